// Acceptance for Table 1 (Jameson 1990): 30 seeds per case through the shipped grid sweep (what
// `hbac-cli sweep --preset P --seeds 1-30` and `hbac-cli reproduce` run). The runs are
// deterministic, so each case must give what docs/results.md reports for it (the reproduce table),
// less at most one, and every success must end with a trial of experiment.success_steps.
#include "hbac/GridSweep.hpp"

#include <nlohmann/json.hpp>

#include <QtTest>

#include <thread>

using namespace hbac;

class TestTable1 : public QObject {
    Q_OBJECT
private slots:
    void table1_data()
    {
        QTest::addColumn<QString>("preset");
        QTest::addColumn<int>("reported"); ///< successes of 30 in docs/results.md
        QTest::newRow("case 1") << "table1-case1-indirect-50hz.json" << 26;
        QTest::newRow("case 2") << "table1-case2-indirect-25hz.json" << 30;
        QTest::newRow("case 3") << "table1-case3-indirect-17hz.json" << 30;
        QTest::newRow("case 4") << "table1-case4-direct-50hz.json" << 23;
        QTest::newRow("case 5") << "table1-case5-direct-25hz.json" << 27;
        QTest::newRow("case 6") << "table1-case6-direct-17hz.json" << 28;
    }

    void table1()
    {
        QFETCH(QString, preset);
        QFETCH(int, reported);
        GridSweepSpec s;
        s.preset = std::string(HBAC_SOURCE_DIR) + "/presets/" + preset.toStdString();
        s.base = loadPreset(s.preset);
        s.firstSeed = 1;
        s.lastSeed = 30;
        s.curves = true;
        const int jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
        const nlohmann::json out = runGridSweep(s, jobs);
        const int successes = out["successes"].get<int>();
        qInfo("%s: %d/30 successes (docs: %d), mean trials to success %s", qPrintable(preset), successes,
              reported, out["mean_trials_to_success"].dump().c_str());
        QCOMPARE(out["experiments"].get<int>(), 30);
        int counted = 0;
        for (const auto& r : out["runs"]) {
            if (!r["success"].get<bool>())
                continue;
            ++counted;
            QCOMPARE(r["trial_steps"].back().get<int>(), s.base.experiment.success_steps);
        }
        QCOMPARE(counted, successes);
        QVERIFY2(successes >= reported - 1 && successes <= 30,
                 qPrintable(QString("%1/30 successes, docs/results.md reports %2").arg(successes).arg(reported)));
    }
};

QTEST_GUILESS_MAIN(TestTable1)
#include "tst_table1.moc"
