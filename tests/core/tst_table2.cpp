// Acceptance for Table 2 (Jameson 1990), each beside its control (the same seeds with the top
// level held at zero, phases.top_policy = zero): the two-level Indirect BAC with the explicit role
// succeeds in at least 9 of 10 seeded experiments, as in the paper, and at least 9 of them need the
// top level; the Direct form at least once; the Response Induction experiment of Sec. 5.1 in at
// least 5 of 15, as in the paper, and more often than its control; and Response Induction with a
// low level that only balances (presets/ri-balance.json) in at least 10 of 15, at least 10 of them
// needing the top level. Beyond the paper, the three-level cascade (presets/three-level-cascade.json)
// in at least 8 of 10, more often than with level 3 held at zero and than with level 2 held at
// zero (phases.zero_level = 2). And with a plan of two components (presets/ri-two-plans.json), the
// diversity term raises the response diversity at the end of phase II above the same seeds' without
// it.
#include "hbac/Sweep.hpp"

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
        QTest::newRow("response induction") << "ri-indirect.json" << 5 << 15 << 1;
        QTest::newRow("response induction, balancing low level") << "ri-balance.json" << 10 << 15 << 10;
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

    void diversityTermRaisesResponseDiversity()
    {
        const Config on = loadPreset(std::string(HBAC_SOURCE_DIR) + "/presets/ri-two-plans.json");
        QVERIFY(on.ri.induction.diversity > 0.0);
        Config off = on;
        off.ri.induction.diversity = 0.0;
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
