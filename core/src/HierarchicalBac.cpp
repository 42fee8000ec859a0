#include "hbac/HierarchicalBac.hpp"

#include "hbac/DirectBac.hpp"
#include "hbac/IndirectBac.hpp"
#include "hbac/Reinforcement.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hbac {

namespace {
constexpr double kDeg = 3.14159265358979323846 / 180.0;
constexpr int kStates = 4;

const char* romanNumeral(int i)
{
    static const char* names[] = {"I", "II", "III", "IV", "V", "VI", "VII", "VIII"};
    return names[i];
}

const BacParams& levelParams(const Config& c, int i)
{
    return i == 0 ? c.bac : i == 1 ? c.bac2 : c.bac3;
}
} // namespace

std::string Phase::description() const
{
    const std::string lv = "level " + std::to_string(level + 1);
    if (kind == PhaseKind::Model)
        return lv + " model learns the change of state for random actions";
    return lv + " action and critic learn";
}

HierarchicalBac::HierarchicalBac(const Config& config, std::uint64_t seed)
    : config_(config)
    , seed_(seed)
    , plant_(config.plant)
    , initRng_(Rng::mix(seed, 1))
    , noiseRng_(Rng::mix(seed, 2))
    , startRng_(Rng::mix(seed, 3))
    , planRng_(Rng::mix(seed, 5))
    , modelRng_(Rng::mix(seed, 4))
{
    validate(config_);
    const int n = config_.hierarchy.levels;
    if (n < 2)
        throw ConfigError("HierarchicalBac needs hierarchy.levels >= 2");
    levels_.resize(static_cast<std::size_t>(n));
    int period = 1;
    for (int i = 0; i < n; ++i) {
        Level& L = levels_[static_cast<std::size_t>(i)];
        const BacParams& p = levelParams(config_, i);
        const int np = config_.hierarchy.plans;
        L.plans = i < n - 1 ? np : 0;
        L.actions = i == 0 ? 1 : np;
        L.period = period;
        period *= config_.hierarchy.period;
        L.role = p.role;
        if (L.role == LevelRole::Auto)
            L.role = i == n - 1 ? LevelRole::External
                                : (i == 0 ? LevelRole::TrackTheta : LevelRole::TrackXDot);
        if (config_.architecture == Architecture::Indirect) {
            auto b = std::make_unique<IndirectBac>(kStates, L.plans, L.actions, p);
            L.model = &b->model();
            L.bac = std::move(b);
        } else {
            L.bac = std::make_unique<DirectBac>(kStates, L.plans, L.actions, p);
        }
        if (i == 0)
            L.bac->actionNetwork().inductionParams = config_.ri.induction;
        L.bac->initialize(initRng_);
        L.input = GaussianNet::Vector::Zero(kStates + L.plans);
        L.nextInput = GaussianNet::Vector::Zero(kStates + L.plans);
        L.action = GaussianNet::Vector::Zero(L.actions);
    }
    deltaSum_ = GaussianNet::Vector::Zero(levels_[0].plans);
    const int cells = config_.ri.exploration_cells;
    visits_.assign(static_cast<std::size_t>(cells * cells), 0);
    buildPhases();
    startPhase();
    startTrial();
}

HierarchicalBac::~HierarchicalBac() = default;

void HierarchicalBac::buildPhases()
{
    int k = 0;
    for (int i = 0; i < levelCount(); ++i) {
        auto add = [&](PhaseKind kind) {
            Phase ph;
            ph.name = romanNumeral(k++);
            ph.level = i;
            ph.kind = kind;
            phases_.push_back(ph);
        };
        if (config_.architecture == Architecture::Indirect)
            add(PhaseKind::Model);
        add(PhaseKind::Control);
    }
}

void HierarchicalBac::scale(const CartPoleState& s, GaussianNet::Vector& out) const
{
    scaleState(config_.inputs, s, out);
}

