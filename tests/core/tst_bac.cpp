// The BAC learning rules: TD(0) (eqs. 20, 30), the failure target, and the action updates of the
// Indirect (through the model) and Direct (through the critic's action input) forms.
#include "hbac/DirectBac.hpp"
#include "hbac/IndirectBac.hpp"
#include "hbac/StateJson.hpp"

#include <QtTest>

#include <cmath>
#include <functional>
#include <memory>

using namespace hbac;
using Vector = GaussianNet::Vector;

namespace {

BacParams testParams()
{
    BacParams p;
    p.action.momentum = 0.0;
    p.critic.momentum = 0.0;
    p.action.learning_rate = 1e-3;
    p.critic.learning_rate = 1e-3;
    p.action.init = NetInit{1.0, 1.0, 0.3};
    p.critic.init = NetInit{1.5, 1.0, 0.5};
    p.noise = 0.0;
    p.gamma = 0.9;
    return p;
}

Vector input4(double a, double b, double c, double d)
{
    Vector v(4);
    v << a, b, c, d;
    return v;
}

/// Flattened view of a network's weights for finite differences.
std::vector<double*> params(GaussianNet& n)
{
    std::vector<double*> out;
    auto& w = n.weights();
    for (Eigen::Index i = 0; i < w.W.size(); ++i)
        out.push_back(w.W.data() + i);
    for (Eigen::Index i = 0; i < w.b.size(); ++i)
        out.push_back(w.b.data() + i);
    for (Eigen::Index i = 0; i < w.V.size(); ++i)
        out.push_back(w.V.data() + i);
    for (Eigen::Index i = 0; i < w.c.size(); ++i)
        out.push_back(w.c.data() + i);
    return out;
}

std::vector<double> snapshot(GaussianNet& n)
{
    std::vector<double> v;
    for (double* p : params(n))
        v.push_back(*p);
    return v;
}

/// Checks that the change of every weight of `net` equals -lr * d objective / dw (finite
/// differences of `objective` evaluated with the weights before the change).
void checkDescentStep(GaussianNet& net, const std::vector<double>& before, double lr,
                      const std::function<double()>& objective)
{
    const std::vector<double> after = snapshot(net);
    auto ps = params(net);
    for (std::size_t i = 0; i < ps.size(); ++i)
        *ps[i] = before[i];
    double norm = 0.0;
    for (std::size_t i = 0; i < ps.size(); ++i) {
        const double h = 1e-6;
        *ps[i] = before[i] + h;
        const double up = objective();
        *ps[i] = before[i] - h;
        const double down = objective();
        *ps[i] = before[i];
        const double expected = -lr * (up - down) / (2 * h);
        const double actual = after[i] - before[i];
        norm += expected * expected;
        QVERIFY2(std::abs(actual - expected) < 1e-6 * lr + 1e-4 * std::abs(expected),
                 qPrintable(QString("weight %1: change %2, expected %3").arg(i).arg(actual).arg(expected)));
    }
    QVERIFY(norm > 1e-16); // the step was not trivially zero
    for (std::size_t i = 0; i < ps.size(); ++i)
        *ps[i] = after[i];
}

} // namespace

class TestBac : public QObject {
    Q_OBJECT
private slots:
    void tdTargetIsEq20()
    {
        QCOMPARE(Critic::target(0.5, 0.9, 2.0), 0.5 + 0.9 * 2.0);
    }

    void criticMovesTowardsItsTarget()
    {
        Critic c(4, testParams().critic);
        Rng rng(3);
        c.initialize(rng);
        const Vector s = input4(0.1, 0.2, -0.3, 0.4);
        const double p0 = c.predict(s);
        const double target = p0 + 1.0;
        const double err = c.learn(s, target);
        QCOMPARE(err, 1.0);
        const double p1 = c.predict(s);
        QVERIFY(p1 > p0);
        QVERIFY(p1 < target);
    }

    void indirectCriticUpdateIsTd0()
    {
        BacParams bp = testParams();
        IndirectBac bac(4, 0, 1, bp);
        Rng rng(1);
        bac.initialize(rng);
        bac.actionLearning = false;
        const Vector s = input4(0.2, -0.1, 0.3, 0.1), next = input4(0.21, -0.05, 0.32, 0.2);
        bac.act(s, rng, false);
        const double r = 0.4;
        const double target = r + bp.gamma * bac.critic().predict(next);
        const auto before = snapshot(bac.critic().net());
        bac.learn(next, r, false);
        // Eq. 30: Delta w = eta * r_hat * grad p  ==  -eta * d/dw [ (target - p)^2 / 2 ].
        checkDescentStep(bac.critic().net(), before, bp.critic.learning_rate, [&] {
            const double p = bac.critic().predict(s);
            return 0.5 * (target - p) * (target - p);
        });
    }

