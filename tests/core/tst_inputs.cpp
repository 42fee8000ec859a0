// A bound on every input and one way to read it: the grid's size capped before anything is
// built, a worker's failure an error and not an abort, agents read strictly (unknown keys,
// missing configuration keys, seeds above 2^53, a level's state in another level's place),
// JSON refused in a pass that builds nothing, and one number grammar for --set and presets.
#include "hbac/AgentFile.hpp"
#include "hbac/Files.hpp"
#include "hbac/GridSweep.hpp"
#include "hbac/Parallel.hpp"
#include "hbac/Trainer.hpp"

#include <nlohmann/json.hpp>

#include <QTemporaryDir>
#include <QtTest>

#include <fstream>
#include <new>

using namespace hbac;
using nlohmann::json;

namespace {
Config preset(const std::string& name)
{
    return loadPreset(std::string(HBAC_SOURCE_DIR) + "/presets/" + name + ".json");
}

template <class F>
std::string errorOf(F&& f)
{
    try {
        f();
    } catch (const std::exception& e) {
        return e.what();
    }
    return "";
}

json agentOf(const std::string& name, int steps)
{
    Trainer t(preset(name), 2);
    for (int k = 0; k < steps; ++k)
        t.step();
    return agentToJson(t);
}
} // namespace

class TestInputs : public QObject {
    Q_OBJECT
private slots:
    void gridIsBoundedBeforeItIsBuilt()
    {
        GridSweepSpec spec;
        spec.preset = "table1-case4-direct-50hz";
        spec.base = preset("table1-case4-direct-50hz");
        std::string values;
        for (int k = 1; k <= 30; ++k)
            values += (k > 1 ? "," : "") + std::to_string(0.9 + k * 0.001);
        for (const char* key : {"bac.gamma", "bac.noise", "bac.action.learning_rate", "bac.critic.learning_rate"})
            spec.grid.push_back(parseGridAxis(std::string(key) + "=" + values));
        spec.firstSeed = 1;
        spec.lastSeed = 30;
        const std::string e = errorOf([&] { runGridSweep(spec, 2); });
        QVERIFY2(e.find("810,000 grid cells x 30 seeds = 24,300,000 experiments") != std::string::npos
                     && e.find("at most 1,000,000") != std::string::npos && e.find("GB") != std::string::npos,
                 e.c_str());
    }

    // A task that fails on a worker thread, out of memory included, is an error on the
    // caller's thread, after every worker has stopped.
    void workerFailureIsAnError()
    {
        // Two threads: the error reaches the caller once every task that started has ended. (How
        // many the other thread starts before it sees the failure depends on scheduling.)
        std::atomic<int> started{0}, ended{0};
        const std::string e = errorOf([&] {
            parallelFor(1000, 2, [&](std::size_t i) {
                ++started;
                if (i == 3)
                    throw std::bad_alloc();
                ++ended;
            });
        });
        QVERIFY2(e.find("out of memory while running experiments") != std::string::npos, e.c_str());
        QCOMPARE(ended.load(), started.load() - 1);
        // One thread: no task starts after the one that failed.
        std::atomic<int> ran{0};
        const std::string one = errorOf([&] {
            parallelFor(1000, 1, [&](std::size_t i) {
                ++ran;
                if (i == 3)
                    throw std::bad_alloc();
            });
        });
        QVERIFY2(one.find("out of memory while running experiments") != std::string::npos, one.c_str());
        QCOMPARE(ran.load(), 4);
        const std::string other = errorOf([] { parallelFor(4, 2, [](std::size_t) { throw std::runtime_error("named"); }); });
        QCOMPARE(other, std::string("named"));
    }

