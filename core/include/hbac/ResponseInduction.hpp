#pragma once
// Response Induction learning (Sec. 5). The low level receives the external reinforcement and its
// action network is trained to maximise E = -E_critic + E_influence (eq. 60), with
//   E_influence = -(k1 / n_p) sum_i exp(-delta_i^2 / k2^2)                               (eq. 70)
//   delta_i     = dp / dY_i                                                               (eq. 53)
// the derivative of the critic output with respect to plan input i of the action network,
// obtained by backpropagating the critic's feedback through model (Indirect) and action network:
// delta_i = sum_j delta_j w_ji, with delta_j the hidden deltas of that feedback (Rumelhart et al.).
// The weights from plan input i to the hidden units get, on top of their usual update,
//   Delta w_ji += g eta k1 k2 delta_i delta_j exp(-delta_i^2 / k2^2) / n_p                (eq. 64)
// with g = ri.gain (1: eq. 64 as printed; the RI presets use 100, docs/results.md)
// (eq. 64 is written for one plan input, n_p = 1; the 1/n_p follows eq. 70). The term increases
// |delta_i|: the plan is induced to influence the critic's prediction, without saying how.
//
// Eq. 64 as printed is not the gradient of eq. 70: that is
//   dE_influence / dw_ji = 2 k1 / (n_p k2^2) delta_i delta_j exp(-delta_i^2 / k2^2),
// 2 / k2^3 times the printed term (about 729 at k2 = .14). ri.scale = gradient uses it instead.
//
// With n_p > 1 the paper asks that each plan component induce a response trajectory of its own
// (end of Sec. 5). Eq. 64 moves every plan column w_{.i} along the same hidden deltas delta_j, so
// nothing keeps the components from acting alike: if the action's sensitivity to Y_k,
//   a_k(x) = dy/dY_k = sum_j v_j g'(net_j) w_jk,   g'(n) = -2 n exp(-n^2),
// is one multiple of a_l(x) over the states, Y_k acts as a multiple of Y_l and their response
// trajectories are the same. ri.diversity adds
//   E_diversity = k_d * mean_{k<l} cos^2(A_k, A_l),   A_k = (a_k(x_1), ..., a_k(x_M))
// to the action network's cost, over M = 16 fixed probe inputs (every corner of +-0.25 in each
// scaled state input, the plan 0), and descends its exact gradient with the rest:
//   d a_k / d v_j = g'(net_j) w_jk,   d a_k / d b_j = v_j g''(net_j) w_jk,
//   d a_k / d w_ji = v_j g''(net_j) w_jk x_i + [i = k] v_j g'(net_j),   g''(n) = (4 n^2 - 2) exp(-n^2).
//
// The variant the paper argues against induces on dy/dY_i (the action output itself) instead:
// delta_i and delta_j then come from a unit error at the action output.
//
// Sign convention: p is a cost here (Config.hpp), so delta_j = dp/dnet_j and the usual update is
// -eta delta_j Y_i; the induction term depends on delta_i delta_j only and has the same meaning.

#include "hbac/Names.hpp"

#include "hbac/GaussianNet.hpp"

namespace hbac {

enum class InductionMode { Off, Critic, Action };
HBAC_NAMES(InductionMode, {InductionMode::Off, "off"}, {InductionMode::Critic, "critic"}, {InductionMode::Action, "action"});

struct InductionParams {
    InductionMode mode = InductionMode::Off;
    double k1 = 0.35; ///< maximal degree of the plan's influence (eq. 70)
    double k2 = 0.14; ///< rate at which the influence is induced (eq. 70)
    bool gradient = false; ///< ri.scale: eq. 64 as printed (false) or the gradient of eq. 70
    double gain = 1.0;     ///< ri.gain: the induction term's rate relative to the action network's
    double diversity = 0.0; ///< ri.diversity: weight of the diversity term (n_p > 1)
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

    /// The diversity penalty E_diversity / k_d of an action network (output 0): the mean over
    /// pairs of plan inputs of cos^2 between their sensitivities at the probe inputs; 0 for
    /// fewer than two plans or a plan input without any sensitivity.
    double diversityPenalty(const GaussianNet& action);
    /// Adds weight * d(diversityPenalty)/dw to grad (a descent gradient). Allocates nothing.
    void addDiversityGradient(const GaussianNet& action, double weight, GaussianNet::Weights& grad);
    static constexpr int kDiversityProbes = 16;

private:
    int planOffset_ = 0;
    int plans_ = 0;
    GaussianNet::Activity unit_; ///< activity for the dy/dY variant
    Vector one_;
    Vector dInUnit_;
    // Buffers of the diversity term: probe inputs, g' and g'' per probe and hidden unit, the
    // sensitivities A and the penalty's gradient with respect to them.
    GaussianNet::Activity probe_;
    GaussianNet::Matrix probes_, g1_, g2_, sens_, dSens_;
};

} // namespace hbac
