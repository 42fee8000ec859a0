#include "hbac/DirectBac.hpp"

namespace hbac {

DirectBac::DirectBac(int states, int plans, int actions, const BacParams& p)
    : Bac(states, plans, actions, p)
    , action_(states + plans, actions, p.action, states, plans)
    , critic_(states + plans + actions, p.critic)
    , criticIn_(Vector::Zero(states + plans + actions))
{
}

void DirectBac::initialize(Rng& rng)
{
    action_.initialize(rng);
    critic_.initialize(rng);
}

const DirectBac::Vector& DirectBac::act(const Vector& input, Rng& rng, bool explore)
{
    // learn() leaves the action network's activity at the next input with the current weights;
    // when that is this input, the forward pass is already done.
    const bool cached = nextActionValid_ && action_.activity().input == input;
    nextActionValid_ = false;
    input_ = input;
    clean_ = cached ? action_.activity().output : action_.compute(input);
    addNoise(rng, explore);
    return applied_;
}

double DirectBac::value(const Vector& input)
{
    const int n = states_ + plans_;
    criticIn_.head(n) = input;
    nextActionValid_ = false;
    criticIn_.tail(actions_) = action_.compute(input).cwiseMax(-1.0).cwiseMin(1.0);
    return critic_.predict(criticIn_);
}

void DirectBac::learn(const Vector& nextInput, double r, bool failed)
{
    const int n = states_ + plans_;
    if (actionLearning) {
        // dp/dy at the noise-free action, from the critic's action inputs (Sec. 2.3).
        criticIn_.head(n) = input_;
        criticIn_.tail(actions_) = cleanClipped_;
        critic_.inputGradient(criticIn_, n, dy_);
        addSaturationPenalty();
        action_.learn(dy_);
    }
    if (criticLearning) {
        double target;
        if (failed) {
            target = failureTarget(r);
        } else {
            criticIn_.head(n) = nextInput;
            criticIn_.tail(actions_) = action_.compute(nextInput).cwiseMax(-1.0).cwiseMin(1.0);
            nextActionValid_ = true;
            target = Critic::target(r, params_.gamma, critic_.predict(criticIn_));
        }
        criticIn_.head(n) = input_;
        criticIn_.tail(actions_) = applied_;
        tdError_ = critic_.learn(criticIn_, target);
    }
}

} // namespace hbac
