// Acceptance for Table 2 (Jameson 1990) through the shipped grid sweep, each beside its control
// (the same seeds with the top level held at zero, phases.top_policy = zero). The runs are
// deterministic, so each must give what its runs give (docs/results.md), less at most one: the
// two-level Indirect BAC with the explicit role 10 of 10, every success needing the top level; the
// Direct form 8 of 10, the same; beyond the paper, the three-level cascade
// (presets/three-level-cascade.json) 9 of 10 on seeds 1-10, 7 needing level 3, and more than
// with level 2's plan held at zero. Response Induction (Sec. 5.1, presets/ri-indirect.json and
// ri-balance.json) on seeds 1-30 beside its own controls: the induction switched off
// (ri.mode = off) and the top level held at zero, each with the other; with induction more
// successes need the top level than without it, in ri-indirect.json with an exact paired p below
// 0.05 (docs/results.md). And with a plan of two components (presets/ri-two-plans.json), the
// diversity term raises the response diversity at the end of phase II above the same seeds'
// without it.
#include "hbac/GridSweep.hpp"

#include <nlohmann/json.hpp>

#include <QtTest>

#include <thread>

using namespace hbac;

class TestTable2 : public QObject {
    Q_OBJECT
private slots:
    void table2_data()
    {
        QTest::addColumn<QString>("preset");
        QTest::addColumn<int>("successes"); ///< of seeds 1-10, as the runs give them
        QTest::addColumn<int>("needing");   ///< successes that fail with the top level at zero
        // Table 2's two rows as docs/results.md's reproduce table reports them (10/10 and 8/10,
        // every success needing the top level); the cascade on seeds 1-10 as it runs.
        QTest::newRow("indirect ERL") << "table2-indirect-erl.json" << 10 << 10;
        QTest::newRow("direct ERL") << "table2-direct-erl.json" << 8 << 8;
        QTest::newRow("three-level cascade") << "three-level-cascade.json" << 9 << 7;
    }

    void table2()
    {
        // Through the shipped grid sweep, each beside its control (the same seeds with the top
        // level held at zero) and, with three levels, level 2's plan held at zero. The runs are
        // deterministic: the counts must be what they give, less at most one.
        QFETCH(QString, preset);
        QFETCH(int, successes);
        QFETCH(int, needing);
        GridSweepSpec s;
        s.preset = std::string(HBAC_SOURCE_DIR) + "/presets/" + preset.toStdString();
        s.base = loadPreset(s.preset);
        s.firstSeed = 1;
        s.lastSeed = 10;
        s.curves = true;
        s.controls = {"top"};
        for (int k = 2; k < s.base.hierarchy.levels; ++k)
            s.controls.push_back("level=" + std::to_string(k));
        const int jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
        const nlohmann::json out = runGridSweep(s, jobs);
        for (const auto& run : out["runs"]) {
            QCOMPARE(run["phases"].back()["success"].get<bool>(), run["success"].get<bool>());
            if (run["success"].get<bool>())
                QCOMPARE(run["trial_steps"].back().get<int>(), s.base.experiment.success_steps);
        }
        const int got = out["successes"].get<int>();
        const nlohmann::json& top = out["paired"]["top"];
        qInfo("%s: %d/10 successes; with the top level at zero %d, needing it %d (%d : %d, p = %.3g)",
              qPrintable(preset), got, top["control"].get<int>(), out["successes_needing_top_level"].get<int>(),
              top["treatment_only"].get<int>(), top["control_only"].get<int>(), top["p"].get<double>());
        QVERIFY2(got >= successes - 1, qPrintable(QString("%1/10 successes, the runs give %2").arg(got).arg(successes)));
        const int needed = out["successes_needing_top_level"].get<int>();
        QVERIFY2(needed >= needing - 1, qPrintable(QString("%1 successes need the top level, the runs give %2").arg(needed).arg(needing)));
        QVERIFY2(got > top["control"].get<int>(),
                 qPrintable(QString("%1 successes, %2 with the top level at zero").arg(got).arg(top["control"].get<int>())));
        for (int k = 2; k < s.base.hierarchy.levels; ++k) {
            const nlohmann::json& held = out["paired"]["level=" + std::to_string(k)];
            qInfo("%s: %d/10 with level %d held at zero", qPrintable(preset), held["control"].get<int>(), k);
            QVERIFY2(got > held["control"].get<int>(),
                     qPrintable(QString("%1 successes, %2 with level %3 at zero").arg(got).arg(held["control"].get<int>()).arg(k)));
        }
    }

