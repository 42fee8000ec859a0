#include "hbac/Experiment.hpp"

#include "hbac/DirectBac.hpp"
#include "hbac/Edits.hpp"
#include "hbac/IndirectBac.hpp"
#include "hbac/Reinforcement.hpp"
#include "hbac/Fields.hpp"
#include "hbac/StateJson.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace hbac {

namespace {
constexpr int kStates = 4;
} // namespace

Experiment::Experiment(const Config& config, std::uint64_t seed, bool pretrain)
    : config_(config)
    , seed_(seed)
    , plant_(config.plant)
    , input_(GaussianNet::Vector::Zero(kStates))
    , nextInput_(GaussianNet::Vector::Zero(kStates))
{
    validate(config_);
    s_.initRng = Rng(Rng::mix(seed, 1));
    s_.noiseRng = Rng(Rng::mix(seed, 2));
    s_.startRng = Rng(Rng::mix(seed, 3));
    if (config_.architecture == Architecture::Indirect)
        level_.bac = std::make_unique<IndirectBac>(kStates, 0, 1, config_.levels[0]);
    else
        level_.bac = std::make_unique<DirectBac>(kStates, 0, 1, config_.levels[0]);
    level_.role = LevelRole::External;
    level_.input = GaussianNet::Vector::Zero(kStates);
    level_.nextInput = GaussianNet::Vector::Zero(kStates);
    level_.action = GaussianNet::Vector::Zero(1);
    level_.bac->initialize(s_.initRng);
    if (config_.architecture == Architecture::Indirect && pretrain)
        startPretraining(0, true);
    // The history of up to 100,000 trials without reallocation (a step budget's run, sweep
    // --control flat, has a trial limit of 10,000,000 it never reaches).
    s_.trialSteps.reserve(static_cast<std::size_t>(std::min(config_.experiment.max_trials, 100000)));
    trialPhase_.reserve(static_cast<std::size_t>(std::min(config_.experiment.max_trials, 100000)));
    Phase learning;
    learning.name = "learning";
    phases_.push_back(learning);
    startTrial();
}

Experiment::~Experiment() = default;

void Experiment::scale(const CartPoleState& s, GaussianNet::Vector& out) const
{
    scaleState(config_.inputs, s, out);
}

void Experiment::startPretraining(std::int64_t done, bool learn)
{
    const ModelParams& mp = config_.levels[0].model;
    pre_ = Pretraining{};
    pre_.samples = mp.train_steps;
    pre_.units = static_cast<std::int64_t>(mp.train_steps) * (1 + mp.epochs);
    pre_.inputs.resize(kStates, mp.train_steps);
    pre_.actions.resize(1, mp.train_steps);
    pre_.deltas.resize(kStates, mp.train_steps);
    pre_.order.resize(static_cast<std::size_t>(mp.train_steps));
    for (int t = 0; t < mp.train_steps; ++t)
        pre_.order[static_cast<std::size_t>(t)] = t;
    pre_.rng = Rng(Rng::mix(seed_, 4));
    pre_.x = randomStart(config_.start, pre_.rng);
    while (pre_.done < done)
        pretrainUnit(learn);
}

void Experiment::pretrainUnit(bool learn)
{
    // Eq. 19: random actions from random starts, then several passes over the samples.
    const int n = pre_.samples;
    const std::int64_t u = pre_.done++;
    if (u < n) {
        const int t = static_cast<int>(u);
        const double y = pre_.rng.uniform(-config_.levels[0].model.random_action, config_.levels[0].model.random_action);
        const CartPoleState next = plant_.step(pre_.x, plant_.force(y));
        scale(pre_.x, input_);
        scale(next, nextInput_);
        pre_.inputs.col(t) = input_;
        pre_.actions(0, t) = y;
        pre_.deltas.col(t) = nextInput_ - input_;
        const bool failed = plant_.failed(next);
        info_ = StepInfo{};
        info_.state = next;
        info_.action = y;
        info_.force = plant_.force(y);
        info_.failed = failed;
        pre_.x = failed ? randomStart(config_.start, pre_.rng) : next;
    } else {
        const std::int64_t k = u - n;
        if (k % n == 0) { // a new pass: Fisher-Yates shuffle
            for (int t = n - 1; t > 0; --t) {
                const int v = static_cast<int>(pre_.rng.uniform() * (t + 1));
                std::swap(pre_.order[static_cast<std::size_t>(t)], pre_.order[static_cast<std::size_t>(v)]);
            }
        }
        if (learn) {
            const int t = pre_.order[static_cast<std::size_t>(k % n)];
            level_.model()->learn(pre_.inputs.col(t), pre_.actions.col(t), pre_.deltas.col(t));
        }
    }
    if (pre_.done == pre_.units) {
        double err = 0.0;
        for (int t = 0; t < n; ++t)
            err += level_.model()->error(pre_.inputs.col(t), pre_.actions.col(t), pre_.deltas.col(t));
        s_.modelError = err / n;
        s_.modelSteps = n;
        if (learn && (level_.bac->nonFiniteNetwork() || !std::isfinite(s_.modelError)))
            diverge("model network weights (pretraining)");
        // The samples are not needed any more: their memory goes back.
        pre_.inputs.resize(0, 0);
        pre_.actions.resize(0, 0);
        pre_.deltas.resize(0, 0);
        pre_.order = std::vector<int>();
    }
}

