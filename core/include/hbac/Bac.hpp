#pragma once
// Common interface of the two single-level BAC forms (Sec. 2): each control step the caller asks
// for an action with act(), applies it to the plant, and reports the next input, the
// reinforcement and whether the trial failed with learn().
//
// Inputs are network inputs: the scaled plant state first (`states` entries), then any plan
// inputs from a higher level (`plans` entries, zero for a single level).

#include "hbac/ActionNet.hpp"
#include "hbac/Config.hpp"
#include "hbac/Critic.hpp"
#include "hbac/GaussianNet.hpp"
#include "hbac/ModelNet.hpp"
#include "hbac/Rng.hpp"

#include <nlohmann/json_fwd.hpp>

#include <algorithm>
#include <optional>

namespace hbac {

class Bac {
public:
    using Vector = GaussianNet::Vector;

    virtual ~Bac() = default;

    /// Weights of every network from the agent's generator.
    virtual void initialize(Rng& rng) = 0;

    /// The action to apply in `input`: the noise-free action plus N(0, noise^2) per component
    /// (no noise when explore is false), clipped to [-1, 1]. With bac.noise_hold = H > 1 one draw
    /// of the noise is held for H exploring steps (temporally extended exploration). The noise-free action stays available as cleanAction().
    virtual const Vector& act(const Vector& input, Rng& rng, bool explore = true) = 0;

    /// The noise-free action at `input` clipped to [-1, 1], exactly as act(input, rng, false)
    /// gives it, computed in `scratch` (an activity of the action network, owned by the caller):
    /// nothing of the BAC changes, so a frozen policy is judged without disturbing the run.
    const Vector& policy(const Vector& input, GaussianNet::Activity& scratch) const;

    /// Learning after the action of the last act() led to `nextInput` with reinforcement r.
    virtual void learn(const Vector& nextInput, double r, bool failed) = 0;

    /// The critic's prediction p for an input (for the Direct BAC, with its noise-free action).
    virtual double value(const Vector& input) = 0;

    const Vector& cleanAction() const { return clean_; }
    /// The critic's TD error r_hat (eq. 20) at the last learn() that trained it (0 before).
    double lastTdError() const { return tdError_; }

    /// The action and critic networks (both forms have them) and the model network (the
    /// Indirect form only: null for the Direct form).
    virtual ActionNet& actionNetwork() = 0;
    virtual const ActionNet& actionNetwork() const = 0;
    virtual Critic& criticNetwork() = 0;
    virtual const Critic& criticNetwork() const = 0;
    virtual ModelNet* modelNetwork() { return nullptr; }
    virtual const ModelNet* modelNetwork() const { return nullptr; }

    /// What carries over between steps: every network, what learns, and the last act()'s input,
    /// noise-free and applied action (a level above the first learns from them at the end of its
    /// interval, many plant steps after it acted).
    struct State {
        bool actionLearning = true;
        bool criticLearning = true;
        GaussianNet::State action;
        GaussianNet::State critic;
        std::optional<GaussianNet::State> model; ///< the Indirect form's
        Vector input;
        Vector clean; ///< empty: recompute from input (agent files of format 1 lack it)
        Vector applied;
        /// bac.noise_hold > 1: exploring steps left on the held noise (0: draw at the next), and
        /// that noise. Absent from files written with nothing held.
        int holdLeft = 0;
        Vector held;
        template <class S, class F>
        static void fields(S& s, F&& f)
        {
            f("action_learning", s.actionLearning);
            f("critic_learning", s.criticLearning);
            f("action", s.action);
            f("critic", s.critic);
            f("model", s.model);
            f("input", s.input);
            f("clean", s.clean, fields::NullAsEmpty{});
            f("applied", s.applied);
            f("hold_left", s.holdLeft, fields::Range{1, 1e6}, fields::Optional{});
            f("held_noise", s.held, fields::Optional{});
        }
    };
    State state() const;
    /// Throws StateError naming the field that does not fit this BAC.
    void setState(const State& s);

    /// Takes new learning parameters while learning goes on (rates, momentum, gamma, noise, ...);
    /// the sizes of the networks stay as they were built.
    virtual void applyParams(const BacParams& p)
    {
        const LevelRole role = params_.role;
        params_ = p;
        params_.role = role;
        keepSizes(actionNetwork().params(), p.action);
    }

