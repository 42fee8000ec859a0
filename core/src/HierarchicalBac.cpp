#include "hbac/HierarchicalBac.hpp"

#include "hbac/DirectBac.hpp"
#include "hbac/Edits.hpp"
#include "hbac/IndirectBac.hpp"
#include "hbac/Reinforcement.hpp"
#include "hbac/StateJson.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <iterator>

namespace hbac {

namespace {
constexpr double kDeg = 3.14159265358979323846 / 180.0;
constexpr int kStates = 4;

/// `c`, once validate() has found it valid (throws ConfigError otherwise).
const Config& validated(const Config& c)
{
    validate(c);
    return c;
}
} // namespace

HierarchicalBac::HierarchicalBac(const Config& config, std::uint64_t seed, bool pretrain)
    : config_(validated(config))
    , spec_(specOf(config_))
    , seed_(seed)
    , plant_(config.plant)
{
    s_.initRng = Rng(Rng::mix(seed, 1));
    s_.noiseRng = Rng(Rng::mix(seed, 2));
    s_.startRng = Rng(Rng::mix(seed, 3));
    s_.planRng = Rng(Rng::mix(seed, 5));
    s_.modelRng = Rng(Rng::mix(seed, 4));
    const int n = static_cast<int>(spec_.levels.size());
    levels_.resize(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) {
        Level& L = levels_[static_cast<std::size_t>(i)];
        const BacParams& p = levelParams(config_, i);
        static_cast<LevelSpec&>(L) = spec_.levels[static_cast<std::size_t>(i)];
        if (config_.architecture == Architecture::Indirect) {
            L.bac = std::make_unique<IndirectBac>(kStates, L.plans, L.actions, p);
        } else {
            L.bac = std::make_unique<DirectBac>(kStates, L.plans, L.actions, p);
        }
        if (L.plans > 0 && i == 0)
            L.bac->actionNetwork().inductionParams = config_.ri.induction;
        L.bac->initialize(s_.initRng);
        // The plan inputs' initial weights, when they are to differ from the state inputs': the
        // same draws, rescaled, so that every other weight is what it would have been.
        const double a = p.action.init.input_weight, pw = p.action.init.plan_weight;
        if (L.plans > 0 && pw >= 0.0) {
            auto& W = L.bac->actionNetwork().net().weights().W;
            for (int k = kStates; k < kStates + L.plans; ++k) {
                if (a > 0.0)
                    W.col(k) *= pw / a;
                else
                    for (Eigen::Index j = 0; j < W.rows(); ++j)
                        W(j, k) = s_.initRng.uniform(-pw, pw);
            }
        }
        L.input = GaussianNet::Vector::Zero(kStates + L.plans);
        L.nextInput = GaussianNet::Vector::Zero(kStates + L.plans);
        L.action = GaussianNet::Vector::Zero(L.actions);
    }
    s_.deltaSum = GaussianNet::Vector::Zero(levels_[0].plans);
    if (levels_[0].plans > 1) {
        probe_ = GaussianNet::Activity(levels_[0].bac->actionNetwork().net());
        probeState_ = GaussianNet::Vector::Zero(kStates);
        responses_.assign(static_cast<std::size_t>(levels_[0].plans),
                          GaussianNet::Vector::Zero(kStates * levels_[1].period));
    }
    const int cells = config_.ri.exploration_cells;
    s_.visits.assign(static_cast<std::size_t>(cells * cells), 0);
    // The history of up to 100,000 trials without reallocation (a step budget's run, sweep
    // --control flat, has a trial limit of 10,000,000 it never reaches).
    const auto history = static_cast<std::size_t>(std::min(config_.experiment.max_trials, 100000));
    s_.trialSteps.reserve(history);
    s_.trialPhase.reserve(history);
    buildPhases();
    if (pretrain && pretrainingUnits() > 0)
        startPretraining(0, true);
    startPhase();
    startTrial();
}

HierarchicalBac::~HierarchicalBac() = default;

void HierarchicalBac::buildPhases()
{
    for (const PhaseSpec& p : spec_.phases) {
        Phase ph;
        static_cast<PhaseSpec&>(ph) = p; // the record of what happens in it starts empty
        s_.phases.push_back(ph);
    }
}

void HierarchicalBac::scale(const CartPoleState& s, GaussianNet::Vector& out) const
{
    scaleState(config_.inputs, s, out);
}

void HierarchicalBac::scaleForLevel(int i, const CartPoleState& s, GaussianNet::Vector& out) const
{
    scaleState(config_.inputs, s, out);
    const auto& sees = levels_[static_cast<std::size_t>(i)].sees;
    for (int k = 0; k < kStates; ++k)
        if (!sees[static_cast<std::size_t>(k)])
            out(k) = 0.0;
}

void HierarchicalBac::startPhase()
{
    const Phase& ph = s_.phases[static_cast<std::size_t>(s_.phase)];
    assignConducts();
    for (auto& L : levels_) {
        L.bac->actionLearning = L.conduct == Conduct::Learn;
        L.bac->criticLearning = L.conduct == Conduct::Learn;
    }
    s_.trackedInRow = 0;
    std::fill(s_.visits.begin(), s_.visits.end(), 0);
    clearModelSamples();
    if (ph.kind == PhaseKind::Model) {
        const Level& L = levels_[static_cast<std::size_t>(ph.level)];
        const auto budget = levelParams(config_, ph.level).model.train_steps;
        s_.train.reserve(static_cast<std::size_t>(std::min(budget / L.period + 1, 200000)));
        s_.validation.reserve(static_cast<std::size_t>(config_.phases.model_validation_samples));
    }
}

void HierarchicalBac::assignConducts()
{
    const Phase& ph = s_.phases[static_cast<std::size_t>(s_.phase)];
    for (int i = 0; i < levelCount(); ++i)
        levels_[static_cast<std::size_t>(i)].conduct = conductOf(config_, levelCount(), &ph, i);
}

void HierarchicalBac::clearModelSamples()
{
    s_.train.clear();
    s_.validation.clear();
    s_.samplesSinceCheck = 0;
    s_.bestValidation = std::numeric_limits<double>::infinity();
    s_.stalledChecks = 0;
}

void HierarchicalBac::startTrial()
{
    s_.state = randomStart(config_.start, s_.startRng);
    s_.stepInTrial = 0;
    s_.trackSq = 0.0;
    s_.deltaSum.setZero();
    s_.deltaCount = 0;
    for (auto& L : levels_) {
        L.bac->restartExploration();
        L.deciding = false;
        L.costSum = 0.0;
        L.intervalSteps = 0;
    }
    s_.stepsBeforeTrial = s_.totalSteps;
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
    if (s_.deltaCount == 0 || component >= s_.deltaSum.size())
        return std::numeric_limits<double>::quiet_NaN();
    return s_.deltaSum(component) / s_.deltaCount;
}

double HierarchicalBac::responseDiversity()
{
    const Level& L = levels_[0];
    const int np = L.plans;
    if (np < 2)
        return std::numeric_limits<double>::quiet_NaN();
    // Probe states: upright at rest, and three inside the start distribution's range.
    static constexpr CartPoleState probes[kProbeStates] = {
        {0.0, 0.0, 0.0, 0.0},
        {0.5, 0.0, 3.0 * kDeg, 0.0},
        {-0.5, 0.1, -3.0 * kDeg, 0.1},
        {0.0, -0.1, 1.5 * kDeg, -0.1},
    };
    const GaussianNet& net = L.bac->actionNetwork().net();
    const int n = levels_[1].period;
    const double a = config_.phases.plan_range > 0.0 ? config_.phases.plan_range : 1.0;
    double sum = 0.0;
    for (const CartPoleState& start : probes) {
        for (int k = 0; k < np; ++k) {
            GaussianNet::Vector& r = responses_[static_cast<std::size_t>(k)];
            for (const double sign : {1.0, -1.0}) {
                CartPoleState s = start;
                for (int t = 0; t < n; ++t) {
                    // A rollout that leaves the bounds stays where it left them: the response
                    // is what the low level does while it still controls the plant.
                    if (!plant_.failed(s)) {
                        scaleState(config_.inputs, s, probe_.input);
                        probe_.input.tail(np).setZero();
                        probe_.input(kStates + k) = sign * a;
                        net.forward(probe_);
                        s = plant_.step(s, plant_.force(probe_.output(0)));
                    }
                    scaleState(config_.inputs, s, probeState_);
                    if (sign > 0.0)
                        r.segment(kStates * t, kStates) = probeState_;
                    else
                        r.segment(kStates * t, kStates) -= probeState_;
                }
            }
        }
        double pairs = 0.0;
        for (int k = 0; k < np; ++k)
            for (int l = k + 1; l < np; ++l) {
                const auto& rk = responses_[static_cast<std::size_t>(k)];
                const auto& rl = responses_[static_cast<std::size_t>(l)];
                const double norms = std::sqrt(rk.squaredNorm() * rl.squaredNorm());
                const double d = norms > 1e-12 && std::isfinite(norms) ? 1.0 - std::abs(rk.dot(rl)) / norms : 0.0;
                pairs += std::clamp(d, 0.0, 1.0);
            }
        sum += pairs / (0.5 * np * (np - 1));
    }
    return sum / kProbeStates;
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
    const int n = s_.visits[static_cast<std::size_t>(k)]++;
    return config_.ri.exploration / std::sqrt(1.0 + n);
}

double HierarchicalBac::roleCost(int i, const CartPoleState& s) const
{
    return roleCost(i, s, plant_.failed(s));
}

double HierarchicalBac::roleCost(int i, const CartPoleState& s, bool failed) const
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
    case LevelRole::Balance: {
        // The pole only: where the cart goes is left to the plans.
        const double e = s.theta / (config_.reinforcement.theta_range_deg * kDeg);
        return e * e;
    }
    case LevelRole::External:
    case LevelRole::Auto:
        break;
    }
    return reinforcement(config_.reinforcement, s, failed);
}

