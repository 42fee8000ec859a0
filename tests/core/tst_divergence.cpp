// Divergence is a result: legal settings that drive a run to non-finite numbers end it
// "diverged", naming the first non-finite value and its step; such a run's agent is never saved
// (the old file stays as it was); a sweep counts divergences apart from failures; `train` exits 3.
#include "hbac/AgentFile.hpp"
#include "hbac/GridSweep.hpp"
#include "hbac/SweepReport.hpp"
#include "hbac/Trainer.hpp"

#include <nlohmann/json.hpp>

#include <QProcess>
#include <QTemporaryDir>
#include <QtTest>

#include <cmath>
#include <fstream>
#include <sstream>

using namespace hbac;
using nlohmann::json;

namespace {
Config preset(const std::string& name)
{
    return loadPreset(std::string(HBAC_SOURCE_DIR) + "/presets/" + name + ".json");
}

std::string readAll(const QString& path)
{
    std::ifstream in(path.toStdString(), std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

Config withSets(Config c, const QStringList& sets)
{
    for (const QString& s : sets) {
        const auto eq = s.indexOf('=');
        setParameter(c, s.left(eq).toStdString(), s.mid(eq + 1).toStdString());
    }
    return c;
}
} // namespace

class TestDivergence : public QObject {
    Q_OBJECT
private slots:
    // The cases a hostile user found: each ends "diverged" at a step, with what went wrong.
    void legalSettingsThatDivergeSayWhereAndWhat_data()
    {
        QTest::addColumn<QString>("name");
        QTest::addColumn<QStringList>("sets");
        QTest::addColumn<QString>("what");
        QTest::newRow("case 6, action rate .3")
            << "table1-case6-direct-17hz" << QStringList{"bac.action.learning_rate=0.3"} << "critic output";
        QTest::newRow("case 1, action rate .3")
            << "table1-case1-indirect-50hz" << QStringList{"bac.action.learning_rate=0.3"} << "level 1 action";
        QTest::newRow("case 4, action rate .3")
            << "table1-case4-direct-50hz" << QStringList{"bac.action.learning_rate=0.3"} << "critic output";
        QTest::newRow("two levels, action rate .5")
            << "table2-indirect-erl" << QStringList{"bac.action.learning_rate=0.5"} << "level 1 action";
        QTest::newRow("huge force on a light cart")
            << "table1-case1-indirect-50hz" << QStringList{"plant.force_max=10000", "plant.cart_mass=0.001"}
            << "model network weights (pretraining)";
    }

    void legalSettingsThatDivergeSayWhereAndWhat()
    {
        QFETCH(QString, name);
        QFETCH(QStringList, sets);
        QFETCH(QString, what);
        const Config c = withSets(preset(name.toStdString()), sets);
        Trainer t(c, 1);
        QTemporaryDir dir;
        const QString path = dir.filePath("agent.json");
        saveAgent(t, path.toStdString()); // a good agent, to be kept
        const std::string good = readAll(path);
        std::int64_t steps = 0;
        while (!t.finished())
            t.step(), ++steps;
        const ExperimentResult r = t.result();
        QVERIFY2(r.diverged.has_value(), qPrintable(QString::fromStdString(r.endedBy())));
        QCOMPARE(QString::fromStdString(r.diverged->what), what);
        QCOMPARE(QString::fromStdString(r.endedBy()), QStringLiteral("diverged"));
        QVERIFY(!r.success);
        // The step is the control step that gave the value, counted as the result counts steps;
        // the run stops there.
        QCOMPARE(r.diverged->step, r.steps);
        QCOMPARE(QString::fromStdString(r.phases.back().endedBy), QStringLiteral("diverged"));
        if (what.contains("pretraining"))
            QCOMPARE(r.diverged->step, std::int64_t{0});
        else
            QVERIFY(r.diverged->step > 0 && r.diverged->step < 10'000'000);
        // Trials and their records agree, the cut trial included.
        QCOMPARE(static_cast<int>(r.trialSteps.size()), r.trials);
        // The shown state is the last finite one.
        QVERIFY(nonFiniteState(t.run().state()) == nullptr);
        const json j = resultToJson(r, name.toStdString(), 0.0);
        QCOMPARE(QString::fromStdString(j["ended_by"].get<std::string>()), QStringLiteral("diverged"));
        QCOMPARE(j["diverged"]["step"].get<std::int64_t>(), r.diverged->step);

        std::string why;
        try {
            saveAgent(t, path.toStdString());
        } catch (const AgentError& e) {
            why = e.what();
        }
        QVERIFY2(why.find("diverged (" + what.toStdString()) != std::string::npos
                     && why.find("left as it was") != std::string::npos,
                 why.c_str());
        QCOMPARE(readAll(path), good);
        QVERIFY(loadAgent(path.toStdString()) != nullptr);
    }

    // A run stopped before it diverges is saved and resumes into the same divergence.
    void resumedRunDivergesAtTheSameStep()
    {
        const Config c = withSets(preset("table1-case4-direct-50hz"), {"bac.action.learning_rate=0.3"});
        Trainer whole(c, 2);
        while (!whole.finished())
            whole.step();
        const ExperimentResult w = whole.result();
        QVERIFY(w.diverged.has_value());
        Trainer first(c, 2);
        for (std::int64_t k = 0; k < w.diverged->step / 2; ++k)
            first.step();
        QVERIFY(!first.finished());
        QTemporaryDir dir;
        const std::string path = dir.filePath("before.json").toStdString();
        saveAgent(first, path);
        // On the way to the divergence every save either is refused or loads: a file that
        // cannot be read back is never written.
        {
            Trainer near(c, 2);
            const std::string probe = dir.filePath("near.json").toStdString();
            int refused = 0, loaded = 0;
            for (std::int64_t k = 0; !near.finished(); ++k) {
                near.step();
                if (k % 10 != 0 && k + 50 < w.diverged->step)
                    continue;
                try {
                    saveAgent(near, probe);
                } catch (const AgentError& e) {
                    ++refused;
                    continue;
                }
                QVERIFY(loadAgent(probe) != nullptr);
                ++loaded;
            }
            QVERIFY2(refused > 0 && loaded > 0, qPrintable(QString("%1 refused, %2 loaded").arg(refused).arg(loaded)));
        }
        auto resumed = loadAgent(path);
        while (!resumed->finished())
            resumed->step();
        const ExperimentResult r = resumed->result();
        QVERIFY(r.diverged.has_value());
        QCOMPARE(r.diverged->step, w.diverged->step);
        QCOMPARE(r.diverged->what, w.diverged->what);
        QCOMPARE(r.trialSteps, w.trialSteps);
    }

    // A non-finite number that is no divergence of the run (put there by hand) is still never
    // saved: the refusal names its place in the file.
    void nonFiniteNumberIsNeverSaved()
    {
        Trainer t(preset("table1-case4-direct-50hz"), 1);
        QTemporaryDir dir;
        const std::string path = dir.filePath("a.json").toStdString();
        saveAgent(t, path);
        const std::string good = readAll(QString::fromStdString(path));
        t.run().level(0).bac->criticNetwork().net().weights().V(0, 1) = std::nan("");
        std::string why;
        try {
            saveAgent(t, path);
        } catch (const AgentError& e) {
            why = e.what();
        }
        QVERIFY2(why.find("is not a finite number") != std::string::npos && why.find("/engine/") != std::string::npos,
                 why.c_str());
        QCOMPARE(readAll(QString::fromStdString(path)), good);
    }

    // A sweep counts the runs that diverged apart from the failures, and merge holds runs to
    // what ended them.
    void sweepCountsDivergedRuns()
    {
        GridSweepSpec spec;
        spec.preset = "table1-case4-direct-50hz";
        spec.base = preset("table1-case4-direct-50hz");
        spec.grid = {parseGridAxis("bac.action.learning_rate=0.3,0.05")};
        spec.base.experiment.max_trials = 300;
        spec.firstSeed = 1;
        spec.lastSeed = 2;
        const json out = runGridSweep(spec, 2);
        const json& diverging = out["cells"][0];
        const json& calm = out["cells"][1];
        QCOMPARE(diverging["diverged"].get<int>(), 2);
        QCOMPARE(calm["diverged"].get<int>(), 0);
        for (const json& r : diverging["runs"]) {
            QCOMPARE(r["ended_by"].get<std::string>(), std::string("diverged"));
            QVERIFY(r["diverged"]["step"].get<std::int64_t>() > 0);
        }
        const std::string md = sweepMarkdown(out);
        QVERIFY2(md.find("0/2 (0–66 %), 2 diverged") != std::string::npos, md.c_str());
        QVERIFY(sweepReport(out).rows[1].diverged == 0);

        GridSweepSpec half = spec;
        half.shardCount = 2;
        half.shardIndex = 1;
        const json a = runGridSweep(half, 1);
        half.shardIndex = 2;
        const json b = runGridSweep(half, 1);
        QCOMPARE(mergeSweeps({a, b})["cells"][0]["diverged"].get<int>(), 2);
        const auto refused = [&](const std::function<void(json&)>& doctor) {
            json bad = a;
            doctor(bad);
            try {
                mergeSweeps({bad, b});
            } catch (const std::runtime_error& e) {
                return std::string(e.what());
            }
            return std::string();
        };
        QVERIFY(refused([](json& j) { j["cells"][0]["runs"][0].erase("diverged"); }).find("diverged") != std::string::npos);
        QVERIFY(refused([](json& j) {
                    json& r = j["cells"][1]["runs"][0];
                    r["ended_by"] = r["success"].get<bool>() ? "trial limit" : "success";
                }).find("ended_by") != std::string::npos);
        QVERIFY(refused([](json& j) { j["cells"][0]["runs"][0]["diverged"]["step"] = 1e12; }).find("step") != std::string::npos);
        QVERIFY(refused([](json& j) { j["cells"][0]["diverged"] = 0; }).find("diverged") != std::string::npos);
    }

    // train: the result says "diverged", the exit status is 3, and --save-agent keeps the old file.
    void trainExitsThreeAndKeepsTheOldAgent()
    {
        QTemporaryDir dir;
        const QString agent = dir.filePath("ag.json");
        QProcess first;
        first.start(QStringLiteral(HBAC_CLI), {"train", "--preset", "table1-case4-direct-50hz", "--steps", "100",
                                               "--save-agent", agent});
        QVERIFY(first.waitForFinished(-1));
        QCOMPARE(first.exitCode(), 0);
        const std::string good = readAll(agent);
        QProcess p;
        p.start(QStringLiteral(HBAC_CLI), {"train", "--preset", "table1-case4-direct-50hz", "--set",
                                           "bac.action.learning_rate=0.3", "--save-agent", agent});
        QVERIFY(p.waitForFinished(-1));
        const QString err = QString::fromUtf8(p.readAllStandardError());
        const json out = json::parse(p.readAllStandardOutput().toStdString());
        QCOMPARE(p.exitCode(), 3);
        QCOMPARE(out["ended_by"].get<std::string>(), std::string("diverged"));
        QVERIFY2(err.contains("the run diverged: critic output was not a finite number at step "), qPrintable(err));
        QVERIFY2(err.contains("left as it was"), qPrintable(err));
        QCOMPARE(readAll(agent), good);
    }
};

QTEST_GUILESS_MAIN(TestDivergence)
#include "tst_divergence.moc"
