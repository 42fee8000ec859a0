#pragma once
// One experiment of Table 1: a single-level BAC learns trial after trial until one trial lasts
// experiment.success_steps control steps (success) or experiment.max_trials trials have been run.
// For the Indirect BAC the model network is first trained on random actions from random starts
// (bac.model.train_steps plant steps) and frozen; those steps are reported apart, as Table 1 does.
//
// The experiment can be advanced one step at a time (for a display) or run to the end. The model's
// pretraining is made of steps too, before the first trial: one per random-action sample, then
// one per model update (bac.model.epochs shuffled passes over the samples). They are not control
// steps (totalSteps() counts none of them), but a caller that runs K steps runs at most K of them,
// and a run saved during pretraining resumes it exactly.

#include "hbac/Bac.hpp"
#include "hbac/CartPole.hpp"
#include "hbac/Config.hpp"
#include "hbac/Rng.hpp"
#include "hbac/Run.hpp"

#include <nlohmann/json_fwd.hpp>

#include <cstdint>
#include <memory>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace hbac {

struct PhaseResult {
    std::string name;
    int trials = 0;
    std::int64_t steps = 0;
    bool success = false;
    int level = 1;              ///< 1-based level that learned in the phase
    std::string kind = "control"; ///< "model" or "control"
    std::string endedBy;        ///< what ended it ("criterion", "budget", "success", ...)
    double modelError = -1.0;   ///< model phases: relative validation error
    double diversity = std::numeric_limits<double>::quiet_NaN(); ///< n_p > 1: response diversity at the phase's end
};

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
    std::vector<PhaseResult> phases;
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

class Experiment final : public Run {
public:
    /// With `pretrain` false the Indirect BAC's model is not trained at construction (for an
    /// experiment about to be restored from an agent file, which holds the trained model).
    Experiment(const Config& config, std::uint64_t seed, bool pretrain = true);
    ~Experiment() override;
    Experiment(const Experiment&) = delete;
    Experiment& operator=(const Experiment&) = delete;

    /// One control step with learning, or during pretraining one of its steps (the state is
    /// then the random-action sample's). Must not be called once finished().
    const StepInfo& step() override;
    /// Steps of the model's pretraining still to run (0 for the Direct BAC and once trained).
    std::int64_t pretrainingLeft() const override { return pre_.units - pre_.done; }
    bool finished() const override { return finished_; }
    /// A single level has one phase: nothing to advance to.
    bool advancePhase() override { return false; }

    /// Edits a parameter while the experiment runs (see Run::setParameter).
    bool setParameter(const std::string& key, const std::string& value) override;

    ExperimentResult result() const override;
    const std::optional<Divergence>& divergence() const override { return divergence_; }

    const Config& config() const override { return config_; }
    const Config& configForReset() const override { return pendingReset_ ? *pendingReset_ : config_; }
    std::uint64_t seed() const override { return seed_; }
    const CartPole& plant() const override { return plant_; }
    const CartPoleState& state() const override { return state_; }
    int levelCount() const override { return 1; }
    Level& level(int) override { return level_; }
    const Level& level(int) const override { return level_; }
    bool modelPretrained(int) const override { return level_.model() != nullptr; }
    const std::vector<Phase>& phases() const override { return phases_; }
    int phaseIndex() const override { return 0; }
    int trial() const { return trial_; }               ///< index of the current trial
    int stepInTrial() const override { return stepInTrial_; }
    std::int64_t totalSteps() const override { return totalSteps_; }
    int totalTrials() const override { return trial_; }
    const std::vector<int>& trialSteps() const override { return trialSteps_; }
    const std::vector<int>& trialPhases() const override { return trialPhase_; }
    const std::vector<double>& trialDeltas() const override { return trialDelta_; }
    const std::vector<double>& trialDiversities() const override { return noDiversity_; }
    double planTarget(int) const override { return 0.0; }
    double currentDelta(int) const override;
    Bac& bac() { return *level_.bac; }
    const Bac& bac() const { return *level_.bac; }

    /// Network input for a plant state: the scaled state (InputScaling).
    void scale(const CartPoleState& s, GaussianNet::Vector& out) const;

