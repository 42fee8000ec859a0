#include "hbac/CartPole.hpp"

#include "hbac/Numbers.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace hbac {

namespace {
constexpr double kPi = 3.14159265358979323846;

/// sin and cos together. Within |a| <= 0.5 rad (where a balancing pole spends its life) the
/// Taylor series to the a^17 / a^18 terms is exact to double rounding (the first omitted term is
/// below 2e-20); elsewhere the library functions are used.
inline void sinCos(double a, double& s, double& c)
{
    if (a > 0.5 || a < -0.5) {
        s = std::sin(a);
        c = std::cos(a);
        return;
    }
    const double a2 = a * a;
    // Horner form of sum (-1)^k a^(2k+1) / (2k+1)!  and  sum (-1)^k a^(2k) / (2k)!
    s = a * (1.0 + a2 * (-1.0 / 6 + a2 * (1.0 / 120 + a2 * (-1.0 / 5040 + a2 * (1.0 / 362880
        + a2 * (-1.0 / 39916800 + a2 * (1.0 / 6227020800 + a2 * (-1.0 / 1307674368000
        + a2 * (1.0 / 355687428096000)))))))));
    c = 1.0 + a2 * (-0.5 + a2 * (1.0 / 24 + a2 * (-1.0 / 720 + a2 * (1.0 / 40320
        + a2 * (-1.0 / 3628800 + a2 * (1.0 / 479001600 + a2 * (-1.0 / 87178291200
        + a2 * (1.0 / 20922789888000 + a2 * (-1.0 / 6402373705728000)))))))));
}

/// sin and cos of theta + d from those of theta, for a small offset d (an RK4 stage inside one
/// sub-step). For |d| <= 0.05 the series of sin d to d^9 and cos d to d^10 are exact to double
/// rounding (first omitted term below 1e-19 relative); larger offsets use sinCos directly.
inline void sinCosOffset(double theta, double sinT, double cosT, double d, double& s, double& c)
{
    if (d > 0.05 || d < -0.05) {
        sinCos(theta + d, s, c);
        return;
    }
    const double d2 = d * d;
    const double sd = d * (1.0 + d2 * (-1.0 / 6 + d2 * (1.0 / 120 + d2 * (-1.0 / 5040
        + d2 * (1.0 / 362880)))));
    const double cd = 1.0 + d2 * (-0.5 + d2 * (1.0 / 24 + d2 * (-1.0 / 720 + d2 * (1.0 / 40320
        + d2 * (-1.0 / 3628800)))));
    s = sinT * cd + cosT * sd;
    c = cosT * cd - sinT * sd;
}
} // namespace

CartPole::CartPole(const CartPoleParams& p)
    : p_(p)
    , tau_(1.0 / p.servo_rate_hz)
    , substeps_(std::max(1, static_cast<int>(std::ceil(tau_ / p.rk4_max_substep - 1e-9))))
    , thetaLimit_(p.theta_limit_deg * kPi / 180.0)
    , totalMass_(p.cart_mass + p.pole_mass)
{
}

CartPole::State CartPole::derivative(const State& s, double f) const
{
    double sinT, cosT;
    sinCos(s.theta, sinT, cosT);
    return derivative(s, f, sinT, cosT);
}

CartPole::State CartPole::derivative(const State& s, double f, double sinT, double cosT) const
{
    const double mpL = p_.pole_mass * p_.pole_length;
    const double temp = (f + mpL * s.theta_dot * s.theta_dot * sinT) / totalMass_;
    const double thetaAcc = (p_.gravity * sinT - cosT * temp)
        / (p_.pole_length * (4.0 / 3.0 - p_.pole_mass * cosT * cosT / totalMass_));
    const double xAcc = temp - mpL * thetaAcc * cosT / totalMass_;
    return State{s.x_dot, xAcc, s.theta_dot, thetaAcc};
}

