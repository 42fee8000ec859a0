#pragma once
// The hierarchical BAC of Sec. 4: a stack of BACs in which each level updates once every N steps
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
// Two levels are what the paper studies; three are a change of hierarchy.levels.

#include "hbac/Bac.hpp"
#include "hbac/CartPole.hpp"
#include "hbac/Config.hpp"
#include "hbac/Experiment.hpp"
#include "hbac/ModelNet.hpp"
#include "hbac/Rng.hpp"

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace hbac {

enum class PhaseKind { Model, Control };

/// One phase of learning, and what happened in it.
struct Phase {
    std::string name;    ///< "I", "II", ...
    int level = 0;       ///< 0-based level that learns in this phase
    PhaseKind kind = PhaseKind::Control;
    int trials = 0;
    std::int64_t steps = 0; ///< plant steps
    bool success = false;
    bool finished = false;
    std::string endedBy;    ///< "criterion", "budget", "caller", "success", "trial limit"
    double modelError = 0.0; ///< model phases: validation error relative to the targets' variance
    std::string description() const;
};

/// One level of the stack.
struct Level {
    std::unique_ptr<Bac> bac;
    ModelNet* model = nullptr; ///< the Indirect form's model (null for Direct)
    LevelRole role = LevelRole::External;
    int period = 1;            ///< plant steps per decision
    int plans = 0;             ///< plan inputs (actions of the level above)
    int actions = 1;           ///< 1 for level 1 (the force), n_p above
    GaussianNet::Vector input;     ///< input at the last decision
    GaussianNet::Vector nextInput; ///< scratch
    GaussianNet::Vector action;    ///< action in force (applied)
    CartPoleState stateAtDecision;
    double costSum = 0.0;      ///< reinforcement accumulated over the current interval
    int intervalSteps = 0;     ///< plant steps since the last decision
    bool deciding = false;     ///< an interval is open
};

class HierarchicalBac {
public:
    HierarchicalBac(const Config& config, std::uint64_t seed);
    ~HierarchicalBac();
    HierarchicalBac(const HierarchicalBac&) = delete;
    HierarchicalBac& operator=(const HierarchicalBac&) = delete;

    /// One plant step with whatever learning the current phase does.
    const StepInfo& step();
    bool finished() const { return finished_; }
    void run();

    /// Ends the current phase now (as the caller's decision) and starts the next one.
    void advancePhase();

    /// Edits a parameter of the running experiment (throws ConfigError for a bad key or value).
    /// Returns false when the key applies only on reset (the edit is then kept in config() for
    /// the caller to rebuild with, but the running experiment is unchanged).
    bool setParameter(const std::string& key, const std::string& value);

    int phaseIndex() const { return phase_; }
    const std::vector<Phase>& phases() const { return phases_; }
    const Phase& currentPhase() const { return phases_[static_cast<std::size_t>(phase_)]; }

    int levelCount() const { return static_cast<int>(levels_.size()); }
    Level& level(int i) { return levels_[static_cast<std::size_t>(i)]; }
    const Level& level(int i) const { return levels_[static_cast<std::size_t>(i)]; }
    const CartPole& plant() const { return plant_; }
    const CartPoleState& state() const { return state_; }
    const Config& config() const { return config_; }
    /// The configuration with every edit, including those that apply on reset.
    const Config& configForReset() const { return pendingReset_ ? *pendingReset_ : config_; }
    int stepInTrial() const { return stepInTrial_; }
    std::int64_t totalSteps() const { return totalSteps_; }
    int totalTrials() const { return totalTrials_; }
    const std::vector<int>& trialSteps() const { return trialSteps_; }
    const std::vector<int>& trialPhases() const { return trialPhase_; }
    const std::vector<double>& trialDeltas() const { return trialDelta_; }

    /// The plan in force for level `i` as the quantity it asks for (rad for track_theta, m/s
    /// for track_x_dot); 0 for the top level.
    double planTarget(int i) const;
    /// Mean |delta_i| of level 1 over the current trial so far (NaN when not measured).
    double currentDelta(int component) const;
    /// Exploration bonus for level 1 at a state, and the visit count it adds.
    double explorationBonus(const CartPoleState& s);
    /// Per-step cost of level i's role at a state (eq. 22 or eq. 40).
    double roleCost(int i, const CartPoleState& s) const;

    ExperimentResult result() const;
    void scale(const CartPoleState& s, GaussianNet::Vector& out) const;

private:
    friend struct AgentCodec; // agent files (AgentFile.cpp)
    struct ModelSample {
        GaussianNet::Vector s, y, delta;
    };

    void buildPhases();
    void startPhase();
    void endPhase(const std::string& endedBy, bool success);
    void startTrial();
    void decide(int i);
    void closeInterval(int i, bool failedForLevel, bool truncated);
    void endTrial(bool poleFailed, bool cartFailed);
    void addModelSample(int i);
    bool modelPhaseDone();
    double validationError(int i);

    Config config_;
    std::optional<Config> pendingReset_;
    std::uint64_t seed_;
    CartPole plant_;
    std::vector<Level> levels_;
    std::vector<Phase> phases_;
    int phase_ = 0;
    Rng initRng_, noiseRng_, startRng_, planRng_, modelRng_;
    CartPoleState state_;
    StepInfo info_;
    int stepInTrial_ = 0;
    std::int64_t totalSteps_ = 0;
    int totalTrials_ = 0;
    bool finished_ = false;
    bool success_ = false;
    std::int64_t stepsBeforeTrial_ = 0;  ///< all phases' steps before the current trial
    std::int64_t phaseStepsBeforeTrial_ = 0;

    // Model phases
    std::vector<ModelSample> train_, validation_;
    std::int64_t samplesSinceCheck_ = 0;
    double bestValidation_ = 0.0;
    int stalledChecks_ = 0;
    double targetVariance_ = 1.0;

    // Control phase of a lower level: tracking and induction statistics
    double trackSq_ = 0.0;
    GaussianNet::Vector deltaSum_;
    int deltaCount_ = 0;
    std::vector<int> visits_; ///< exploration counts over the (x, x_dot) grid
    std::vector<int> trialPhase_;
    std::vector<double> trialDelta_;
    int trackedInRow_ = 0;
    std::vector<int> trialSteps_;
};

/// Runs an experiment of any number of levels to the end (single level: Experiment).
ExperimentResult runAnyExperiment(const Config& config, std::uint64_t seed);

} // namespace hbac
