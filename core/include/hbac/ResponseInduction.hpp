#pragma once
// Response Induction learning (Sec. 5). The low level receives the external reinforcement and its
// action network is trained to maximise E = -E_critic + E_influence (eq. 60), with
//   E_influence = -(k1 / n_p) sum_i exp(-delta_i^2 / k2^2)                               (eq. 70)
//   delta_i     = dp / dY_i                                                               (eq. 53)
// the derivative of the critic output with respect to plan input i of the action network,
// obtained by backpropagating the critic's feedback through model (Indirect) and action network:
// delta_i = sum_j delta_j w_ji, with delta_j the hidden deltas of that feedback (Rumelhart et al.).
// The weights from plan input i to the hidden units get, on top of their usual update,
//   Delta w_ji += eta k1 k2 delta_i delta_j exp(-delta_i^2 / k2^2) / n_p                  (eq. 64)
// (eq. 64 is written for one plan input, n_p = 1; the 1/n_p follows eq. 70). The term increases
// |delta_i|: the plan is induced to influence the critic's prediction, without saying how.
//
// Eq. 64 as printed is not the gradient of eq. 70: that is
//   dE_influence / dw_ji = 2 k1 / (n_p k2^2) delta_i delta_j exp(-delta_i^2 / k2^2),
// 2 / k2^3 times the printed term (about 729 at k2 = .14). ri.scale = gradient uses it instead.
//
// The variant the paper argues against induces on dy/dY_i (the action output itself) instead:
// delta_i and delta_j then come from a unit error at the action output.
//
// Sign convention: p is a cost here (Config.hpp), so delta_j = dp/dnet_j and the usual update is
// -eta delta_j Y_i; the induction term depends on delta_i delta_j only and has the same meaning.

#include "hbac/GaussianNet.hpp"

namespace hbac {

enum class InductionMode { Off, Critic, Action };

struct InductionParams {
    InductionMode mode = InductionMode::Off;
    double k1 = 0.35; ///< maximal degree of the plan's influence (eq. 70)
    double k2 = 0.14; ///< rate at which the influence is induced (eq. 70)
    bool gradient = false; ///< ri.scale: eq. 64 as printed (false) or the gradient of eq. 70
};

class ResponseInduction {
public:
    using Vector = GaussianNet::Vector;

    ResponseInduction() = default;
    ResponseInduction(const GaussianNet& action, int planOffset, int plans);

    /// Adds the induction term of eq. 64 to `grad` (a descent gradient dE/dw: the term is
    /// subtracted) for the activity `a` of the action network, whose backward pass for the
    /// critic's feedback has just filled a.hiddenDelta and written dp/d(input) to dInput.
    /// Writes delta_i to `delta`. With mode Off only `delta` is written.
    void apply(const GaussianNet& action, GaussianNet::Activity& a, const Vector& dInput,
               const InductionParams& p, GaussianNet::Weights& grad, Vector& delta);

    /// The eq. 64 term alone for given deltas (for tests): returns the change of w_ji per unit
    /// learning rate.
    /// `gradient`: the gradient of eq. 70 instead of eq. 64 as printed.
    static double term(double deltaI, double deltaJ, double k1, double k2, int plans,
                       bool gradient = false);

private:
    int planOffset_ = 0;
    int plans_ = 0;
    GaussianNet::Activity unit_; ///< activity for the dy/dY variant
    Vector one_;
    Vector dInUnit_;
};

} // namespace hbac
