#pragma once
// The engine of every run: a stack of one to six BACs. One level is Table 1's experiment: it
// learns in one phase, "learning", until one trial lasts experiment.success_steps control steps
// or experiment.max_trials trials have been run; for the Indirect form the model network is first
// trained on random actions from random starts (level 1's model.train_steps samples, then
// model.epochs shuffled passes over them, eq. 19) and frozen. That pretraining is made of steps
// too, before the first trial, one per sample and one per model update: they are not control
// steps (totalSteps() counts none of them), a caller that runs K steps runs at most K of them,
// and a run saved during it resumes it exactly (its samples and shuffles are replayed on loading).
//
// Two levels or more are the hierarchical BAC of Sec. 4: a stack of BACs in which each level updates once every N steps
// of the level below and its action, the plan Y, is a plan input of the action and critic
// networks of the level below (not of its model). Level 1 drives the plant; the top level
// receives the external reinforcement (eq. 22, averaged over its own interval) and sees the plant
// state at its own, slower rate. A level below the top has an explicit role set by the plan
// (eq. 40: r' = ((theta - theta_plan) / theta_r)^2, theta_plan = Y * plan_angle_deg).
//
// Learning proceeds in phases, bottom-up, two per level for the Indirect form (model, then
// action and critic) and one per level for the Direct form:
//   I   level-1 model learns Delta x for random level-1 actions;
//   II  level-1 action and critic learn to follow random plans;
//   III level-2 model learns the N-step Delta x for random plans (level 1 frozen);
//   IV  level-2 action and critic learn to keep the cart centred.
// Each phase freezes what it trained when it ends. A phase ends at its budget or, with
// phases.switching = auto, when the engine detects it is done (the model's validation error has
// stopped improving; the low level tracks random plans for K consecutive trials) — the
// "mechanisms for automatically detecting when to switch these phases" of the Conclusion.
//
// Two levels are what the paper studies; more are a change of hierarchy.levels.