void HierarchicalBac::startPhase()
{
    const Phase& ph = currentPhase();
    for (auto& L : levels_) {
        L.bac->actionLearning = false;
        L.bac->criticLearning = false;
    }
    if (ph.kind == PhaseKind::Control) {
        levels_[static_cast<std::size_t>(ph.level)].bac->actionLearning = true;
        levels_[static_cast<std::size_t>(ph.level)].bac->criticLearning = true;
    }
    trackedInRow_ = 0;
    std::fill(visits_.begin(), visits_.end(), 0);
    train_.clear();
    validation_.clear();
    samplesSinceCheck_ = 0;
    bestValidation_ = std::numeric_limits<double>::infinity();
    stalledChecks_ = 0;
    if (ph.kind == PhaseKind::Model) {
        const Level& L = levels_[static_cast<std::size_t>(ph.level)];
        const auto budget = levelParams(config_, ph.level).model.train_steps;
        train_.reserve(static_cast<std::size_t>(std::min(budget / L.period + 1, 200000)));
        validation_.reserve(static_cast<std::size_t>(config_.phases.model_validation_samples));
    }
}

void HierarchicalBac::startTrial()
{
    state_ = randomStart(config_.start, startRng_);
    stepInTrial_ = 0;
    trackSq_ = 0.0;
    deltaSum_.setZero();
    deltaCount_ = 0;
    for (auto& L : levels_) {
        L.deciding = false;
        L.costSum = 0.0;
        L.intervalSteps = 0;
    }
    stepsBeforeTrial_ = totalSteps_;
}

double HierarchicalBac::planTarget(int i) const
{
    if (i + 1 >= levelCount())
        return 0.0;
    const double y = levels_[static_cast<std::size_t>(i + 1)].action(0);
    const Level& L = levels_[static_cast<std::size_t>(i)];
    if (L.role == LevelRole::TrackXDot)
        return y * config_.hierarchy.plan_speed;
    return y * config_.hierarchy.plan_angle_deg * kDeg;
}

double HierarchicalBac::currentDelta(int component) const
{
    if (deltaCount_ == 0 || component >= deltaSum_.size())
        return std::numeric_limits<double>::quiet_NaN();
    return deltaSum_(component) / deltaCount_;
}

double HierarchicalBac::explorationBonus(const CartPoleState& s)
{
    // Count-based novelty over a grid of (x, x_dot): rarely visited cells cost less.
    const int cells = config_.ri.exploration_cells;
    auto cell = [cells](double v, double range) {
        const int c = static_cast<int>((v / range + 1.0) * 0.5 * cells);
        return std::clamp(c, 0, cells - 1);
    };
    const int k = cell(s.x, config_.plant.x_limit) * cells + cell(s.x_dot, 2.0 * config_.inputs.x_dot);
    const int n = visits_[static_cast<std::size_t>(k)]++;
    return config_.ri.exploration / std::sqrt(1.0 + n);
}

double HierarchicalBac::roleCost(int i, const CartPoleState& s) const
{
    const Level& L = levels_[static_cast<std::size_t>(i)];
    switch (L.role) {
    case LevelRole::TrackTheta: {
        // Eq. 40, scaled by theta_r so that it is of the order of eq. 22.
        const double e = (s.theta - planTarget(i)) / (config_.reinforcement.theta_range_deg * kDeg);
        return e * e;
    }
    case LevelRole::TrackXDot: {
        const double e = (s.x_dot - planTarget(i)) / config_.hierarchy.plan_speed;
        return e * e;
    }
    case LevelRole::External:
    case LevelRole::Auto:
        break;
    }
    return reinforcement(config_.reinforcement, s, plant_.failed(s));
}

void HierarchicalBac::decide(int i)
{
    Level& L = levels_[static_cast<std::size_t>(i)];
    const Phase& ph = currentPhase();
    scaleState(config_.inputs, state_, L.input);
    if (L.plans)
        L.input.tail(L.plans) = levels_[static_cast<std::size_t>(i + 1)].action;
    if (i > ph.level) {
        // Levels above the learning one are replaced by random plans.
        const double a = config_.phases.plan_range;
        for (Eigen::Index k = 0; k < L.action.size(); ++k)
            L.action(k) = planRng_.uniform(-a, a);
    } else if (i == ph.level && ph.kind == PhaseKind::Model) {
        const double a = levelParams(config_, i).model.random_action;
        for (Eigen::Index k = 0; k < L.action.size(); ++k)
            L.action(k) = modelRng_.uniform(-a, a);
    } else {
        // The learning level explores; frozen levels below act noise-free.
        L.action = L.bac->act(L.input, noiseRng_, i == ph.level);
    }
    L.stateAtDecision = state_;
    L.costSum = 0.0;
    L.intervalSteps = 0;
    L.deciding = true;
}

