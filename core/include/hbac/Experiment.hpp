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
#include "hbac/Records.hpp"
#include "hbac/Run.hpp"

#include <nlohmann/json_fwd.hpp>

#include <cstdint>
#include <memory>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace hbac {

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
    bool finished() const override { return s_.finished; }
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
    const CartPoleState& state() const override { return s_.state; }
    int levelCount() const override { return 1; }
    Level& level(int) override { return level_; }
    const Level& level(int) const override { return level_; }
    bool modelPretrained(int) const override { return level_.model() != nullptr; }
    const std::vector<Phase>& phases() const override { return phases_; }
    int phaseIndex() const override { return 0; }
    int trial() const { return s_.trial; }               ///< index of the current trial
    int stepInTrial() const override { return s_.stepInTrial; }
    std::int64_t totalSteps() const override { return s_.totalSteps; }
    int totalTrials() const override { return s_.trial; }
    const std::vector<int>& trialSteps() const override { return s_.trialSteps; }
    const std::vector<int>& trialPhases() const override { return trialPhase_; }
    const std::vector<double>& trialDeltas() const override { return trialDelta_; }
    const std::vector<double>& trialDiversities() const override { return noDiversity_; }
    double planTarget(int) const override { return 0.0; }
    double currentDelta(int) const override;
    Bac& bac() { return *level_.bac; }
    const Bac& bac() const { return *level_.bac; }

    /// Network input for a plant state: the scaled state (InputScaling).
    void scale(const CartPoleState& s, GaussianNet::Vector& out) const;

    /// Everything that changes as the experiment runs: the experiment keeps its state in one
    /// such value (the BAC's apart, which it holds; runState() gathers it and the pretraining's
    /// progress).
    struct State {
        Rng initRng{0}, noiseRng{0}, startRng{0};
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

        template <class S, class F>
        static void fields(S& s, F&& f)
        {
            using namespace hbac::fields;
            f("rng.init", s.initRng);
            f("rng.noise", s.noiseRng);
            f("rng.start", s.startRng);
            f("state", s.state);
            f("trial", s.trial, Range{0, 2e9});
            f("step_in_trial", s.stepInTrial, Range{0, 2e9});
            f("total_steps", s.totalSteps, Range{0, 9e15});
            f("finished", s.finished);
            f("success", s.success);
            f("steps_before_trial", s.stepsBeforeTrial, Range{0, 9e15});
            f("model_steps", s.modelSteps, Range{0, 9e15});
            f("model_error", s.modelError);
            f("trial_steps", s.trialSteps, Range{0, 2e9});
            f("bac", s.bac);
            f("pretraining_done", s.pretrainingDone, Range{0, 9e15});
        }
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
    /// Everything that changes (s_.bac and s_.pretrainingDone are not used: the BAC and pre_
    /// hold them).
    State s_;
    GaussianNet::Vector input_;
    GaussianNet::Vector nextInput_;
    GaussianNet::Vector controlAction_ = GaussianNet::Vector::Zero(1); ///< top_policy zero, random
    StepInfo info_;
    std::vector<int> trialPhase_;     ///< all 0
    std::vector<double> trialDelta_;  ///< empty: no plans
    std::vector<double> noDiversity_; ///< a single level has no plans
    std::vector<Phase> phases_;       ///< the one phase, "learning"
    Pretraining pre_;
    std::optional<Divergence> divergence_;
};

/// By its field list.
void to_json(nlohmann::json& j, const Experiment::State& s);
void from_json(const nlohmann::json& j, Experiment::State& s);

/// Runs one experiment to the end.
ExperimentResult runExperiment(const Config& config, std::uint64_t seed);

} // namespace hbac
