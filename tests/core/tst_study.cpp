// Studies (hbac/Study.hpp): the spec read strictly, every learner given the same budget and
// criterion, the summary from the runs (successes, Wilson interval, median plant steps, the
// paired test beside the first learner, the plant's time scales), shards that merge into exactly
// the unsharded result, and merges that refuse what is not one study's.
#include "hbac/Roles.hpp"
#include "hbac/Statistics.hpp"
#include "hbac/Study.hpp"

#include <nlohmann/json.hpp>

#include <QtTest>

#include <cmath>

using namespace hbac;
using json = nlohmann::json;

namespace {
const std::string kPresets = std::string(HBAC_SOURCE_DIR) + "/presets/";

/// A study small enough for the suite: the flat learner and Table 2's hierarchy at two servo
/// rates, three seeds, a budget that ends most runs.
json smallSpec()
{
    return {{"learners", {{{"name", "flat"}, {"preset", "table1-case1-indirect-50hz.json"}},
                          {{"name", "hierarchy"}, {"preset", "table2-indirect-erl.json"}, {"set", {"hierarchy.period=20"}}}}},
            {"grid", {"plant.servo_rate_hz=50,25"}},
            {"seeds", {1, 3}},
            {"success", "policy"},
            {"budget", 40000},
            {"controls", {"top"}}};
}

StudySpec parse(const json& j)
{
    return parseStudySpec(j, kPresets + "study.json");
}

std::string refusal(const json& j)
{
    try {
        parse(j);
    } catch (const ConfigError& e) {
        return e.what();
    }
    return "accepted";
}

std::string mergeRefusal(const std::vector<json>& shards)
{
    try {
        mergeStudies(shards, {"a.json", "b.json", "c.json"});
    } catch (const std::exception& e) {
        return e.what();
    }
    return "accepted";
}
} // namespace

class TestStudy : public QObject {
    Q_OBJECT
private slots:
    void everyLearnerHasTheBudgetAndTheCriterion()
    {
        const StudySpec s = parse(smallSpec());
        QCOMPARE(s.learners.size(), std::size_t(2));
        for (const auto& l : s.learners) {
            QCOMPARE(l.config.experiment.max_steps, 40000);
            QVERIFY(l.config.experiment.success == SuccessCriterion::Policy);
            QCOMPARE(l.config.experiment.max_trials, 10'000'000);
            QCOMPARE(l.config.phases.top_max_trials, 10'000'000);
        }
        QCOMPARE(s.learners[1].config.hierarchy.periods[0], 20);
        QCOMPARE(s.learners[0].config.hierarchy.levels, 1);
        const StudySpec q = quickStudy(parse(smallSpec()));
        QCOMPARE(q.lastSeed, std::uint64_t(2));
        QCOMPARE(q.budget, std::int64_t(20000));
        QCOMPARE(q.learners[1].config.experiment.max_steps, 20000);
        QCOMPARE(q.source["quick"], json(true));
    }

    void aBadSpecIsRefusedByName_data()
    {
        QTest::addColumn<QString>("path");
        QTest::addColumn<QString>("value");
        QTest::addColumn<QString>("message");
        QTest::newRow("unknown field") << "/budgets" << "1" << "budgets: unknown field";
        QTest::newRow("no budget") << "/budget" << "" << "budget: missing";
        QTest::newRow("budget zero") << "/budget" << "0" << "budget: expected an integer";
        QTest::newRow("budget text") << "/budget" << "\"many\"" << "budget: expected an integer";
        QTest::newRow("seeds reversed") << "/seeds" << "[5, 2]" << "seeds: expected first <= last";
        QTest::newRow("seed negative") << "/seeds" << "[-1, 2]" << "seeds[0]: expected an integer seed";
        QTest::newRow("success") << "/success" << "\"often\"" << "success: expected \"policy\" or \"trial\"";
        QTest::newRow("grid key") << "/grid" << "[\"plant.servo=50\"]" << "grid: unknown key 'plant.servo'";
        QTest::newRow("grid value") << "/grid" << "[\"plant.servo_rate_hz=-5\"]" << "grid";
        QTest::newRow("no learners") << "/learners" << "[]" << "learners: expected an array of 1 to 32";
        QTest::newRow("learner field") << "/learners/1/sets" << "[]" << "learners[1].sets: unknown field";
        QTest::newRow("learner preset") << "/learners/0/preset" << "\"nowhere.json\"" << "learners[0].preset";
        QTest::newRow("learner edit") << "/learners/1/set/0" << "\"bac.gamma=2\"" << "learners[1].set[0]";
        QTest::newRow("learner edit form") << "/learners/1/set/0" << "\"gamma\"" << "is not of the form key=value";
        QTest::newRow("learner name twice") << "/learners/1/name" << "\"flat\"" << "learners[1].name: 'flat' is given twice";
        QTest::newRow("control") << "/controls" << "[\"flatter\"]" << "controls: unknown control 'flatter'";
    }

