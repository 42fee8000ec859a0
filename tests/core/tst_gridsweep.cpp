// Sweeps over seeds and grid cells: grid expansion, shards, and cancelling a running sweep.
#include "hbac/GridSweep.hpp"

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
