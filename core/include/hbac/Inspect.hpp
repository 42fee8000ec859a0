#pragma once
// A look inside a running agent: a copy of one of its networks (the action, model or critic
// network of one level) with its weights and one forward pass at the current state, the inputs
// and outputs named, and for a critic its prediction p over a 2-D slice of the state space.
//
// Everything here reads the run through const paths and evaluates on its own activity buffers:
// it consumes no random numbers and changes no state, so inspecting a run as often as one likes
// leaves its learning bit-for-bit as it would have been.
//
// What "the current input" of each network is (the state is the plant state after the last step,
// scaled as in scaleState; the plan is the action in force of the level above, as the level's
// next decision would see it):
//   action  (scaled state, plan)                                 -> noise-free action
//   model   (scaled state, the level's noise-free action at it, clipped to [-1, 1])
//                                                                -> k_m * Delta s_pred (eq. 19)
//   critic  Indirect: (scaled state, plan)                       -> p (eq. 10)
//           Direct:   (scaled state, plan, noise-free action clipped to [-1, 1]) -> p (Sec. 2.3)
// The model is queried with the noise-free action because that is the action the feedback
// pathway of the Indirect BAC runs it with (Sec. 2.2); the Direct critic likewise sees the action
// its own action network would take, as in DirectBac::value.

#include "hbac/Names.hpp"

#include "hbac/CartPole.hpp"
#include "hbac/GaussianNet.hpp"

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace hbac {

class Trainer;

enum class NetworkKind { Action, Model, Critic };
HBAC_NAMES(NetworkKind, {NetworkKind::Action, "action"}, {NetworkKind::Model, "model"}, {NetworkKind::Critic, "critic"});
/// The inverse of nameOf (case-insensitive); nullopt for anything else.
std::optional<NetworkKind> networkKindFromString(const std::string& s);

/// The two state-space slices of the critic: theta on the horizontal axis, and x or theta_dot on
/// the vertical one.
enum class SliceAxes { ThetaX, ThetaThetaDot };
HBAC_NAMES(SliceAxes, {SliceAxes::ThetaX, "theta-x"}, {SliceAxes::ThetaThetaDot, "theta-theta_dot"});
/// The inverse of nameOf (case-insensitive); also accepts "x" and "theta_dot" for the vertical
/// variable alone.
std::optional<SliceAxes> sliceAxesFromString(const std::string& s);

/// One input or output of a network: what it is and how to read its value in plant units.
/// Names are UTF-8 and use precomposed characters only: the pole's angular rate (the paper's
/// theta with a dot above) is written "dθ/dt", since a combining dot above (U+0307) is misplaced
/// or dropped by common fonts (DejaVu Sans with Qt 6.4, among others).
struct NetworkPort {
    std::string name;        ///< "x", "ẋ", "θ", "dθ/dt", "Y_1", "y", "p", "Δθ", ...
    std::string description; ///< a sentence for a tooltip
    std::string unit;        ///< unit of value * toPhysical ("m", "deg", ...), empty if none
    double toPhysical = 0.0; ///< value * toPhysical is the plant quantity; 0 when there is none
};

/// p of a level's critic over an n x n grid of two state variables. The other two state
/// variables are held at their current values, and so are the plan inputs; the Direct critic's
/// action input is the action network's noise-free action at each grid point (clipped). The grid
/// therefore passes through the current state's plane, and p at the current state is reported
/// alongside.
struct CriticSlice {
    SliceAxes axes = SliceAxes::ThetaX;
    int n = 0;                       ///< grid points per axis
    std::string hName, vName;        ///< "θ" and "x" or "dθ/dt"
    std::string hUnit, vUnit;        ///< "deg"; "m" or "rad/s"
    double hMin = 0, hMax = 0;       ///< horizontal range, in hUnit
    double vMin = 0, vMax = 0;       ///< vertical range, in vUnit
    std::vector<double> p;           ///< p[iv * n + ih] at (h_ih, v_iv), h_i = hMin + i (hMax - hMin) / (n - 1)
    double pMin = 0, pMax = 0;       ///< range of p over the grid
    double hState = 0, vState = 0;   ///< the current state, in hUnit and vUnit
    double pState = 0;               ///< p at the current state (as Trainer::criticValue for level 1)

    double h(int i) const { return n > 1 ? hMin + i * (hMax - hMin) / (n - 1) : hMin; }
    double v(int i) const { return n > 1 ? vMin + i * (vMax - vMin) / (n - 1) : vMin; }
    double at(int ih, int iv) const { return p[static_cast<std::size_t>(iv * n + ih)]; }
};

/// What to inspect.
struct InspectRequest {
    int level = 1;                       ///< 1-based; a single-level run has only level 1
    NetworkKind kind = NetworkKind::Critic;
    SliceAxes axes = SliceAxes::ThetaX;  ///< critic only
    int grid = 0;                        ///< critic slice points per axis; 0: no slice
    /// Slice ranges, in the slice's units (deg for theta, m for x, rad/s for theta_dot). NaN
    /// takes the default: the plant's failure limits for theta (+-plant.theta_limit_deg) and x
    /// (+-plant.x_limit), and +-inputs.theta_dot for theta_dot (where its scaled input is +-1,
    /// as it is for theta and x at their limits with the default scaling).
    double hMin = kDefault, hMax = kDefault, vMin = kDefault, vMax = kDefault;
    static constexpr double kDefault = std::numeric_limits<double>::quiet_NaN();
};

/// A copy of one network of a run and one forward pass through it.
struct NetworkView {
    int level = 1;                  ///< 1-based, as requested
    NetworkKind kind = NetworkKind::Critic;
    bool available = false;
    std::string unavailable;        ///< why not, when !available
    int levels = 0;                 ///< levels of the run
    std::string architecture;       ///< "indirect" or "direct"
    std::string title;              ///< e.g. "Level 1 critic network"
    std::string context;            ///< role, rate and whether it learns now, in a line
    bool learning = false;          ///< the network learns in the current phase
    std::int64_t totalSteps = 0;    ///< plant steps of the run when inspected
    CartPoleState state;            ///< plant state when inspected

    GaussianNet::Weights weights;   ///< W (hidden x inputs), b, V (outputs x hidden), c
    GaussianNet::Vector input;      ///< x, the current input vector
    GaussianNet::Vector net;        ///< net_j = b_j + sum_i W_ji x_i
    GaussianNet::Vector hidden;     ///< h_j = exp(-net_j^2)
    GaussianNet::Vector output;     ///< o_k = c_k + sum_j V_kj h_j
    std::vector<NetworkPort> inputs;  ///< one per input
    std::vector<NetworkPort> outputs; ///< one per output

    std::optional<CriticSlice> slice; ///< critic with grid > 0

    int inputCount() const { return static_cast<int>(input.size()); }
    int hiddenCount() const { return static_cast<int>(hidden.size()); }
    int outputCount() const { return static_cast<int>(output.size()); }
};

/// The network a request names, at the run's current state (and the critic's slice when asked).
/// Never throws for a network the run lacks: the view is then !available with the reason.
NetworkView inspect(const Trainer& trainer, const InspectRequest& request);

} // namespace hbac
