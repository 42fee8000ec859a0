// Experiments and sweeps: determinism, counting, model training, and learning on fixed seeds.
#include "hbac/HierarchicalBac.hpp"
#include "hbac/IndirectBac.hpp"
#include "hbac/Run.hpp"

#include "FusedDirectBac.hpp"
#include "hbac/GridSweep.hpp"

#include <nlohmann/json.hpp>

#include <QtTest>

using namespace hbac;

namespace {
/// A single level's BAC.
Bac& bacOf(Run& run)
{
    return *run.level(0).bac;
}

Config preset(const char* name)
{
    return loadPreset(std::string(HBAC_SOURCE_DIR) + "/presets/" + name);
}

/// The shipped grid sweep of `c` over seeds [first, last] on `jobs` threads, with every run's
/// trial lengths.
nlohmann::json sweep(const Config& c, std::uint64_t first, std::uint64_t last, int jobs)
{
    GridSweepSpec s;
    s.preset = "p";
    s.base = c;
    s.firstSeed = first;
    s.lastSeed = last;
    s.curves = true;
    return runGridSweep(s, jobs);
}
} // namespace

class TestExperiment : public QObject {
    Q_OBJECT
private slots:
    void sameSeedSameResult()
    {
        Config c = preset("table1-case2-indirect-25hz.json");
        c.experiment.max_trials = 200;
        const auto a = runAnyExperiment(c, 5);
        const auto b = runAnyExperiment(c, 5);
        QCOMPARE(resultToJson(a, "p", 0).dump(), resultToJson(b, "p", 0).dump());
        QVERIFY(a.trialSteps == b.trialSteps);
        const auto d = runAnyExperiment(c, 6);
        QVERIFY(d.trialSteps != a.trialSteps);
    }

    void sweepDoesNotDependOnThreads()
    {
        Config c = preset("table1-case6-direct-17hz.json");
        c.experiment.max_trials = 150;
        const auto one = sweep(c, 1, 5, 1);
        const auto two = sweep(c, 1, 5, 2);
        const auto four = sweep(c, 1, 5, 4);
        QCOMPARE(one["runs"].size(), std::size_t{5});
        QCOMPARE(one.dump(), two.dump());
        QCOMPARE(one.dump(), four.dump());
    }

    // `hbac-cli bench` prints the engine's speed as a ratio to the same Direct BAC step fused by
    // hand; the ratio means something only if the two do the same arithmetic. They do: over
    // 100,000 steps (hundreds of trials, from the first random start to a learned pole) the
    // plant state, the trial count and the networks' weights agree bit for bit.
    void fusedBenchLoopIsTheEngine()
    {
        Config c;
        c.architecture = Architecture::Direct;
        c.experiment.max_trials = 1000000000;
        c.experiment.success_steps = 1000000000;
        const auto run = makeRun(c, 1);
        cli::FusedDirectBac fused(c, 1);
        for (int i = 1; i <= 100000; ++i) {
            run->step();
            fused.step();
            const CartPoleState& a = run->state();
            const CartPoleState& b = fused.state();
            if (a.x != b.x || a.x_dot != b.x_dot || a.theta != b.theta || a.theta_dot != b.theta_dot)
                QFAIL(qPrintable(QString("the plant states differ at step %1").arg(i)));
        }
        QCOMPARE(fused.steps(), run->totalSteps());
        QCOMPARE(fused.trials(), run->totalTrials());
        QVERIFY(run->totalTrials() > 100);
        QVERIFY(run->level(0).bac->actionNetwork().net().weights().W == fused.actionW());
        QVERIFY(run->level(0).bac->criticNetwork().net().weights().W == fused.criticW());
    }

    void countsAreConsistent()
    {
        Config c = preset("table1-case3-indirect-17hz.json");
        c.experiment.max_trials = 50;
        c.experiment.success_steps = 300;
        const auto r = runAnyExperiment(c, 2);
        QCOMPARE(static_cast<int>(r.trialSteps.size()), r.trials);
        std::int64_t sum = 0;
        for (int s : r.trialSteps)
            sum += s;
        QCOMPARE(sum, r.steps);
        QCOMPARE(r.phases.size(), std::size_t(1));
        QCOMPARE(r.phases[0].steps, r.steps);
        if (r.success) {
            QCOMPARE(r.trialSteps.back(), 300);
            QCOMPARE(*r.trialsToSuccess, r.trials - 1);
            QCOMPARE(*r.stepsToSuccess, r.steps - 300);
        } else {
            QCOMPARE(r.trials, 50);
        }
        QCOMPARE(r.modelTrainingSteps, std::int64_t(1000));
    }