#include "hbac/Bac.hpp"
#include "hbac/CartPole.hpp"
#include "hbac/Config.hpp"
#include "hbac/Records.hpp"
#include "hbac/ModelNet.hpp"
#include "hbac/Rng.hpp"
#include "hbac/Run.hpp"
#include "hbac/RunState.hpp"

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace hbac {

class HierarchicalBac final : public Run {
public:
    /// At most this many samples of a model phase are stored for replay (about 200 bytes each:
    /// some 40 MB at the bound, more than Table 2's 150,000-step phase III needs); later ones are
    /// learned from once.
    static constexpr std::size_t kMaxModelSamples = 200'000;

    /// With `pretrain` false a single level's model is not pretrained at construction (for a run
    /// about to be restored from an agent file, which holds the trained model).
    HierarchicalBac(const Config& config, std::uint64_t seed, bool pretrain = true);
    ~HierarchicalBac() override;
    HierarchicalBac(const HierarchicalBac&) = delete;
    HierarchicalBac& operator=(const HierarchicalBac&) = delete;

    /// One plant step with whatever learning the current phase does, or during a single level's
    /// model pretraining one of its steps (the state is then the random-action sample's).
    const StepInfo& step() override;
    /// Steps of a single level's model pretraining still to run (0 for the Direct form, for a
    /// hierarchy, whose models learn in phases of their own, and once trained).
    std::int64_t pretrainingLeft() const override { return pre_.units - pre_.done; }
    bool finished() const override { return s_.finished; }

    /// Ends the current phase now (as the caller's decision) and starts the next one.
    bool advancePhase() override;

    bool setParameter(const std::string& key, const std::string& value) override;

    int phaseIndex() const override { return s_.phase; }
    const std::vector<Phase>& phases() const override { return s_.phases; }

    const RunSpec& spec() const override { return spec_; }
    int levelCount() const override { return static_cast<int>(levels_.size()); }
    Level& level(int i) override { return levels_[static_cast<std::size_t>(i)]; }
    const Level& level(int i) const override { return levels_[static_cast<std::size_t>(i)]; }
    bool modelPretrained(int) const override { return levelCount() == 1 && levels_[0].model() != nullptr; }
    std::uint64_t seed() const override { return seed_; }
    const CartPole& plant() const override { return plant_; }
    const CartPoleState& state() const override { return s_.state; }
    const Config& config() const override { return config_; }
    const Config& configForReset() const override { return pendingReset_ ? *pendingReset_ : config_; }
    int stepInTrial() const override { return s_.stepInTrial; }
    std::int64_t totalSteps() const override { return s_.totalSteps; }
    int totalTrials() const override { return s_.totalTrials; }
    const std::vector<int>& trialSteps() const override { return s_.trialSteps; }
    const std::vector<int>& trialPhases() const override { return s_.trialPhase; }
    const std::vector<double>& trialDeltas() const override { return s_.trialDelta; }
    const std::vector<double>& trialDiversities() const override { return s_.trialDiversity; }
    void scaleForLevel(int i, const CartPoleState& s, GaussianNet::Vector& out) const override;

    /// Response diversity of level 1 for a plan of n_p > 1 components (the end of Sec. 5), in
    /// [0, 1]; NaN for one component. Level 1's response trajectory to component k from a probe
    /// state is the difference of its noise-free, N-step scaled state trajectories under the plans
    /// +a e_k and -a e_k (a = phases.plan_range, the other components 0, N the interval a plan
    /// holds); the diversity is 1 - |cos| between two components' trajectories, averaged over the
    /// pairs and over kProbeStates fixed probe states (within the default start distribution's range) (a component with no response at all adds
    /// no diversity; a rollout that leaves the bounds stays at the state where it left them). Deterministic: uses no random numbers and leaves the run as it was.
    double responseDiversity();
    static constexpr int kProbeStates = 4;

    double planTarget(int i) const override;
    double currentDelta(int component) const override;
    /// Exploration bonus for level 1 at a state, and the visit count it adds.
    double explorationBonus(const CartPoleState& s);
    /// Per-step cost of level i's role at a state (eq. 22 or eq. 40).
    double roleCost(int i, const CartPoleState& s) const;

    ExperimentResult result() const override;
    const std::optional<Divergence>& divergence() const override { return divergence_; }
    void scale(const CartPoleState& s, GaussianNet::Vector& out) const;

    /// The whole state as one value (RunState.hpp): the engine's own, with each level's
    /// gathered from its BAC.
    RunState runState() const;
    /// Checks the state against the configuration and its own invariants (at every point a run
    /// can be saved, including after its last trial); throws StateError naming the field.
    void setRunState(const RunState& s);
    nlohmann::json saveState() const override;
    void restoreState(const nlohmann::json& j) override;

private:
    /// A single level's model pretraining (eq. 19), one unit per step: first model.train_steps
    /// samples of random actions from random starts, then model.epochs passes over them, each
    /// shuffled. Its generator is drawn from the seed (stream 4), so that the samples and shuffles
    /// can be replayed.
    struct Pretraining {
        std::int64_t units = 0; ///< samples + epochs × samples
        std::int64_t done = 0;
        int samples = 0;
        Eigen::MatrixXd inputs, actions, deltas;
        std::vector<int> order;
        CartPoleState x;
        Rng rng{0};
        GaussianNet::Vector in, next; ///< scratch: a sample's scaled states
    };
    /// Sets up the pretraining, run to `done` units; `learn` false skips the model updates (a
    /// restored model already has them) while replaying the samples and shuffles.
    void startPretraining(std::int64_t done, bool learn);
    void pretrainUnit(bool learn);
    /// The steps a single level's pretraining has when it runs (0 for a hierarchy).
    std::int64_t pretrainingUnits() const;
    /// experiment.max_steps reached: plant steps, a single level's pretraining samples included.
    bool stepBudgetSpent() const
    {
        return config_.experiment.max_steps > 0
            && s_.totalSteps + s_.modelSteps >= static_cast<std::int64_t>(config_.experiment.max_steps);
    }
    /// The trials the top level's control phase may run: experiment.max_trials for a single
    /// level, phases.top_max_trials above one below.
    int topTrialLimit() const;
    /// " of level i+1", or nothing for a single level (its messages name no level).
    std::string ofLevel(int i) const;
    void buildPhases();
    void startPhase();
    void endPhase(const std::string& endedBy, bool success);
    /// experiment.max_steps reached: the run ends in the phase it is in (see the key in ParameterTable.cpp).
    void stopAtStepBudget();
    /// Ends the run: `what` was the first non-finite value, at the current control step.
    void diverge(std::string what);
    /// Ends the phase under way and those after it unsuccessful, `endedBy`, cutting the trial
    /// under way (its δ_i and diversity measured when `measure`) unless it is recorded already
    /// (`recorded`: it has just ended).
    void stopRun(const char* endedBy, bool measure, bool recorded = false);
    /// Ends the run "diverged" when a weight of a network the phase trains is not finite.
    bool divergedNetworks();
    /// Forgets a model phase's samples and its stopping checks (a phase ends, or the run).
    void clearModelSamples();
    void startTrial();
    void decide(int i);
    /// Each level's conduct in the phase under way (conductOf): at a phase's start, and when a
    /// state is put back.
    void assignConducts();
    void closeInterval(int i, bool failedForLevel);
    /// roleCost at a state whose failure is known (the external reinforcement depends on it).
    double roleCost(int i, const CartPoleState& s, bool failed) const;
    /// Whether level i decides (and closes an interval) at this step of the trial.
    bool onBeat(const Level& L) const { return L.period == 1 || s_.stepInTrial % L.period == 0; }
    void endTrial(bool poleFailed, bool cartFailed);
    /// The trial just ended (or cut) joins the record: its length, phase, δ_i and diversity.
    void recordTrial(bool measure = true);
    void addModelSample(int i);
    bool modelPhaseDone();
    double validationError(int i);

    Config config_;
    const RunSpec spec_;
    std::optional<Config> pendingReset_;
    std::uint64_t seed_;
    CartPole plant_;
    std::vector<Level> levels_;
    /// Everything that changes (s_.levels is empty: the levels hold theirs).
    RunState s_;
    StepInfo info_;
    std::optional<Divergence> divergence_;
    // Buffers of responseDiversity()
    GaussianNet::Activity probe_;
    GaussianNet::Vector probeState_;
    std::vector<GaussianNet::Vector> responses_;
    Pretraining pre_;
};

} // namespace hbac
