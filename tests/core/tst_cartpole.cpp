// The plant: eqs. cp1-cp2, the integrators, energy, failure and force limits.
#include "hbac/CartPole.hpp"
#include "hbac/Reinforcement.hpp"

#include <QtTest>

#include <cmath>

using hbac::CartPole;
using hbac::CartPoleParams;
using State = hbac::CartPoleState;

namespace {
double maxDiff(const State& a, const State& b)
{
    return std::max({std::abs(a.x - b.x), std::abs(a.x_dot - b.x_dot), std::abs(a.theta - b.theta),
                     std::abs(a.theta_dot - b.theta_dot)});
}
} // namespace

class TestCartPole : public QObject {
    Q_OBJECT
private slots:
    void initTestCase() { QLocale::setDefault(QLocale::c()); }

    void derivativeSatisfiesBothEquations()
    {
        // cp1 contains theta'' on its right-hand side: check the solved pair satisfies cp1 and cp2
        // as written, with the paper's constants.
        const CartPole plant;
        const double mc = 1.0, mp = 0.1, L = 1.0, g = 9.8;
        for (const State s : {State{0.3, -0.2, 0.1, 0.5}, State{-1.0, 1.0, -0.2, -1.5},
                              State{0.0, 0.0, 0.0, 0.0}}) {
            for (double f : {-10.0, 0.0, 3.5}) {
                const State d = plant.derivative(s, f);
                QCOMPARE(d.x, s.x_dot);
                QCOMPARE(d.theta, s.theta_dot);
                const double xAcc = (f + mp * L * (s.theta_dot * s.theta_dot * std::sin(s.theta)
                                                   - d.theta_dot * std::cos(s.theta)))
                    / (mc + mp);
                const double thetaAcc = (g * std::sin(s.theta)
                                         + std::cos(s.theta)
                                             * ((-f - mp * L * s.theta_dot * s.theta_dot
                                                          * std::sin(s.theta))
                                                / (mc + mp)))
                    / (L * (4.0 / 3.0 - mp * std::cos(s.theta) * std::cos(s.theta) / (mc + mp)));
                QVERIFY(std::abs(d.x_dot - xAcc) < 1e-12);
                QVERIFY(std::abs(d.theta_dot - thetaAcc) < 1e-12);
            }
        }
        // Upright, at rest, a push to the right accelerates the cart right and tips the pole left.
        const State d = plant.derivative(State{}, 10.0);
        QVERIFY(d.x_dot > 0.0);
        QVERIFY(d.theta_dot < 0.0);
    }

    void rk4AgreesWithConvergedSolution_data()
    {
        QTest::addColumn<double>("rate");
        QTest::newRow("50 Hz") << 50.0;
        QTest::newRow("25 Hz") << 25.0;
        QTest::newRow("17 Hz") << 17.0;
    }

    void rk4AgreesWithConvergedSolution()
    {
        // Two seconds under a varying force (the pole falls over and swings): the default
        // sub-stepping agrees with a 2,000-sub-step solution to better than 1e-8.
        QFETCH(double, rate);
        CartPoleParams p;
        p.servo_rate_hz = rate;
        const CartPole plant(p);
        State s{0.1, 0.2, 0.15, -0.3};
        State ref = s;
        double err = 0.0;
        const int n = static_cast<int>(std::round(2.0 * rate));
        for (int k = 0; k < n; ++k) {
            const double f = 10.0 * std::sin(0.7 * k);
            s = plant.step(s, f);
            ref = plant.integrateRk4(ref, f, plant.tau(), 2000);
            err = std::max(err, maxDiff(s, ref));
        }
        QVERIFY2(err < 1e-8, qPrintable(QString("max deviation %1").arg(err)));
        QVERIFY(std::abs(ref.theta) > 1.0); // the test really left the small-angle region
    }

    void rk4ConservesEnergyUnderZeroForce()
    {
        // 5 s: the pole falls and swings through the bottom. The drift is the integrator's
        // truncation error, so it must also shrink as h^4 when the sub-steps are halved.
        auto drift = [](double maxSubstep) {
            CartPoleParams p;
            p.rk4_max_substep = maxSubstep;
            const CartPole plant(p);
            State s{0.0, 0.3, 0.2, 0.0};
            const double e0 = plant.energy(s);
            double worst = 0.0;
            for (int k = 0; k < 250; ++k) {
                s = plant.step(s, 0.0);
                worst = std::max(worst, std::abs(plant.energy(s) - e0) / std::abs(e0));
            }
            return worst;
        };
        const double worst = drift(CartPoleParams{}.rk4_max_substep);
        QVERIFY2(worst < 1e-8, qPrintable(QString::number(worst)));
        const double finer = drift(CartPoleParams{}.rk4_max_substep / 2);
        QVERIFY2(finer < worst / 8, qPrintable(QString("%1 vs %2").arg(finer).arg(worst)));
        const double e0 = CartPole().energy(State{0.0, 0.3, 0.2, 0.0});
        // The energy function is not trivially constant: Euler drifts visibly.
        CartPoleParams pe;
        pe.integrator = hbac::Integrator::Euler;
        const CartPole euler(pe);
        State se{0.0, 0.3, 0.2, 0.0};
        for (int k = 0; k < 250; ++k)
            se = euler.step(se, 0.0);
        QVERIFY(std::abs(euler.energy(se) - e0) > 1e-4);
    }