void HierarchicalBac::decide(int i)
{
    Level& L = levels_[static_cast<std::size_t>(i)];
    scaleForLevel(i, s_.state, L.input);
    if (L.plans)
        L.input.tail(L.plans) = levels_[static_cast<std::size_t>(i + 1)].action;
    switch (L.conduct) {
    case Conduct::Learn:
        L.action = L.bac->act(L.input, s_.noiseRng, true);
        break;
    case Conduct::Act:
        L.action = L.bac->act(L.input, s_.noiseRng, false);
        break;
    case Conduct::Zero:
        L.action.setZero();
        break;
    case Conduct::RandomPlan:
        drawUniform(s_.planRng, config_.phases.plan_range, L.action);
        break;
    case Conduct::RandomForce:
        // As Table 1's controls have always drawn them: from the noise generator.
        drawUniform(s_.noiseRng, 1.0, L.action);
        break;
    case Conduct::ModelProbe:
        drawUniform(s_.modelRng, levelParams(config_, i).model.random_action, L.action);
        break;
    }
    L.stateAtDecision = s_.state;
    L.costSum = 0.0;
    L.intervalSteps = 0;
    L.deciding = true;
}

void HierarchicalBac::closeInterval(int i, bool failedForLevel)
{
    Level& L = levels_[static_cast<std::size_t>(i)];
    if (!L.deciding)
        return;
    L.deciding = false;
    if (L.conduct == Conduct::Learn) {
        // The reinforcement of a level is the mean per-step cost over its interval; its next
        // input carries the plan that was in force.
        const double r = L.intervalSteps == 1 ? L.costSum : L.costSum / L.intervalSteps; // x / 1 is x
        scaleForLevel(i, s_.state, L.nextInput);
        if (L.plans)
            L.nextInput.tail(L.plans) = levels_[static_cast<std::size_t>(i + 1)].action;
        L.bac->learn(L.nextInput, r, failedForLevel);
        if (i == 0 && L.plans && L.bac->actionLearning) {
            s_.deltaSum += L.bac->actionNetwork().planDeltas().cwiseAbs();
            ++s_.deltaCount;
        }
    } else if (L.conduct == Conduct::ModelProbe && L.intervalSteps == L.period && !failedForLevel) {
        addModelSample(i);
    }
}