    void aBadSpecIsRefusedByName()
    {
        QFETCH(QString, path);
        QFETCH(QString, value);
        QFETCH(QString, message);
        json j = smallSpec();
        const json::json_pointer at(path.toStdString());
        if (value.isEmpty())
            j.at(at.parent_pointer()).erase(at.back());
        else
            j[at] = json::parse(value.toStdString());
        const std::string got = refusal(j);
        QVERIFY2(got.find("study '") == 0 && got.find(message.toStdString()) != std::string::npos, got.c_str());
    }

    // The summary is what the runs give, the plant's time scales are roles', every run stays in
    // its budget, and the result is the same for any number of threads.
    void theSummaryIsTheRuns()
    {
        const StudySpec s = parse(smallSpec());
        const json out = runStudy(s, 2);
        QCOMPARE(runStudy(s, 1).dump(), out.dump());
        QCOMPARE(out["cells"], studySummary(out));
        QCOMPARE(out["cells"].size(), std::size_t(2));
        for (std::size_t c = 0; c < 2; ++c) {
            const json& cell = out["cells"][c];
            Config plant = s.learners[0].config;
            plant.plant.servo_rate_hz = c == 0 ? 50.0 : 25.0;
            const RoleEstimate e = estimateRoles(plant, 1);
            QCOMPARE(cell["tau_fast_s"].get<double>(), e.fastTime);
            QCOMPARE(cell["tau_slow_s"].get<double>(), e.slowTime);
            QCOMPARE(cell["params"], json({{"plant.servo_rate_hz", c == 0 ? "50" : "25"}}));
            std::vector<bool> first;
            for (std::size_t l = 0; l < 2; ++l) {
                const json& runs = out["learners"][l]["sweep"]["cells"][c]["runs"];
                QCOMPARE(runs.size(), std::size_t(3));
                int successes = 0;
                std::vector<double> steps;
                std::vector<bool> outcome;
                for (const auto& r : runs) {
                    QVERIFY(r["plant_steps"].get<std::int64_t>() <= 40000);
                    outcome.push_back(r["success"].get<bool>());
                    if (outcome.back()) {
                        ++successes;
                        steps.push_back(r["plant_steps_to_success"].get<double>());
                    }
                    if (!outcome.back())
                        QCOMPARE(r["plant_steps"].get<std::int64_t>(), std::int64_t(40000));
                }
                const json& got = cell["learners"][l == 0 ? "flat" : "hierarchy"];
                QCOMPARE(got["successes"].get<int>(), successes);
                QCOMPARE(got["experiments"].get<int>(), 3);
                const Interval ci = wilsonInterval(successes, 3, kZ95);
                QCOMPARE(got["ratio_ci95"][0].get<double>(), ci.lo);
                QCOMPARE(got["ratio_ci95"][1].get<double>(), ci.hi);
                QCOMPARE(got["median_plant_steps_to_success"].is_null(), steps.empty());
                if (!steps.empty())
                    QCOMPARE(got["median_plant_steps_to_success"].get<double>(), median(steps));
                if (l == 0) {
                    first = outcome;
                    QVERIFY(!got.contains("paired"));
                } else {
                    int only = 0, firstOnly = 0;
                    for (std::size_t k = 0; k < 3; ++k) {
                        only += outcome[k] && !first[k];
                        firstOnly += first[k] && !outcome[k];
                    }
                    QCOMPARE(got["paired"]["against"], json("flat"));
                    QCOMPARE(got["paired"]["treatment_only"].get<int>(), only);
                    QCOMPARE(got["paired"]["control_only"].get<int>(), firstOnly);
                    QCOMPARE(got["paired"]["p"].get<double>(), mcnemarExactP(only, firstOnly));
                }
            }
        }
        // The top-level control runs beside the learners it applies to.
        QVERIFY(out["learners"][1]["sweep"]["cells"][0]["runs"][0]["controls"].contains("top"));
        const std::string csv = studyCsv(out);
        QCOMPARE(static_cast<int>(std::count(csv.begin(), csv.end(), '\n')), 1 + 2 * 2);
        QVERIFY(csv.find("plant.servo_rate_hz,tau_fast_s,tau_slow_s,ratio,learner,successes") == 0);
        QVERIFY(studyMarkdown(out).find("| plant.servo_rate_hz | τ_slow/τ_fast | flat | hierarchy |") == 0);
    }

