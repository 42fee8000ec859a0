#pragma once
// The cart-pole plant of Jameson (1990), Sec. 3.1, eqs. cp1-cp2.
//
//   x''     = (f + m_p L (theta'^2 sin theta - theta'' cos theta)) / (m_c + m_p)          (cp1)
//   theta'' = (g sin theta + cos theta (-f - m_p L theta'^2 sin theta) / (m_c + m_p))
//             / (L (4/3 - m_p cos^2 theta / (m_c + m_p)))                                  (cp2)
//
// L is used exactly as written in cp1-cp2 (1.0 m by default; pole.c reads it as the half-length
// 0.5 m, which is one parameter change away). The force is held constant over one control
// interval tau = 1 / servo_rate_hz.

#include "hbac/Names.hpp"

#include <string>

namespace hbac {

enum class Integrator { Rk4, Euler };
HBAC_NAMES(Integrator, {Integrator::Rk4, "rk4"}, {Integrator::Euler, "euler"});

struct CartPoleParams {
    double cart_mass = 1.0;      ///< m_c [kg]
    double pole_mass = 0.1;      ///< m_p [kg]
    double pole_length = 1.0;    ///< L of eqs. cp1-cp2 [m]
    double gravity = 9.8;        ///< g [m/s^2]
    double servo_rate_hz = 50.0; ///< control rate [Hz]; tau = 1 / rate
    double theta_limit_deg = 12.0; ///< failure when |theta| exceeds this [deg]
    double x_limit = 2.4;        ///< failure when |x| exceeds this [m]
    double force_max = 10.0;     ///< force for action y = 1; |y| is clipped to 1 [N]
    Integrator integrator = Integrator::Rk4;
    double rk4_max_substep = 0.005;  ///< longest RK4 sub-step inside one control interval [s]
};

struct CartPoleState {
    double x = 0.0;         ///< cart position [m]
    double x_dot = 0.0;     ///< cart velocity [m/s]
    double theta = 0.0;     ///< pole angle from top centre [rad]
    double theta_dot = 0.0; ///< pole angular rate [rad/s]
};

class CartPole {
public:
    using State = CartPoleState;

    explicit CartPole(const CartPoleParams& p = {});

    const CartPoleParams& params() const { return p_; }
    double tau() const { return tau_; }
    int substeps() const { return substeps_; }

    /// Time derivative of the state under a constant force [N] (eqs. cp1-cp2).
    State derivative(const State& s, double force) const;
    /// The same with sin(theta) and cos(theta) given.
    State derivative(const State& s, double force, double sinTheta, double cosTheta) const;

    /// Advances one control interval with the force held constant.
    State step(const State& s, double force) const;

    /// Advances by dt with `n` classic RK4 sub-steps (used by step() and by tests).
    State integrateRk4(const State& s, double force, double dt, int n) const;

    /// Force for a (noisy) action value: force_max * clip(y, -1, 1).
    double force(double y) const;

    /// Failure: |theta| > theta_limit or |x| > x_limit.
    bool failed(const State& s) const;

    /// How far a state a run can be saved at may lie: a trial ends at the first step past a
    /// limit, so the plant is within its limits or one step beyond them. An agent's plant state
    /// with |x| above kReachFactor x plant.x_limit or |theta| above kReachFactor x
    /// plant.theta_limit_deg is refused on loading and never saved.
    static constexpr double kReachFactor = 10.0;
    /// Empty when `s` is within reach, else which variable is not and why (for the error).
    std::string beyondReach(const State& s) const;

    /// Total mechanical energy (kinetic + potential) of the system described by cp1-cp2,
    /// treating the pole as a uniform rod of half-length L whose inertia about its centre is
    /// m_p L^2 / 3 (the 4/3 term). Conserved under zero force.
    double energy(const State& s) const;

    double thetaLimit() const { return thetaLimit_; }

private:
    CartPoleParams p_;
    double tau_;
    int substeps_;
    double thetaLimit_;
    double totalMass_;
};


} // namespace hbac
