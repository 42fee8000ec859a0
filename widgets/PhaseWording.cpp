#include "PhaseWording.h"

#include <string>

using namespace hbac;

namespace {
/// How experiment.success ends the run, after "a trial of N steps".
std::string successBy(SuccessCriterion s)
{
    if (s == SuccessCriterion::Trial)
        return " while it still learns (experiment.success = trial; frozen, the agent may fall)";
    return " and then the frozen policy balancing from " + std::to_string(kPolicyBalanced) + " of "
        + std::to_string(kPolicyStarts) + " random starts (experiment.success = policy)";
}

std::string aTrialOf(const Config& c, int maxTrials)
{
    return "a trial of " + std::to_string(c.experiment.success_steps) + " steps" + successBy(c.experiment.success)
        + ", at most " + std::to_string(maxTrials) + " trials";
}

/// ", induced to respond to them (eqs. 53-64)" for level 1 under response induction.
std::string induced(const Config& c, const Phase& p)
{
    return p.level == 0 && c.ri.induction.mode != InductionMode::Off ? ", induced to respond to them (eqs. 53-64)"
                                                                      : "";
}
} // namespace

QString phaseDescription(const Config& c, const std::vector<LevelRole>& roles, const Phase& p)
{
    const int top = static_cast<int>(roles.size()) - 1;
    if (top <= 0)
        return QString::fromStdString(
            std::string("single-level ") + nameOf(c.architecture)
            + (c.phases.top_policy == TopPolicy::Learn
                   ? " BAC learns to balance the pole and centre the cart"
                   : " BAC held as a control (phases.top_policy = " + nameOf(c.phases.top_policy)
                         + "): it does not learn"));
    const std::string lv = "level " + std::to_string(p.level + 1);
    const std::string heldNote = c.phases.zero_level > 0
        ? "; level " + std::to_string(c.phases.zero_level) + " sends a plan of 0 throughout, as a control (phases.zero_level)"
        : std::string();
    const LevelRole role = roles[static_cast<std::size_t>(p.level)];
    std::string d;
    if (p.kind == PhaseKind::Model)
        d = lv + (p.level == 0 ? " model learns the one-step change of state for random actions"
                               : " model learns the change of state over its interval for random plans, the levels below frozen");
    else if (p.level == top && c.phases.top_policy != TopPolicy::Learn)
        d = lv + " held as a control (phases.top_policy = " + nameOf(c.phases.top_policy)
            + "): it does not learn, so what the levels below do alone is measured" + heldNote;
    else if (p.level == top)
        d = lv + " action and critic learn to keep the cart centred (eq. 22)" + heldNote;
    else if (role == LevelRole::Balance)
        d = lv + " action and critic learn to balance the pole (cost (θ/θ_r)², no cart term) under random plans"
            + induced(c, p);
    else if (role == LevelRole::External)
        d = lv + " action and critic learn under random plans with the external reinforcement" + induced(c, p);
    else if (role == LevelRole::TrackXDot)
        d = lv + " action and critic learn to give the cart the velocity random plans ask for"
            + (p.level > 0 ? (roles[static_cast<std::size_t>(p.level - 1)] == LevelRole::TrackXDot
                                  ? ", through the velocity level " + std::to_string(p.level) + " gives it"
                                  : ", through the pole angle level " + std::to_string(p.level) + " holds")
                           : std::string())
            + " (role track_x_dot)";
    else
        d = lv + " action and critic learn to follow random plans (explicit role, eq. 40)";
    return QString::fromStdString(d);
}

QString phaseCriterion(const Config& c, int levels, const Phase& p)
{
    if (levels <= 1)
        return QString::fromStdString(aTrialOf(c, c.experiment.max_trials));
    const bool autoSwitch = c.phases.switching == PhaseSwitching::Auto;
    if (p.kind == PhaseKind::Model) {
        std::string s = "budget " + std::to_string(levelParams(c, p.level).model.train_steps) + " steps";
        if (autoSwitch)
            s = "validation error stops improving (" + std::to_string(c.phases.model_patience) + " checks), or " + s;
        return QString::fromStdString(s);
    }
    if (p.level == levels - 1)
        return QString::fromStdString(aTrialOf(c, c.phases.top_max_trials));
    std::string s = "budget " + std::to_string(c.phases.control_budget_trials) + " trials";
    if (autoSwitch)
        s = std::to_string(c.phases.track_trials) + " good trials in a row, or " + s;
    return QString::fromStdString(s);
}
