#include "hbac/IndirectBac.hpp"

namespace hbac {

IndirectBac::IndirectBac(int states, int plans, int actions, const BacParams& p)
    : Bac(states, plans, actions, p)
    , action_(states + plans, actions, p.action, states, plans)
    , critic_(states + plans, p.critic)
    , model_(states, actions, p.model)
    , predicted_(Vector::Zero(states + plans))
    , dInput_(Vector::Zero(states))
{
}

void IndirectBac::initialize(Rng& rng)
{
    action_.initialize(rng);
    critic_.initialize(rng);
    model_.initialize(rng);
}

const IndirectBac::Vector& IndirectBac::act(const Vector& input, Rng& rng, bool explore)
{
    input_ = input;
    clean_ = action_.compute(input);
    addNoise(rng, explore);
    return applied_;
}

void IndirectBac::learn(const Vector& nextInput, double r, bool failed)
{
    if (actionLearning) {
        // Feedback along the model pathway with the noise-free action (Sec. 2.2).
        const Vector& delta = model_.predict(input_.head(states_), cleanClipped_);
        predicted_ = input_;
        predicted_.head(states_) += delta;
        critic_.inputGradient(predicted_, 0, dInput_);
        model_.actionGradient(dInput_, dy_);
        addSaturationPenalty();
        action_.learn(dy_);
    }
    if (criticLearning) {
        tdError_ = critic_.learn(input_, failed ? failureTarget(r)
                                                : Critic::target(r, params_.gamma, critic_.predict(nextInput)));
    }
}

} // namespace hbac
