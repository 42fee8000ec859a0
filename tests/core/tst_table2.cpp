// Acceptance for Table 2 (Jameson 1990): the two-level Indirect BAC with the explicit role
// succeeds in at least 9 of 10 seeded experiments, as in the paper; the Direct form at least once.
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
        QTest::newRow("indirect ERL") << "table2-indirect-erl.json" << 9;
        QTest::newRow("direct ERL") << "table2-direct-erl.json" << 1;
    }

    void table2()
    {
        QFETCH(QString, preset);
        QFETCH(int, minimum);
        const Config c =
            loadPreset(std::string(HBAC_SOURCE_DIR) + "/presets/" + preset.toStdString());
        std::vector<std::uint64_t> seeds;
        for (std::uint64_t s = 1; s <= 10; ++s)
            seeds.push_back(s);
        const int jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
        const SweepResult r = runSweep(c, seeds, jobs);
        for (const auto& run : r.runs) {
            QCOMPARE(run.phases.back().success, run.success);
            if (run.success)
                QCOMPARE(run.trialSteps.back(), c.experiment.success_steps);
        }
        qInfo("%s: %d/10 successes, mean steps to success over all phases %.0f",
              qPrintable(preset), r.successes(), r.meanStepsToSuccess());
        QVERIFY2(r.successes() >= minimum,
                 qPrintable(QString("%1/10 successes, need %2").arg(r.successes()).arg(minimum)));
    }
};

QTEST_GUILESS_MAIN(TestTable2)
#include "tst_table2.moc"
