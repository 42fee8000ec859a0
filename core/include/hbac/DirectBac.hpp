#pragma once
// The Direct BAC (Sec. 2.3): no model network; the critic's input is the input and the action,
// so dp/dy is the critic's own input gradient with respect to its action inputs. The TD target
// uses the next noise-free action.

#include "hbac/ActionNet.hpp"
#include "hbac/Bac.hpp"
#include "hbac/Critic.hpp"

namespace hbac {

class DirectBac : public Bac {
public:
    DirectBac(int states, int plans, int actions, const BacParams& p);

    void initialize(Rng& rng) override;
    const Vector& act(const Vector& input, Rng& rng, bool explore = true) override;
    void learn(const Vector& nextInput, double r, bool failed) override;
    double value(const Vector& input) override;

    /// The action network; a caller that changes its weights must call invalidate().
    ActionNet& action() { return action_; }
    ActionNet& actionNetwork() override { return action_; }
    const ActionNet& actionNetwork() const override { return action_; }
    Critic& criticNetwork() override { return critic_; }
    const Critic& criticNetwork() const override { return critic_; }
    void applyParams(const BacParams& p) override
    {
        Bac::applyParams(p);
        keepSizes(critic_.params(), p.critic);
    }

    void invalidate() { nextActionValid_ = false; }

protected:
    void restored() override { invalidate(); }

public:
    Critic& critic() { return critic_; }
    const ActionNet& action() const { return action_; }
    const Critic& critic() const { return critic_; }

private:
    ActionNet action_;
    Critic critic_;
    Vector criticIn_;     ///< (input, action)
    bool nextActionValid_ = false; ///< the action activity holds the next input's action
};

} // namespace hbac