    void responseInductionEarnsTheTopLevelItsSuccesses_data()
    {
        QTest::addColumn<QString>("preset");
        QTest::addColumn<int>("successes"); ///< at least
        QTest::addColumn<int>("needing");   ///< at least: successes that fail with the top level at zero
        QTest::addColumn<int>("needingOff"); ///< at most: the same with induction off
        QTest::addColumn<double>("p");      ///< the exact paired p of those two, at most
        QTest::newRow("ri-indirect") << "ri-indirect.json" << 20 << 19 << 7 << 0.05;
        QTest::newRow("ri-balance") << "ri-balance.json" << 23 << 23 << 16 << 0.1;
    }

    void responseInductionEarnsTheTopLevelItsSuccesses()
    {
        QFETCH(QString, preset);
        QFETCH(int, successes);
        QFETCH(int, needing);
        QFETCH(int, needingOff);
        QFETCH(double, p);
        GridSweepSpec s;
        s.preset = std::string(HBAC_SOURCE_DIR) + "/presets/" + preset.toStdString();
        s.base = loadPreset(s.preset);
        s.firstSeed = 1;
        s.lastSeed = 30;
        s.controls = {"induction", "top"};
        const int jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
        const nlohmann::json out = runGridSweep(s, jobs);
        const nlohmann::json& n = out["paired"]["induction"]["needing_top_level"];
        qInfo("%s, seeds 1-30: %d successes; needing the top level %d with induction, %d without (%d : %d, p = %.3g)",
              qPrintable(preset), out["successes"].get<int>(), n["treatment"].get<int>(), n["control"].get<int>(),
              n["treatment_only"].get<int>(), n["control_only"].get<int>(), n["p"].get<double>());
        QVERIFY(out["successes"].get<int>() >= successes);
        QVERIFY(n["treatment"].get<int>() >= needing);
        QVERIFY(n["control"].get<int>() <= needingOff);
        QVERIFY(n["p"].get<double>() < p);
        QVERIFY(out["successes_without_top_level"].get<int>() <= 1);
    }

    void diversityTermRaisesResponseDiversity()
    {
        // The preset ships with the term off (it costs successes, docs/results.md); on is 10.
        const Config off = loadPreset(std::string(HBAC_SOURCE_DIR) + "/presets/ri-two-plans.json");
        QCOMPARE(off.ri.induction.diversity, 0.0);
        Config on = off;
        on.ri.induction.diversity = 10.0;
        const int jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
        auto sweep = [jobs](const Config& c) {
            GridSweepSpec g;
            g.preset = "ri-two-plans.json";
            g.base = c;
            g.firstSeed = 1;
            g.lastSeed = 10;
            return runGridSweep(g, jobs);
        };
        const nlohmann::json a = sweep(on), b = sweep(off);
        const std::size_t seeds = 10;
        double sumOn = 0.0, sumOff = 0.0;
        int higher = 0, lower = 0;
        for (std::size_t k = 0; k < seeds; ++k) {
            // Phase II is the low level's: its diversity at the end, as the run reports it.
            const double dOn = a["runs"][k]["phases"][1]["diversity"].get<double>();
            const double dOff = b["runs"][k]["phases"][1]["diversity"].get<double>();
            QVERIFY(dOn >= 0.0 && dOn <= 1.0 && dOff >= 0.0 && dOff <= 1.0);
            sumOn += dOn;
            sumOff += dOff;
            higher += dOn > dOff;
            lower += dOn < dOff;
        }
        qInfo("ri-two-plans.json, seeds 1-10: mean diversity at the end of phase II %.4f with the term, "
              "%.4f without (higher in %d seeds, lower in %d); phase-IV successes %d and %d",
              sumOn / 10, sumOff / 10, higher, lower, a["successes"].get<int>(), b["successes"].get<int>());
        QVERIFY2(sumOn > 10.0 * sumOff, "the diversity term did not raise the diversity tenfold");
        QVERIFY2(higher > lower, qPrintable(QString("higher in %1 of 10 seeds, lower in %2").arg(higher).arg(lower)));
    }
};

QTEST_GUILESS_MAIN(TestTable2)
#include "tst_table2.moc"
