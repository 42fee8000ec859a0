// Response Induction (Sec. 5): delta_i = dp/dY_i (eq. 53), the induction term of eq. 64, the
// dy/dY variant, external reinforcement for the low level, several plan components, metrics.
#include "hbac/DirectBac.hpp"
#include "hbac/HierarchicalBac.hpp"
#include "hbac/IndirectBac.hpp"
#include "hbac/Reinforcement.hpp"

#include <QtTest>

#include <cmath>
#include <sstream>

using namespace hbac;
using Vector = GaussianNet::Vector;

namespace {
BacParams params()
{
    BacParams p;
    p.action.momentum = 0.0;
    p.critic.momentum = 0.0;
    p.action.learning_rate = 1e-3;
    p.action.init = NetInit{1.0, 1.0, 0.5};
    p.critic.init = NetInit{1.5, 1.0, 0.8};
    p.model.net.init = NetInit{1.0, 1.0, 0.5};
    p.noise = 0.0;
    return p;
}

Vector input(double y)
{
    Vector v(5);
    v << 0.2, -0.3, 0.1, 0.4, y;
    return v;
}

Config riPreset()
{
    return loadPreset(std::string(HBAC_SOURCE_DIR) + "/presets/ri-indirect.json");
}
} // namespace

class TestInduction : public QObject {
    Q_OBJECT
private slots:
    void deltaIsDpDyThroughModelAndAction()
    {
        IndirectBac bac(4, 1, 1, params());
        Rng rng(3);
        bac.initialize(rng);
        bac.criticLearning = false;
        bac.actionNetwork().inductionParams = InductionParams{InductionMode::Critic, 0.35, 0.14};
        const Vector in = input(0.2);
        // p at the model's prediction, with Y entering through the action network only.
        auto p = [&](double y) {
            Vector a = bac.action().compute(input(y));
            Vector pred = in;
            pred.head(4) += bac.model().predict(in.head(4), a);
            return bac.critic().predict(pred);
        };
        const double h = 1e-6;
        const double numeric = (p(0.2 + h) - p(0.2 - h)) / (2 * h);
        bac.act(in, rng, false);
        bac.learn(input(0.2), 0.3, false);
        const double delta = bac.actionNetwork().planDeltas()(0);
        QVERIFY2(std::abs(delta - numeric) < 1e-7 * (1 + std::abs(numeric)),
                 qPrintable(QString("delta %1, finite difference %2").arg(delta).arg(numeric)));
        QVERIFY(std::abs(numeric) > 1e-6);
    }

    void deltaIsDpDyThroughTheDirectCritic()
    {
        DirectBac bac(4, 1, 1, params());
        Rng rng(5);
        bac.initialize(rng);
        bac.criticLearning = false;
        const Vector in = input(-0.1);
        auto p = [&](double y) {
            Vector c(6);
            c.head(5) = in;
            c(5) = bac.action().compute(input(y))(0);
            return bac.critic().predict(c);
        };
        const double h = 1e-6;
        const double numeric = (p(-0.1 + h) - p(-0.1 - h)) / (2 * h);
        bac.act(in, rng, false);
        bac.learn(input(-0.1), 0.3, false);
        QVERIFY(std::abs(bac.actionNetwork().planDeltas()(0) - numeric) < 1e-7 * (1 + std::abs(numeric)));
    }

    void actionVariantInducesOnDyDY()
    {
        IndirectBac bac(4, 1, 1, params());
        Rng rng(7);
        bac.initialize(rng);
        bac.criticLearning = false;
        bac.actionNetwork().inductionParams = InductionParams{InductionMode::Action, 0.35, 0.14};
        const double h = 1e-6;
        const double numeric = (bac.action().compute(input(0.3 + h))(0)
                                - bac.action().compute(input(0.3 - h))(0)) / (2 * h);
        bac.act(input(0.3), rng, false);
        bac.learn(input(0.3), 0.3, false);
        QVERIFY(std::abs(bac.actionNetwork().planDeltas()(0) - numeric) < 1e-7 * (1 + std::abs(numeric)));
    }