void HierarchicalBac::addModelSample(int i)
{
    Level& L = levels_[static_cast<std::size_t>(i)];
    ModelSample m{GaussianNet::Vector(kStates), L.action, GaussianNet::Vector(kStates)};
    scaleForLevel(i, L.stateAtDecision, m.s);
    scaleForLevel(i, s_.state, m.delta);
    m.delta -= m.s;
    if (static_cast<int>(s_.validation.size()) < config_.phases.model_validation_samples) {
        s_.validation.push_back(std::move(m));
        if (static_cast<int>(s_.validation.size()) == config_.phases.model_validation_samples) {
            GaussianNet::Vector mean = GaussianNet::Vector::Zero(kStates);
            for (const auto& v : s_.validation)
                mean += v.delta;
            mean /= static_cast<double>(s_.validation.size());
            double var = 0.0;
            for (const auto& v : s_.validation)
                var += (v.delta - mean).squaredNorm();
            s_.targetVariance = std::max(var / static_cast<double>(s_.validation.size()), 1e-300);
        }
        return;
    }
    // The stored samples are bounded (kMaxModelSamples); past the bound a sample is learned from
    // once and not kept for replay.
    if (s_.train.size() < kMaxModelSamples) {
        s_.train.push_back(std::move(m));
        const ModelSample& last = s_.train.back();
        L.model()->learn(last.s, last.y, last.delta);
    } else {
        L.model()->learn(m.s, m.y, m.delta);
    }
    const int replay = levelParams(config_, i).model.replay_updates;
    for (int k = 1; k < replay; ++k) {
        const auto j = static_cast<std::size_t>(s_.modelRng.uniform() * static_cast<double>(s_.train.size()));
        const ModelSample& r = s_.train[std::min(j, s_.train.size() - 1)];
        L.model()->learn(r.s, r.y, r.delta);
    }
    ++s_.samplesSinceCheck;
}

