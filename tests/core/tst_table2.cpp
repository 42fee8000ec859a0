// Acceptance for Table 2 (Jameson 1990), each beside its control (the same seeds with the top
// level held at zero, phases.top_policy = zero): the two-level Indirect BAC with the explicit role
// succeeds in at least 9 of 10 seeded experiments, as in the paper, and at least 9 of them need the
// top level; the Direct form at least once. Response Induction (Sec. 5.1, presets/ri-indirect.json
// and ri-balance.json) on seeds 1-30 beside its own controls through the shipped grid sweep: the
// induction switched off (ri.mode = off) and the top level held at zero, each with the other; with
// induction more successes need the top level than without it, in ri-indirect.json with an exact
// paired p below 0.05 (docs/results.md). Beyond the paper, the three-level cascade (presets/three-level-cascade.json)
// in at least 8 of 10, more often than with level 3 held at zero and than with level 2 held at
// zero (phases.zero_level = 2). And with a plan of two components (presets/ri-two-plans.json), the
// diversity term raises the response diversity at the end of phase II above the same seeds' without
// it.
#include "hbac/GridSweep.hpp"
#include "hbac/Sweep.hpp"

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
        QTest::addColumn<int>("minimum");
        QTest::addColumn<int>("experiments");
        QTest::addColumn<int>("needing"); ///< successes that fail with the top level at zero
        QTest::newRow("indirect ERL") << "table2-indirect-erl.json" << 9 << 10 << 9;
        QTest::newRow("direct ERL") << "table2-direct-erl.json" << 1 << 10 << 1;
        QTest::newRow("three-level cascade") << "three-level-cascade.json" << 8 << 10 << 6;
    }

    void table2()
    {
        QFETCH(QString, preset);
        QFETCH(int, minimum);
        QFETCH(int, experiments);
        QFETCH(int, needing);
        const Config c =
            loadPreset(std::string(HBAC_SOURCE_DIR) + "/presets/" + preset.toStdString());
        std::vector<std::uint64_t> seeds;
        for (std::uint64_t s = 1; s <= static_cast<std::uint64_t>(experiments); ++s)
            seeds.push_back(s);
        const int jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
        const SweepResult r = runSweep(c, seeds, jobs);
        for (const auto& run : r.runs) {
            QCOMPARE(run.phases.back().success, run.success);
            if (run.success)
                QCOMPARE(run.trialSteps.back(), c.experiment.success_steps);
        }
        qInfo("%s: %d/%d successes, mean steps to success over all phases %.0f",
              qPrintable(preset), r.successes(), experiments, r.meanStepsToSuccess());
        QVERIFY2(r.successes() >= minimum, qPrintable(QString("%1/%2 successes, need %3")
                                                          .arg(r.successes())
                                                          .arg(experiments)
                                                          .arg(minimum)));
        // The control: the same seeds, the top level held at zero in its control phase.
        Config zero = c;
        zero.phases.top_policy = TopPolicy::Zero;
        const SweepResult z = runSweep(zero, seeds, jobs);
        int needed = 0;
        for (std::size_t k = 0; k < seeds.size(); ++k)
            needed += r.runs[k].success && !z.runs[k].success;
        qInfo("%s: %d/%d with the top level held at zero; %d successes need it", qPrintable(preset),
              z.successes(), experiments, needed);
        QVERIFY2(r.successes() > z.successes(),
                 qPrintable(QString("%1 successes, %2 with the top level at zero").arg(r.successes()).arg(z.successes())));
        QVERIFY2(needed >= needing, qPrintable(QString("%1 successes need the top level, want %2").arg(needed).arg(needing)));
        // Each level between: the same seeds with its plan held at zero in the last phase.
        for (int k = 2; k < c.hierarchy.levels; ++k) {
            Config held = c;
            held.phases.zero_level = k;
            const SweepResult m = runSweep(held, seeds, jobs);
            qInfo("%s: %d/%d with level %d held at zero", qPrintable(preset), m.successes(), experiments, k);
            QVERIFY2(r.successes() > m.successes(),
                     qPrintable(QString("%1 successes, %2 with level %3 at zero").arg(r.successes()).arg(m.successes()).arg(k)));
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
        std::vector<std::uint64_t> seeds;
        for (std::uint64_t s = 1; s <= 10; ++s)
            seeds.push_back(s);
        const int jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
        const SweepResult a = runSweep(on, seeds, jobs), b = runSweep(off, seeds, jobs);
        double sumOn = 0.0, sumOff = 0.0;
        int higher = 0, lower = 0;
        for (std::size_t k = 0; k < seeds.size(); ++k) {
            // Phase II is the low level's: its diversity at the end, as the run reports it.
            const double dOn = a.runs[k].phases[1].diversity, dOff = b.runs[k].phases[1].diversity;
            QVERIFY(dOn >= 0.0 && dOn <= 1.0 && dOff >= 0.0 && dOff <= 1.0);
            sumOn += dOn;
            sumOff += dOff;
            higher += dOn > dOff;
            lower += dOn < dOff;
        }
        qInfo("ri-two-plans.json, seeds 1-10: mean diversity at the end of phase II %.4f with the term, "
              "%.4f without (higher in %d seeds, lower in %d); phase-IV successes %d and %d",
              sumOn / 10, sumOff / 10, higher, lower, a.successes(), b.successes());
        QVERIFY2(sumOn > 10.0 * sumOff, "the diversity term did not raise the diversity tenfold");
        QVERIFY2(higher > lower, qPrintable(QString("higher in %1 of 10 seeds, lower in %2").arg(higher).arg(lower)));
    }
};

QTEST_GUILESS_MAIN(TestTable2)
#include "tst_table2.moc"
