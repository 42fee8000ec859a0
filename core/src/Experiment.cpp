#include "hbac/Experiment.hpp"

#include "hbac/DirectBac.hpp"
#include "hbac/IndirectBac.hpp"
#include "hbac/Reinforcement.hpp"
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
    , initRng_(Rng::mix(seed, 1))
    , noiseRng_(Rng::mix(seed, 2))
    , startRng_(Rng::mix(seed, 3))
    , input_(GaussianNet::Vector::Zero(kStates))
    , nextInput_(GaussianNet::Vector::Zero(kStates))
{
    validate(config_);
    if (config_.architecture == Architecture::Indirect)
        level_.bac = std::make_unique<IndirectBac>(kStates, 0, 1, config_.bac);
    else
        level_.bac = std::make_unique<DirectBac>(kStates, 0, 1, config_.bac);
    level_.role = LevelRole::External;
    level_.input = GaussianNet::Vector::Zero(kStates);
    level_.nextInput = GaussianNet::Vector::Zero(kStates);
    level_.action = GaussianNet::Vector::Zero(1);
    level_.bac->initialize(initRng_);
    if (config_.architecture == Architecture::Indirect && pretrain)
        startPretraining(0, true);
    // The history of up to 100,000 trials without reallocation (a step budget's run, sweep
    // --control flat, has a trial limit of 10,000,000 it never reaches).
    trialSteps_.reserve(static_cast<std::size_t>(std::min(config_.experiment.max_trials, 100000)));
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
    const ModelParams& mp = config_.bac.model;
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
        const double y = pre_.rng.uniform(-config_.bac.model.random_action, config_.bac.model.random_action);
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
        modelError_ = err / n;
        modelSteps_ = n;
        if (learn && (level_.bac->nonFiniteNetwork() || !std::isfinite(modelError_)))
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
    state_ = randomStart(config_.start, startRng_);
    stepInTrial_ = 0;
    stepsBeforeTrial_ = totalSteps_;
    level_.bac->restartExploration();
}