    void modelLearnsTheOneStepChange()
    {
        Config c = preset("table1-case1-indirect-50hz.json");
        HierarchicalBac e(c, 3);
        // Pretraining runs step by step before the first trial: 1,000 samples, 30 passes.
        QCOMPARE(e.pretrainingLeft(), std::int64_t(1000 * 31));
        e.finishPretraining();
        QCOMPARE(e.pretrainingLeft(), std::int64_t(0));
        QCOMPARE(e.totalSteps(), std::int64_t(0));
        QCOMPARE(e.totalTrials(), 0);
        auto& model = static_cast<IndirectBac&>(bacOf(e)).model();
        // Compare the frozen model with the plant on fresh states: a push must change the cart
        // and pole rates in the right directions, and the error must be small.
        Rng rng(99);
        double err = 0.0, var = 0.0;
        GaussianNet::Vector s(4), s1(4), y(1);
        for (int i = 0; i < 200; ++i) {
            const CartPoleState x = randomStart(c.start, rng);
            y(0) = rng.uniform(-1.0, 1.0);
            const CartPoleState n = e.plant().step(x, e.plant().force(y(0)));
            e.scale(x, s);
            e.scale(n, s1);
            const GaussianNet::Vector pred = model.predict(s, y);
            err += (pred - (s1 - s)).squaredNorm();
            var += (s1 - s).squaredNorm();
        }
        QVERIFY2(err < 0.05 * var, qPrintable(QString("relative error %1").arg(err / var)));
        s.setZero();
        y(0) = 1.0;
        const GaussianNet::Vector push = model.predict(s, y);
        y(0) = -1.0;
        const GaussianNet::Vector pull = model.predict(s, y);
        QVERIFY(push(1) > pull(1)); // x_dot grows with the force
        QVERIFY(push(3) < pull(3)); // theta_dot falls with it
    }

    void indirectLearnsToBalance()
    {
        // Case 2 (25 Hz) on fixed seeds: trials get much longer than a random controller's, and
        // most seeds succeed.
        const Config c = preset("table1-case2-indirect-25hz.json");
        const auto s = sweep(c, 1, 6, 2);
        QVERIFY2(s["successes"].get<int>() >= 5, qPrintable(QString("%1 of 6").arg(s["successes"].get<int>())));
        for (const auto& r : s["runs"])
            if (r["success"].get<bool>())
                QCOMPARE(r["trial_steps"].back().get<int>(), 20000);
    }

    void directLearnsToBalance()
    {
        const Config c = preset("table1-case6-direct-17hz.json");
        const auto s = sweep(c, 1, 6, 2);
        QVERIFY2(s["successes"].get<int>() >= 3, qPrintable(QString("%1 of 6").arg(s["successes"].get<int>())));
    }

    void liveEditsReachTheRunningBac()
    {
        HierarchicalBac e(preset("table1-case5-direct-25hz.json"), 2);
        for (int i = 0; i < 500; ++i)
            e.step();
        QVERIFY(e.setParameter("bac.critic.learning_rate", "0.04"));
        QVERIFY(e.setParameter("bac.noise", "0.05"));
        QVERIFY(e.setParameter("plant.servo_rate_hz", "17"));
        QCOMPARE(bacOf(e).params().noise, 0.05);
        QVERIFY(std::abs(e.plant().tau() - 1.0 / 17.0) < 1e-15);
        QVERIFY(!e.setParameter("bac.critic.hidden", "3"));
        QVERIFY(!e.setParameter("architecture", "indirect"));
        QCOMPARE(e.config().levels[0].critic.hidden, 7);
        for (int i = 0; i < 500 && !e.finished(); ++i)
            e.step();
    }

