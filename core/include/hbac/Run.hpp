#pragma once
// One run of any experiment, whatever its number of levels: the interface through which the
// trainer, agent files, the network inspector, sweeps and the window drive and read a run.
// HierarchicalBac, the one engine, implements it for one level (Table 1) and for more (Sec. 4).
//
// A run is a sequence of phases (a single level has one, "learning"); each level is a BAC that
// decides every `period` plant steps. Its whole state is a value: saveState() gives it as JSON
// and restoreState() puts it back, after which the run goes on exactly as if it had not stopped.

#include "hbac/Names.hpp"

#include "hbac/Bac.hpp"
#include "hbac/CartPole.hpp"
#include "hbac/FieldTags.hpp"
#include "hbac/Config.hpp"
#include "hbac/GaussianNet.hpp"
#include "hbac/Records.hpp"
#include "hbac/RunSpec.hpp"

#include <nlohmann/json_fwd.hpp>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace hbac {

/// What a level does while a phase runs, decided in one place (conductOf):
/// - Learn: acts exploring and learns at the end of each of its intervals;
/// - Act: its noise-free policy, not learning (a frozen level, or phases.top_policy = frozen);
/// - Zero: its action held at 0 (phases.zero_level, or phases.top_policy = zero);
/// - RandomPlan: each plan component uniform in [-phases.plan_range, phases.plan_range] (the
///   levels above the learning one, or phases.top_policy = random for the top of several levels);
/// - RandomForce: a single level's random forces, uniform in [-1, 1] (top_policy = random);
/// - ModelProbe: a model phase's random actions in [-model.random_action, model.random_action],
///   whose outcomes are the model's samples.
enum class Conduct { Learn, Act, Zero, RandomPlan, RandomForce, ModelProbe };

/// What of a level changes as it runs, its BAC apart.
struct LevelProgress {
    GaussianNet::Vector input;     ///< input at the last decision
    GaussianNet::Vector action;    ///< action in force (applied)
    CartPoleState stateAtDecision;
    double costSum = 0.0;      ///< reinforcement accumulated over the current interval
    int intervalSteps = 0;     ///< plant steps since the last decision
    bool deciding = false;     ///< an interval is open
};

/// One level of the stack: what it is (its spec, as the run's RunSpec has it), its BAC and what
/// changes as it runs.
struct Level : LevelSpec, LevelProgress {
    std::unique_ptr<Bac> bac;
    Conduct conduct = Conduct::Learn; ///< in the phase under way (conductOf), not state: the phase decides it
    GaussianNet::Vector nextInput; ///< scratch

    /// The Indirect form's model network (null for the Direct form).
    ModelNet* model() { return bac->modelNetwork(); }
    const ModelNet* model() const { return bac->modelNetwork(); }

    struct State : LevelProgress {
        Bac::State bac;
        /// Where the state belongs: its level (1-based, from the plant up) and role ("external",
        /// "track_theta", ...); 0 and empty in files before format 4, which did not state them.
        int number = 0;
        std::string role;
        template <class S, class F>
        static void fields(S& s, F&& f)
        {
            f("bac", s.bac);
            f("input", s.input);
            f("action", s.action);
            f("state_at_decision", s.stateAtDecision);
            f("cost_sum", s.costSum);
            f("interval_steps", s.intervalSteps, fields::Range{0, 2e9});
            f("deciding", s.deciding);
            f("level", s.number, fields::Range{1, 64}, fields::Optional{});
            f("role", s.role, fields::Optional{});
        }
    };
    State state() const;
    /// Throws StateError naming the field that does not fit the level.
    void setState(const State& s);
};

/// By its field list.
void to_json(nlohmann::json& j, const Level::State& s);
void from_json(const nlohmann::json& j, Level::State& s);

class Run {
public:
    virtual ~Run() = default;

    /// One plant step with whatever learning the current phase does. Not once finished().
    virtual const StepInfo& step() = 0;
    virtual bool finished() const = 0;
    /// Runs until finished().
    void run();
    /// Runs what is left of the model's pretraining (pretrainingLeft() steps).
    void finishPretraining();

    /// Ends the current phase now (as the caller's decision) and starts the next one; false when
    /// the run has no phase to advance to (finished, or a single level).
    virtual bool advancePhase() = 0;

    /// Edits a parameter of the running experiment (throws ConfigError for a bad key or value).
    /// Returns false when the key applies only on reset (the edit is then kept in
    /// configForReset() for the caller to rebuild with, and the running experiment is unchanged).
    virtual bool setParameter(const std::string& key, const std::string& value) = 0;

    virtual const Config& config() const = 0;
    /// The configuration with every edit, including those that apply on reset.
    virtual const Config& configForReset() const = 0;
    virtual std::uint64_t seed() const = 0;
    virtual const CartPole& plant() const = 0;
    /// The plant state after the last step.
    virtual const CartPoleState& state() const = 0;

