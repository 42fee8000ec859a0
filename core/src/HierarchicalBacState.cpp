// The hierarchy's state as a value: the result it records, gathering it, checking a loaded one
// against the configuration and its own invariants, and its JSON form (from the field list in
// HierarchicalBac.hpp).
#include "hbac/HierarchicalBac.hpp"

#include "hbac/Fields.hpp"
#include "hbac/StateJson.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hbac {

namespace {
constexpr int kStates = 4;
} // namespace

ExperimentResult HierarchicalBac::result() const
{
    ExperimentResult r;
    r.seed = seed_;
    r.success = s_.success;
    r.trials = s_.totalTrials;
    r.steps = s_.totalSteps;
    const Phase& last = s_.phases.back();
    if (s_.success) {
        r.trialsToSuccess = last.trials - 1;
        r.stepsToSuccess = s_.stepsBeforeTrial;
    }
    r.phases = s_.phases;
    // A single level's pretraining samples, or the steps of a hierarchy's model phases.
    r.modelTrainingSteps = s_.modelSteps;
    r.modelError = s_.modelError;
    for (const auto& ph : s_.phases)
        if (ph.kind == PhaseKind::Model)
            r.modelTrainingSteps += ph.steps;
    r.trialSteps = s_.trialSteps;
    r.trialPhase = s_.trialPhase;
    r.plans = levels_[0].plans;
    r.trialDelta = s_.trialDelta;
    r.trialDiversity = s_.trialDiversity;
    r.diverged = divergence_;
    // Each phase's diversity is that at its last trial's end.
    for (std::size_t t = 0; t < s_.trialDiversity.size(); ++t)
        r.phases[static_cast<std::size_t>(s_.trialPhase[t])].diversity = s_.trialDiversity[t];
    return r;
}

RunState HierarchicalBac::runState() const
{
    RunState s = s_;
    if (pre_.units > 0)
        s.pretrainingDone = pre_.done;
    for (const auto& L : levels_) {
        s.levels.push_back(L.state());
        s.levels.back().number = static_cast<int>(s.levels.size());
        s.levels.back().role = nameOf(L.role);
    }
    return s;
}