CartPole::State CartPole::integrateRk4(const State& s, double f, double dt, int n) const
{
    const double h = dt / n;
    State y = s;
    auto axpy = [](const State& a, double k, const State& d) {
        return State{a.x + k * d.x, a.x_dot + k * d.x_dot, a.theta + k * d.theta,
                     a.theta_dot + k * d.theta_dot};
    };
    for (int i = 0; i < n; ++i) {
        // The stages differ from y.theta by small offsets; their sines and cosines follow from
        // those of y.theta by the angle-addition formulas.
        double s0, c0, s1, c1;
        sinCos(y.theta, s0, c0);
        const State k1 = derivative(y, f, s0, c0);
        const State y2 = axpy(y, 0.5 * h, k1);
        sinCosOffset(y.theta, s0, c0, y2.theta - y.theta, s1, c1);
        const State k2 = derivative(y2, f, s1, c1);
        const State y3 = axpy(y, 0.5 * h, k2);
        sinCosOffset(y.theta, s0, c0, y3.theta - y.theta, s1, c1);
        const State k3 = derivative(y3, f, s1, c1);
        const State y4 = axpy(y, h, k3);
        sinCosOffset(y.theta, s0, c0, y4.theta - y.theta, s1, c1);
        const State k4 = derivative(y4, f, s1, c1);
        const double w = h / 6.0;
        y.x += w * (k1.x + 2.0 * k2.x + 2.0 * k3.x + k4.x);
        y.x_dot += w * (k1.x_dot + 2.0 * k2.x_dot + 2.0 * k3.x_dot + k4.x_dot);
        y.theta += w * (k1.theta + 2.0 * k2.theta + 2.0 * k3.theta + k4.theta);
        y.theta_dot += w * (k1.theta_dot + 2.0 * k2.theta_dot + 2.0 * k3.theta_dot + k4.theta_dot);
    }
    return y;
}

CartPole::State CartPole::step(const State& s, double f) const
{
    if (p_.integrator == Integrator::Euler) {
        // The one-step explicit Euler of pole.c / Gymnasium: positions advance with the old rates.
        const State d = derivative(s, f);
        return State{s.x + tau_ * s.x_dot, s.x_dot + tau_ * d.x_dot, s.theta + tau_ * s.theta_dot,
                     s.theta_dot + tau_ * d.theta_dot};
    }
    return integrateRk4(s, f, tau_, substeps_);
}

double CartPole::force(double y) const
{
    return p_.force_max * std::clamp(y, -1.0, 1.0);
}

bool CartPole::failed(const State& s) const
{
    return !(std::abs(s.theta) <= thetaLimit_ && std::abs(s.x) <= p_.x_limit);
}

std::string CartPole::beyondReach(const State& s) const
{
    if (!(std::abs(s.x) <= kReachFactor * p_.x_limit))
        return "x = " + formatNumber(s.x) + " is beyond " + formatNumber(kReachFactor) + " x plant.x_limit (" + formatNumber(p_.x_limit)
            + "), where no trial reaches";
    if (!(std::abs(s.theta) <= kReachFactor * thetaLimit_))
        return "theta = " + formatNumber(s.theta) + " rad is beyond " + formatNumber(kReachFactor) + " x plant.theta_limit_deg ("
            + formatNumber(thetaLimit_) + " rad), where no trial reaches";
    return {};
}

double CartPole::energy(const State& s) const
{
    // Pole centre of mass at (x + L sin theta, L cos theta); inertia about the centre m_p L^2/3.
    const double L = p_.pole_length;
    const double mp = p_.pole_mass;
    const double vx = s.x_dot + L * std::cos(s.theta) * s.theta_dot;
    const double vy = -L * std::sin(s.theta) * s.theta_dot;
    const double kinetic = 0.5 * p_.cart_mass * s.x_dot * s.x_dot + 0.5 * mp * (vx * vx + vy * vy)
        + 0.5 * (mp * L * L / 3.0) * s.theta_dot * s.theta_dot;
    const double potential = mp * p_.gravity * L * std::cos(s.theta);
    return kinetic + potential;
}

} // namespace hbac