const StepInfo& Experiment::step()
{
    if (pre_.done < pre_.units) {
        pretrainUnit(true);
        return info_;
    }
    Bac& bac = *level_.bac;
    scale(state_, input_);
    // phases.top_policy: the level learns, or acts as a control for what its learning earns.
    const TopPolicy policy = config_.phases.top_policy;
    if (policy == TopPolicy::Zero)
        controlAction_(0) = 0.0;
    else if (policy == TopPolicy::Random)
        controlAction_(0) = noiseRng_.uniform(-1.0, 1.0);
    const GaussianNet::Vector& y = policy == TopPolicy::Learn ? bac.act(input_, noiseRng_)
        : policy == TopPolicy::Frozen                        ? bac.act(input_, noiseRng_, false)
                                                             : controlAction_;
    const double force = plant_.force(y(0));
    const CartPoleState next = plant_.step(state_, force);
    const bool failed = plant_.failed(next);
    const double r = reinforcement(config_.reinforcement, next, failed);
    ++stepInTrial_;
    ++totalSteps_;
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
    info_.trialEnded = failed || stepInTrial_ >= config_.experiment.success_steps || budgetSpent;
    state_ = next;
    if (info_.trialEnded) {
        if (const char* net = bac.nonFiniteNetwork(true)) {
            diverge(net);
            return info_;
        }
        trialSteps_.push_back(stepInTrial_);
        trialPhase_.push_back(0);
        ++trial_;
        // experiment.success = policy: a long trial counts only if the frozen policy balances
        // from enough random starts (its own generator: the run's are left alone).
        const bool succeeded = !failed && stepInTrial_ >= config_.experiment.success_steps
            && longTrialSucceeds(*this, static_cast<std::uint64_t>(trial_));
        if (succeeded) {
            success_ = true;
            finished_ = true;
        } else if (trial_ >= config_.experiment.max_trials || budgetSpent) {
            finished_ = true;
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
    ph.trials = trial_;
    ph.steps = totalSteps_;
    ph.finished = finished_;
    ph.success = success_;
    ph.endedBy = success_ ? "success"
        : !finished_      ? ""
        : divergence_     ? "diverged"
        : stepBudgetSpent() ? "step limit"
                            : "trial limit";
}

void Experiment::diverge(const char* what)
{
    divergence_ = Divergence{what, totalSteps_};
    // The trial under way is cut and recorded, as a step budget cuts it.
    if (stepInTrial_ > 0) {
        trialSteps_.push_back(stepInTrial_);
        trialPhase_.push_back(0);
        ++trial_;
    }
    success_ = false;
    finished_ = true;
    info_.trialEnded = true;
    updatePhase();
}

bool Experiment::stepBudgetSpent() const
{
    return config_.experiment.max_steps > 0
        && totalSteps_ + modelSteps_ >= static_cast<std::int64_t>(config_.experiment.max_steps);
}

double Experiment::currentDelta(int) const
{
    return std::numeric_limits<double>::quiet_NaN();
}

bool Experiment::setParameter(const std::string& key, const std::string& value)
{
    Config edited = config_;
    hbac::setParameter(edited, key, value);
    if (!appliesLive(key)) {
        pendingReset_ = edited;
        return false;
    }
    config_ = edited;
    if (pendingReset_)
        hbac::setParameter(*pendingReset_, key, value);
    plant_ = CartPole(config_.plant);
    level_.bac->applyParams(config_.bac);
    return true;
}

ExperimentResult Experiment::result() const
{
    ExperimentResult r;
    r.seed = seed_;
    r.success = success_;
    r.trials = trial_;
    r.steps = totalSteps_;
    if (success_) {
        r.trialsToSuccess = trial_ - 1;
        r.stepsToSuccess = stepsBeforeTrial_;
    }
    r.modelTrainingSteps = modelSteps_;
    r.modelError = modelError_;
    PhaseResult learning;
    learning.name = "learning";
    learning.trials = r.trials;
    learning.steps = r.steps;
    learning.success = r.success;
    learning.endedBy = phases_.front().endedBy;
    r.phases.push_back(learning);
    r.trialSteps = trialSteps_;
    r.trialPhase.assign(trialSteps_.size(), 0);
    r.diverged = divergence_;
    return r;
}

Experiment::State Experiment::runState() const
{
    State s;
    s.initRng = initRng_.state();
    s.noiseRng = noiseRng_.state();
    s.startRng = startRng_.state();
    s.state = state_;
    s.trial = trial_;
    s.stepInTrial = stepInTrial_;
    s.totalSteps = totalSteps_;
    s.finished = finished_;
    s.success = success_;
    s.stepsBeforeTrial = stepsBeforeTrial_;
    s.modelSteps = modelSteps_;
    s.modelError = modelError_;
    s.trialSteps = trialSteps_;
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
    const std::int64_t units = indirect ? static_cast<std::int64_t>(config_.bac.model.train_steps)
            * (1 + config_.bac.model.epochs) : 0;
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
    initRng_.setState(s.initRng);
    noiseRng_.setState(s.noiseRng);
    startRng_.setState(s.startRng);
    state_ = s.state;
    trial_ = s.trial;
    stepInTrial_ = s.stepInTrial;
    totalSteps_ = s.totalSteps;
    finished_ = s.finished;
    success_ = s.success;
    stepsBeforeTrial_ = s.stepsBeforeTrial;
    modelSteps_ = s.modelSteps;
    modelError_ = s.modelError;
    trialSteps_ = s.trialSteps;
    trialSteps_.reserve(static_cast<std::size_t>(std::min(config_.experiment.max_trials, 100000)));
    trialPhase_.assign(trialSteps_.size(), 0);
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
    j = nlohmann::json::object();
    j["rng"] = {{"init", s.initRng}, {"noise", s.noiseRng}, {"start", s.startRng}};
    j["state"] = statejson::state(s.state);
    j["trial"] = s.trial;
    j["step_in_trial"] = s.stepInTrial;
    j["total_steps"] = s.totalSteps;
    j["finished"] = s.finished;
    j["success"] = s.success;
    j["steps_before_trial"] = s.stepsBeforeTrial;
    j["model_steps"] = s.modelSteps;
    j["model_error"] = s.modelError;
    j["trial_steps"] = s.trialSteps;
    j["bac"] = s.bac;
    if (s.pretrainingDone)
        j["pretraining_done"] = *s.pretrainingDone;
}

void from_json(const nlohmann::json& j, Experiment::State& s)
{
    using namespace statejson;
    in(j, "rng", [&](const json& r) {
        s.initRng = in(r, "init", [](const json& v) { return v.get<Rng::State>(); });
        s.noiseRng = in(r, "noise", [](const json& v) { return v.get<Rng::State>(); });
        s.startRng = in(r, "start", [](const json& v) { return v.get<Rng::State>(); });
        return 0;
    });
    s.state = in(j, "state", [](const json& v) { return stateFrom(v); });
    s.trial = static_cast<int>(integer(j, "trial", 0, 2e9));
    s.stepInTrial = static_cast<int>(integer(j, "step_in_trial", 0, 2e9));
    s.totalSteps = integer(j, "total_steps", 0, 9e15);
    s.finished = boolean(j, "finished");
    s.success = boolean(j, "success");
    s.stepsBeforeTrial = integer(j, "steps_before_trial", 0, 9e15);
    s.modelSteps = integer(j, "model_steps", 0, 9e15);
    s.modelError = number(j, "model_error");
    s.trialSteps = in(j, "trial_steps", [](const json& v) { return ints(v, 0, 2000000000); });
    s.bac = in(j, "bac", [](const json& v) { return v.get<Bac::State>(); });
    if (j.contains("pretraining_done"))
        s.pretrainingDone = integer(j, "pretraining_done", 0, 9e15);
}

ExperimentResult runExperiment(const Config& config, std::uint64_t seed)
{
    Experiment e(config, seed);
    e.run();
    return e.result();
}

} // namespace hbac