void HierarchicalBac::closeInterval(int i, bool failedForLevel, bool truncated)
{
    (void)truncated;
    Level& L = levels_[static_cast<std::size_t>(i)];
    if (!L.deciding)
        return;
    L.deciding = false;
    const Phase& ph = currentPhase();
    if (i != ph.level)
        return;
    if (ph.kind == PhaseKind::Control) {
        // The reinforcement of a level is the mean per-step cost over its interval; its next
        // input carries the plan that was in force.
        const double r = L.costSum / L.intervalSteps;
        scaleState(config_.inputs, state_, L.nextInput);
        if (L.plans)
            L.nextInput.tail(L.plans) = levels_[static_cast<std::size_t>(i + 1)].action;
        L.bac->learn(L.nextInput, r, failedForLevel);
        if (i == 0 && L.plans && L.bac->actionLearning) {
            deltaSum_ += L.bac->actionNetwork().planDeltas().cwiseAbs();
            ++deltaCount_;
        }
    } else if (L.intervalSteps == L.period && !failedForLevel) {
        addModelSample(i);
    }
}

void HierarchicalBac::addModelSample(int i)
{
    Level& L = levels_[static_cast<std::size_t>(i)];
    ModelSample m{GaussianNet::Vector(kStates), L.action, GaussianNet::Vector(kStates)};
    scaleState(config_.inputs, L.stateAtDecision, m.s);
    scaleState(config_.inputs, state_, m.delta);
    m.delta -= m.s;
    if (static_cast<int>(validation_.size()) < config_.phases.model_validation_samples) {
        validation_.push_back(std::move(m));
        if (static_cast<int>(validation_.size()) == config_.phases.model_validation_samples) {
            GaussianNet::Vector mean = GaussianNet::Vector::Zero(kStates);
            for (const auto& v : validation_)
                mean += v.delta;
            mean /= static_cast<double>(validation_.size());
            double var = 0.0;
            for (const auto& v : validation_)
                var += (v.delta - mean).squaredNorm();
            targetVariance_ = std::max(var / static_cast<double>(validation_.size()), 1e-300);
        }
        return;
    }
    train_.push_back(std::move(m));
    const ModelSample& last = train_.back();
    L.model->learn(last.s, last.y, last.delta);
    const int replay = levelParams(config_, i).model.replay_updates;
    for (int k = 1; k < replay; ++k) {
        const auto j = static_cast<std::size_t>(modelRng_.uniform() * static_cast<double>(train_.size()));
        const ModelSample& r = train_[std::min(j, train_.size() - 1)];
        L.model->learn(r.s, r.y, r.delta);
    }
    ++samplesSinceCheck_;
}

double HierarchicalBac::validationError(int i)
{
    Level& L = levels_[static_cast<std::size_t>(i)];
    if (validation_.empty() || !L.model)
        return 0.0;
    double err = 0.0;
    for (const auto& v : validation_)
        err += (L.model->predict(v.s, v.y) - v.delta).squaredNorm();
    return err / static_cast<double>(validation_.size()) / targetVariance_;
}

bool HierarchicalBac::modelPhaseDone()
{
    const Phase& ph = currentPhase();
    if (ph.steps >= levelParams(config_, ph.level).model.train_steps) {
        endPhase("budget", true);
        return true;
    }
    if (config_.phases.switching != PhaseSwitching::Auto
        || samplesSinceCheck_ < config_.phases.model_check_steps)
        return false;
    samplesSinceCheck_ = 0;
    const double e = validationError(ph.level);
    if (e < bestValidation_ * (1.0 - config_.phases.model_min_improvement)) {
        bestValidation_ = e;
        stalledChecks_ = 0;
        return false;
    }
    if (++stalledChecks_ >= config_.phases.model_patience) {
        endPhase("criterion", true);
        return true;
    }
    return false;
}