    void eq64TermActsOnPlanWeightsOnlyAndVanishesWithK1Zero()
    {
        auto run = [](InductionMode mode, double k1) {
            IndirectBac bac(4, 1, 1, params());
            Rng rng(11);
            bac.initialize(rng);
            bac.criticLearning = false;
            bac.actionNetwork().inductionParams = InductionParams{mode, k1, 0.14};
            const auto w0 = bac.action().net().weights();
            bac.act(input(0.25), rng, false);
            bac.learn(input(0.25), 0.2, false);
            const auto& w = bac.action().net().weights();
            struct Out {
                GaussianNet::Matrix dW, dV;
                Vector delta, hiddenDelta;
            };
            return Out{w.W - w0.W, w.V - w0.V, bac.actionNetwork().planDeltas(),
                       bac.action().activity().hiddenDelta};
        };
        const auto off = run(InductionMode::Off, 0.35);
        const auto zero = run(InductionMode::Critic, 0.0);
        QVERIFY(off.dW == zero.dW); // k1 = 0: exactly the usual update
        QVERIFY(off.dV == zero.dV);
        const auto on = run(InductionMode::Critic, 0.35);
        QVERIFY(on.dW.leftCols(4) == off.dW.leftCols(4)); // state weights update as usual
        QVERIFY(on.dV == off.dV);
        const double lr = 1e-3;
        double biggest = 0.0;
        for (Eigen::Index j = 0; j < on.dW.rows(); ++j) {
            const double extra = on.dW(j, 4) - off.dW(j, 4);
            const double expected = lr * ResponseInduction::term(on.delta(0), on.hiddenDelta(j), 0.35, 0.14, 1);
            QVERIFY(std::abs(extra - expected) < 1e-15 + 1e-9 * std::abs(expected));
            biggest = std::max(biggest, std::abs(extra));
        }
        QVERIFY(biggest > 0.0);
        QCOMPARE(ResponseInduction::term(0.1, 0.2, 0.0, 0.14, 1), 0.0);
        // The term pushes |delta_i| up: its change of delta_i = sum_j delta_j dw_ji has delta_i's sign.
        double change = 0.0;
        for (Eigen::Index j = 0; j < on.dW.rows(); ++j)
            change += on.hiddenDelta(j) * ResponseInduction::term(on.delta(0), on.hiddenDelta(j), 0.35, 0.14, 1);
        QVERIFY(change * on.delta(0) > 0.0);
    }

    void gradientScaleIsTheGradientOfEq70()
    {
        // ri.scale = gradient: the term is dE_influence/dw_ji of eq. 70, E = -(k1/n_p) sum_i
        // exp(-delta_i^2/k2^2) with delta_i = sum_j delta_j w_ji, as a central finite difference
        // gives it; eq. 64 as printed is 2/k2^3 times smaller.
        const double k1 = 0.35, k2 = 0.14;
        const std::vector<double> deltaJ{0.03, -0.02, 0.05};
        std::vector<double> w{0.4, -0.7, 0.2};
        auto energy = [&](const std::vector<double>& ww) {
            double di = 0.0;
            for (std::size_t j = 0; j < ww.size(); ++j)
                di += deltaJ[j] * ww[j];
            return -(k1 / 2.0) * std::exp(-di * di / (k2 * k2)); // n_p = 2, one component shown
        };
        double di = 0.0;
        for (std::size_t j = 0; j < w.size(); ++j)
            di += deltaJ[j] * w[j];
        for (std::size_t j = 0; j < w.size(); ++j) {
            const double h = 1e-6;
            auto up = w, down = w;
            up[j] += h;
            down[j] -= h;
            const double numeric = (energy(up) - energy(down)) / (2 * h);
            const double exact = ResponseInduction::term(di, deltaJ[j], k1, k2, 2, true);
            QVERIFY2(std::abs(exact - numeric) < 1e-7 * std::abs(numeric) + 1e-12,
                     qPrintable(QString("%1 vs %2").arg(exact).arg(numeric)));
            const double printed = ResponseInduction::term(di, deltaJ[j], k1, k2, 2, false);
            QVERIFY(std::abs(exact / printed - 2.0 / (k2 * k2 * k2)) < 1e-9 * (2.0 / (k2 * k2 * k2)));
        }
        // The key reaches the running network.
        Config c = riPreset();
        setParameter(c, "ri.scale", "gradient");
        HierarchicalBac h(c, 1);
        QVERIFY(h.level(0).bac->actionNetwork().inductionParams.gradient);
        QVERIFY(!riPreset().ri.induction.gradient); // printed stays the default
    }

