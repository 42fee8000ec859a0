// Acceptance for Table 1 (Jameson 1990): 30 seeds per case, the same sweeps docs/results.md
// reports. Case 2 must reach the paper's 15/30, case 6 its 11/30, and every case must succeed.
#include "hbac/Sweep.hpp"

#include <QtTest>

#include <thread>

using namespace hbac;

class TestTable1 : public QObject {
    Q_OBJECT
private slots:
    void table1_data()
    {
        QTest::addColumn<QString>("preset");
        QTest::addColumn<int>("minimum");
        QTest::newRow("case 1") << "table1-case1-indirect-50hz.json" << 1;
        QTest::newRow("case 2") << "table1-case2-indirect-25hz.json" << 15;
        QTest::newRow("case 3") << "table1-case3-indirect-17hz.json" << 1;
        QTest::newRow("case 4") << "table1-case4-direct-50hz.json" << 1;
        QTest::newRow("case 5") << "table1-case5-direct-25hz.json" << 1;
        QTest::newRow("case 6") << "table1-case6-direct-17hz.json" << 11;
    }

    void table1()
    {
        QFETCH(QString, preset);
        QFETCH(int, minimum);
        const Config c =
            loadPreset(std::string(HBAC_SOURCE_DIR) + "/presets/" + preset.toStdString());
        std::vector<std::uint64_t> seeds;
        for (std::uint64_t s = 1; s <= 30; ++s)
            seeds.push_back(s);
        const int jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
        const SweepResult r = runSweep(c, seeds, jobs);
        qInfo("%s: %d/30 successes, mean trials to success %.1f, mean steps to success %.0f",
              qPrintable(preset), r.successes(), r.meanTrialsToSuccess(), r.meanStepsToSuccess());
        QVERIFY2(r.successes() >= minimum,
                 qPrintable(QString("%1/30 successes, need %2").arg(r.successes()).arg(minimum)));
    }
};

QTEST_GUILESS_MAIN(TestTable1)
#include "tst_table1.moc"