double HierarchicalBac::validationError(int i)
{
    Level& L = levels_[static_cast<std::size_t>(i)];
    if (s_.validation.empty() || !L.model())
        return 0.0;
    double err = 0.0;
    for (const auto& v : s_.validation)
        err += (L.model()->predict(v.s, v.y) - v.delta).squaredNorm();
    return err / static_cast<double>(s_.validation.size()) / s_.targetVariance;
}

bool HierarchicalBac::modelPhaseDone()
{
    const Phase& ph = s_.phases[static_cast<std::size_t>(s_.phase)];
    if (ph.steps >= levelParams(config_, ph.level).model.train_steps) {
        endPhase("budget", true);
        return true;
    }
    if (config_.phases.switching != PhaseSwitching::Auto
        || s_.samplesSinceCheck < config_.phases.model_check_steps)
        return false;
    s_.samplesSinceCheck = 0;
    const double e = validationError(ph.level);
    if (e < s_.bestValidation * (1.0 - config_.phases.model_min_improvement)) {
        s_.bestValidation = e;
        s_.stalledChecks = 0;
        return false;
    }
    if (++s_.stalledChecks >= config_.phases.model_patience) {
        endPhase("criterion", true);
        return true;
    }
    return false;
}

void HierarchicalBac::endPhase(const std::string& endedBy, bool success)
{
    Phase& ph = s_.phases[static_cast<std::size_t>(s_.phase)];
    ph.finished = true;
    ph.success = success;
    ph.endedBy = endedBy;
    if (ph.kind == PhaseKind::Model)
        ph.modelError = validationError(ph.level);
    // Freeze what the phase trained.
    levels_[static_cast<std::size_t>(ph.level)].bac->actionLearning = false;
    levels_[static_cast<std::size_t>(ph.level)].bac->criticLearning = false;
    ++s_.phase;
    if (s_.phase >= static_cast<int>(s_.phases.size())) {
        s_.phase = static_cast<int>(s_.phases.size()) - 1;
        s_.finished = true;
        s_.success = success;
        return;
    }
    startPhase();
}

void HierarchicalBac::stopAtStepBudget()
{
    // experiment.max_steps: the trial under way is cut and recorded; the phase ends unsuccessful
    // and the phases after it end without having run.
    if (!divergedNetworks())
        stopRun("step limit", true);
}

void HierarchicalBac::diverge(std::string what)
{
    divergence_ = Divergence{std::move(what), s_.totalSteps};
    info_.trialEnded = true;
    // The trial under way is cut and recorded without measuring what non-finite numbers would
    // make meaningless (its δ_i and diversity).
    stopRun("diverged", false);
}

