// Save and resume at any point: for every preset (lessons included) and several seeds, agents
// saved at random steps — before the first step, inside the single level's model pretraining and
// just after it, anywhere, at a phase switch and either side of it, inside a high-level interval, at the end of the run and past it — are
// loaded and run on, in one hop and in two, and must give the
// final result and the final agent file of the uninterrupted run byte for byte. Loading a file and
// saving it again gives the same bytes.
#include "hbac/AgentFile.hpp"
#include "hbac/GridSweep.hpp"
#include "hbac/Rng.hpp"

#include <nlohmann/json.hpp>

#include <QtTest>

#include <algorithm>
#include <filesystem>
#include <map>
#include <set>

using namespace hbac;
using nlohmann::json;

namespace {

struct Outcome {
    std::string result; ///< the result JSON without wall time
    std::string agent;  ///< the agent file
};

Outcome outcomeOf(const Trainer& t)
{
    json r = resultToJson(t.result(), t.preset(), 0.0);
    r.erase("wall_seconds");
    r["finished"] = t.finished();
    return {r.dump(), agentToJson(t).dump()};
}

std::unique_ptr<Trainer> load(const std::string& text)
{
    return agentFromJson(json::parse(text));
}

void runOn(Trainer& t, std::int64_t steps = -1)
{
    for (std::int64_t k = 0; !t.finished() && (steps < 0 || k < steps); ++k)
        t.step();
}

/// Steps run so far: pretraining steps (of `pretraining` in all) and control steps.
std::int64_t stepsRun(const Trainer& t, std::int64_t pretraining)
{
    return pretraining - t.run().pretrainingLeft() + t.totalSteps();
}

/// The top level is inside an interval: it decided and has not yet learned.
bool insideHighLevelInterval(const Trainer& t)
{
    const Run& r = t.run();
    if (r.levelCount() < 2)
        return false;
    const Level& top = r.level(r.levelCount() - 1);
    return top.deciding && top.intervalSteps > 0 && top.intervalSteps < top.period;
}

} // namespace

class TestResume : public QObject {
    Q_OBJECT
private slots:
    void resumeAnywhereEqualsTheUninterruptedRun_data()
    {
        QTest::addColumn<QString>("preset");
        QTest::addColumn<int>("seed");
        const std::filesystem::path dir = std::filesystem::path(HBAC_SOURCE_DIR) / "presets";
        std::set<std::string> files;
        // Every preset, the lessons' and the paper's too (presets/studies/ holds studies, whose
        // learners are presets resumed here).
        for (const auto& e : std::filesystem::recursive_directory_iterator(dir))
            if (e.path().extension() == ".json" && e.path().parent_path().filename() != "studies")
                files.insert(std::filesystem::relative(e.path(), dir).string());
        QVERIFY(files.size() >= 14);
        for (const auto& f : files)
            for (int seed : {1, 2})
                QTest::newRow((f + " seed " + std::to_string(seed)).c_str())
                    << QString::fromStdString(f) << seed;
    }

    void resumeAnywhereEqualsTheUninterruptedRun()
    {
        QFETCH(QString, preset);
        QFETCH(int, seed);
        const std::string name = preset.toStdString();
        resumeAnywhere(loadPreset(std::string(HBAC_SOURCE_DIR) + "/presets/" + name), name, seed);
    }

    // The flat learners beside a hierarchy (sweep --control flat, explore): a step budget that
    // ends the run inside a trial, and exploration held for N steps, saved inside a held draw.
    void resumeTheFlatControlsAnywhere_data()
    {
        QTest::addColumn<QString>("control");
        QTest::addColumn<int>("seed");
        for (const char* control : {"flat", "explore"})
            for (int seed : {1, 2})
                QTest::newRow((std::string(control) + " seed " + std::to_string(seed)).c_str()) << control << seed;
    }