void HierarchicalBac::endPhase(const std::string& endedBy, bool success)
{
    Phase& ph = phases_[static_cast<std::size_t>(phase_)];
    ph.finished = true;
    ph.success = success;
    ph.endedBy = endedBy;
    if (ph.kind == PhaseKind::Model)
        ph.modelError = validationError(ph.level);
    // Freeze what the phase trained.
    levels_[static_cast<std::size_t>(ph.level)].bac->actionLearning = false;
    levels_[static_cast<std::size_t>(ph.level)].bac->criticLearning = false;
    ++phase_;
    if (phase_ >= static_cast<int>(phases_.size())) {
        phase_ = static_cast<int>(phases_.size()) - 1;
        finished_ = true;
        success_ = success;
        return;
    }
    startPhase();
}

bool HierarchicalBac::setParameter(const std::string& key, const std::string& value)
{
    Config edited = config_;
    hbac::setParameter(edited, key, value);
    if (!appliesLive(key)) {
        pendingReset_ = edited;
        return false;
    }
    config_ = edited;
    plant_ = CartPole(config_.plant);
    for (int i = 0; i < levelCount(); ++i) {
        Level& L = levels_[static_cast<std::size_t>(i)];
        L.bac->applyParams(levelParams(config_, i));
        if (i == 0)
            L.bac->actionNetwork().inductionParams = config_.ri.induction;
    }
    return true;
}

void HierarchicalBac::advancePhase()
{
    if (finished_)
        return;
    const Phase& ph = currentPhase();
    const bool top = ph.level == levelCount() - 1;
    bool success = true;
    if (ph.kind == PhaseKind::Control)
        success = top ? false : trackedInRow_ >= config_.phases.track_trials;
    endPhase("caller", success);
    if (!finished_)
        startTrial();
}

void HierarchicalBac::endTrial(bool poleFailed, bool cartFailed)
{
    Phase& ph = phases_[static_cast<std::size_t>(phase_)];
    ++ph.trials;
    ++totalTrials_;
    trialSteps_.push_back(stepInTrial_);
    trialPhase_.push_back(phase_);
    for (int k = 0; k < levels_[0].plans; ++k)
        trialDelta_.push_back(currentDelta(k));
    const bool top = ph.level == levelCount() - 1;
    if (ph.kind == PhaseKind::Control && top) {
        if (!poleFailed && !cartFailed && stepInTrial_ >= config_.experiment.success_steps)
            endPhase("success", true);
        else if (ph.trials >= config_.phases.top_max_trials)
            endPhase("trial limit", false);
    } else if (ph.kind == PhaseKind::Control) {
        // An explicit role must be tracked; under response induction (external reinforcement)
        // the trial must be stable and the plan must have come to influence the critic.
        bool tracked = !poleFailed && stepInTrial_ >= config_.phases.track_min_steps;
        const Level& L = levels_[static_cast<std::size_t>(ph.level)];
        if (L.role == LevelRole::External) {
            if (ph.level == 0 && config_.ri.induction.mode != InductionMode::Off)
                for (int k = 0; k < L.plans; ++k)
                    tracked = tracked && currentDelta(k) >= config_.ri.induced_delta;
        } else {
            tracked = tracked
                && std::sqrt(trackSq_ / std::max(1, stepInTrial_)) <= config_.phases.track_tolerance;
        }
        trackedInRow_ = tracked ? trackedInRow_ + 1 : 0;
        const bool met = trackedInRow_ >= config_.phases.track_trials;
        if (config_.phases.switching == PhaseSwitching::Auto && met)
            endPhase("criterion", true);
        else if (ph.trials >= config_.phases.control_budget_trials
                 || ph.steps >= config_.phases.control_budget_steps)
            endPhase("budget", met);
    }
    if (!finished_)
        startTrial();
}