    void eulerIsTheClassicStep()
    {
        CartPoleParams p;
        p.integrator = hbac::Integrator::Euler;
        p.servo_rate_hz = 50.0;
        const CartPole plant(p);
        const State s{0.5, -0.4, 0.05, 0.7};
        const double f = -6.0;
        // pole.c: positions advance with the old rates, rates with the accelerations at s.
        const double mc = 1.0, mp = 0.1, L = 1.0, g = 9.8, tau = 0.02, M = mc + mp;
        const double temp = (f + mp * L * s.theta_dot * s.theta_dot * std::sin(s.theta)) / M;
        const double thAcc = (g * std::sin(s.theta) - std::cos(s.theta) * temp)
            / (L * (4.0 / 3.0 - mp * std::cos(s.theta) * std::cos(s.theta) / M));
        const double xAcc = temp - mp * L * thAcc * std::cos(s.theta) / M;
        const State n = plant.step(s, f);
        QCOMPARE(n.x, s.x + tau * s.x_dot);
        QCOMPARE(n.x_dot, s.x_dot + tau * xAcc);
        QCOMPARE(n.theta, s.theta + tau * s.theta_dot);
        QVERIFY(std::abs(n.theta_dot - (s.theta_dot + tau * thAcc)) < 1e-15);
    }

    void substepsFollowTheServoRate()
    {
        CartPoleParams p;
        p.servo_rate_hz = 17.0;
        p.rk4_max_substep = 0.005;
        QCOMPARE(CartPole(p).substeps(), 12);
        p.servo_rate_hz = 50.0;
        QCOMPARE(CartPole(p).substeps(), 4);
        QVERIFY(std::abs(CartPole(p).tau() - 0.02) < 1e-15);
    }

    void failureBounds()
    {
        const CartPole plant;
        const double lim = 12.0 * M_PI / 180.0;
        QVERIFY(!plant.failed(State{2.39, 0, lim * 0.999, 0}));
        QVERIFY(plant.failed(State{0, 0, lim * 1.001, 0}));
        QVERIFY(plant.failed(State{0, 0, -lim * 1.001, 0}));
        QVERIFY(plant.failed(State{2.41, 0, 0, 0}));
        QVERIFY(plant.failed(State{-2.41, 0, 0, 0}));
        QVERIFY(plant.failed(State{0, 0, std::nan(""), 0}));
    }

    void forceIsProportionalAndSaturates()
    {
        const CartPole plant;
        QCOMPARE(plant.force(0.25), 2.5);
        QCOMPARE(plant.force(-3.0), -10.0);
        QCOMPARE(plant.force(7.0), 10.0);
    }

    void reinforcementIsEq22OrFailureDriven()
    {
        hbac::ReinforcementParams p;
        const double th = 6.0 * M_PI / 180.0;
        QVERIFY(std::abs(hbac::reinforcement(p, State{1.2, 0, th, 0}, false) - std::sqrt(0.5)) < 1e-15);
        QCOMPARE(hbac::reinforcement(p, State{}, false), 0.0);
        QVERIFY(hbac::reinforcement(p, State{0, 0, 12.5 * M_PI / 180.0, 0}, true) > 1.0);
        p.kind = hbac::ReinforcementKind::Failure;
        QCOMPARE(hbac::reinforcement(p, State{1.2, 0, th, 0}, false), 0.0);
        QCOMPARE(hbac::reinforcement(p, State{2.5, 0, 0, 0}, true), 1.0);
    }

    void integratorNames()
    {
        QVERIFY(hbac::fromString<hbac::Integrator>("euler") == hbac::Integrator::Euler);
        QCOMPARE(hbac::nameOf(hbac::Integrator::Rk4), std::string("rk4"));
        QVERIFY(!hbac::fromString<hbac::Integrator>("verlet"));
        QVERIFY(hbac::namesOf<hbac::Integrator>() == (std::vector<std::string>{"rk4", "euler"}));
    }
};

QTEST_GUILESS_MAIN(TestCartPole)
#include "tst_cartpole.moc"
