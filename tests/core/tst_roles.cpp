// Role learning by time-constant identification (Sec. 6): on the cart-pole at 50, 25 and 17 Hz
// the pole's variables come out fast and the cart's slow, and the pole's time constant grows as
// the square root of its length, as the plant's linearisation about upright says it must.
#include "hbac/Config.hpp"
#include "hbac/Roles.hpp"

#include <QtTest>

#include <cmath>

using namespace hbac;

namespace {
Config preset(const char* name)
{
    return loadPreset(std::string(HBAC_SOURCE_DIR) + "/presets/" + name);
}

const RoleVariable& variable(const RoleEstimate& e, const std::string& name)
{
    for (const auto& v : e.variables)
        if (v.name == name)
            return v;
    throw std::runtime_error("no variable " + name);
}

/// 1 / lambda of the pole's unstable mode of eqs. cp1-cp2 linearised about upright at rest.
double linearTimeConstant(const CartPoleParams& p)
{
    const double total = p.cart_mass + p.pole_mass;
    const double lambda = std::sqrt(p.gravity / (p.pole_length * (4.0 / 3.0 - p.pole_mass / total)));
    return 1.0 / lambda;
}
} // namespace

class TestRoles : public QObject {
    Q_OBJECT
private slots:
    void poleFastCartSlowAtEveryServoRate_data()
    {
        QTest::addColumn<QString>("preset");
        QTest::newRow("50 Hz") << "table1-case1-indirect-50hz.json";
        QTest::newRow("25 Hz") << "table1-case2-indirect-25hz.json";
        QTest::newRow("17 Hz") << "table1-case3-indirect-17hz.json";
    }

    void poleFastCartSlowAtEveryServoRate()
    {
        QFETCH(QString, preset);
        const Config c = ::preset(preset.toStdString().c_str());
        for (std::uint64_t seed : {1, 2, 3}) {
            const RoleEstimate e = estimateRoles(c, seed);
            QCOMPARE(e.variables.size(), std::size_t(4));
            QVERIFY(variable(e, "theta").fast);
            QVERIFY(variable(e, "theta_dot").fast);
            QVERIFY(!variable(e, "x").fast);
            QVERIFY(!variable(e, "x_dot").fast);
            // The fast ones take part in the pole's pair of modes (falling and settling, e^(+-t/T),
            // in equal shares), whose time constant is the linearisation's within 15 %; the slow
            // ones are at least ten times slower.
            const RoleVariable& theta = variable(e, "theta");
            int growing = 0;
            for (const RoleMode& m : e.modes)
                growing += m.growing && std::abs(m.timeConstant / theta.timeConstant - 1.0) < 0.1;
            QVERIFY(growing >= 1);
            const double want = linearTimeConstant(c.plant);
            QVERIFY2(std::abs(theta.timeConstant / want - 1.0) < 0.15,
                     qPrintable(QString("%1 s against %2 s").arg(theta.timeConstant).arg(want)));
            QVERIFY(variable(e, "x").timeConstant > 10.0 * theta.timeConstant);
            QVERIFY(variable(e, "x_dot").timeConstant > 10.0 * theta.timeConstant);
            QCOMPARE(e.tau, 1.0 / c.plant.servo_rate_hz);
        }
    }

    void poleTimeConstantGrowsAsTheRootOfItsLength()
    {
        Config c = preset("table1-case1-indirect-50hz.json");
        double at1 = 0.0;
        c.plant.pole_length = 1.0;
        at1 = variable(estimateRoles(c, 1), "theta").timeConstant;
        for (double length : {0.25, 4.0}) {
            c.plant.pole_length = length;
            const RoleEstimate e = estimateRoles(c, 1);
            QVERIFY(variable(e, "theta").fast && !variable(e, "x").fast);
            const double ratio = variable(e, "theta").timeConstant / at1;
            QVERIFY2(std::abs(ratio / std::sqrt(length) - 1.0) < 0.25,
                     qPrintable(QString("L = %1: %2 times the time constant at 1 m, sqrt(L) = %3")
                                    .arg(length).arg(ratio).arg(std::sqrt(length))));
        }
    }

    // The two time scales of the time-scale study: the fast one is the pole's time constant
    // (the fast variables'), the slow one the track's crossing time, sqrt(2 x_limit / (g tan
    // theta_limit)) = 1.518 s for the default plant, whatever the servo rate; the ratio falls
    // as 1/sqrt(L) with the pole's length and grows as sqrt(x_limit) with the track's.
    void timeScalesAreThePolesAndTheTracks()
    {
        Config c = preset("table1-case1-indirect-50hz.json");
        const RoleEstimate base = estimateRoles(c, 1);
        QCOMPARE(base.fastTime, variable(base, "theta").timeConstant);
        QVERIFY(std::abs(base.slowTime - 1.5183) < 1e-3);
        QVERIFY(std::abs(base.timeScaleRatio() - base.slowTime / base.fastTime) < 1e-12);
        for (double hz : {17.0, 200.0}) {
            Config d = c;
            d.plant.servo_rate_hz = hz;
            const RoleEstimate e = estimateRoles(d, 1);
            QCOMPARE(e.slowTime, base.slowTime);
            QVERIFY(std::abs(e.fastTime / base.fastTime - 1.0) < 0.05);
        }
        Config longPole = c;
        longPole.plant.pole_length = 16.0;
        const double r = estimateRoles(longPole, 1).timeScaleRatio() / base.timeScaleRatio();
        QVERIFY2(std::abs(r - 0.25) < 0.05, qPrintable(QString::number(r)));
        Config longTrack = c;
        longTrack.plant.x_limit = 4 * 2.4;
        QVERIFY(std::abs(trackTime(longTrack.plant) / base.slowTime - 2.0) < 1e-9);
        Config noGravity = c;
        noGravity.plant.gravity = 0.0;
        QVERIFY(std::isinf(trackTime(noGravity.plant)));
    }

    void deterministicAndRefusesTooFewSamples()
    {
        const Config c = preset("table1-case1-indirect-50hz.json");
        const RoleEstimate a = estimateRoles(c, 7, 2000), b = estimateRoles(c, 7, 2000);
        for (std::size_t i = 0; i < 4; ++i)
            QCOMPARE(a.variables[i].timeConstant, b.variables[i].timeConstant);
        QVERIFY(estimateRoles(c, 8, 2000).variables[2].timeConstant != a.variables[2].timeConstant);
        QVERIFY_THROWS_EXCEPTION(ConfigError, estimateRoles(c, 1, 99));
    }
};

QTEST_GUILESS_MAIN(TestRoles)
#include "tst_roles.moc"