    // Shards 1..N of a study merge into exactly the unsharded result, in any order; a missing or
    // repeated shard, another study's shard and doctored figures are refused by name.
    void shardsMergeIntoTheWholeStudy()
    {
        StudySpec s = parse(smallSpec());
        const json whole = runStudy(s, 2);
        std::vector<json> shards;
        for (int i = 1; i <= 3; ++i) {
            s.shardIndex = i;
            s.shardCount = 3;
            shards.push_back(runStudy(s, 2));
        }
        QCOMPARE(mergeStudies(shards).dump(), whole.dump());
        QCOMPARE(mergeStudies({shards[2], shards[0], shards[1]}).dump(), whole.dump());
        QVERIFY(isStudyResult(whole));

        QVERIFY2(mergeRefusal({shards[0], shards[1]}).find("shard 3/3 is missing") != std::string::npos,
                 mergeRefusal({shards[0], shards[1]}).c_str());
        QVERIFY(mergeRefusal({shards[0], shards[1], shards[1]}).find("given twice") != std::string::npos);
        QVERIFY(mergeRefusal({whole}).find("no field 'shard'") != std::string::npos);
        json other = shards[1];
        other["budget"] = 50000;
        QVERIFY(mergeRefusal({shards[0], other, shards[2]}).find("shard 'b.json': is from a different study") != std::string::npos);
        other = shards[1];
        other["study"]["learners"][1]["set"] = {"hierarchy.period=40"};
        QVERIFY(mergeRefusal({shards[0], other, shards[2]}).find("different study") != std::string::npos);
        other = shards[2];
        other["cells"][0]["learners"]["flat"]["successes"] = 3;
        QVERIFY(mergeRefusal({shards[0], shards[1], other}).find("shard 'c.json': field 'cells' is not what its runs give")
                != std::string::npos);
        // A run's outcome changed inside a learner's sweep: the sweep's own merge refuses it.
        other = shards[0];
        json& run = other["learners"][0]["sweep"]["cells"][0]["runs"][0];
        run["success"] = !run["success"].get<bool>();
        const std::string got = mergeRefusal({other, shards[1], shards[2]});
        QVERIFY2(got.find("(learner 'flat')") != std::string::npos, got.c_str());
        other = shards[1];
        other["time_scales"][0]["ratio"] = 99.0;
        QVERIFY(mergeRefusal({shards[0], other, shards[2]}).find("different study") == std::string::npos);
        QVERIFY(mergeRefusal({shards[0], other, shards[2]}).find("time_scales") != std::string::npos);
    }
};

QTEST_GUILESS_MAIN(TestStudy)
#include "tst_study.moc"