    void policyEvaluationLeavesTheRunAlone()
    {
        // Evaluating the frozen policy in the middle of a run (as experiment.success = policy
        // does after each long trial) changes nothing the run does afterwards.
        for (const char* name : {"table1-case3-indirect-17hz.json", "table1-case6-direct-17hz.json"}) {
            const Config c = preset(name);
            HierarchicalBac a(c, 4), b(c, 4);
            a.finishPretraining();
            b.finishPretraining();
            for (int k = 0; k < 20000 && !a.finished(); ++k) {
                if (k % 997 == 0) {
                    const PolicyEvaluation ev = evaluatePolicy(a, 3, 200, static_cast<std::uint64_t>(k));
                    QCOMPARE(ev.starts, 3);
                    QVERIFY(ev.balanced >= 0 && ev.balanced <= 3);
                    QVERIFY(ev.meanSteps >= 1.0 && ev.meanSteps <= 200.0);
                }
                const StepInfo& x = a.step();
                const StepInfo& y = b.step();
                QCOMPARE(x.action, y.action);
                QCOMPARE(x.state.theta, y.state.theta);
            }
            QVERIFY(a.saveState() == b.saveState());
        }
    }

    void policyEvaluationLeavesAHierarchyAlone()
    {
        // The same for hierarchies, judged in every phase and inside the upper levels' intervals
        // (997 steps is no multiple of any period): a level above the first learns at the end of
        // its interval from what it did at its start, which judging the policy must not touch.
        for (const char* name : {"table2-direct-erl.json", "three-level-cascade.json"}) {
            const Config c = preset(name);
            HierarchicalBac a(c, 6), b(c, 6);
            int judged = 0, insideIntervals = 0;
            for (int k = 1; k <= 24000 && !a.finished(); ++k) {
                if (k % 997 == 0) {
                    const PolicyEvaluation ev = evaluatePolicy(a, 2, 150, static_cast<std::uint64_t>(k));
                    QCOMPARE(ev.starts, 2);
                    ++judged;
                    insideIntervals += a.level(a.levelCount() - 1).intervalSteps > 0;
                }
                if (k % 6000 == 0 && a.phaseIndex() + 1 < static_cast<int>(a.phases().size())) { // to the last phase
                    QCOMPARE(a.advancePhase(), b.advancePhase());
                    continue;
                }
                const StepInfo& x = a.step();
                const StepInfo& y = b.step();
                QCOMPARE(x.action, y.action);
                QCOMPARE(x.state.theta, y.state.theta);
            }
            QVERIFY(a.phaseIndex() == static_cast<int>(a.phases().size()) - 1);
            QVERIFY2(judged >= 20 && insideIntervals >= 10, qPrintable(QString("%1: %2 judged, %3 inside, finished %4").arg(name).arg(judged).arg(insideIntervals).arg(a.finished())));
            QVERIFY(a.saveState() == b.saveState());
        }
    }

    void policySuccessEndsWithAPolicyThatBalances()
    {
        // experiment.success = policy: the run ends only when, after a long trial, the frozen
        // policy also balances from at least 9 of 10 random starts; the paper's criterion ends at
        // the first long trial, whatever the frozen policy does.
        Config c = preset("table1-case3-indirect-17hz.json");
        c.experiment.success_steps = 2000;
        Config policy = c;
        setParameter(policy, "experiment.success", "policy");
        int longer = 0;
        for (std::uint64_t seed : {1, 2, 3}) {
            const ExperimentResult t = runAnyExperiment(c, seed);
            HierarchicalBac e(policy, seed);
            e.run();
            const ExperimentResult p = e.result();
            QVERIFY(t.success && p.success);
            QCOMPARE(p.trialSteps.back(), 2000);
            QVERIFY(p.trials >= t.trials); // the same run up to the first long trial
            longer += p.trials > t.trials;
            const PolicyEvaluation ev = evaluatePolicy(e, kPolicyStarts, 2000, 12345);
            QVERIFY2(ev.balanced >= 8, qPrintable(QString("seed %1: %2/10").arg(seed).arg(ev.balanced)));
        }
        qInfo("%d of 3 runs went on past their first long trial", longer);
        QVERIFY(longer >= 1); // the criterion did refuse a long trial whose policy did not hold
    }

    void frozenNetworksDoNotLearn()
    {
        Config c = preset("table1-case2-indirect-25hz.json");
        HierarchicalBac e(c, 4);
        bacOf(e).actionLearning = false;
        bacOf(e).criticLearning = false;
        auto& bac = static_cast<IndirectBac&>(bacOf(e));
        const auto w = bac.action().net().weights().W;
        const auto v = bac.critic().net().weights().V;
        for (int i = 0; i < 500; ++i)
            e.step();
        QVERIFY(bac.action().net().weights().W == w);
        QVERIFY(bac.critic().net().weights().V == v);
    }
};

QTEST_GUILESS_MAIN(TestExperiment)
#include "tst_experiment.moc"
