// Acceptance for Table 2 (Jameson 1990): the two-level Indirect BAC with the explicit role
// succeeds in at least 9 of 10 seeded experiments, as in the paper; the Direct form at least once;
// and the Response Induction experiment of Sec. 5.1 in at least 5 of 15, as in the paper.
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
        QTest::newRow("indirect ERL") << "table2-indirect-erl.json" << 9 << 10;
        QTest::newRow("direct ERL") << "table2-direct-erl.json" << 1 << 10;
        QTest::newRow("response induction") << "ri-indirect.json" << 5 << 15;
    }

    void table2()
    {
        QFETCH(QString, preset);
        QFETCH(int, minimum);
        QFETCH(int, experiments);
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
    }
};

QTEST_GUILESS_MAIN(TestTable2)
#include "tst_table2.moc"