void HierarchicalBac::stopRun(const char* endedBy, bool measure, bool recorded)
{
    info_.trialEnded = true;
    if (!recorded && s_.stepInTrial > 0)
        recordTrial(measure);
    for (std::size_t k = static_cast<std::size_t>(s_.phase); k < s_.phases.size(); ++k) {
        Phase& ph = s_.phases[k];
        ph.finished = true;
        ph.success = false;
        ph.endedBy = endedBy;
        if (measure && ph.kind == PhaseKind::Model && static_cast<int>(k) == s_.phase)
            ph.modelError = validationError(ph.level);
    }
    for (auto& L : levels_) {
        L.bac->actionLearning = false;
        L.bac->criticLearning = false;
    }
    s_.phase = static_cast<int>(s_.phases.size()) - 1;
    assignConducts(); // of the phase the run now rests in, as a restored copy of it has
    s_.finished = true;
    s_.success = false;
    // As a phase change would: a model phase's samples are kept only while it runs.
    clearModelSamples();
}

bool HierarchicalBac::divergedNetworks()
{
    // Only the level the phase trains changes its weights, and only its learning networks.
    const Phase& ph = s_.phases[static_cast<std::size_t>(s_.phase)];
    if (const char* net = levels_[static_cast<std::size_t>(ph.level)].bac->nonFiniteNetwork(true, ph.kind == PhaseKind::Model)) {
        diverge(net + ofLevel(ph.level));
        return true;
    }
    return false;
}

bool HierarchicalBac::setParameter(const std::string& key, const std::string& value)
{
    if (!applyEdit(config_, pendingReset_, key, value))
        return false;
    plant_ = CartPole(config_.plant);
    for (int i = 0; i < levelCount(); ++i) {
        Level& L = levels_[static_cast<std::size_t>(i)];
        L.bac->applyParams(levelParams(config_, i));
        if (L.plans > 0 && i == 0)
            L.bac->actionNetwork().inductionParams = config_.ri.induction;
    }
    return true;
}

bool HierarchicalBac::advancePhase()
{
    if (s_.finished)
        return false;
    const Phase& ph = s_.phases[static_cast<std::size_t>(s_.phase)];
    const bool top = ph.level == levelCount() - 1;
    bool success = true;
    if (ph.kind == PhaseKind::Control)
        success = top ? false : s_.trackedInRow >= config_.phases.track_trials;
    endPhase("caller", success);
    if (!s_.finished)
        startTrial();
    return true;
}

void HierarchicalBac::recordTrial(bool measure)
{
    ++s_.phases[static_cast<std::size_t>(s_.phase)].trials;
    ++s_.totalTrials;
    s_.trialSteps.push_back(s_.stepInTrial);
    s_.trialPhase.push_back(s_.phase);
    constexpr double unmeasured = std::numeric_limits<double>::quiet_NaN();
    for (int k = 0; k < levels_[0].plans; ++k)
        s_.trialDelta.push_back(measure ? currentDelta(k) : unmeasured);
    // A single level has no plans, and so no diversity to record.
    if (levelCount() > 1)
        s_.trialDiversity.push_back(measure ? responseDiversity() : unmeasured);
}

void HierarchicalBac::endTrial(bool poleFailed, bool cartFailed)
{
    if (divergedNetworks())
        return;
    recordTrial();
    Phase& ph = s_.phases[static_cast<std::size_t>(s_.phase)];
    const bool top = ph.level == levelCount() - 1;
    if (ph.kind == PhaseKind::Control && top) {
        if (!poleFailed && !cartFailed && s_.stepInTrial >= config_.experiment.success_steps
            && longTrialSucceeds(*this, static_cast<std::uint64_t>(s_.totalTrials)))
            endPhase("success", true);
        else if (stepBudgetSpent())
            stopRun("step limit", true, true); // before the trial limit: the budget is the run's
        else if (ph.trials >= topTrialLimit())
            endPhase("trial limit", false);
    } else if (ph.kind == PhaseKind::Control) {
        // An explicit role must be tracked; under response induction (external reinforcement)
        // the trial must be stable and the plan must have come to influence the critic.
        bool tracked = !poleFailed && s_.stepInTrial >= config_.phases.track_min_steps;
        const Level& L = levels_[static_cast<std::size_t>(ph.level)];
        if (L.role == LevelRole::External || L.role == LevelRole::Balance) {
            if (ph.level == 0 && config_.ri.induction.mode != InductionMode::Off)
                for (int k = 0; k < L.plans; ++k)
                    tracked = tracked && currentDelta(k) >= config_.ri.induced_delta;
        } else {
            tracked = tracked
                && std::sqrt(s_.trackSq / std::max(1, s_.stepInTrial)) <= config_.phases.track_tolerance;
        }
        s_.trackedInRow = tracked ? s_.trackedInRow + 1 : 0;
        const bool met = s_.trackedInRow >= config_.phases.track_trials;
        if (config_.phases.switching == PhaseSwitching::Auto && met)
            endPhase("criterion", true);
        else if (ph.trials >= config_.phases.control_budget_trials
                 || ph.steps >= config_.phases.control_budget_steps)
            endPhase("budget", met);
    }
    if (!s_.finished)
        startTrial();
}