const StepInfo& HierarchicalBac::step()
{
    const int n = levelCount();
    for (int i = n - 1; i >= 0; --i)
        if (stepInTrial_ % levels_[static_cast<std::size_t>(i)].period == 0)
            decide(i);
    Phase& ph = phases_[static_cast<std::size_t>(phase_)];
    const double y = levels_[0].action(0);
    const double force = plant_.force(y);
    const CartPoleState next = plant_.step(state_, force);
    ++stepInTrial_;
    ++totalSteps_;
    ++ph.steps;
    const bool poleFailed = !(std::abs(next.theta) <= plant_.thetaLimit());
    const bool cartFailed = !(std::abs(next.x) <= config_.plant.x_limit);
    for (int i = 0; i < n; ++i) {
        Level& L = levels_[static_cast<std::size_t>(i)];
        L.costSum += roleCost(i, next);
        ++L.intervalSteps;
    }
    if (config_.ri.exploration > 0.0 && ph.kind == PhaseKind::Control && ph.level == 0)
        levels_[0].costSum -= explorationBonus(next);
    if (ph.kind == PhaseKind::Control && ph.level < n - 1
        && levels_[static_cast<std::size_t>(ph.level)].role != LevelRole::External) {
        const Level& L = levels_[static_cast<std::size_t>(ph.level)];
        const double scaleOf = L.role == LevelRole::TrackXDot
            ? config_.hierarchy.plan_speed
            : config_.hierarchy.plan_angle_deg * kDeg;
        const double value = L.role == LevelRole::TrackXDot ? next.x_dot : next.theta;
        const double e = (value - planTarget(ph.level)) / scaleOf;
        trackSq_ += e * e;
    }
    state_ = next;
    const bool trialEnd =
        poleFailed || cartFailed || stepInTrial_ >= config_.experiment.success_steps;
    for (int i = 0; i < n; ++i) {
        const Level& L = levels_[static_cast<std::size_t>(i)];
        if (stepInTrial_ % L.period != 0 && !trialEnd)
            continue;
        const bool cartIsFailure = L.role == LevelRole::External
            || config_.hierarchy.cart_limit == CartLimit::Failure;
        const bool failed = poleFailed || (cartFailed && cartIsFailure);
        closeInterval(i, failed, trialEnd && !failed);
    }
    info_.state = next;
    info_.action = y;
    info_.force = force;
    info_.reinforcement = roleCost(0, next);
    info_.failed = poleFailed || cartFailed;
    info_.trialEnded = trialEnd;
    if (trialEnd)
        endTrial(poleFailed, cartFailed);
    else if (ph.kind == PhaseKind::Model && modelPhaseDone())
        startTrial();
    return info_;
}

void HierarchicalBac::run()
{
    while (!finished_)
        step();
}

ExperimentResult HierarchicalBac::result() const
{
    ExperimentResult r;
    r.seed = seed_;
    r.success = success_;
    r.trials = totalTrials_;
    r.steps = totalSteps_;
    const Phase& last = phases_.back();
    if (success_) {
        r.trialsToSuccess = last.trials - 1;
        r.stepsToSuccess = stepsBeforeTrial_;
    }
    for (const auto& ph : phases_) {
        PhaseResult p;
        p.name = ph.name;
        p.trials = ph.trials;
        p.steps = ph.steps;
        p.success = ph.success;
        p.level = ph.level + 1;
        p.kind = ph.kind == PhaseKind::Model ? "model" : "control";
        p.endedBy = ph.endedBy;
        if (ph.kind == PhaseKind::Model) {
            p.modelError = ph.modelError;
            r.modelTrainingSteps += ph.steps;
        }
        r.phases.push_back(p);
    }
    r.trialSteps = trialSteps_;
    r.trialPhase = trialPhase_;
    r.plans = levels_[0].plans;
    r.trialDelta = trialDelta_;
    return r;
}

ExperimentResult runAnyExperiment(const Config& config, std::uint64_t seed)
{
    if (config.hierarchy.levels <= 1)
        return runExperiment(config, seed);
    HierarchicalBac h(config, seed);
    h.run();
    return h.result();
}

} // namespace hbac