    void diversityTermIsTheGradientOfItsPenalty()
    {
        // ri.diversity: the term added to the gradient is k_d times the gradient of the penalty
        // (mean cos^2 between the plan inputs' sensitivities at the probe inputs) with respect to
        // every weight, as a central finite difference gives it; a network whose plan columns are
        // multiples of each other has the penalty 1 (the components act alike), and one plan has
        // none.
        for (int plans : {2, 3}) {
            GaussianNet net(4 + plans, 7, 1);
            Rng rng(Rng::mix(11, static_cast<std::uint64_t>(plans)));
            net.initialize(rng, NetInit{1.0, 1.0, 0.5, -1.0});
            ResponseInduction ri(net, 4, plans);
            const double k = 2.5;
            GaussianNet::Weights grad(4 + plans, 7, 1);
            grad.setZero();
            ri.addDiversityGradient(net, k, grad);
            const double p0 = ri.diversityPenalty(net);
            QVERIFY(p0 > 0.0 && p0 < 1.0);
            auto check = [&](double& w, double exact, const char* what) {
                const double h = 1e-6, keep = w;
                w = keep + h;
                const double up = ri.diversityPenalty(net);
                w = keep - h;
                const double down = ri.diversityPenalty(net);
                w = keep;
                const double numeric = k * (up - down) / (2 * h);
                QVERIFY2(std::abs(exact - numeric) < 1e-6 * std::abs(numeric) + 1e-9,
                         qPrintable(QString("%1 (%2 plans): %3 vs %4").arg(what).arg(plans).arg(exact).arg(numeric)));
            };
            auto& w = net.weights();
            for (Eigen::Index j = 0; j < w.W.rows(); ++j) {
                for (Eigen::Index i = 0; i < w.W.cols(); ++i)
                    check(w.W(j, i), grad.W(j, i), "W");
                check(w.b(j), grad.b(j), "b");
                check(w.V(0, j), grad.V(0, j), "V");
            }
            QCOMPARE(grad.c(0), 0.0);
            // Collinear plan columns: every pair's sensitivities are one multiple of the other.
            for (int k2 = 1; k2 < plans; ++k2)
                w.W.col(4 + k2) = (1.0 + k2) * w.W.col(4);
            QVERIFY(std::abs(ri.diversityPenalty(net) - 1.0) < 1e-12);
        }
        GaussianNet one(5, 7, 1);
        Rng rng(3);
        one.initialize(rng, NetInit{1.0, 1.0, 0.5, -1.0});
        ResponseInduction single(one, 4, 1);
        QCOMPARE(single.diversityPenalty(one), 0.0);
        // The key reaches the running network, and only with it on does the term act.
        Config c = loadPreset(std::string(HBAC_SOURCE_DIR) + "/presets/ri-two-plans.json");
        QCOMPARE(c.hierarchy.plans, 2);
        QCOMPARE(c.ri.induction.diversity, 0.0); // the preset ships with it off (docs/results.md)
        c.ri.induction.diversity = 10.0;
        HierarchicalBac h(c, 1);
        QCOMPARE(h.level(0).bac->actionNetwork().inductionParams.diversity, c.ri.induction.diversity);
        QCOMPARE(Config{}.ri.induction.diversity, 0.0);
    }

    void riModeFeedsTheExternalReinforcementToTheLowLevel()
    {
        const Config c = riPreset();
        HierarchicalBac h(c, 1);
        QVERIFY(h.level(0).role == LevelRole::External);
        QVERIFY(h.level(0).bac->actionNetwork().inductionParams.mode == InductionMode::Critic);
        QCOMPARE(h.level(0).bac->actionNetwork().inductionParams.k1, 0.35);
        CartPoleState s{1.2, 0.0, 6.0 * M_PI / 180.0, 0.0};
        h.level(1).action(0) = 0.3;
        const double withPlan = h.roleCost(0, s);
        h.level(1).action(0) = -0.3;
        QCOMPARE(h.roleCost(0, s), withPlan); // the plan does not enter the reinforcement
        QCOMPARE(withPlan, reinforcement(c.reinforcement, s, false));
        QCOMPARE(c.phases.plan_range, 0.3);
        QCOMPARE(c.levels[1].model.random_action, 0.7);
        QCOMPARE(c.phases.top_max_trials, 700);
    }

