#pragma once
// The action (controller) network of Sec. 2.2: maps the network input (scaled state, and the plan
// for a low level) to the action y. Trained by a feedback signal dp/dy from the critic; small
// Gaussian noise is added to the action that is applied, while learning uses the noise-free
// output (Werbos 1990, as cited in Sec. 2.2).

#include "hbac/Config.hpp"
#include "hbac/GaussianNet.hpp"
#include "hbac/ResponseInduction.hpp"

namespace hbac {

class ActionNet {
public:
    using Vector = GaussianNet::Vector;

    ActionNet() = default;
    /// `plans` of the inputs, starting at `planOffset`, come from the level above.
    ActionNet(int inputs, int actions, const NetParams& p, int planOffset = 0, int plans = 0)
        : net_(inputs, p.hidden, actions), act_(net_), grad_(inputs, p.hidden, actions),
          dIn_(Vector::Zero(inputs)), delta_(Vector::Zero(plans)),
          induction_(net_, planOffset, plans), plans_(plans), params_(p)
    {
    }

    void initialize(Rng& rng) { net_.initialize(rng, params_.init); }

    /// Noise-free action for an input; the activity is kept for learn().
    const Vector& compute(const Vector& input)
    {
        act_.input = input;
        net_.forward(act_);
        return act_.output;
    }

    /// Descends the cost: one momentum step along -dCost/dy (at the input of the last compute()).
    void learn(const Vector& dCostDy)
    {
        if (plans_ == 0) {
            net_.descend(act_, dCostDy, params_.learning_rate, params_.momentum);
            return;
        }
        // With plan inputs, also measure delta_i = dp/dY_i and apply response induction (eq. 64)
        // when it is on, between the gradient and the step.
        net_.backward(act_, dCostDy, &grad_, &dIn_, GaussianNet::Gradient::Set);
        induction_.apply(net_, act_, dIn_, inductionParams, grad_, delta_);
        net_.update(grad_, params_.learning_rate, params_.momentum);
    }

    /// delta_i of the last learn() (eq. 53; dy/dY_i for the Action variant).
    const Vector& planDeltas() const { return delta_; }
    int plans() const { return plans_; }

    InductionParams inductionParams{};

    GaussianNet& net() { return net_; }
    const GaussianNet& net() const { return net_; }
    GaussianNet::Activity& activity() { return act_; }
    NetParams& params() { return params_; }
    const NetParams& params() const { return params_; }

private:
    GaussianNet net_;
    GaussianNet::Activity act_;
    GaussianNet::Weights grad_;
    Vector dIn_;
    Vector delta_;
    ResponseInduction induction_;
    int plans_ = 0;
    NetParams params_;
};

} // namespace hbac
