#pragma once
// The vocabulary a run speaks in, whatever its number of levels: one control step as seen from
// outside (StepInfo), a phase and a run's result (Phase, ExperimentResult) with what ended
// it (Divergence), their JSON and CSV forms, and the two maps every level shares: a plant state to
// a network input (scaleState) and a trial's random start (randomStart).

#include "hbac/CartPole.hpp"
#include "hbac/Config.hpp"
#include "hbac/FieldTags.hpp"
#include "hbac/GaussianNet.hpp"
#include "hbac/Rng.hpp"

#include <nlohmann/json_fwd.hpp>

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace hbac {

enum class PhaseKind { Model, Control };
HBAC_NAMES(PhaseKind, {PhaseKind::Model, "model"}, {PhaseKind::Control, "control"});

/// One phase of a run as its RunSpec lists it: which level learns, and what (its model, or its
/// action and critic). Levels are counted from 0 here, as everywhere in the code; files and the
/// screen count them from 1.
struct PhaseSpec {
    std::string name; ///< "I", "II", ...; "learning" for a single level
    int level = 0;    ///< the level that learns in this phase
    PhaseKind kind = PhaseKind::Control;
};

/// One phase of learning, and what happened in it: the one phase record of the engines, their
/// results, the window and the files.
struct Phase : PhaseSpec {
    int trials = 0;
    std::int64_t steps = 0; ///< plant steps
    bool success = false;
    bool finished = false;
    std::string endedBy;    ///< "criterion", "budget", "caller", "success", "trial limit",
                            ///< "step limit", "diverged"
    double modelError = 0.0; ///< model phases: validation error relative to the targets' variance
    /// n_p > 1: level 1's response diversity at the phase's last trial (results only: it follows
    /// from the per-trial record).
    double diversity = std::numeric_limits<double>::quiet_NaN();

    /// What of a phase a run's state keeps; level and kind follow from the configuration.
    template <class S, class F>
    static void fields(S& s, F&& f)
    {
        f("name", s.name);
        f("trials", s.trials, fields::Range{0, 1e8});
        f("steps", s.steps, fields::Range{0, 9e15});
        f("success", s.success);
        f("finished", s.finished);
        f("ended_by", s.endedBy);
        f("model_error", s.modelError, fields::Nullable{});
    }
};

/// By its field list.
void to_json(nlohmann::json& j, const Phase& p);
void from_json(const nlohmann::json& j, Phase& p);

/// What ended a run that went numerically wrong: the first non-finite value ("plant state x",
/// "level 1 action", "critic network weights of level 2", ...) and the control step that gave it
/// (1-based, counted as ExperimentResult::steps; 0 for the model's pretraining).
struct Divergence {
    std::string what;
    std::int64_t step = 0;
};

/// The name of the first non-finite variable of a plant state ("plant state x", ...), or null.
const char* nonFiniteState(const CartPoleState& s);

struct ExperimentResult {
    std::uint64_t seed = 0;
    bool success = false;
    int trials = 0;                          ///< trials run, including the successful one
    std::int64_t steps = 0;                  ///< learning control steps, all trials
    std::optional<int> trialsToSuccess;      ///< trials before the successful one (N_ave)
    std::optional<std::int64_t> stepsToSuccess; ///< steps before the successful trial (M_ave)
    std::int64_t modelTrainingSteps = 0;     ///< plant steps used to train the model
    double modelError = 0.0;                 ///< mean squared scaled error of the frozen model
    std::vector<Phase> phases;
    std::vector<int> trialSteps;             ///< length of every trial
    std::vector<int> trialPhase;             ///< index into phases of every trial
    int plans = 0;                           ///< plan components measured per trial
    std::vector<double> trialDelta;          ///< trials x plans: mean |delta_i| (NaN: not measured)
    std::vector<double> trialDiversity;      ///< per trial (hierarchies): response diversity, NaN if n_p = 1
    std::optional<Divergence> diverged;      ///< the run ended "diverged"
    /// What ended the run: "success", "diverged", or the last phase's reason ("trial limit",
    /// "step limit", "budget", ...); "" while it runs.
    std::string endedBy() const;
};

/// Per-trial metrics as CSV: phase,trial,steps[,delta_1,...][,diversity]; trial counts within its
/// phase; diversity for a plan of more than one component.
std::string metricsCsv(const ExperimentResult& r);
/// The same in bins of `bin` trials within each phase (Figure 5 uses 50):
/// phase,first_trial,last_trial,steps[,delta_1,...][,diversity] with bin means.
std::string binnedMetricsCsv(const ExperimentResult& r, int bin);

/// One control step as seen from outside.
struct StepInfo {
    CartPoleState state;    ///< state after the step
    double action = 0.0;    ///< applied action y (first component)
    double force = 0.0;     ///< force on the cart [N]
    double reinforcement = 0.0;
    bool trialEnded = false;
    bool failed = false;
};

/// The result as the JSON object printed by `hbac-cli train`.
nlohmann::json resultToJson(const ExperimentResult& r, const std::string& preset, double wallSeconds);

/// Network input for a plant state: the scaled state (InputScaling), in out(0..3).
void scaleState(const InputScaling& k, const CartPoleState& s, GaussianNet::Vector& out);

/// Draws a trial start from StartParams.
CartPoleState randomStart(const StartParams& p, Rng& rng);

} // namespace hbac
