#pragma once
// The Indirect BAC (Sec. 2.2, Fig. 1): action, model and critic networks. The critic sees the
// input only; the gradient dp/dy reaches the action network through the (frozen) model:
//   s_hat_{t+1} = s_t + M(s_t, a_t)               (a_t: noise-free action)
//   dp/dy       = grad_s p(s_hat_{t+1}) . dM/dy
// and the action network descends it.

#include "hbac/ActionNet.hpp"
#include "hbac/Bac.hpp"
#include "hbac/Critic.hpp"
#include "hbac/ModelNet.hpp"

namespace hbac {

class IndirectBac : public Bac {
public:
    IndirectBac(int states, int plans, int actions, const BacParams& p);

    void initialize(Rng& rng) override;
    const Vector& act(const Vector& input, Rng& rng, bool explore = true) override;
    void learn(const Vector& nextInput, double r, bool failed) override;
    double value(const Vector& input) override { return critic_.predict(input); }

    ActionNet& action() { return action_; }
    ActionNet& actionNetwork() override { return action_; }
    const ActionNet& actionNetwork() const override { return action_; }
    Critic& criticNetwork() override { return critic_; }
    const Critic& criticNetwork() const override { return critic_; }
    ModelNet* modelNetwork() override { return &model_; }
    const ModelNet* modelNetwork() const override { return &model_; }
    void applyParams(const BacParams& p) override
    {
        Bac::applyParams(p);
        keepSizes(critic_.params(), p.critic);
        const int hidden = model_.params().net.hidden;
        model_.params() = p.model;
        model_.params().net.hidden = hidden;
    }

    Critic& critic() { return critic_; }
    ModelNet& model() { return model_; }
    const ActionNet& action() const { return action_; }
    const Critic& critic() const { return critic_; }
    const ModelNet& model() const { return model_; }

private:
    ActionNet action_;
    Critic critic_;
    ModelNet model_;
    Vector predicted_; ///< s_hat_{t+1} with the plan inputs of s_t
    Vector dInput_;    ///< dp/d(state input) at s_hat_{t+1}
};

} // namespace hbac