    /// The next exploring act() draws new noise (a trial's start: a held draw does not carry
    /// over from the trial before).
    void restartExploration() { holdLeft_ = 0; }

    /// The first network holding a non-finite weight or momentum term ("action network weights",
    /// "critic network weights", "model network weights"), or null when all are finite. With
    /// `learning`, only the weights of the networks that learn now (the action and critic
    /// networks by their flags, the model when `modelLearns`): what a trial can have changed,
    /// checked at its end at a cost the step rate does not feel.
    const char* nonFiniteNetwork(bool learning = false, bool modelLearns = false) const;

    /// Which networks learn (phases freeze them).
    bool actionLearning = true;
    bool criticLearning = true;

    BacParams& params() { return params_; }
    const BacParams& params() const { return params_; }

protected:
    /// Called after setState() (drops caches of derived values).
    virtual void restored() {}

    Bac(int states, int plans, int actions, const BacParams& p)
        : states_(states), plans_(plans), actions_(actions), params_(p),
          input_(Vector::Zero(states + plans)), clean_(Vector::Zero(actions)),
          applied_(Vector::Zero(actions)), cleanClipped_(Vector::Zero(actions)), dy_(Vector::Zero(actions)),
          held_(Vector::Zero(actions))
    {
    }

    /// Copies a network's parameters but its size.
    static void keepSizes(NetParams& live, const NetParams& edited)
    {
        const int hidden = live.hidden;
        live = edited;
        live.hidden = hidden;
    }

    /// The critic's target when the step that cost r failed the trial (BacParams::failure_target).
    /// `Forever`: r plus the discounted cost of staying at the failing state forever, at least
    /// that of a unit cost forever (eq. 22 is at least 1 at any failure; a tracking role's cost
    /// need not be). `Cost`: r alone. `Zero`: 0.
    double failureTarget(double r) const
    {
        switch (params_.failure_target) {
        case FailureTarget::Cost:
            return r;
        case FailureTarget::Zero:
            return 0.0;
        case FailureTarget::Forever:
            break;
        }
        const double stay = params_.failure_value * std::max(r, 1.0) / (1.0 - params_.gamma);
        return Critic::target(r, params_.gamma, stay);
    }

    void addNoise(Rng& rng, bool explore)
    {
        applied_ = clean_;
        if (explore && params_.noise > 0.0) {
            if (params_.noise_hold > 1) {
                if (holdLeft_ <= 0) {
                    for (Eigen::Index k = 0; k < held_.size(); ++k)
                        held_(k) = params_.noise * rng.normal();
                    holdLeft_ = params_.noise_hold;
                }
                --holdLeft_;
                applied_ += held_;
            } else {
                for (Eigen::Index k = 0; k < applied_.size(); ++k)
                    applied_(k) += params_.noise * rng.normal();
            }
        }
        applied_ = applied_.cwiseMax(-1.0).cwiseMin(1.0);
        cleanClipped_ = clean_.cwiseMax(-1.0).cwiseMin(1.0);
    }

    /// Adds to dy_ the gradient of the saturation penalty k/2 |a - clip(a)|^2 that keeps the
    /// noise-free action inside the range the plant accepts ([-1, 1]).
    void addSaturationPenalty()
    {
        dy_ += params_.saturation_penalty * (clean_ - cleanClipped_);
    }

    int states_;
    int plans_;
    int actions_;
    BacParams params_;
    Vector input_;   ///< input of the last act()
    Vector clean_;   ///< noise-free action of the last act()
    Vector applied_; ///< action actually applied (noisy, clipped to [-1, 1])
    Vector cleanClipped_; ///< noise-free action clipped to [-1, 1]; learning feedback uses it
    Vector dy_;      ///< dCost/dy scratch
    Vector held_;    ///< bac.noise_hold > 1: the noise held
    int holdLeft_ = 0; ///< exploring steps left on held_
    double tdError_ = 0.0; ///< of the last critic update: a non-finite one means divergence
};

/// By its field list.
void to_json(nlohmann::json& j, const Bac::State& s);
void from_json(const nlohmann::json& j, Bac::State& s);

} // namespace hbac
