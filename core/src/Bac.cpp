#include "hbac/Bac.hpp"

#include "hbac/Fields.hpp"
#include "hbac/StateJson.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace hbac {

const char* Bac::nonFiniteNetwork(bool learning, bool modelLearns) const
{
    const auto bad = [learning](const GaussianNet& n, bool learns) {
        return learning ? learns && !n.weights().allFinite() : !n.allFinite();
    };
    if (bad(actionNetwork().net(), actionLearning))
        return "action network weights";
    if (bad(criticNetwork().net(), criticLearning))
        return "critic network weights";
    if (modelNetwork() && bad(modelNetwork()->net(), modelLearns))
        return "model network weights";
    return nullptr;
}

const Bac::Vector& Bac::policy(const Vector& input, GaussianNet::Activity& scratch) const
{
    scratch.input = input;
    actionNetwork().net().forward(scratch);
    scratch.output = scratch.output.cwiseMax(-1.0).cwiseMin(1.0);
    return scratch.output;
}

Bac::State Bac::state() const
{
    State s;
    s.actionLearning = actionLearning;
    s.criticLearning = criticLearning;
    s.action = actionNetwork().net().state();
    s.critic = criticNetwork().net().state();
    if (const ModelNet* m = modelNetwork())
        s.model = m->net().state();
    s.input = input_;
    s.clean = clean_;
    s.applied = applied_;
    s.holdLeft = holdLeft_;
    if (holdLeft_ > 0)
        s.held = held_;
    return s;
}

void Bac::setState(const State& s)
{
    using statejson::fail;
    using statejson::requireSize;
    auto net = [](const char* key, GaussianNet& n, const GaussianNet::State& st) {
        try {
            n.setState(st);
        } catch (StateError& e) {
            e.prepend(key);
            throw;
        }
    };
    requireSize(s.input, states_ + plans_, "input");
    if (s.clean.size() != 0)
        requireSize(s.clean, actions_, "clean");
    requireSize(s.applied, actions_, "applied");
    if (s.holdLeft < 0 || s.holdLeft >= std::max(params_.noise_hold, 1))
        fail("hold_left", "expected an integer in [0, " + std::to_string(std::max(params_.noise_hold, 1) - 1)
                              + "] (bac.noise_hold = " + std::to_string(params_.noise_hold) + ")");
    if (s.holdLeft > 0) {
        requireSize(s.held, actions_, "held_noise");
        for (Eigen::Index k = 0; k < s.held.size(); ++k)
            if (!(std::abs(s.held(k)) <= 1e6))
                fail("held_noise", "expected numbers of magnitude at most 1e6");
    }
    if (modelNetwork() && !s.model)
        fail("model", "missing");
    if (!modelNetwork() && s.model)
        fail("model", "this BAC form has no model network");
    net("action", actionNetwork().net(), s.action);
    net("critic", criticNetwork().net(), s.critic);
    if (ModelNet* m = modelNetwork())
        net("model", m->net(), *s.model);
    actionLearning = s.actionLearning;
    criticLearning = s.criticLearning;
    // The action network's activity at the last input, which learn() descends from: the weights
    // have not changed since act() computed it (only learn() changes them), so this pass gives
    // the same numbers.
    input_ = s.input;
    const Vector& y = actionNetwork().compute(input_);
    clean_ = s.clean.size() != 0 ? s.clean : y;
    applied_ = s.applied;
    holdLeft_ = s.holdLeft;
    held_ = s.holdLeft > 0 ? s.held : Vector::Zero(actions_);
    cleanClipped_ = clean_.cwiseMax(-1.0).cwiseMin(1.0);
    restored();
}

void to_json(nlohmann::json& j, const Bac::State& s)
{
    j = fields::toJson(s);
}

void from_json(const nlohmann::json& j, Bac::State& s)
{
    fields::fromJson(j, s);
}

} // namespace hbac