void Experiment::startTrial()
{
    s_.state = randomStart(config_.start, s_.startRng);
    s_.stepInTrial = 0;
    s_.stepsBeforeTrial = s_.totalSteps;
    level_.bac->restartExploration();
}

const StepInfo& Experiment::step()
{
    if (pre_.done < pre_.units) {
        pretrainUnit(true);
        return info_;
    }
    Bac& bac = *level_.bac;
    scale(s_.state, input_);
    // phases.top_policy: the level learns, or acts as a control for what its learning earns.
    const TopPolicy policy = config_.phases.top_policy;
    if (policy != TopPolicy::Learn)
        heldAction(policy, bac, input_, s_.noiseRng, s_.noiseRng, 1.0, controlAction_);
    const GaussianNet::Vector& y = policy == TopPolicy::Learn ? bac.act(input_, s_.noiseRng) : controlAction_;
    const double force = plant_.force(y(0));
    const CartPoleState next = plant_.step(s_.state, force);
    const bool failed = plant_.failed(next);
    const double r = reinforcement(config_.reinforcement, next, failed);
    ++s_.stepInTrial;
    ++s_.totalSteps;
    ++phases_.front().steps;
    // The first non-finite number ends the run before anything learns from it.
    const char* state = nonFiniteState(next);
    const char* bad = !std::isfinite(y(0)) || !bac.cleanAction().allFinite() ? "level 1 action"
        : !std::isfinite(force)                                             ? "force"
        : state                                                             ? state
        : !std::isfinite(r)                                                 ? "reinforcement"
                                                                            : nullptr;
    if (bad) {
        diverge(bad);
        return info_;
    }
    scale(next, nextInput_);
    if (policy == TopPolicy::Learn) {
        bac.learn(nextInput_, r, failed);
        if (!std::isfinite(bac.lastTdError())) {
            diverge("critic output");
            return info_;
        }
    }

    info_.state = next;
    info_.action = y(0);
    info_.force = force;
    info_.reinforcement = r;
    info_.failed = failed;
    // experiment.max_steps: the budget ends the run, inside a trial or at its end.
    const bool budgetSpent = stepBudgetSpent();
    info_.trialEnded = failed || s_.stepInTrial >= config_.experiment.success_steps || budgetSpent;
    s_.state = next;
    if (info_.trialEnded) {
        if (const char* net = bac.nonFiniteNetwork(true)) {
            diverge(net);
            return info_;
        }
        s_.trialSteps.push_back(s_.stepInTrial);
        trialPhase_.push_back(0);
        ++s_.trial;
        // experiment.success = policy: a long trial counts only if the frozen policy balances
        // from enough random starts (its own generator: the run's are left alone).
        const bool succeeded = !failed && s_.stepInTrial >= config_.experiment.success_steps
            && longTrialSucceeds(*this, static_cast<std::uint64_t>(s_.trial));
        if (succeeded) {
            s_.success = true;
            s_.finished = true;
        } else if (s_.trial >= config_.experiment.max_trials || budgetSpent) {
            s_.finished = true;
        } else {
            startTrial();
        }
        updatePhase();
    }
    return info_;
}

void Experiment::updatePhase()
{
    Phase& ph = phases_.front();
    ph.trials = s_.trial;
    ph.steps = s_.totalSteps;
    ph.finished = s_.finished;
    ph.success = s_.success;
    ph.endedBy = s_.success ? "success"
        : !s_.finished      ? ""
        : divergence_     ? "diverged"
        : stepBudgetSpent() ? "step limit"
                            : "trial limit";
}

void Experiment::diverge(const char* what)
{
    divergence_ = Divergence{what, s_.totalSteps};
    // The trial under way is cut and recorded, as a step budget cuts it.
    if (s_.stepInTrial > 0) {
        s_.trialSteps.push_back(s_.stepInTrial);
        trialPhase_.push_back(0);
        ++s_.trial;
    }
    s_.success = false;
    s_.finished = true;
    info_.trialEnded = true;
    updatePhase();
}

bool Experiment::stepBudgetSpent() const
{
    return config_.experiment.max_steps > 0
        && s_.totalSteps + s_.modelSteps >= static_cast<std::int64_t>(config_.experiment.max_steps);
}

double Experiment::currentDelta(int) const
{
    return std::numeric_limits<double>::quiet_NaN();
}

bool Experiment::setParameter(const std::string& key, const std::string& value)
{
    if (!applyEdit(config_, pendingReset_, key, value))
        return false;
    plant_ = CartPole(config_.plant);
    level_.bac->applyParams(config_.levels[0]);
    return true;
}