    void resumeTheFlatControlsAnywhere()
    {
        QFETCH(QString, control);
        QFETCH(int, seed);
        const Config table2 = loadPreset(std::string(HBAC_SOURCE_DIR) + "/presets/table2-indirect-erl.json");
        // A budget the learner spends before it succeeds: the run ends inside a trial.
        const Config c = controlConfig(table2, control.toStdString(), 9000 + 777 * seed);
        QCOMPARE(c.levels[0].noise_hold, control == "explore" ? 40 : 1);
        Trainer t(c, static_cast<std::uint64_t>(seed));
        runOn(t);
        QVERIFY(!t.result().success);
        QCOMPARE(t.result().phases.front().endedBy, std::string("step limit"));
        QCOMPARE(t.result().steps + t.result().modelTrainingSteps, std::int64_t(c.experiment.max_steps));
        // Inside a held draw the file holds it (the random save points of resumeAnywhere fall
        // inside one 39 times in 40).
        Trainer mid(c, static_cast<std::uint64_t>(seed));
        mid.run().finishPretraining();
        runOn(mid, 17);
        QCOMPARE(agentToJson(mid).dump().find("\"hold_left\"") != std::string::npos, control == "explore");
        resumeAnywhere(c, "table2-indirect-erl.json --control " + control.toStdString(), seed);
    }

