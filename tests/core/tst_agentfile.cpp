// Agent files: round trips of every kind, exact resume, atomic saves, and every class of bad file.
#include "hbac/AgentFile.hpp"

#include <nlohmann/json.hpp>

#include <QtTest>

#include <functional>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <sys/resource.h>

using namespace hbac;
using nlohmann::json;

namespace {
Config preset(const char* name)
{
    return loadPreset(std::string(HBAC_SOURCE_DIR) + "/presets/" + name);
}

std::string tempPath(const std::string& name)
{
    return (std::filesystem::temp_directory_path() / ("hbac-tst-agent-" + name)).string();
}

std::string readAll(const std::string& path)
{
    std::ifstream in(path, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

std::string errorOf(const json& j)
{
    try {
        agentFromJson(j);
    } catch (const AgentError& e) {
        return e.what();
    }
    return "";
}

json sampleAgent()
{
    Config c = preset("ri-indirect.json");
    Trainer t(c, 3);
    for (int i = 0; i < 3000; ++i)
        t.step();
    return agentToJson(t);
}
} // namespace

class TestAgentFile : public QObject {
    Q_OBJECT
private slots:
    void roundTripEveryKind_data()
    {
        QTest::addColumn<QString>("preset");
        QTest::addColumn<int>("steps");
        QTest::addColumn<int>("levels");
        QTest::newRow("single indirect") << "table1-case2-indirect-25hz.json" << 5000 << 1;
        QTest::newRow("single direct") << "table1-case6-direct-17hz.json" << 5000 << 1;
        QTest::newRow("two-level indirect ERL") << "table2-indirect-erl.json" << 60000 << 2;
        QTest::newRow("two-level direct ERL") << "table2-direct-erl.json" << 60000 << 2;
        QTest::newRow("two-level RI") << "ri-indirect.json" << 30000 << 2;
        QTest::newRow("three levels") << "table2-indirect-erl.json" << 20000 << 3;
    }

    void roundTripEveryKind()
    {
        QFETCH(QString, preset);
        QFETCH(int, steps);
        QFETCH(int, levels);
        Config c = ::preset(preset.toLatin1().constData());
        c.hierarchy.levels = levels;
        if (levels == 3)
            c.hierarchy.periods[0] = 5;
        Trainer t(c, 11);
        for (int i = 0; i < steps && !t.finished(); ++i)
            t.step();
        const json a = agentToJson(t);
        QCOMPARE(a["format_version"].get<int>(), kAgentFormatVersion);
        QVERIFY(a.contains("program_version"));
        const auto back = agentFromJson(a);
        QCOMPARE(agentToJson(*back).dump(), a.dump());
        QCOMPARE(back->levels(), levels);
        QCOMPARE(back->totalSteps(), t.totalSteps());
    }

    void resumeIsExact_data()
    {
        QTest::addColumn<QString>("preset");
        QTest::addColumn<int>("n");
        QTest::addColumn<int>("m");
        QTest::newRow("single level") << "table1-case1-indirect-50hz.json" << 7000 << 9000;
        QTest::newRow("direct") << "table1-case5-direct-25hz.json" << 4000 << 6000;
        QTest::newRow("two-level RI, inside phase II") << "ri-indirect.json" << 50000 << 60000;
        QTest::newRow("two-level ERL, across phases") << "table2-indirect-erl.json" << 9000 << 300000;
    }

    void resumeIsExact()
    {
        QFETCH(QString, preset);
        QFETCH(int, n);
        QFETCH(int, m);
        const Config c = ::preset(preset.toLatin1().constData());
        Trainer straight(c, 5);
        for (int i = 0; i < n + m && !straight.finished(); ++i)
            straight.step();

        Trainer first(c, 5);
        for (int i = 0; i < n && !first.finished(); ++i)
            first.step();
        const std::string path = tempPath("resume.json");
        saveAgent(first, path);
        auto resumed = loadAgent(path);
        for (int i = 0; i < m && !resumed->finished(); ++i)
            resumed->step();
        QCOMPARE(resumed->totalSteps(), straight.totalSteps());
        QCOMPARE(resultToJson(resumed->result(), "p", 0).dump(), resultToJson(straight.result(), "p", 0).dump());
        QCOMPARE(metricsCsv(resumed->result()), metricsCsv(straight.result()));
        QCOMPARE(agentToJson(*resumed).dump(), agentToJson(straight).dump());
    }

    void evaluationLeavesTheRunAlone()
    {
        Trainer t(preset("table2-indirect-erl.json"), 2);
        for (int i = 0; i < 20000; ++i)
            t.step();
        const std::string before = agentToJson(t).dump();
        const Evaluation e = t.evaluate(3000, 9);
        QVERIFY(e.stepsBalanced > 0);
        QCOMPARE(agentToJson(t).dump(), before);
        const Evaluation again = t.evaluate(3000, 9);
        QCOMPARE(again.stepsBalanced, e.stepsBalanced);
    }

    void failedSaveLeavesTheOldFile()
    {
        Trainer t(preset("table1-case2-indirect-25hz.json"), 1);
        const std::string path = tempPath("atomic.json");
        saveAgent(t, path);
        const std::string old = readAll(path);
        QVERIFY(old.size() > 2000);
        for (int i = 0; i < 1000; ++i)
            t.step();
        // Fail in the middle of the write: the file size limit stops it after 1,000 bytes.
        std::signal(SIGXFSZ, SIG_IGN);
        rlimit saved{};
        getrlimit(RLIMIT_FSIZE, &saved);
        rlimit small = saved;
        small.rlim_cur = 1000;
        setrlimit(RLIMIT_FSIZE, &small);
        bool threw = false;
        try {
            saveAgent(t, path);
        } catch (const AgentError& e) {
            threw = std::string(e.what()).find("cannot write") != std::string::npos;
        }
        setrlimit(RLIMIT_FSIZE, &saved);
        QVERIFY(threw);
        QCOMPARE(readAll(path), old);
        const auto dir = std::filesystem::path(path).parent_path();
        for (const auto& e : std::filesystem::directory_iterator(dir))
            QVERIFY2(e.path().filename().string().find(".hbac-tst-agent-atomic.json.tmp") == std::string::npos,
                     "the temporary file was left behind");
        // And a save into a missing folder fails without creating anything.
        QVERIFY_THROWS_EXCEPTION(AgentError, saveAgent(t, tempPath("no-such-dir/agent.json")));
    }

    // A run that diverged (an action learning rate of 0.3 on Table 1 case 6 makes the weights
    // NaN within 2,000 steps) is not saved: the error names the first non-finite field by its JSON
    // pointer, and the agent saved before it, at the same path, is left as it was.
    void badFilesNameTheProblem_data()
    {
        QTest::addColumn<QString>("what");
        QTest::addColumn<QString>("message");
        QTest::newRow("not an object") << "array" << "JSON object";
        QTest::newRow("not an agent") << "format" << "not an HBAC agent";
        QTest::newRow("newer version") << "version" << "newer";
        QTest::newRow("wrong type") << "type" << "engine.total_steps";
        QTest::newRow("wrong size") << "size" << "engine.levels[0].bac.action.W";
        QTest::newRow("NaN weight") << "nan" << "engine.levels[1].bac.critic.V.data[2]";
        QTest::newRow("huge size") << "huge" << "engine.levels[0].bac.model.W";
        QTest::newRow("weight near 1e308") << "bigweight" << "engine.levels[0].bac.action.W.data[0]': magnitude above 1e6";
        QTest::newRow("plant state near 1e308") << "bigstate" << "engine.state[1]': magnitude above 1e6";
        // Beyond where a trial reaches: ten times the configured limits (CartPole::beyondReach).
        QTest::newRow("cart beyond reach") << "farcart" << "engine.state': x = 25 is beyond 10 x plant.x_limit (2.4)";
        QTest::newRow("pole beyond reach") << "farpole" << "engine.state': theta = -2.2 rad is beyond 10 x plant.theta_limit_deg";
        QTest::newRow("cart beyond reach, one level") << "farcart1" << "engine.state': x = -24.5 is beyond 10 x plant.x_limit (2.4)";
        QTest::newRow("momentum of 2e6") << "bigmomentum" << "engine.levels[1].bac.critic.dV.data[0]': magnitude above 1e6";
        QTest::newRow("bad parameter") << "param" << "bac.gamma";
        QTest::newRow("missing field") << "missing" << "engine.rng.noise";
        QTest::newRow("inconsistent counts") << "counts" << "engine.trial_steps";
        QTest::newRow("phase out of range") << "phase" << "engine.phase";
    }

    void badFilesNameTheProblem()
    {
        QFETCH(QString, what);
        QFETCH(QString, message);
        json j = sampleAgent();
        const std::string w = what.toStdString();
        if (w == "array")
            j = json::array({1, 2});
        else if (w == "format")
            j["format"] = "something else";
        else if (w == "version")
            j["format_version"] = kAgentFormatVersion + 1;
        else if (w == "type")
            j["engine"]["total_steps"] = "many";
        else if (w == "size")
            j["engine"]["levels"][0]["bac"]["action"]["W"]["cols"] = 4;
        else if (w == "nan")
            j["engine"]["levels"][1]["bac"]["critic"]["V"]["data"][2] = nullptr;
        else if (w == "huge")
            j["engine"]["levels"][0]["bac"]["model"]["W"]["rows"] = 1e12;
        else if (w == "bigweight")
            j["engine"]["levels"][0]["bac"]["action"]["W"]["data"][0] = 1e307;
        else if (w == "bigstate")
            j["engine"]["state"][1] = -1e307;
        else if (w == "farcart")
            j["engine"]["state"][0] = 25.0;
        else if (w == "farpole")
            j["engine"]["state"][2] = -2.2;
        else if (w == "farcart1") {
            Trainer one(preset("table1-case2-indirect-25hz.json"), 1);
            for (int i = 0; i < 200; ++i)
                one.step();
            j = agentToJson(one);
            j["engine"]["state"][0] = -24.5;
        } else if (w == "bigmomentum")
            j["engine"]["levels"][1]["bac"]["critic"]["dV"]["data"][0] = 2e6;
        else if (w == "param")
            j["config"]["bac"]["gamma"] = 7.0;
        else if (w == "missing")
            j["engine"]["rng"].erase("noise");
        else if (w == "counts")
            j["engine"]["total_trials"] = j["engine"]["total_trials"].get<int>() + 1;
        else if (w == "phase")
            j["engine"]["phase"] = 9;
        const std::string msg = errorOf(j);
        QVERIFY2(msg.find(message.toStdString()) != std::string::npos, msg.c_str());
    }

    // A plant state no trial reaches is never saved either: the limits edited down while the cart
    // is away from the centre, then a save before the next step is refused and the old file kept;
    // one step later the trial has ended and the save goes through.
    void plantBeyondReachIsNotSaved()
    {
        Trainer t(preset("table1-case2-indirect-25hz.json"), 1);
        const std::string path = tempPath("reach-agent.json");
        saveAgent(t, path);
        const std::string old = readAll(path);
        for (int i = 0; i < 1000000 && std::abs(t.run().state().x) < 0.2; ++i)
            t.step();
        const double x = t.run().state().x;
        QVERIFY(std::abs(x) > 10 * 0.01);
        QVERIFY(t.setParameter("start.x", "0"));
        QVERIFY(t.setParameter("plant.x_limit", "0.01"));
        QVERIFY(t.run().plant().beyondReach(t.run().state()).find("plant.x_limit") != std::string::npos);
        std::string msg;
        try {
            saveAgent(t, path);
        } catch (const AgentError& e) {
            msg = e.what();
        }
        QVERIFY2(msg.find("x = ") != std::string::npos && msg.find("left as it was") != std::string::npos, msg.c_str());
        QCOMPARE(readAll(path), old);
        const int trials = t.run().totalTrials();
        t.step();
        QCOMPARE(t.run().totalTrials(), trials + 1);
        saveAgent(t, path);
        QVERIFY(loadAgent(path)->totalSteps() == t.totalSteps());
    }

    void formatOneFilesLoadAndResumeExactly_data()
    {
        QTest::addColumn<QString>("file");
        QTest::addColumn<QString>("preset");
        QTest::addColumn<int>("seed");
        // Written by the version before format 2 (hbac-cli train --steps K --save-agent).
        QTest::newRow("one level, within a trial") << "format1-table1-case2-seed1-5000.json"
                                                   << "table1-case2-indirect-25hz.json" << 1;
        QTest::newRow("two levels, inside a high-level interval")
            << "format1-table2-direct-erl-seed1-44403.json" << "table2-direct-erl.json" << 1;
    }

    void formatOneFilesLoadAndResumeExactly()
    {
        // A format 1 file lacks each BAC's last input and actions; the level's record of its last
        // decision holds them, so the resumed run is still the uninterrupted one.
        QFETCH(QString, file);
        QFETCH(QString, preset);
        QFETCH(int, seed);
        const std::string path = std::string(HBAC_SOURCE_DIR) + "/tests/data/" + file.toStdString();
        QCOMPARE(json::parse(readAll(path))["format_version"].get<int>(), 1);
        auto resumed = loadAgent(path);
        QVERIFY(resumed->totalSteps() > 0);
        while (!resumed->finished())
            resumed->step();
        Trainer straight(::preset(preset.toLatin1().constData()), static_cast<std::uint64_t>(seed));
        while (!straight.finished())
            straight.step();
        QCOMPARE(resultToJson(resumed->result(), "p", 0).dump(), resultToJson(straight.result(), "p", 0).dump());
        QCOMPARE(agentToJson(*resumed)["engine"]["trial_steps"], agentToJson(straight)["engine"]["trial_steps"]);
        // Saved again, it is a format 2 file.
        QCOMPARE(agentToJson(*resumed)["format_version"].get<int>(), kAgentFormatVersion);
    }

    void formatFourFilesLoadAndResumeExactly_data()
    {
        QTest::addColumn<QString>("file");
        QTest::addColumn<QString>("preset");
        QTest::addColumn<int>("seed");
        QTest::addColumn<int>("saved"); // the steps run when it was saved
        // Written by the version before format 5 (hbac-cli train --preset P --seed 3 --steps K
        // --save-agent), whose configuration names the levels bac, bac2, bac3.
        QTest::newRow("one level, inside the model's pretraining") << "format4-table1-case1-seed3-500.json"
                                                                  << "table1-case1-indirect-50hz.json" << 3 << 500;
        QTest::newRow("three levels, phase I") << "format4-three-level-cascade-seed3-20000.json"
                                               << "three-level-cascade.json" << 3 << 20000;
    }

    void formatFourFilesLoadAndResumeExactly()
    {
        QFETCH(QString, file);
        QFETCH(QString, preset);
        QFETCH(int, seed);
        QFETCH(int, saved);
        const std::string path = std::string(HBAC_SOURCE_DIR) + "/tests/data/" + file.toStdString();
        const json old = json::parse(readAll(path));
        QCOMPARE(old["format_version"].get<int>(), 4);
        QVERIFY(old["config"].contains("bac2") && old["config"]["hierarchy"].contains("period"));
        auto resumed = loadAgent(path);
        const Config c = ::preset(preset.toLatin1().constData());
        QCOMPARE(configToJson(resumed->config()), configToJson(c)); // the aliases read as the levels they name
        Trainer straight(c, static_cast<std::uint64_t>(seed));
        const std::int64_t more = 30000;
        for (std::int64_t k = 0; k < more && !resumed->finished(); ++k)
            resumed->step();
        for (std::int64_t k = 0; k < saved + more && !straight.finished(); ++k)
            straight.step();
        QCOMPARE(agentToJson(*resumed)["engine"], agentToJson(straight)["engine"]);
        // Saved again, it is of the current format, its levels a list.
        const json again = agentToJson(*resumed);
        QCOMPARE(again["format_version"].get<int>(), kAgentFormatVersion);
        QVERIFY(again["config"]["levels"].is_array() && again["config"]["levels"].size() == std::size_t(kMaxLevels));
        QVERIFY(!again["config"].contains("bac2"));
        // A key a format 4 file lacks is named as that format spells it.
        json missing = old;
        missing["config"]["bac2"].erase("gamma");
        const std::string cut = tempPath("format4-missing.json");
        std::ofstream(cut, std::ios::binary) << missing.dump();
        try {
            loadAgent(cut);
            QFAIL("a format 4 file without bac2.gamma loaded");
        } catch (const AgentError& e) {
            QVERIFY2(std::string(e.what()).find("agent field 'config.bac2.gamma': missing") != std::string::npos, e.what());
        }
    }

    void formatFiveSingleLevelFilesLoadAndResumeExactly_data()
    {
        QTest::addColumn<QString>("file");
        QTest::addColumn<QString>("preset");
        QTest::addColumn<int>("seed");
        QTest::addColumn<int>("saved"); // the steps run when it was saved (pretraining included)
        // Written by the version before format 6 (hbac-cli train --preset P --seed S [--steps K]
        // --save-agent), whose single level had a state layout of its own.
        QTest::newRow("within a trial, after the pretraining") << "format5-table1-case2-seed1-45000.json"
                                                               << "table1-case2-indirect-25hz.json" << 1 << 45000;
        QTest::newRow("finished: success") << "format5-table1-case2-seed2-finished.json"
                                           << "table1-case2-indirect-25hz.json" << 2 << -1;
        QTest::newRow("finished: trial limit") << "format5-table1-case5-seed2-finished.json"
                                               << "table1-case5-direct-25hz.json" << 2 << -1;
    }

    void formatFiveSingleLevelFilesLoadAndResumeExactly()
    {
        QFETCH(QString, file);
        QFETCH(QString, preset);
        QFETCH(int, seed);
        QFETCH(int, saved);
        const std::string path = std::string(HBAC_SOURCE_DIR) + "/tests/data/" + file.toStdString();
        const json old = json::parse(readAll(path));
        QCOMPARE(old["format_version"].get<int>(), 5);
        QVERIFY(old["engine"].contains("trial") && old["engine"].contains("bac") && !old["engine"].contains("levels"));
        auto resumed = loadAgent(path);
        Trainer straight(::preset(preset.toLatin1().constData()), static_cast<std::uint64_t>(seed));
        const std::int64_t more = 30000;
        for (std::int64_t k = 0; k < more && !resumed->finished(); ++k)
            resumed->step();
        for (std::int64_t k = 0; (saved < 0 || k < saved + more) && !straight.finished(); ++k)
            straight.step();
        QCOMPARE(resumed->finished(), straight.finished());
        QCOMPARE(resultToJson(resumed->result(), "p", 0).dump(), resultToJson(straight.result(), "p", 0).dump());
        json a = agentToJson(*resumed)["engine"], b = agentToJson(straight)["engine"];
        QCOMPARE(a["levels"][0]["bac"], b["levels"][0]["bac"]);
        if (saved < 0) {
            // The old layout did not keep the level's record of its last decision, which the next
            // step rewrites: a run that has finished takes none.
            for (const char* key : {"input", "action", "state_at_decision", "cost_sum", "interval_steps", "deciding"})
                a["levels"][0].erase(key), b["levels"][0].erase(key);
        }
        QCOMPARE(a, b);
        QCOMPARE(agentToJson(*resumed)["format_version"].get<int>(), kAgentFormatVersion);
        // An error in such a file names the field as that layout spells it.
        const std::vector<std::pair<std::function<void(json&)>, std::string>> broken{
            {[](json& e) { e["bac"]["action"]["W"]["cols"] = 7; }, "agent field 'engine.bac.action.W"},
            {[](json& e) { e["trial"] = "many"; }, "agent field 'engine.trial'"},
            {[](json& e) { e["trial"] = e["trial"].get<int>() + 1; }, "agent field 'engine.trial_steps'"},
            {[](json& e) { e.erase("model_steps"); }, "agent field 'engine.model_steps': missing"},
            {[](json& e) { e["levels"] = json::array(); }, "agent field 'engine.levels': unknown key"},
            {[](json& e) { e["bac"]["junk"] = 1; }, "agent field 'engine.bac.junk': unknown key"},
        };
        for (const auto& [spoil, message] : broken) {
            json j = old;
            spoil(j["engine"]);
            const std::string msg = errorOf(j);
            QVERIFY2(msg.find(message) != std::string::npos, (message + " not in: " + msg).c_str());
        }
    }

    void unreadableFilesAreErrors()
    {
        const std::string truncated = tempPath("truncated.json");
        const std::string text = sampleAgent().dump();
        std::ofstream(truncated, std::ios::binary) << text.substr(0, text.size() / 2);
        try {
            loadAgent(truncated);
            QFAIL("a truncated file loaded");
        } catch (const AgentError& e) {
            QVERIFY(std::string(e.what()).find("not valid JSON") != std::string::npos);
        }
        const std::string garbage = tempPath("garbage.json");
        std::ofstream(garbage, std::ios::binary) << "\x89PNG\r\n not json at all";
        QVERIFY_THROWS_EXCEPTION(AgentError, loadAgent(garbage));
        QVERIFY_THROWS_EXCEPTION(AgentError, loadAgent(tempPath("does-not-exist.json")));
    }
};

QTEST_GUILESS_MAIN(TestAgentFile)
#include "tst_agentfile.moc"