    // An experiment of a sweep that runs out of memory is left out and said so; the others
    // finish, and merge refuses the incomplete shard.
    void sweepOutOfMemoryKeepsTheRest()
    {
        GridSweepSpec spec;
        spec.preset = "table1-case4-direct-50hz";
        spec.base = preset("table1-case4-direct-50hz");
        spec.base.experiment.max_trials = 5;
        spec.firstSeed = 1;
        spec.lastSeed = 4;
        spec.shardCount = 2;
        qputenv("HBAC_TEST_OUT_OF_MEMORY_AT", "1");
        const json out = runGridSweep(spec, 2);
        qunsetenv("HBAC_TEST_OUT_OF_MEMORY_AT");
        QCOMPARE(out["runs"].size(), std::size_t{1});
        QCOMPARE(out["runs"][0]["seed"].get<int>(), 1);
        QVERIFY2(out["error"].get<std::string>().find("out of memory in 1 of 2 experiments") != std::string::npos,
                 out["error"].dump().c_str());
        spec.shardIndex = 2;
        const json other = runGridSweep(spec, 2);
        QVERIFY(!other.contains("error"));
        QVERIFY(errorOf([&] { mergeSweeps({out, other}); }).find("is incomplete: out of memory") != std::string::npos);
    }

    void agentsAreReadStrictly_data()
    {
        QTest::addColumn<QString>("edit");
        QTest::addColumn<QString>("message");
        QTest::newRow("unknown top-level key") << "top" << "agent field 'junk': unknown key";
        QTest::newRow("unknown key in a level") << "nested" << "agent field 'engine.levels[1].bac.junk': unknown key";
        QTest::newRow("unknown key in the engine") << "engine" << "agent field 'engine.extra': unknown key";
        QTest::newRow("a missing configuration key") << "missing" << "agent field 'config.plant.servo_rate_hz': missing";
        QTest::newRow("a seed above 2^53") << "seed" << "agent field 'seed': expected an integer in [0, 2^53]";
        QTest::newRow("level 1 in level 2's place") << "swap" << "engine.levels[1].level': is the state of level 1";
        QTest::newRow("a level of another role") << "role" << "engine.levels[0].role': is \"track_x_dot\"";
        QTest::newRow("a level without its place") << "noplace" << "engine.levels[2].level': missing";
    }

    void agentsAreReadStrictly()
    {
        QFETCH(QString, edit);
        QFETCH(QString, message);
        json j = agentOf("three-level-cascade", 3000);
        QVERIFY(agentFromJson(j) != nullptr); // as saved, it loads
        const std::string e = edit.toStdString();
        if (e == "top")
            j["junk"] = json::array({1, 2, 3});
        else if (e == "nested")
            j["engine"]["levels"][1]["bac"]["junk"] = 1;
        else if (e == "engine")
            j["engine"]["extra"] = json::object();
        else if (e == "missing")
            j["config"]["plant"].erase("servo_rate_hz");
        else if (e == "seed")
            j["seed"] = (std::uint64_t{1} << 53) + 1;
        else if (e == "swap") {
            json level0 = j["engine"]["levels"][0];
            level0["role"] = j["engine"]["levels"][1]["role"];
            j["engine"]["levels"][1] = level0;
        } else if (e == "role")
            j["engine"]["levels"][0]["role"] = "track_x_dot";
        else if (e == "noplace")
            j["engine"]["levels"][2].erase("level");
        const std::string why = errorOf([&] { agentFromJson(j); });
        QVERIFY2(why.find(message.toStdString()) != std::string::npos, why.c_str());
    }

    // Files of earlier formats still load: keys added since take their defaults, and their
    // levels did not state their place.
    void earlierFormatsStillLoad()
    {
        json j = agentOf("table2-indirect-erl", 2000);
        j["format_version"] = 3;
        j["config"]["plant"].erase("servo_rate_hz");
        for (json& L : j["engine"]["levels"]) {
            L.erase("level");
            L.erase("role");
        }
        const auto t = agentFromJson(j);
        QVERIFY(t != nullptr);
        QCOMPARE(t->config().plant.servo_rate_hz, Config{}.plant.servo_rate_hz);
        QCOMPARE(agentToJson(*t)["format_version"].get<int>(), kAgentFormatVersion);
        QVERIFY(agentToJson(*t)["config"]["plant"].contains("servo_rate_hz"));
    }