    void failureTargetCostsStayingAtTheFailureForever()
    {
        BacParams bp = testParams();
        bp.failure_value = 1.5;
        IndirectBac bac(4, 0, 1, bp);
        Rng rng(2);
        bac.initialize(rng);
        bac.actionLearning = false;
        const Vector s = input4(0.5, 0.5, 0.9, 0.8), next = input4(0.6, 0.6, 1.05, 0.9);
        bac.act(s, rng, false);
        const double r = 1.05;
        const double p0 = bac.critic().predict(s);
        const double c0 = bac.critic().net().weights().c(0);
        bac.learn(next, r, true);
        // The output bias moves by eta * (target - p) since dp/dc = 1.
        const double target = r + bp.gamma * (1.5 * r / (1.0 - bp.gamma));
        const double dc = bac.critic().net().weights().c(0) - c0;
        QVERIFY(std::abs(dc - bp.critic.learning_rate * (target - p0)) < 1e-12);
        // Failing is never cheaper than staying at the bound: the target exceeds r / (1 - gamma).
        QVERIFY(target >= r / (1.0 - bp.gamma));
    }

    void failureTargetChoices_data()
    {
        QTest::addColumn<bool>("direct");
        QTest::addColumn<QString>("target");
        for (const bool direct : {false, true})
            for (const char* t : {"forever", "cost", "zero"})
                QTest::newRow((std::string(direct ? "direct " : "indirect ") + t).c_str()) << direct << QString(t);
    }

    // bac.failure_target: the critic's target on a failing step is r + gamma * failure_value *
    // max(r, 1) / (1 - gamma) (`forever`), r alone (`cost`) or 0 (`zero`), for either BAC form,
    // and r = 0.5 < 1 shows the max(r, 1) floor of `forever`.
    void failureTargetChoices()
    {
        QFETCH(bool, direct);
        QFETCH(QString, target);
        BacParams bp = testParams();
        bp.failure_value = 2.0;
        bp.failure_target = fromString<FailureTarget>(target.toStdString()).value();
        QCOMPARE(QString::fromStdString(nameOf(bp.failure_target)), target);
        const double r = 0.5;
        const double expected = target == "forever" ? r + bp.gamma * (2.0 * 1.0 / (1.0 - bp.gamma))
                              : target == "cost"    ? r
                                                    : 0.0;
        const Vector s = input4(0.5, 0.5, 0.9, 0.8), next = input4(0.6, 0.6, 1.05, 0.9);
        Rng rng(2);
        auto check = [&](auto& bac, auto predict) {
            bac.initialize(rng);
            bac.actionLearning = false;
            const double a = bac.act(s, rng, false)(0);
            const double p0 = predict(bac, a);
            const double c0 = bac.critic().net().weights().c(0);
            bac.learn(next, r, true);
            // The output bias moves by eta * (target - p) since dp/dc = 1.
            const double dc = bac.critic().net().weights().c(0) - c0;
            QVERIFY2(std::abs(dc - bp.critic.learning_rate * (expected - p0)) < 1e-12,
                     qPrintable(QString("moved %1, expected %2").arg(dc).arg(bp.critic.learning_rate * (expected - p0))));
        };
        if (direct) {
            DirectBac bac(4, 0, 1, bp);
            check(bac, [&](DirectBac& b, double a) {
                Vector in(5);
                in.head(4) = s;
                in(4) = a;
                return b.critic().predict(in);
            });
        } else {
            IndirectBac bac(4, 0, 1, bp);
            check(bac, [&](IndirectBac& b, double) { return b.critic().predict(s); });
        }
        QVERIFY(!fromString<FailureTarget>("none"));
    }