const StepInfo& HierarchicalBac::step()
{
    if (pre_.done < pre_.units) {
        pretrainUnit(true);
        return info_;
    }
    const int n = levelCount();
    for (int i = n - 1; i >= 0; --i)
        if (onBeat(levels_[static_cast<std::size_t>(i)]))
            decide(i);
    Phase& ph = s_.phases[static_cast<std::size_t>(s_.phase)];
    const double y = levels_[0].action(0);
    const double force = plant_.force(y);
    const CartPoleState next = plant_.step(s_.state, force);
    ++s_.stepInTrial;
    ++s_.totalSteps;
    ++ph.steps;
    // The first non-finite number ends the run before anything learns from it.
    for (int i = 0; i < n; ++i) {
        const Level& L = levels_[static_cast<std::size_t>(i)];
        if (!L.action.allFinite() || !L.bac->cleanAction().allFinite()) {
            diverge("level " + std::to_string(i + 1) + " action");
            return info_;
        }
    }
    if (const char* bad = !std::isfinite(force) ? "force" : nonFiniteState(next)) {
        diverge(bad);
        return info_;
    }
    const bool poleFailed = !(std::abs(next.theta) <= plant_.thetaLimit());
    const bool cartFailed = !(std::abs(next.x) <= config_.plant.x_limit);
    // Nothing learns from a reinforcement that is not finite.
    info_.reinforcement = roleCost(0, next, poleFailed || cartFailed);
    if (!std::isfinite(info_.reinforcement)) {
        diverge("reinforcement");
        return info_;
    }
    for (int i = 0; i < n; ++i) {
        Level& L = levels_[static_cast<std::size_t>(i)];
        L.costSum += i == 0 ? info_.reinforcement : roleCost(i, next, poleFailed || cartFailed);
        ++L.intervalSteps;
    }
    if (config_.ri.exploration > 0.0 && ph.kind == PhaseKind::Control && ph.level == 0 && n > 1)
        levels_[0].costSum -= explorationBonus(next);
    const LevelRole learningRole = levels_[static_cast<std::size_t>(ph.level)].role;
    if (ph.kind == PhaseKind::Control && ph.level < n - 1 && learningRole != LevelRole::External
        && learningRole != LevelRole::Balance) {
        const Level& L = levels_[static_cast<std::size_t>(ph.level)];
        const double scaleOf = L.role == LevelRole::TrackXDot
            ? config_.hierarchy.plan_speed
            : config_.hierarchy.plan_angle_deg * kDeg;
        const double value = L.role == LevelRole::TrackXDot ? next.x_dot : next.theta;
        const double e = (value - planTarget(ph.level)) / scaleOf;
        s_.trackSq += e * e;
    }
    s_.state = next;
    const bool trialEnd =
        poleFailed || cartFailed || s_.stepInTrial >= config_.experiment.success_steps;
    for (int i = 0; i < n; ++i) {
        const Level& L = levels_[static_cast<std::size_t>(i)];
        if (!onBeat(L) && !trialEnd)
            continue;
        const bool cartIsFailure = L.role == LevelRole::External
            || config_.hierarchy.cart_limit == CartLimit::Failure;
        const bool failed = poleFailed || (cartFailed && cartIsFailure);
        closeInterval(i, failed);
    }
    info_.state = next;
    info_.action = y;
    info_.force = force;
    info_.failed = poleFailed || cartFailed;
    info_.trialEnded = trialEnd;
    for (int i = 0; i < n; ++i)
        if (!std::isfinite(levels_[static_cast<std::size_t>(i)].bac->lastTdError())) {
            diverge("critic output" + ofLevel(i));
            return info_;
        }
    if (trialEnd)
        endTrial(poleFailed, cartFailed);
    else if (ph.kind == PhaseKind::Model && modelPhaseDone() && !divergedNetworks())
        startTrial();
    if (!s_.finished && stepBudgetSpent())
        stopAtStepBudget();
    return info_;
}

} // namespace hbac
