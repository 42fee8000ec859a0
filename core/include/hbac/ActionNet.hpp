#pragma once
// The action (controller) network of Sec. 2.2: maps the network input (scaled state, and the plan
// for a low level) to the action y. Trained by a feedback signal dp/dy from the critic; small
// Gaussian noise is added to the action that is applied, while learning uses the noise-free
// output (Werbos 1990, as cited in Sec. 2.2).

#include "hbac/Config.hpp"
#include "hbac/GaussianNet.hpp"

namespace hbac {

class ActionNet {
public:
    using Vector = GaussianNet::Vector;

    ActionNet() = default;
    ActionNet(int inputs, int actions, const NetParams& p)
        : net_(inputs, p.hidden, actions), act_(net_), grad_(inputs, p.hidden, actions),
          params_(p)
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
        grad_.setZero();
        net_.backward(act_, dCostDy, &grad_, nullptr);
        net_.update(grad_, params_.learning_rate, params_.momentum);
    }

    GaussianNet& net() { return net_; }
    const GaussianNet& net() const { return net_; }
    GaussianNet::Activity& activity() { return act_; }
    NetParams& params() { return params_; }
    const NetParams& params() const { return params_; }

private:
    GaussianNet net_;
    GaussianNet::Activity act_;
    GaussianNet::Weights grad_;
    NetParams params_;
};

} // namespace hbac