    // A hierarchy with a step budget (a study's learners): the run ends inside phase II, the
    // later phases not run; saved and resumed anywhere, at the budget's step too.
    void resumeABudgetedHierarchyAnywhere()
    {
        Config c = loadPreset(std::string(HBAC_SOURCE_DIR) + "/presets/table2-indirect-erl.json");
        c.experiment.max_steps = 41234;
        Trainer t(c, 2);
        runOn(t);
        QVERIFY(!t.result().success);
        QCOMPARE(t.result().steps, std::int64_t(41234));
        QCOMPARE(t.result().phases[1].endedBy, std::string("step limit"));
        resumeAnywhere(c, "table2-indirect-erl.json --set experiment.max_steps=41234", 2);
    }

private:
    void resumeAnywhere(const Config& c, const std::string& name, int seed)
    {
        // The uninterrupted run: its length, and the steps at which the top level is inside an
        // interval (in the last phase, and in any phase).
        Trainer straight(c, static_cast<std::uint64_t>(seed));
        straight.setPreset(name);
        // The Indirect single level's pretraining comes first, one step per sample and update.
        const std::int64_t pretraining = straight.run().pretrainingLeft();
        QCOMPARE(pretraining, c.hierarchy.levels == 1 && c.architecture == Architecture::Indirect
                     ? std::int64_t(c.levels[0].model.train_steps) * (1 + c.levels[0].model.epochs) : 0);
        std::vector<std::int64_t> inside, insideLast, phaseStarts;
        const int lastPhase = static_cast<int>(straight.run().phases().size()) - 1;
        while (!straight.finished()) {
            const int phaseBefore = straight.phaseIndex();
            straight.step();
            if (straight.phaseIndex() != phaseBefore) // the step that switched phases
                phaseStarts.push_back(stepsRun(straight, pretraining));
            if (insideHighLevelInterval(straight)) {
                inside.push_back(stepsRun(straight, pretraining));
                if (straight.phaseIndex() == lastPhase)
                    insideLast.push_back(stepsRun(straight, pretraining));
            }
        }
        const std::int64_t total = stepsRun(straight, pretraining);
        const Outcome want = outcomeOf(straight);
        QVERIFY(total > 0);

        // Save points: before the first step, three at random, inside a high-level interval
        // (hierarchies), and at the end. Past the end is the end: a run stops when it finishes.
        Rng rng(Rng::mix(static_cast<std::uint64_t>(seed), 77));
        auto pick = [&](std::int64_t lo, std::int64_t hi) {
            return lo + static_cast<std::int64_t>(rng.uniform() * static_cast<double>(hi - lo + 1));
        };
        std::set<std::int64_t> points{0, total};
        for (int k = 0; k < 3; ++k)
            points.insert(pick(1, total - 1));
        // Exactly at a phase switch, and one step either side of it.
        if (!phaseStarts.empty()) {
            const std::int64_t at = phaseStarts[static_cast<std::size_t>(pick(0, static_cast<std::int64_t>(phaseStarts.size()) - 1))];
            for (std::int64_t k : {at - 1, at, at + 1})
                if (k > 0 && k < total)
                    points.insert(k);
        }
        if (pretraining > 0) { // inside the pretraining (its samples, its passes), and just after
            points.insert(pick(1, c.levels[0].model.train_steps));
            points.insert(pick(c.levels[0].model.train_steps + 1, pretraining - 1));
            points.insert(pretraining);
        }
        if (c.hierarchy.levels > 1) {
            QVERIFY2(!inside.empty() && !insideLast.empty(), "the top level never was inside an interval");
            QVERIFY2(!phaseStarts.empty(), "a hierarchy that never switched phases");
            points.insert(inside[static_cast<std::size_t>(pick(0, static_cast<std::int64_t>(inside.size()) - 1))]);
            points.insert(insideLast[static_cast<std::size_t>(pick(0, static_cast<std::int64_t>(insideLast.size()) - 1))]);
        }

        // The same run again, saved at each point on the way (saving must not disturb it).
        Trainer again(c, static_cast<std::uint64_t>(seed));
        again.setPreset(name);
        std::map<std::int64_t, std::string> saved;
        for (std::int64_t k : points) {
            runOn(again, k - stepsRun(again, pretraining));
            QCOMPARE(stepsRun(again, pretraining), k);
            saved[k] = agentToJson(again).dump();
        }
        runOn(again);
        QVERIFY2(outcomeOf(again).agent == want.agent, "saving changed the run");
        // Asked to run past the end, a run stops at its end: saved there, it is the finished agent.
        runOn(again, 1000);
        QCOMPARE(stepsRun(again, pretraining), total);
        QVERIFY2(agentToJson(again).dump() == saved[total], "past the end differs from the end");

        for (const auto& [k, text] : saved) {
            const std::string where = name + " seed " + std::to_string(seed) + ", saved at step "
                + std::to_string(k) + " of " + std::to_string(total);
            // Loading and saving again gives the same bytes.
            auto loaded = load(text);
            QVERIFY2(agentToJson(*loaded).dump() == text, ("load + save changed the file: " + where).c_str());
            // One hop: load and run to the end (a finished agent has nothing left to run).
            QCOMPARE(loaded->finished(), k == total);
            if (k == total) { // a finished agent evaluates, frozen, as the run that saved it
                const Evaluation a = loaded->evaluate(300, 5), b = straight.evaluate(300, 5);
                QVERIFY(a.stepsBalanced >= 1);
                QCOMPARE(a.stepsBalanced, b.stepsBalanced);
                QCOMPARE(a.meanAbsThetaDeg, b.meanAbsThetaDeg);
            }
            runOn(*loaded);
            const Outcome got = outcomeOf(*loaded);
            QVERIFY2(got.result == want.result, ("result differs, one hop: " + where + "\n" + got.result
                                                 + "\n" + want.result).c_str());
            QVERIFY2(got.agent == want.agent, ("agent file differs, one hop: " + where).c_str());
            // Two hops: load, run part of the rest, save, load, run to the end.
            if (k < total) {
                auto first = load(text);
                runOn(*first, pick(1, total - k));
                auto second = load(agentToJson(*first).dump());
                runOn(*second);
                const Outcome two = outcomeOf(*second);
                QVERIFY2(two.result == want.result, ("result differs, two hops: " + where).c_str());
                QVERIFY2(two.agent == want.agent, ("agent file differs, two hops: " + where).c_str());
            }
        }
    }

private slots:
    void finishedAgentsEvaluate()
    {
        // A finished agent of either kind loads and runs frozen.
        for (const char* name : {"table1-case2-indirect-25hz.json", "table2-direct-erl.json"}) {
            const Config c = loadPreset(std::string(HBAC_SOURCE_DIR) + "/presets/" + name);
            Trainer t(c, 1);
            runOn(t);
            QVERIFY(t.finished());
            auto loaded = load(agentToJson(t).dump());
            QVERIFY(loaded->finished());
            const Evaluation a = loaded->evaluate(500, 4);
            const Evaluation b = t.evaluate(500, 4);
            QVERIFY(a.stepsBalanced > 0);
            QCOMPARE(a.stepsBalanced, b.stepsBalanced);
            QCOMPARE(a.meanAbsX, b.meanAbsX);
        }
    }
};

QTEST_GUILESS_MAIN(TestResume)
#include "tst_resume.moc"