    /// What the run is: its levels and phases, decided when it was built.
    virtual const RunSpec& spec() const = 0;
    virtual int levelCount() const = 0;
    virtual Level& level(int i) = 0;
    virtual const Level& level(int i) const = 0;
    /// Whether level i's model was trained before the first trial (not in a phase of its own).
    virtual bool modelPretrained(int i) const = 0;
    /// Steps of that pretraining still to run before the first control step (step() runs them
    /// first, one at a time; they are not counted as control steps).
    virtual std::int64_t pretrainingLeft() const { return 0; }

    virtual const std::vector<Phase>& phases() const = 0;
    virtual int phaseIndex() const = 0;
    const Phase& currentPhase() const { return phases()[static_cast<std::size_t>(phaseIndex())]; }

    virtual int stepInTrial() const = 0;
    virtual std::int64_t totalSteps() const = 0;
    /// Finished trials, all phases; the per-trial records below have this many entries
    /// (trialDeltas() has plans of level 1 per trial).
    virtual int totalTrials() const = 0;
    virtual const std::vector<int>& trialSteps() const = 0;
    virtual const std::vector<int>& trialPhases() const = 0;
    virtual const std::vector<double>& trialDeltas() const = 0;
    /// One per trial for a hierarchy: level 1's response diversity at the trial's end (NaN with a
    /// plan of one component); empty for a single level.
    virtual const std::vector<double>& trialDiversities() const = 0;
    /// The network input of level i (0-based) at a plant state, scaled: the state variables the
    /// level sees (LevelSpec::sees), the others 0.
    virtual void scaleForLevel(int i, const CartPoleState& s, GaussianNet::Vector& out) const;

    /// The plan in force for level i as the quantity it asks for (rad for track_theta, m/s for
    /// track_x_dot); 0 for the top level.
    virtual double planTarget(int i) const = 0;
    /// Mean |delta_i| of level 1 over the current trial so far (NaN when not measured).
    virtual double currentDelta(int component) const = 0;

    virtual ExperimentResult result() const = 0;
    /// Set once a step or a trial's end found a non-finite number (the run is then finished,
    /// unsuccessful, its phases "diverged").
    virtual const std::optional<Divergence>& divergence() const = 0;

    /// The whole state, as JSON (the engine part of an agent file).
    virtual nlohmann::json saveState() const = 0;
    /// Puts a state from saveState() back (of a run built from the same configuration and seed).
    /// Throws StateError naming the field that is wrong or inconsistent; the run is then unusable.
    virtual void restoreState(const nlohmann::json& j) = 0;
};

/// Level i's conduct among n levels while `phase` runs; with no phase, when the trained policy
/// is judged: nothing explores or learns, and a level held as a control acts as it ran.
Conduct conductOf(const Config& c, int n, const Phase* phase, int i);

/// Each component of `out` uniform in [-range, range], drawn in order from `rng`.
void drawUniform(Rng& rng, double range, GaussianNet::Vector& out);

/// The frozen, noise-free policy of a run's levels from several random starts.
struct PolicyEvaluation {
    int starts = 0;
    int balanced = 0;            ///< starts that lasted every step asked for
    double meanSteps = 0.0;      ///< steps lasted, mean over the starts
    double meanAbsX = 0.0;       ///< [m], over every step of every start
    double meanAbsThetaDeg = 0.0; ///< [deg], over every step of every start
};

/// One start of the frozen policy: the steps it lasted (at most those asked for) and the sums of
/// |x| [m] and |theta| [deg] over them.
struct PolicyRollout {
    int steps = 0;
    bool failed = false;
    double sumAbsX = 0.0;
    double sumAbsThetaDeg = 0.0;
};

/// Runs the policy of `run` (every level noise-free, not learning; a level above the first decides
/// every its-period steps) from `start` for at most `steps` steps. `rng` draws what a level held
/// as a random control gives. The run is only read: its levels' policies are computed in the
/// rollout's own buffers (Bac::policy), so the run goes on exactly as if it had not been judged.
PolicyRollout rollOutPolicy(const Run& run, CartPoleState start, int steps, Rng& rng);

/// Runs the policy of `run` (every level noise-free, not learning; a level above the first decides
/// every its-period steps, as in training) from `starts` starts drawn from the run's start
/// distribution, each for at most `steps` steps. Its own generator (from `seed`) draws the starts;
/// the run is only read.
PolicyEvaluation evaluatePolicy(const Run& run, int starts, int steps, std::uint64_t seed);

/// Whether a trial of experiment.success_steps ends `run` with success: always for the paper's
/// criterion; for experiment.success = policy, when the frozen policy then balances from
/// kPolicyBalanced of kPolicyStarts starts (drawn from the run's seed and `trial`).
bool longTrialSucceeds(const Run& run, std::uint64_t trial);

/// A run of `config`, of any number of levels. With `restoring` the work that only a fresh start
/// needs is skipped (a single level's model pretraining), for a run whose state is about to be
/// restored.
std::unique_ptr<Run> makeRun(const Config& config, std::uint64_t seed, bool restoring = false);

/// Runs an experiment of any number of levels to the end.
ExperimentResult runAnyExperiment(const Config& config, std::uint64_t seed);

} // namespace hbac
