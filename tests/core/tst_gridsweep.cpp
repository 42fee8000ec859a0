// Sweeps over seeds and grid cells: grid expansion, shards, and cancelling a running sweep.
#include "hbac/GridSweep.hpp"
#include "hbac/LearningCurve.hpp"

#include <nlohmann/json.hpp>

#include <QtTest>

#include <chrono>
#include <thread>

using namespace hbac;
using nlohmann::json;

namespace {
GridSweepSpec spec(const char* preset, std::uint64_t last)
{
    GridSweepSpec s;
    s.preset = std::string(HBAC_SOURCE_DIR) + "/presets/" + preset;
    s.base = loadPreset(s.preset);
    s.firstSeed = 1;
    s.lastSeed = last;
    return s;
}
} // namespace

class TestGridSweep : public QObject {
    Q_OBJECT
private slots:
    void gridExpansion()
    {
        const auto cells = expandGrid({parseGridAxis("ri.k1=0.2,0.35"), parseGridAxis("ri.k2=0.07,0.14,0.3")});
        QCOMPARE(cells.size(), std::size_t(6));
        QCOMPARE(cells[0][0].second, std::string("0.2"));
        QCOMPARE(cells[2][1].second, std::string("0.3"));
        QCOMPARE(cells[3][0].second, std::string("0.35"));
        QVERIFY_THROWS_EXCEPTION(ConfigError, parseGridAxis("ri.k1"));
        QVERIFY_THROWS_EXCEPTION(ConfigError, parseGridAxis("ri.k1=-3"));
        QCOMPARE(expandGrid({}).size(), std::size_t(1));
        // A key on two axes is refused, by name.
        QVERIFY_THROWS_EXCEPTION(ConfigError, checkGrid({parseGridAxis("ri.k1=0.2"), parseGridAxis("ri.k1=0.3")}));
        GridSweepSpec twice = spec("table1-case3-indirect-17hz.json", 1);
        twice.grid = {parseGridAxis("bac.gamma=0.9"), parseGridAxis("bac.gamma=0.95")};
        try {
            runGridSweep(twice, 1);
            QFAIL("a key on two axes ran");
        } catch (const ConfigError& e) {
            QVERIFY(std::string(e.what()).find("'bac.gamma' is on two axes") != std::string::npos);
        }
    }

    void shardsPartitionTheWork()
    {
        GridSweepSpec s = spec("table1-case3-indirect-17hz.json", 5);
        s.base.experiment.max_trials = 60;
        s.grid = {parseGridAxis("bac.gamma=0.9,0.95")};
        const json whole = runGridSweep(s, 2);
        std::vector<json> parts;
        int runs = 0;
        for (int i = 1; i <= 3; ++i) {
            s.shardIndex = i;
            s.shardCount = 3;
            parts.push_back(runGridSweep(s, 1));
            for (const auto& c : parts.back()["cells"])
                runs += static_cast<int>(c["runs"].size());
        }
        QCOMPARE(runs, 10); // every (cell, seed) once
        QCOMPARE(mergeSweeps(parts).dump(), whole.dump());
        QCOMPARE(whole["cells"][1]["runs"][4]["seed"].get<int>(), 5);
    }

    void mergeChecksItsShards_data()
    {
        QTest::addColumn<QString>("edit");
        QTest::addColumn<QString>("message");
        QTest::newRow("a seed that is not its") << "seed" << "cells[0].runs[0].seed': expected seed 1";
        QTest::newRow("steps not a number") << "steps" << "cells[0].runs[0].steps': expected a number";
        QTest::newRow("steps to success out of range") << "huge" << "steps_to_success': expected an integer";
        QTest::newRow("a run twice") << "twice" << "runs more than its shard holds";
        QTest::newRow("a run missing") << "missing" << "cells[1].runs[0].seed': expected seed 1 here, found 3";
        QTest::newRow("another preset") << "preset" << "different sweep";
        QTest::newRow("a shard twice") << "shard" << "given twice";
        QTest::newRow("shard index not a number") << "index" << "is not I/N";
        QTest::newRow("NaN model error") << "nan" << "model_error': expected a number";
        QTest::newRow("success without its figures") << "success" << "trials_to_success': a successful run has a value";
    }