    void indirectActionDescendsCriticThroughModel()
    {
        BacParams bp = testParams();
        bp.model.net.init = NetInit{1.0, 1.0, 0.5};
        IndirectBac bac(4, 0, 1, bp);
        Rng rng(4);
        bac.initialize(rng);
        bac.criticLearning = false;
        const Vector s = input4(0.3, -0.2, 0.1, 0.4);
        const double a = bac.act(s, rng, false)(0);
        QVERIFY(std::abs(a) < 1.0); // inside the range: no saturation penalty
        const auto before = snapshot(bac.action().net());
        bac.learn(input4(0.3, -0.2, 0.12, 0.5), 0.3, false);
        // Objective: p(s + M(s, a_w(s))), the critic at the model's prediction.
        checkDescentStep(bac.action().net(), before, bp.action.learning_rate, [&] {
            Vector y = bac.action().compute(s);
            Vector pred = s + bac.model().predict(s, y);
            return bac.critic().predict(pred);
        });
    }

    void directActionDescendsCriticActionInput()
    {
        BacParams bp = testParams();
        DirectBac bac(4, 0, 1, bp);
        Rng rng(6);
        bac.initialize(rng);
        bac.criticLearning = false;
        const Vector s = input4(-0.3, 0.2, 0.1, -0.4);
        const double a = bac.act(s, rng, false)(0);
        QVERIFY(std::abs(a) < 1.0);
        const auto before = snapshot(bac.action().net());
        bac.learn(input4(-0.3, 0.2, 0.12, -0.3), 0.3, false);
        checkDescentStep(bac.action().net(), before, bp.action.learning_rate, [&] {
            Vector in(5);
            in.head(4) = s;
            in(4) = bac.action().compute(s)(0);
            return bac.critic().predict(in);
        });
    }

    void directCriticSeesTheAppliedActionAndNextCleanAction()
    {
        BacParams bp = testParams();
        bp.noise = 0.3;
        DirectBac bac(4, 0, 1, bp);
        Rng rng(8);
        bac.initialize(rng);
        bac.actionLearning = false;
        const Vector s = input4(0.1, 0.1, 0.1, 0.1), next = input4(0.1, 0.12, 0.11, 0.15);
        const double applied = bac.act(s, rng)(0);
        QVERIFY(std::abs(applied - bac.cleanAction()(0)) > 1e-6); // the noise was applied
        Vector in(5);
        in.head(4) = s;
        in(4) = applied;
        const double q = bac.critic().predict(in);
        Vector nin(5);
        nin.head(4) = next;
        nin(4) = std::clamp(bac.action().compute(next)(0), -1.0, 1.0);
        const double target = 0.2 + bp.gamma * bac.critic().predict(nin);
        const double c0 = bac.critic().net().weights().c(0);
        bac.learn(next, 0.2, false);
        const double dc = bac.critic().net().weights().c(0) - c0;
        QVERIFY(std::abs(dc - bp.critic.learning_rate * (target - q)) < 1e-12);
    }

    void saturatedActionIsPulledBack()
    {
        BacParams bp = testParams();
        bp.saturation_penalty = 10.0;
        DirectBac bac(4, 0, 1, bp);
        Rng rng(6);
        bac.initialize(rng);
        bac.criticLearning = false;
        // Push the action far out of range through its output bias.
        bac.action().net().weights().c(0) = 5.0;
        const Vector s = input4(0.0, 0.0, 0.0, 0.0);
        QCOMPARE(bac.act(s, rng, false)(0), 1.0); // the applied action is clipped
        const double a0 = bac.cleanAction()(0);
        QVERIFY(a0 > 4.0);
        for (int i = 0; i < 200; ++i) {
            bac.act(s, rng, false);
            bac.learn(s, 0.0, false);
        }
        bac.act(s, rng, false);
        QVERIFY(bac.cleanAction()(0) < a0 - 1.0);
    }

    void noiseFreeFeedbackUsesTheCleanAction()
    {
        // With noise, the action update of the Indirect BAC must equal the noise-free one.
        BacParams bp = testParams();
        bp.noise = 0.5;
        IndirectBac noisy(4, 0, 1, bp), clean(4, 0, 1, bp);
        Rng r1(9), r2(9);
        noisy.initialize(r1);
        clean.initialize(r2);
        noisy.criticLearning = clean.criticLearning = false;
        const Vector s = input4(0.2, 0.1, -0.1, 0.3);
        Rng noise(77);
        noisy.act(s, noise, true);
        clean.act(s, noise, false);
        noisy.learn(s, 0.1, false);
        clean.learn(s, 0.1, false);
        QVERIFY((noisy.action().net().weights().W - clean.action().net().weights().W).norm() == 0.0);
    }

