#include "hbac/Trainer.hpp"


#include <nlohmann/json.hpp>

#include <cmath>
#include <limits>

namespace hbac {

namespace {
/// How experiment.success ends the run, after "a trial of N steps".
std::string successBy(SuccessCriterion s)
{
    if (s == SuccessCriterion::Trial)
        return " while it still learns (experiment.success = trial; frozen, the agent may fall)";
    return " and then the frozen policy balancing from " + std::to_string(kPolicyBalanced) + " of "
        + std::to_string(kPolicyStarts) + " random starts (experiment.success = policy)";
}

std::string criterionText(const Config& c, const Phase& ph, bool top)
{
    const bool autoSwitch = c.phases.switching == PhaseSwitching::Auto;
    if (ph.kind == PhaseKind::Model) {
        const BacParams& p = levelParams(c, ph.level);
        std::string s = "budget " + std::to_string(p.model.train_steps) + " steps";
        if (autoSwitch)
            s = "validation error stops improving (" + std::to_string(c.phases.model_patience)
                + " checks), or " + s;
        return s;
    }
    if (top)
        return "a trial of " + std::to_string(c.experiment.success_steps) + " steps"
            + successBy(c.experiment.success)
            + ", at most " + std::to_string(c.phases.top_max_trials) + " trials";
    std::string s = "budget " + std::to_string(c.phases.control_budget_trials) + " trials";
    if (autoSwitch)
        s = std::to_string(c.phases.track_trials) + " good trials in a row, or " + s;
    return s;
}
} // namespace

Trainer::Trainer(const Config& config, std::uint64_t seed, bool restoring)
    : run_(makeRun(config, seed, restoring))
    , probe_(GaussianNet::Vector::Zero(4 + run_->level(0).plans))
{
}

const StepInfo& Trainer::step()
{
    const StepInfo& info = run_->step();
    lastReinforcement_ = info.reinforcement;
    return info;
}

bool Trainer::finished() const
{
    return run_->finished();
}

bool Trainer::advancePhase()
{
    return run_->advancePhase();
}

bool Trainer::setParameter(const std::string& key, const std::string& value)
{
    return run_->setParameter(key, value);
}

const Config& Trainer::config() const
{
    return run_->config();
}

const CartPoleState& Trainer::state() const
{
    return run_->state();
}

int Trainer::levels() const
{
    return run_->levelCount();
}

int Trainer::plans() const
{
    return run_->level(0).plans;
}

int Trainer::phaseIndex() const
{
    return run_->phaseIndex();
}

std::vector<PhaseView> Trainer::phases() const
{
    std::vector<PhaseView> out;
    const Config& c = config();
    const int top = run_->levelCount() - 1;
    for (const auto& p : run_->phases()) {
        PhaseView v;
        v.name = p.name;
        const std::string lv = "level " + std::to_string(p.level + 1);
        if (top == 0) {
            v.description = std::string("single-level ") + nameOf(c.architecture)
                + (c.phases.top_policy == TopPolicy::Learn
                       ? " BAC learns to balance the pole and centre the cart"
                       : " BAC held as a control (phases.top_policy = " + nameOf(c.phases.top_policy)
                             + "): it does not learn");
            v.criterion = "a trial of " + std::to_string(c.experiment.success_steps) + " steps"
                + successBy(c.experiment.success)
                + ", at most " + std::to_string(c.experiment.max_trials) + " trials";
        } else {
            const std::string heldNote = c.phases.zero_level > 0
                ? "; level " + std::to_string(c.phases.zero_level) + " sends a plan of 0 throughout, as a control (phases.zero_level)"
                : std::string();
            if (p.kind == PhaseKind::Model)
                v.description = lv + (p.level == 0 ? " model learns the one-step change of state for random actions"
                                                   : " model learns the change of state over its interval for random plans, the levels below frozen");
            else if (p.level == top && c.phases.top_policy != TopPolicy::Learn)
                v.description = lv + " held as a control (phases.top_policy = " + nameOf(c.phases.top_policy)
                    + "): it does not learn, so what the levels below do alone is measured" + heldNote;
            else if (p.level == top)
                v.description = lv + " action and critic learn to keep the cart centred (eq. 22)" + heldNote;
            else if (run_->level(p.level).role == LevelRole::Balance)
                v.description = lv + " action and critic learn to balance the pole (cost (θ/θ_r)², no cart term) under random plans"
                    + (p.level == 0 && c.ri.induction.mode != InductionMode::Off ? std::string(", induced to respond to them (eqs. 53-64)")
                                                                                 : std::string());
            else if (run_->level(p.level).role == LevelRole::External)
                v.description = lv + " action and critic learn under random plans with the external "
                                     "reinforcement" + (p.level == 0 && c.ri.induction.mode != InductionMode::Off
                                                            ? std::string(", induced to respond to them (eqs. 53-64)")
                                                            : std::string());
            else if (run_->level(p.level).role == LevelRole::TrackXDot)
                v.description = lv + " action and critic learn to give the cart the velocity random plans ask for"
                    + (p.level > 0 ? ", through the pole angle level " + std::to_string(p.level) + " holds" : std::string())
                    + " (role track_x_dot)";
            else
                v.description = lv + " action and critic learn to follow random plans (explicit role, eq. 40)";
            v.criterion = criterionText(c, p, p.level == top);
        }
        v.trials = p.trials;
        v.steps = p.steps;
        v.finished = p.finished;
        v.success = p.success;
        v.endedBy = p.endedBy;
        out.push_back(v);
    }
    return out;
}

int Trainer::trials() const
{
    return run_->totalTrials();
}

int Trainer::stepInTrial() const
{
    return run_->stepInTrial();
}

std::int64_t Trainer::totalSteps() const
{
    return run_->totalSteps();
}

double Trainer::criticValue()
{
    scaleState(config().inputs, state(), probe_);
    Level& L = run_->level(0);
    if (L.plans)
        probe_.tail(L.plans) = run_->level(1).action;
    return L.bac->value(probe_);
}

double Trainer::planAngle() const
{
    if (run_->level(0).role != LevelRole::TrackTheta)
        return std::numeric_limits<double>::quiet_NaN();
    return run_->planTarget(0);
}

double Trainer::plan(int k) const
{
    if (k >= run_->level(0).plans)
        return 0.0;
    return run_->level(1).action(k);
}

int Trainer::trialSteps(int i) const
{
    return run_->trialSteps()[static_cast<std::size_t>(i)];
}

int Trainer::trialPhase(int i) const
{
    return run_->trialPhases()[static_cast<std::size_t>(i)];
}

double Trainer::trialDiversity(int i) const
{
    const auto& d = run_->trialDiversities();
    return static_cast<std::size_t>(i) < d.size() ? d[static_cast<std::size_t>(i)]
                                                   : std::numeric_limits<double>::quiet_NaN();
}

double Trainer::trialDelta(int i, int k) const
{
    if (k >= plans())
        return std::numeric_limits<double>::quiet_NaN();
    return run_->trialDeltas()[static_cast<std::size_t>(i * plans() + k)];
}

nlohmann::json Trainer::saveState() const
{
    return run_->saveState();
}

void Trainer::restoreState(const nlohmann::json& j)
{
    run_->restoreState(j);
}

Evaluation Trainer::evaluate(int steps, std::uint64_t seed)
{
    // On an exact copy, so that the BACs' state of the step in progress is left alone.
    Trainer copy(config(), run_->seed(), true);
    copy.restoreState(saveState());
    return copy.evaluateInPlace(steps, seed);
}

Evaluation Trainer::evaluateInPlace(int steps, std::uint64_t seed)
{
    Rng rng(Rng::mix(seed, 6));
    const CartPoleState start = randomStart(config().start, rng);
    const PolicyRollout r = rollOutPolicy(*run_, start, steps, rng);
    Evaluation ev;
    ev.stepsBalanced = r.steps;
    ev.failed = r.failed;
    if (r.steps > 0) {
        ev.meanAbsX = r.sumAbsX / r.steps;
        ev.meanAbsThetaDeg = r.sumAbsThetaDeg / r.steps;
    }
    return ev;
}

ExperimentResult Trainer::result() const
{
    return run_->result();
}

} // namespace hbac
