#pragma once
// The whole state of a run as one plain value: its generators, the plant state, the counters, the
// phase records, each level's state (its BAC's networks and what it is doing), the model phase in
// progress, the tracking statistics and the per-trial log. HierarchicalBac::runState() gives it
// and setRunState() puts it back; an agent file's "engine" is its JSON (by the field list below,
// which is also where its checks and its comparison in the tests come from). What the run *is*
// (its levels and phases) is its RunSpec; what it does with its state is HierarchicalBac.
//
// stepsBeforeTrial is all phases' steps before the current trial; visits the exploration counts
// over the (x, x_dot) grid; trialDiversity per trial level 1's response diversity at its end.

#include "hbac/CartPole.hpp"
#include "hbac/FieldTags.hpp"
#include "hbac/GaussianNet.hpp"
#include "hbac/Records.hpp"
#include "hbac/Rng.hpp"
#include "hbac/Run.hpp"

#include <nlohmann/json_fwd.hpp>

#include <cstdint>
#include <optional>
#include <vector>

namespace hbac {

/// One sample of a model phase: scaled state, action, observed change of the scaled state; in a
/// file [s, y, delta].
struct ModelSample {
    GaussianNet::Vector s, y, delta;
};

struct RunState {
    Rng initRng{0}, noiseRng{0}, startRng{0}, planRng{0}, modelRng{0};
    CartPoleState state;
    int stepInTrial = 0;
    std::int64_t totalSteps = 0;
    int totalTrials = 0;
    bool finished = false;
    bool success = false;
    std::int64_t stepsBeforeTrial = 0;
    int phase = 0;
    std::vector<Phase> phases;
    std::vector<Level::State> levels;
    // The model phase in progress
    std::vector<ModelSample> train, validation;
    std::int64_t samplesSinceCheck = 0;
    double bestValidation = 0.0;
    int stalledChecks = 0;
    double targetVariance = 1.0;
    // The control phase of a lower level
    double trackSq = 0.0;
    int trackedInRow = 0;
    GaussianNet::Vector deltaSum;
    int deltaCount = 0;
    std::vector<int> visits;
    // Per-trial records
    std::vector<int> trialSteps;
    std::vector<int> trialPhase;
    std::vector<double> trialDelta;
    std::vector<double> trialDiversity;
    // A single level's model pretraining: its samples, the model's mean error after it (0
    // until then, and for a hierarchy), and the steps of it run (of samples + epochs ×
    // samples; absent when there is none).
    std::int64_t modelSteps = 0;
    double modelError = 0.0;
    std::optional<std::int64_t> pretrainingDone;

    template <class S, class F>
    static void fields(S& s, F&& f)
    {
        using namespace hbac::fields;
        f("rng.init", s.initRng);
        f("rng.noise", s.noiseRng);
        f("rng.start", s.startRng);
        f("rng.plan", s.planRng);
        f("rng.model", s.modelRng);
        f("state", s.state);
        f("step_in_trial", s.stepInTrial, Range{0, 2e9});
        f("total_steps", s.totalSteps, Range{0, 9e15});
        f("total_trials", s.totalTrials, Range{0, 1e8});
        f("finished", s.finished);
        f("success", s.success);
        f("steps_before_trial", s.stepsBeforeTrial, Range{0, 9e15});
        f("phase", s.phase, Range{0, 64});
        f("phases", s.phases);
        f("levels", s.levels);
        f("model_phase.train", s.train);
        f("model_phase.validation", s.validation);
        f("model_phase.since_check", s.samplesSinceCheck, Range{0, 1e8});
        f("model_phase.best", s.bestValidation, Nullable{});
        f("model_phase.stalled", s.stalledChecks, Range{0, 1e6});
        f("model_phase.target_variance", s.targetVariance);
        f("tracking.sq", s.trackSq);
        f("tracking.in_row", s.trackedInRow, Range{0, 1e8});
        f("tracking.delta_sum", s.deltaSum);
        f("tracking.delta_count", s.deltaCount, Range{0, 2e9});
        f("tracking.visits", s.visits, Range{0, 2147483647.0});
        f("trial_steps", s.trialSteps, Range{0, 2e9});
        f("trial_phase", s.trialPhase, Range{0, 64});
        f("trial_delta", s.trialDelta, Nullable{});
        // Earlier builds did not measure it: each trial's is then unmeasured (from_json).
        f("trial_diversity", s.trialDiversity, Nullable{}, MayBeAbsent{});
        f("model_steps", s.modelSteps, Range{0, 1e9}, MayBeAbsent{});
        f("model_error", s.modelError, MayBeAbsent{});
        f("pretraining_done", s.pretrainingDone, Range{0, 9e15});
    }
};

/// By its field list.
void to_json(nlohmann::json& j, const RunState& s);
void from_json(const nlohmann::json& j, RunState& s);
void to_json(nlohmann::json& j, const ModelSample& m);
void from_json(const nlohmann::json& j, ModelSample& m);

} // namespace hbac