ExperimentResult Experiment::result() const
{
    ExperimentResult r;
    r.seed = seed_;
    r.success = s_.success;
    r.trials = s_.trial;
    r.steps = s_.totalSteps;
    if (s_.success) {
        r.trialsToSuccess = s_.trial - 1;
        r.stepsToSuccess = s_.stepsBeforeTrial;
    }
    r.modelTrainingSteps = s_.modelSteps;
    r.modelError = s_.modelError;
    r.phases = phases_;
    r.trialSteps = s_.trialSteps;
    r.trialPhase.assign(s_.trialSteps.size(), 0);
    r.diverged = divergence_;
    return r;
}

Experiment::State Experiment::runState() const
{
    State s = s_;
    s.bac = level_.bac->state();
    s.pretrainingDone = pre_.done;
    return s;
}

void Experiment::setRunState(const State& s)
{
    using statejson::fail;
    if (const std::string why = plant_.beyondReach(s.state); !why.empty())
        fail("state", why);
    // The invariants of every point a run can be saved at: before its first step, within a
    // trial, and after its last trial (success or the trial limit). The limits themselves
    // (experiment.success_steps, max_trials) can be edited while a run goes on, so a state is
    // not checked against them.
    if (s.trialSteps.size() != static_cast<std::size_t>(s.trial))
        fail("trial_steps", "expected " + std::to_string(s.trial) + " entries (one per trial), found "
                                + std::to_string(s.trialSteps.size()));
    std::int64_t sum = 0;
    for (std::size_t k = 0; k < s.trialSteps.size(); ++k) {
        if (s.trialSteps[k] < 1)
            fail("trial_steps[" + std::to_string(k) + "]", "a trial lasts at least one step");
        sum += s.trialSteps[k];
    }
    if (s.success && !s.finished)
        fail("success", "a successful run is finished");
    if (s.finished) {
        // A finished run keeps its last trial's length in step_in_trial; that trial is recorded.
        if (s.trial == 0)
            fail("finished", "a finished run has run at least one trial");
        if (s.stepInTrial != s.trialSteps.back())
            fail("step_in_trial", "does not equal the length of the last trial");
    }
    if (sum + (s.finished ? 0 : s.stepInTrial) != s.totalSteps)
        fail("total_steps", "does not equal the steps of the recorded trials");
    const std::int64_t before = s.finished && s.trial > 0 ? sum - s.trialSteps.back() : sum;
    if (s.stepsBeforeTrial != before)
        fail("steps_before_trial", "does not equal the steps of the trials before the current one");
    if (s.modelSteps < 0 || s.modelSteps > 1'000'000'000)
        fail("model_steps", "expected an integer in [0, 1000000000]");
    // Pretraining comes before the first control step; a file without the field was saved
    // after it.
    const bool indirect = config_.architecture == Architecture::Indirect;
    const std::int64_t units = indirect ? static_cast<std::int64_t>(config_.levels[0].model.train_steps)
            * (1 + config_.levels[0].model.epochs) : 0;
    const std::int64_t done = s.pretrainingDone.value_or(units);
    if (done < 0 || done > units)
        fail("pretraining_done", "expected an integer in [0, " + std::to_string(units)
                                     + "] (bac.model.train_steps × (1 + bac.model.epochs))");
    if (done < units && (s.totalSteps != 0 || s.trial != 0 || s.finished || s.modelSteps != 0))
        fail("pretraining_done", "the model is still pretraining, but control steps have run");
    try {
        level_.bac->setState(s.bac);
    } catch (StateError& e) {
        e.prepend("bac");
        throw;
    }
    s_ = s;
    s_.bac = Bac::State{};
    s_.pretrainingDone.reset();
    s_.trialSteps.reserve(static_cast<std::size_t>(std::min(config_.experiment.max_trials, 100000)));
    trialPhase_.assign(s_.trialSteps.size(), 0);
    trialPhase_.reserve(static_cast<std::size_t>(std::min(config_.experiment.max_trials, 100000)));
    if (done < units) {
        // The samples and shuffles so far are replayed (they do not depend on the model, whose
        // state the file holds); the model's updates are not.
        startPretraining(done, false);
    } else {
        pre_ = Pretraining{};
        pre_.units = pre_.done = units;
    }
    updatePhase();
}

nlohmann::json Experiment::saveState() const
{
    return runState();
}

void Experiment::restoreState(const nlohmann::json& j)
{
    setRunState(j.get<State>());
}

void to_json(nlohmann::json& j, const Experiment::State& s)
{
    j = fields::toJson(s);
}

void from_json(const nlohmann::json& j, Experiment::State& s)
{
    fields::fromJson(j, s);
}

ExperimentResult runExperiment(const Config& config, std::uint64_t seed)
{
    Experiment e(config, seed);
    e.run();
    return e.result();
}

} // namespace hbac