    void policyIsActWithoutNoiseAndChangesNothing()
    {
        // Bac::policy gives act(input, rng, false) bit for bit, saturated outputs included, and
        // leaves the BAC as it was: its state, and what the next learn() does.
        BacParams bp = testParams();
        bp.noise = 0.3;
        bp.action.init.output_weight = 3.0; // actions well outside [-1, 1] at some inputs
        for (int form = 0; form < 2; ++form) {
            const int plans = form == 0 ? 0 : 2;
            auto make = [&]() -> std::unique_ptr<Bac> {
                if (form == 0)
                    return std::make_unique<DirectBac>(4, plans, 1, bp);
                return std::make_unique<IndirectBac>(4, plans, 2, bp);
            };
            // a is judged between its act() and learn(); b is not; ref acts noise-free.
            std::unique_ptr<Bac> a = make(), b = make(), ref = make();
            Rng r1(3), r2(3), noiseA(5), noiseB(5), inputs(11);
            a->initialize(r1);
            b->initialize(r2);
            GaussianNet::Activity scratch(a->actionNetwork().net());
            int saturated = 0;
            for (int k = 0; k < 200; ++k) {
                Vector in(4 + plans), next(4 + plans);
                for (Eigen::Index i = 0; i < in.size(); ++i)
                    in(i) = inputs.uniform(-1.5, 1.5), next(i) = inputs.uniform(-1.5, 1.5);
                a->act(in, noiseA, true);
                b->act(in, noiseB, true);
                const Vector judged = a->policy(next, scratch);
                ref->setState(a->state());
                Rng unused(1);
                const Vector reference = ref->act(next, unused, false);
                QCOMPARE(judged, reference);
                saturated += judged.cwiseAbs().maxCoeff() == 1.0;
                a->learn(next, 0.1 * k, k % 17 == 0);
                b->learn(next, 0.1 * k, k % 17 == 0);
                QVERIFY(a->actionNetwork().net().weights().W == b->actionNetwork().net().weights().W);
                QVERIFY(a->criticNetwork().net().weights().W == b->criticNetwork().net().weights().W);
                QCOMPARE(a->lastTdError(), b->lastTdError());
            }
            QVERIFY(saturated > 0);
        }
    }

    // bac.noise_hold = H: one noise draw for H exploring steps, then a new one; a trial's start
    // (restartExploration) draws anew; noise-free steps neither use nor spend the held draw.
    // H = 1 draws every step, as before the key existed.
    void heldExplorationKeepsOneDrawForItsSteps()
    {
        BacParams bp = testParams();
        bp.noise = 0.05;
        bp.noise_hold = 4;
        DirectBac bac(4, 0, 1, bp);
        Rng init(3), rng(11);
        bac.initialize(init);
        bac.actionLearning = bac.criticLearning = false;
        const Vector s = input4(0.0, 0.0, 0.0, 0.0);
        auto noiseOf = [&](bool explore) {
            const double applied = bac.act(s, rng, explore)(0);
            return applied - bac.cleanAction()(0);
        };
        std::vector<double> n;
        for (int k = 0; k < 8; ++k)
            n.push_back(noiseOf(true));
        for (int k = 1; k < 4; ++k) {
            QCOMPARE(n[k], n[0]);
            QCOMPARE(n[4 + k], n[4]);
        }
        QVERIFY(n[4] != n[0]);
        QVERIFY(std::abs(n[0]) > 0.0);
        const double held = noiseOf(true); // a new draw, one step of four spent
        QCOMPARE(noiseOf(false), 0.0);     // noise-free: nothing added, nothing spent
        QCOMPARE(noiseOf(true), held);
        QCOMPARE(bac.state().holdLeft, 2);
        bac.restartExploration();
        QVERIFY(noiseOf(true) != held);
        QCOMPARE(bac.state().holdLeft, 3);
        // H = 1: the same draws as a BAC that has no hold at all.
        bp.noise_hold = 1;
        DirectBac a(4, 0, 1, bp), b(4, 0, 1, testParams());
        Rng ia(3), ib(3), ra(5), rb(5);
        a.initialize(ia);
        b.params().noise = 0.05;
        b.initialize(ib);
        for (int k = 0; k < 5; ++k)
            QCOMPARE(a.act(s, ra, true)(0), b.act(s, rb, true)(0));
        // A state that holds more steps than bac.noise_hold allows is refused by name.
        Bac::State st = bac.state();
        st.holdLeft = 4;
        QVERIFY_THROWS_EXCEPTION(StateError, bac.setState(st));
    }
};

QTEST_GUILESS_MAIN(TestBac)
#include "tst_bac.moc"