    /// Everything that changes as the experiment runs.
    struct State {
        Rng::State initRng, noiseRng, startRng;
        CartPoleState state;
        int trial = 0;
        int stepInTrial = 0;
        std::int64_t totalSteps = 0;
        bool finished = false;
        bool success = false;
        std::int64_t stepsBeforeTrial = 0;
        std::int64_t modelSteps = 0;
        double modelError = 0.0;
        std::vector<int> trialSteps;
        Bac::State bac;
        /// Pretraining steps run (of samples + epochs × samples); absent in older files, whose
        /// runs were saved after it.
        std::optional<std::int64_t> pretrainingDone;
    };
    State runState() const;
    /// Checks the state against the configuration and its own invariants (at every point a run
    /// can be saved, including after its last trial); throws StateError naming the field.
    void setRunState(const State& s);
    nlohmann::json saveState() const override;
    void restoreState(const nlohmann::json& j) override;

private:
    /// The model's pretraining (eq. 19), one unit per step: first bac.model.train_steps samples of
    /// random actions from random starts, then bac.model.epochs passes over them, each shuffled.
    struct Pretraining {
        std::int64_t units = 0; ///< samples + epochs × samples
        std::int64_t done = 0;
        int samples = 0;
        Eigen::MatrixXd inputs, actions, deltas;
        std::vector<int> order;
        CartPoleState x;
        Rng rng{0};
    };
    /// Sets up the pretraining (Indirect BAC), run to `done` units; `learn` false skips the model
    /// updates (a restored model already has them) while replaying the samples and shuffles.
    void startPretraining(std::int64_t done, bool learn);
    void pretrainUnit(bool learn);
    void startTrial();
    void updatePhase();
    /// Ends the run: `what` was the first non-finite value, at the current control step.
    void diverge(const char* what);
    /// experiment.max_steps reached: plant steps, the model's pretraining samples included.
    bool stepBudgetSpent() const;

    Config config_;
    std::optional<Config> pendingReset_;
    std::uint64_t seed_;
    CartPole plant_;
    Level level_;
    Rng initRng_;
    Rng noiseRng_;
    Rng startRng_;
    CartPoleState state_;
    GaussianNet::Vector input_;
    GaussianNet::Vector nextInput_;
    GaussianNet::Vector controlAction_ = GaussianNet::Vector::Zero(1); ///< top_policy zero, random
    StepInfo info_;
    int trial_ = 0;
    int stepInTrial_ = 0;
    std::int64_t totalSteps_ = 0;
    bool finished_ = false;
    bool success_ = false;
    std::int64_t stepsBeforeTrial_ = 0;
    std::int64_t modelSteps_ = 0;
    double modelError_ = 0.0;
    std::vector<int> trialSteps_;
    std::vector<int> trialPhase_;     ///< all 0
    std::vector<double> trialDelta_;  ///< empty: no plans
    std::vector<double> noDiversity_; ///< a single level has no plans
    std::vector<Phase> phases_;       ///< the one phase, "learning"
    Pretraining pre_;
    std::optional<Divergence> divergence_;
};

/// {"rng": {"init", "noise", "start"}, "state", "trial", "step_in_trial", "total_steps",
/// "finished", "success", "steps_before_trial", "model_steps", "model_error", "trial_steps",
/// "bac", "pretraining_done"}.
void to_json(nlohmann::json& j, const Experiment::State& s);
void from_json(const nlohmann::json& j, Experiment::State& s);

/// Runs one experiment to the end.
ExperimentResult runExperiment(const Config& config, std::uint64_t seed);

/// The result as the JSON object printed by `hbac-cli train`.
nlohmann::json resultToJson(const ExperimentResult& r, const std::string& preset, double wallSeconds);

/// Network input for a plant state: the scaled state (InputScaling), in out(0..3).
void scaleState(const InputScaling& k, const CartPoleState& s, GaussianNet::Vector& out);

/// Draws a trial start from StartParams.
CartPoleState randomStart(const StartParams& p, Rng& rng);

} // namespace hbac