    // A refused document is refused before its tree is built: an unknown top-level key of an
    // agent with a large array under it, too many values, too deep.
    void jsonIsBoundedBeforeItIsBuilt()
    {
        QTemporaryDir dir;
        const std::string path = dir.filePath("junk.json").toStdString();
        {
            std::ofstream out(path);
            out << R"({"format": "hbac-agent", "junk": [)";
            for (int k = 0; k < 2'000'000; ++k)
                out << (k ? ",1" : "1");
            out << "]}";
        }
        const std::string e = errorOf([&] { loadAgent(path); });
        QVERIFY2(e.find("has an unknown key 'junk'") != std::string::npos, e.c_str());
        JsonShape small;
        small.maxValues = 1000;
        QVERIFY(errorOf([&] { parseJson("[1,,2]", "x", small); }).find("not valid JSON") != std::string::npos);
        std::string many = "[";
        for (int k = 0; k < 2000; ++k)
            many += k ? ",0" : "0";
        many += "]";
        QVERIFY(errorOf([&] { parseJson(many, "x", small); }).find("holds more than 1000 values") != std::string::npos);
        QVERIFY(errorOf([&] { parseJson(many, "x"); }).empty());
    }

    void oneNumberGrammar_data()
    {
        QTest::addColumn<QString>("key");
        QTest::addColumn<QString>("value");
        QTest::addColumn<bool>("taken");
        QTest::newRow("decimal") << "bac.gamma" << "0.5" << true;
        QTest::newRow("exponent") << "bac.gamma" << "5e-1" << true;
        QTest::newRow("plus sign") << "bac.gamma" << "+0.5" << true;
        QTest::newRow("hexadecimal") << "bac.gamma" << "0x0.5" << false;
        QTest::newRow("leading space") << "bac.gamma" << " 0.5" << false;
        QTest::newRow("trailing space") << "bac.gamma" << "0.5 " << false;
        QTest::newRow("inf") << "bac.gamma" << "inf" << false;
        QTest::newRow("integer") << "experiment.max_trials" << "200" << true;
        QTest::newRow("integer with exponent") << "experiment.max_trials" << "2e2" << true;
        QTest::newRow("not whole") << "experiment.max_trials" << "200.5" << false;
        QTest::newRow("hex integer") << "experiment.max_trials" << "0x10" << false;
        QTest::newRow("seed 2^53") << "experiment.seed" << "9007199254740992" << true;
        QTest::newRow("seed 2^53 + 1") << "experiment.seed" << "9007199254740993" << false;
    }

    void oneNumberGrammar()
    {
        QFETCH(QString, key);
        QFETCH(QString, value);
        QFETCH(bool, taken);
        Config c;
        const std::string e = errorOf([&] { setParameter(c, key.toStdString(), value.toStdString()); });
        QVERIFY2(e.empty() == taken, e.c_str());
        if (!taken)
            QVERIFY2(e.find(key.toStdString()) != std::string::npos, e.c_str());
        if (key == "experiment.seed" && taken)
            QCOMPARE(c.experiment.seed, std::int64_t{9007199254740992});
    }

    void presetKeysAreGivenOnce()
    {
        const std::string e = errorOf([] {
            configFromJson(json::parse(R"({"plant.servo_rate_hz": 17, "plant": {"servo_rate_hz": 50}})"));
        });
        QVERIFY2(e.find("key 'plant.servo_rate_hz' is given twice") != std::string::npos, e.c_str());
        const std::string big = errorOf([] { configFromJson(json::parse(R"({"experiment": {"seed": 9007199254740993}})")); });
        QVERIFY2(big.find("out of range") != std::string::npos, big.c_str());
    }
};

QTEST_GUILESS_MAIN(TestInputs)
#include "tst_inputs.moc"