void HierarchicalBac::setRunState(const RunState& s)
{
    using statejson::fail;
    if (const std::string why = plant_.beyondReach(s.state); !why.empty())
        fail("state", why);
    using statejson::requireSize;
    const auto nPhases = s_.phases.size();
    // The invariants of every point a run can be saved at, from before its first step to after
    // its last trial. Budgets and limits can be edited while a run goes on, so a state is not
    // checked against them.
    if (s.phase < 0 || static_cast<std::size_t>(s.phase) >= nPhases)
        fail("phase", "expected an integer in [0, " + std::to_string(nPhases - 1) + "]");
    if (s.phases.size() != nPhases)
        fail("phases", "expected " + std::to_string(nPhases) + " entries, found " + std::to_string(s.phases.size()));
    std::int64_t phaseSteps = 0;
    std::vector<int> phaseTrials(nPhases, 0);
    for (std::size_t k = 0; k < nPhases; ++k) {
        const std::string q = "phases[" + std::to_string(k) + "]";
        const Phase& ph = s.phases[k];
        if (ph.name != s_.phases[k].name)
            fail(q + ".name", "expected \"" + s_.phases[k].name + "\"");
        if (ph.steps < 0 || ph.trials < 0)
            fail(q + ".steps", "must not be negative");
        const bool before = static_cast<int>(k) < s.phase;
        if (before != ph.finished && !(s.finished && static_cast<int>(k) == s.phase))
            fail(q + ".finished", before ? "a phase before the current one has finished"
                                         : "a phase after the current one has not started");
        if (static_cast<int>(k) > s.phase && (ph.steps != 0 || ph.trials != 0))
            fail(q + ".steps", "a phase after the current one has not started");
        phaseSteps += ph.steps;
    }
    if (s.finished && !s.phases[static_cast<std::size_t>(s.phase)].finished)
        fail("finished", "a finished run has finished its last phase");
    if (s.finished && static_cast<std::size_t>(s.phase) != nPhases - 1)
        fail("phase", "a finished run is in its last phase");
    if (s.success && !s.finished)
        fail("success", "a successful run is finished");
    if (phaseSteps != s.totalSteps)
        fail("total_steps", "does not equal the steps of the phases");
    const auto trials = static_cast<std::size_t>(s.totalTrials);
    if (s.trialSteps.size() != trials)
        fail("trial_steps", "expected " + std::to_string(trials) + " entries (one per trial), found "
                                + std::to_string(s.trialSteps.size()));
    if (s.trialPhase.size() != trials)
        fail("trial_phase", "expected " + std::to_string(trials) + " entries (one per trial), found "
                                + std::to_string(s.trialPhase.size()));
    const auto plans = static_cast<std::size_t>(levels_[0].plans);
    if (s.trialDelta.size() != trials * plans)
        fail("trial_delta", "expected " + std::to_string(trials * plans) + " entries (" + std::to_string(plans)
                                + " per trial), found " + std::to_string(s.trialDelta.size()));
    // A single level has no plans, and records no diversity.
    const std::size_t diversities = levels_.size() > 1 ? trials : 0;
    if (s.trialDiversity.size() != diversities)
        fail("trial_diversity", "expected " + std::to_string(diversities) + " entries ("
                                    + (diversities ? "one per trial" : "a single level has no plans") + "), found "
                                    + std::to_string(s.trialDiversity.size()));
    for (std::size_t t = 0; t < diversities; ++t) {
        const double d = s.trialDiversity[t];
        if (plans > 1 ? !(std::isnan(d) || (d >= 0.0 && d <= 1.0)) : !std::isnan(d))
            fail("trial_diversity[" + std::to_string(t) + "]",
                 plans > 1 ? "expected null or a number in [0, 1]" : "expected null (a plan of one component)");
    }
    std::int64_t sum = 0;
    for (std::size_t t = 0; t < trials; ++t) {
        const int k = s.trialPhase[t];
        if (k < 0 || k > s.phase || (t > 0 && k < s.trialPhase[t - 1]))
            fail("trial_phase[" + std::to_string(t) + "]", "phases run in order, up to the current one");
        ++phaseTrials[static_cast<std::size_t>(k)];
        if (s.trialSteps[t] < 1)
            fail("trial_steps[" + std::to_string(t) + "]", "a trial lasts at least one step");
        sum += s.trialSteps[t];
    }
    for (std::size_t k = 0; k < nPhases; ++k)
        if (phaseTrials[k] != s.phases[k].trials)
            fail("phases[" + std::to_string(k) + "].trials", "does not equal the trials recorded in the phase");
    // Trials cut short by a phase change are not recorded, so the recorded ones can only add up
    // to less. A finished run keeps its last trial's length in step_in_trial.
    if (s.stepInTrial < 0)
        fail("step_in_trial", "must not be negative");
    if (sum + (s.finished ? 0 : s.stepInTrial) > s.totalSteps)
        fail("total_steps", "is less than the steps of the recorded trials");
    if (s.stepsBeforeTrial < 0 || s.stepsBeforeTrial > s.totalSteps)
        fail("steps_before_trial", "expected an integer in [0, total_steps]");
    if (nPhases == 1) {
        // With one phase no trial is cut by a phase change: every step is in a recorded trial or
        // in the one under way, and a finished run's last trial is the one it ended in.
        if (sum + (s.finished ? 0 : s.stepInTrial) != s.totalSteps)
            fail("total_steps", "does not equal the steps of the recorded trials");
        if (s.finished && trials > 0 && s.stepInTrial != s.trialSteps.back())
            fail("step_in_trial", "does not equal the length of the last trial");
        const std::int64_t before = s.finished && trials > 0 ? sum - s.trialSteps.back() : sum;
        if (s.stepsBeforeTrial != before)
            fail("steps_before_trial", "does not equal the steps of the trials before the current one");
    }
    // A single level's pretraining comes before its first control step; a state without the
    // field was saved after it.
    const std::int64_t units = pretrainingUnits();
    const std::int64_t done = s.pretrainingDone.value_or(units);
    if (done < 0 || done > units)
        fail("pretraining_done", "expected an integer in [0, " + std::to_string(units)
                                     + "] (levels[0].model.train_steps × (1 + levels[0].model.epochs) for a single "
                                       "Indirect level, else 0)");
    if (done < units && (s.totalSteps != 0 || s.totalTrials != 0 || s.finished || s.modelSteps != 0))
        fail("pretraining_done", "the model is still pretraining, but control steps have run");
    if (s.levels.size() != levels_.size())
        fail("levels", "expected " + std::to_string(levels_.size()) + " entries, found "
                           + std::to_string(s.levels.size()));
    requireSize(s.deltaSum, levels_[0].plans, "tracking.delta_sum");
    if (s.visits.size() != s_.visits.size())
        fail("tracking.visits", "expected " + std::to_string(s_.visits.size()) + " entries, found "
                                    + std::to_string(s.visits.size()));
    for (int v : s.visits)
        if (v < 0)
            fail("tracking.visits", "a visit count must not be negative");
    const Phase& now = s_.phases[static_cast<std::size_t>(s.phase)];
    const int sampleActions = now.kind == PhaseKind::Model ? levels_[static_cast<std::size_t>(now.level)].actions : -1;
    for (const auto* set : {&s.train, &s.validation}) {
        const char* key = set == &s.train ? "model_phase.train" : "model_phase.validation";
        if (sampleActions < 0 && !set->empty())
            fail(key, "samples are kept only in a model phase");
        for (std::size_t k = 0; k < set->size(); ++k) {
            const ModelSample& m = (*set)[k];
            const std::string q = std::string(key) + "[" + std::to_string(k) + "]";
            requireSize(m.s, kStates, q + "[0]");
            requireSize(m.y, sampleActions, q + "[1]");
            requireSize(m.delta, kStates, q + "[2]");
        }
    }
    // Files of earlier builds, whose bound was 1,000,000, still load; such a run adds no more.
    constexpr std::size_t kMaxLoadedModelSamples = 1'000'000;
    if (s.train.size() > std::max(kMaxModelSamples, kMaxLoadedModelSamples))
        fail("model_phase.train", "more than " + std::to_string(kMaxLoadedModelSamples) + " samples");
    if (s.validation.size() > static_cast<std::size_t>(config_.phases.model_validation_samples))
        fail("model_phase.validation", "more samples than phases.model_validation_samples");
    if (!(s.targetVariance > 0.0))
        fail("model_phase.target_variance", "must be positive");
    if (s.samplesSinceCheck < 0 || s.stalledChecks < 0 || s.deltaCount < 0 || s.trackedInRow < 0)
        fail("tracking", "counters must not be negative");
    for (std::size_t i = 0; i < levels_.size(); ++i) {
        // A level's state belongs to its place and role, not only to a network of its size.
        const std::string at = "levels[" + std::to_string(i) + "]";
        const Level::State& L = s.levels[i];
        if (L.number != 0 && L.number != static_cast<int>(i) + 1)
            fail(at + ".level", "is the state of level " + std::to_string(L.number) + ", found in the place of level "
                                    + std::to_string(i + 1));
        if (L.number != 0 && L.role != nameOf(levels_[i].role))
            fail(at + ".role", "is \"" + L.role + "\"; level " + std::to_string(i + 1) + " of this configuration is \""
                                   + nameOf(levels_[i].role) + "\"");
        try {
            levels_[i].setState(s.levels[i]);
        } catch (StateError& e) {
            e.prepend("levels[" + std::to_string(i) + "]");
            throw;
        }
    }
    // Level and kind of a phase follow from the configuration; the rest is what the phase did.
    const std::vector<Phase> built = std::move(s_.phases);
    s_ = s;
    s_.levels.clear();
    s_.pretrainingDone.reset();
    const auto history = static_cast<std::size_t>(std::min(config_.experiment.max_trials, 100000));
    s_.trialSteps.reserve(history);
    s_.trialPhase.reserve(history);
    if (done < units) {
        // The samples and shuffles so far are replayed (they do not depend on the model, whose
        // state the file holds); the model's updates are not.
        startPretraining(done, false);
    } else {
        pre_ = Pretraining{};
        pre_.units = pre_.done = units;
    }
    for (std::size_t k = 0; k < nPhases; ++k) {
        s_.phases[k].level = built[k].level;
        s_.phases[k].kind = built[k].kind;
    }
    assignConducts();
    if (now.kind == PhaseKind::Model) {
        const auto budget = levelParams(config_, now.level).model.train_steps;
        const int period = levels_[static_cast<std::size_t>(now.level)].period;
        s_.train.reserve(static_cast<std::size_t>(std::min(budget / period + 1, 200000)));
        s_.validation.reserve(static_cast<std::size_t>(config_.phases.model_validation_samples));
    }
}

nlohmann::json HierarchicalBac::saveState() const
{
    return runState();
}

void HierarchicalBac::restoreState(const nlohmann::json& j)
{
    setRunState(j.get<RunState>());
}

void to_json(nlohmann::json& j, const ModelSample& m)
{
    using statejson::vector;
    j = {vector(m.s), vector(m.y), vector(m.delta)};
}

void from_json(const nlohmann::json& j, ModelSample& m)
{
    using namespace statejson;
    array(j, 3);
    m.s = at(j, 0, [](const json& v) { return vectorFrom(v); });
    m.y = at(j, 1, [](const json& v) { return vectorFrom(v); });
    m.delta = at(j, 2, [](const json& v) { return vectorFrom(v); });
}

void to_json(nlohmann::json& j, const RunState& s)
{
    j = fields::toJson(s);
}

void from_json(const nlohmann::json& j, RunState& s)
{
    fields::fromJson(j, s);
    if (!j.contains("trial_diversity"))
        s.trialDiversity.assign(static_cast<std::size_t>(s.totalTrials), std::numeric_limits<double>::quiet_NaN());
}

} // namespace hbac