    void parametersChangeWhileTrainingRuns()
    {
        HierarchicalBac h(riPreset(), 4);
        for (int i = 0; i < 3000; ++i)
            h.step();
        QVERIFY(h.setParameter("ri.k1", "0.7"));
        QVERIFY(h.setParameter("ri.k2", "0.35"));
        QVERIFY(h.setParameter("phases.plan_range", "0.5"));
        QVERIFY(h.setParameter("bac2.model.random_action", "0.6"));
        QVERIFY(h.setParameter("bac.action.learning_rate", "0.005"));
        QVERIFY(h.setParameter("ri.mode", "action"));
        const auto& ind = h.level(0).bac->actionNetwork().inductionParams;
        QCOMPARE(ind.k1, 0.7);
        QCOMPARE(ind.k2, 0.35);
        QVERIFY(ind.mode == InductionMode::Action);
        QCOMPARE(h.level(0).bac->actionNetwork().params().learning_rate, 0.005);
        QCOMPARE(h.config().phases.plan_range, 0.5);
        // Sizes apply on reset: the running networks keep theirs.
        QVERIFY(!h.setParameter("bac.action.hidden", "9"));
        QCOMPARE(h.level(0).bac->actionNetwork().net().hidden(), 7);
        QCOMPARE(h.configForReset().levels[0].action.hidden, 9);
        // A second edit that applies on reset keeps the first; a live one after them joins both.
        QVERIFY(!h.setParameter("bac.critic.hidden", "5"));
        QVERIFY(h.setParameter("bac.noise", "0.2"));
        QCOMPARE(h.configForReset().levels[0].action.hidden, 9);
        QCOMPARE(h.configForReset().levels[0].critic.hidden, 5);
        QCOMPARE(h.configForReset().levels[0].noise, 0.2);
        QCOMPARE(h.config().levels[0].action.hidden, 7);
        QVERIFY_THROWS_EXCEPTION(ConfigError, h.setParameter("ri.k1", "-1"));
        QCOMPARE(h.level(0).bac->actionNetwork().inductionParams.k1, 0.7);
        for (int i = 0; i < 3000 && !h.finished(); ++i)
            h.step(); // keeps running with the edits
        QVERIFY(h.totalSteps() > 3000);
    }

    void severalPlanComponentsAreTracked()
    {
        Config c = riPreset();
        c.hierarchy.plans = 2;
        c.levels[0].model.train_steps = 2000;
        c.phases.control_budget_trials = 60;
        c.levels[1].model.train_steps = 4000;
        c.phases.top_max_trials = 5;
        HierarchicalBac h(c, 2);
        QCOMPARE(h.level(0).plans, 2);
        QCOMPARE(h.level(1).actions, 2);
        QCOMPARE(h.level(0).bac->actionNetwork().net().inputs(), 6);
        h.run();
        const auto r = h.result();
        QCOMPARE(r.plans, 2);
        QCOMPARE(r.trialDelta.size(), r.trialSteps.size() * 2);
        const std::string csv = metricsCsv(r);
        QVERIFY(csv.rfind("phase,trial,steps,delta_1,delta_2,diversity\n", 0) == 0);
        // Phase II trials have both deltas measured, phase I trials none; every trial has the
        // response diversity, in [0, 1], the run's own record of it.
        QCOMPARE(r.trialDiversity.size(), r.trialSteps.size());
        std::istringstream lines(csv);
        std::string line;
        std::getline(lines, line);
        int phase2 = 0;
        std::size_t t = 0;
        while (std::getline(lines, line)) {
            std::vector<std::string> f;
            std::stringstream fields(line + ",");
            for (std::string x; std::getline(fields, x, ',');)
                f.push_back(x);
            QCOMPARE(f.size(), std::size_t(6));
            if (f[0] == "II") {
                ++phase2;
                QVERIFY2(!f[3].empty() && !f[4].empty(), line.c_str());
            }
            if (f[0] == "I")
                QVERIFY2(f[3].empty() && f[4].empty(), line.c_str());
            const double d = std::stod(f[5]);
            QVERIFY2(d >= 0.0 && d <= 1.0, line.c_str());
            QVERIFY(std::abs(d - r.trialDiversity[t++]) <= 1e-8);
        }
        QCOMPARE(t, r.trialSteps.size());
        QCOMPARE(phase2, 60);
        const std::string bins = binnedMetricsCsv(r, 50);
        QVERIFY(bins.rfind("phase,first_trial,last_trial,steps,delta_1,delta_2,diversity\n", 0) == 0);
        QVERIFY(bins.find("\nII,1,50,") != std::string::npos);
        QVERIFY(bins.find("\nII,51,60,") != std::string::npos);
    }
};

QTEST_GUILESS_MAIN(TestInduction)
#include "tst_induction.moc"