    void mergeChecksItsShards()
    {
        QFETCH(QString, edit);
        QFETCH(QString, message);
        GridSweepSpec s = spec("table1-case3-indirect-17hz.json", 4);
        s.base.experiment.max_trials = 40;
        s.grid = {parseGridAxis("bac.gamma=0.9,0.95")};
        std::vector<json> parts;
        for (int i = 1; i <= 2; ++i) {
            s.shardIndex = i;
            s.shardCount = 2;
            parts.push_back(runGridSweep(s, 1));
        }
        QVERIFY(mergeSweeps(parts).is_object()); // as made, they merge
        json& run = parts[0]["cells"][0]["runs"][0];
        const std::string e = edit.toStdString();
        if (e == "seed")
            run["seed"] = 999;
        else if (e == "steps")
            run["steps"] = "x";
        else if (e == "huge") {
            run["success"] = true;
            run["trials_to_success"] = 0;
            run["steps_to_success"] = 1e300;
        } else if (e == "twice")
            parts[0]["cells"][0]["runs"].push_back(run);
        else if (e == "missing")
            parts[0]["cells"][1]["runs"].erase(0);
        else if (e == "preset")
            parts[1]["preset"] = "other.json";
        else if (e == "shard")
            parts[1]["shard"] = "1/2";
        else if (e == "index")
            parts[1]["shard"] = "x/2";
        else if (e == "nan")
            run["model_error"] = nullptr;
        else if (e == "success") {
            run["success"] = true;
            run["trials_to_success"] = nullptr;
        }
        try {
            mergeSweeps(parts, {"a.json", "b.json"});
            QFAIL("merged");
        } catch (const std::runtime_error& err) {
            const std::string msg = err.what();
            QVERIFY2(msg.find(message.toStdString()) != std::string::npos, msg.c_str());
            QVERIFY2(msg.find("shard 'a.json'") != std::string::npos || msg.find("shard 'b.json'") != std::string::npos,
                     msg.c_str());
        }
    }

    void quantilesInterpolate()
    {
        std::vector<double> v{4, 1, 3, 2};
        QCOMPARE(quantile(v, 0.0), 1.0);
        QCOMPARE(quantile(v, 0.5), 2.5);
        QCOMPARE(quantile(v, 0.25), 1.75); // 1 + 0.75 * (2 - 1)
        QCOMPARE(quantile(v, 1.0), 4.0);
        std::vector<double> one{7};
        QCOMPARE(quantile(one, 0.75), 7.0);
        std::vector<double> none;
        QVERIFY(std::isnan(quantile(none, 0.5)));
    }

    void learningCurveHoldsEndedRunsAtTheirLastTrial()
    {
        // Three runs of 2, 4 and 3 trials; from its last trial on a run counts with that length.
        const std::vector<std::vector<double>> runs{{10, 100}, {20, 30, 40, 50}, {}, {5, 60, 1000}};
        const CurveBand b = learningCurve(runs);
        QCOMPARE(b.runs, std::size_t(3));
        QCOMPARE(b.trial, (std::vector<double>{1, 2, 3, 4}));
        QCOMPARE(b.median, (std::vector<double>{10, 60, 100, 100}));
        QCOMPARE(b.lower[0], 7.5);   // of 5, 10, 20
        QCOMPARE(b.upper[3], 550.0); // of 50, 100, 1000: 100 + 0.5 * 900
        // Bins of 2 trials average each run first: {55}, {25, 45}, {32.5, 1000}.
        const CurveBand binned = learningCurve(runs, 2);
        QCOMPARE(binned.bin, 2);
        QCOMPARE(binned.trial, (std::vector<double>{1.5, 3.5}));
        QCOMPARE(binned.median, (std::vector<double>{32.5, 100}));
        QCOMPARE(binFor(1000, 400), 3);
        QCOMPARE(binFor(400, 400), 1);
        QCOMPARE(learningCurve({}).trial.size(), std::size_t(0));
    }

    void curvesKeepEveryTrialLength()
    {
        GridSweepSpec s = spec("table1-case6-direct-17hz.json", 3);
        s.base.experiment.max_trials = 80;
        QVERIFY(!runGridSweep(s, 2)["runs"][0].contains("trial_steps"));
        s.curves = true;
        const json out = runGridSweep(s, 2);
        for (const auto& r : out["runs"]) {
            const auto lengths = r["trial_steps"].get<std::vector<int>>();
            QCOMPARE(static_cast<int>(lengths.size()), r["trials"].get<int>());
            long long sum = 0;
            for (int n : lengths)
                sum += n;
            QCOMPARE(sum, r["steps"].get<long long>());
        }
    }

    void cancelStopsPromptlyAndKeepsFinishedRuns()
    {
        GridSweepSpec s = spec("ri-indirect.json", 12);
        SweepControl control;
        json out;
        std::thread t([&] { out = runGridSweep(s, 2, &control); });
        while (control.finished.load() < 1)
            std::this_thread::sleep_for(std::chrono::milliseconds(5));
        const auto t0 = std::chrono::steady_clock::now();
        control.cancel = true;
        t.join();
        const double stopSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        QVERIFY2(stopSeconds < 1.0, qPrintable(QString::number(stopSeconds)));
        QCOMPARE(control.total.load(), 12);
        QVERIFY(out["cancelled"].get<bool>());
        const int kept = static_cast<int>(out["runs"].size());
        QVERIFY(kept >= 1 && kept < 12);
        QCOMPARE(out["experiments"].get<int>(), kept);
        // The runs kept are exactly what an uncancelled sweep gives for those seeds.
        for (const auto& r : out["runs"]) {
            GridSweepSpec one = s;
            one.firstSeed = one.lastSeed = r["seed"].get<std::uint64_t>();
            QCOMPARE(runGridSweep(one, 1)["runs"][0].dump(), r.dump());
        }
    }
};

QTEST_GUILESS_MAIN(TestGridSweep)
#include "tst_gridsweep.moc"
