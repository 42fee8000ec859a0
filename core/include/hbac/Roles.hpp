#pragma once
// Role learning by time-constant identification (Jameson 1990, Sec. 6): which of the plant's
// state variables are fast and which slow, found from data, so that the fast ones go to the low
// level and the slow ones to the high level. See docs/roles.md for the method and its checks.
//
// The data are what phase I collects: transitions (s_t, y_t, s_t+1) of the plant under random
// actions, trials restarted from the preset's starts when they fail. A linear model
// s_t+1 = Phi s_t + Gamma y_t + c is fitted to them by least squares; each eigenvalue mu of Phi is a
// mode with the time constant T = tau / |ln |mu|| (tau the control interval: the time for the mode
// to grow or decay by e). A variable's time constant is that of the mode it takes part in most
// (its participation factor |v_i w_i|, right and left eigenvectors). The variables are split at the
// widest gap between their time constants (on a log scale), if it is at least tenfold: below it
// fast, above it slow.

#include "hbac/Config.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace hbac {

struct RoleVariable {
    std::string name;      ///< "x", "x_dot", "theta", "theta_dot"
    double timeConstant;   ///< [s]; at most kSlowestTimeConstant
    bool fast = false;
    int mode = 0;          ///< the mode it takes part in most (index into RoleEstimate::modes)
    /// How much of the variable's participation (summed over all modes) lies in that mode, 0..1.
    double participation = 0.0;
};

struct RoleMode {
    double re = 0.0, im = 0.0;  ///< the eigenvalue mu of Phi
    double timeConstant = 0.0;  ///< tau / |ln |mu||, at most kSlowestTimeConstant [s]
    bool growing = false;       ///< |mu| > 1
};

struct RoleEstimate {
    std::vector<RoleVariable> variables;
    std::vector<RoleMode> modes;
    int samples = 0;
    double fitRms = 0.0;        ///< root mean square of the fit's residuals, over all variables
    double tau = 0.0;           ///< the control interval [s]
    /// The fast time scale: the longest time constant among the fast variables (with none fast,
    /// the shortest of all) [s].
    double fastTime = 0.0;
    /// The slow time scale [s]. The cart's modes are an integrator's: their estimated time constant
    /// is set by the noise of the data (tens to thousands of seconds), not by the plant. The time
    /// on which the slow variables matter to the task is the track's: from rest at the centre to
    /// the end of the track (x_limit) at the largest acceleration a balanced pole allows, g tan
    /// theta_limit (the pole held at its failure angle), T = sqrt(2 x_limit / (g tan theta_limit)).
    double slowTime = 0.0;
    /// slowTime / fastTime: how far apart the two time scales are (the time-scale study's axis).
    double timeScaleRatio() const { return slowTime / fastTime; }
};

/// The track's time scale of `plant` (RoleEstimate::slowTime) [s]; infinite with gravity 0.
double trackTime(const CartPoleParams& plant);

/// Fast and slow are told apart only by a gap of at least this factor between time constants;
/// without one, no variable is fast.
constexpr double kRoleSeparation = 10.0;

/// A time constant longer than this (a mode that neither grows nor decays within the data) is
/// reported as this [s].
constexpr double kSlowestTimeConstant = 1.0e6;

/// Estimates the roles of the state variables of the plant of `config` from `samples` random-
/// action transitions (at the preset's servo rate, forces uniform in [-force_max, force_max]).
/// Deterministic for a seed. Throws ConfigError for fewer than 100 samples.
RoleEstimate estimateRoles(const Config& config, std::uint64_t seed, int samples = 5000);

/// The seed of the random-action data the roles are estimated from: a property of the plant, not
/// of the run, so the same for every seed, and validate() (which refuses a plant whose variables
/// do not separate) and the run agree.
constexpr std::uint64_t kRoleDataSeed = 1;

/// Whether the variable `name` ("x", "x_dot", "theta", "theta_dot") is fast in `e`.
bool isFast(const RoleEstimate& e, const std::string& name);
/// The low level's role from an estimate: it holds a set-point of its fastest position variable
/// (track_theta, or track_x_dot when only the cart is fast). Throws ConfigError when the
/// variables do not separate.
LevelRole lowLevelRole(const RoleEstimate& e);

/// The low level's role from the time constants of the state variables (hierarchy.roles = auto,
/// Sec. 6), estimated from the kRoleDataSeed data: track_theta when the pole is fast and the cart
/// slow, track_x_dot when only the cart's velocity is. Throws ConfigError when they do not
/// separate (validate() says so first).
LevelRole roleFromTimeConstants(const Config& config);

} // namespace hbac
