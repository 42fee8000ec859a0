#pragma once
// Every parameter of an experiment, with its default. Presets (JSON files in presets/) override
// any subset by key; `hbac-cli train --set key=value` overrides one by its dotted path. The table
// returned by parameterTable() is the single source of truth for keys, units, ranges and
// documentation: it validates presets, parses --set, and generates docs/preset-reference.md.
//
// Sign convention (stated once, here): the reinforcement r of eq. 22 grows with the distance from
// the centre, so it is a *cost*. The critic output p predicts the discounted sum of future costs
// (eq. 10) and the action network is trained to *decrease* it ("increase p" in the paper is read as
// "improve p").

#include "hbac/Names.hpp"

#include "hbac/CartPole.hpp"
#include "hbac/GaussianNet.hpp"
#include "hbac/ResponseInduction.hpp"

#include <nlohmann/json_fwd.hpp>

#include <array>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace hbac {

enum class Architecture { Indirect, Direct };
HBAC_NAMES(Architecture, {Architecture::Indirect, "indirect"}, {Architecture::Direct, "direct"});
enum class ReinforcementKind { Distance, Failure };
HBAC_NAMES(ReinforcementKind, {ReinforcementKind::Distance, "distance"}, {ReinforcementKind::Failure, "failure"});
/// What a level's reinforcement is (Sec. 4): the external one, or an explicit role set by the
/// plan of the level above.
enum class LevelRole { Auto, External, TrackTheta, TrackXDot, Balance };
HBAC_NAMES(LevelRole, {LevelRole::Auto, "auto"}, {LevelRole::External, "external"}, {LevelRole::TrackTheta, "track_theta"},
           {LevelRole::TrackXDot, "track_x_dot"}, {LevelRole::Balance, "balance"});
enum class CartLimit { Failure, Truncation };
HBAC_NAMES(CartLimit, {CartLimit::Failure, "failure"}, {CartLimit::Truncation, "truncation"});
/// How the low level's role is chosen: as each level's bac.role says (explicit), or from the
/// time constants of the plant's state variables (auto, Sec. 6: hbac/Roles.hpp).
enum class RoleChoice { Explicit, Auto };
HBAC_NAMES(RoleChoice, {RoleChoice::Explicit, "explicit"}, {RoleChoice::Auto, "auto"});
/// The critic's target when a trial fails: the cost of staying at the failing state forever
/// (the default), the failing step's cost alone (the trial treated as ending there), or 0.
enum class FailureTarget { Forever, Cost, Zero };
HBAC_NAMES(FailureTarget, {FailureTarget::Forever, "forever"}, {FailureTarget::Cost, "cost"}, {FailureTarget::Zero, "zero"});
enum class PhaseSwitching { Auto, Budget };
HBAC_NAMES(PhaseSwitching, {PhaseSwitching::Auto, "auto"}, {PhaseSwitching::Budget, "budget"});
/// What the top level does in its control phase: learn, or a control for it (a plan of 0, its
/// initial network frozen and noise-free, uniform random plans).
enum class TopPolicy { Learn, Zero, Frozen, Random };
HBAC_NAMES(TopPolicy, {TopPolicy::Learn, "learn"}, {TopPolicy::Zero, "zero"}, {TopPolicy::Frozen, "frozen"},
           {TopPolicy::Random, "random"});
/// What ends a run with success: one trial of experiment.success_steps (the paper's), or that
/// trial and then the frozen policy balancing from at least kPolicyBalanced of kPolicyStarts
/// random starts for as long.
enum class SuccessCriterion { Trial, Policy };
HBAC_NAMES(SuccessCriterion, {SuccessCriterion::Trial, "trial"}, {SuccessCriterion::Policy, "policy"});
inline constexpr int kPolicyStarts = 10;
inline constexpr int kPolicyBalanced = 9;

/// Eq. 22 or the failure-driven alternative.
struct ReinforcementParams {
    ReinforcementKind kind = ReinforcementKind::Distance;
    double theta_range_deg = 12.0; ///< theta_r of eq. 22 [deg]
    double x_range = 2.4;          ///< x_r of eq. 22 [m]
};

/// Scales that bring the plant state to network inputs of order one.
struct InputScaling {
    double x = 2.4;
    double x_dot = 1.5;
    double theta_deg = 12.0;
    double theta_dot = 1.5;
};

struct NetParams {
    int hidden = 7;
    double learning_rate = 0.01;
    double momentum = 0.5;
    NetInit init{};
};

struct ModelParams {
    NetParams net{7, 0.1, 0.5, {}};
    double output_scale = 2.0;  ///< k_m of eq. 19
    int train_steps = 1000;     ///< plant time steps of random actions used to train the model
    int epochs = 30;            ///< passes over those samples
    double random_action = 1.0; ///< random actions are uniform in [-a, a]
    int replay_updates = 10;    ///< hierarchy model phases: updates per new sample
};

struct BacParams {
    LevelRole role = LevelRole::Auto;
    double gamma = 0.95;        ///< discount factor of eq. 10
    double noise = 0.2;         ///< std. dev. of the Gaussian noise added to the action
    int noise_hold = 1;         ///< one noise draw held for this many exploring steps
    FailureTarget failure_target = FailureTarget::Forever;
    double failure_value = 1.0; ///< Forever: p after failure = failure_value * max(r, 1) / (1 - gamma)
 double saturation_penalty = 10.0; ///< k of the penalty k/2 |a - clip(a)|^2 on the action
    NetParams action{7, 0.01, 0.2, {0.5, 1.0, 0.1}};
    NetParams critic{7, 0.02, 0.2, {3.0, 1.0, 0.1}};
    ModelParams model{};
};

/// Defaults for a level above the lowest: it steps every N plant steps, so it discounts faster
/// per step of its own, and its model learns from random plans over a longer phase.
inline BacParams upperLevelDefaults()
{
    BacParams p;
    p.gamma = 0.9;
    p.noise = 0.1;
    p.action.learning_rate = 0.1;
    p.critic.learning_rate = 0.06;
    p.model.train_steps = 150000;
    p.model.random_action = 0.7;
    return p;
}

/// Start of each trial: each state variable uniform in [-a, a].
struct StartParams {
    double x = 0.5;
    double x_dot = 0.1;
    double theta_deg = 3.0;
    double theta_dot = 0.1;
};

/// The most levels a hierarchy may have.
inline constexpr int kMaxLevels = 6;

/// The hierarchy of Sec. 4.
struct HierarchyParams {
    int levels = 1;              ///< 1: single-level BAC (Table 1); 2: two-level BAC (Table 2)
    /// periods[k]: steps of level k+1 per step of level k+2 (1-based levels); periods[0] is the
    /// paper's N, and an entry of 0 above it takes periods[0].
    std::array<int, kMaxLevels - 1> periods{40, 0, 0, 0, 0};
    int plans = 1;               ///< n_p: components of a plan
    double plan_angle_deg = 4.0; ///< theta_plan for Y = 1 (role track_theta)
    double plan_speed = 0.5;     ///< cart velocity for Y = 1 (role track_x_dot)
    CartLimit cart_limit = CartLimit::Truncation;
    RoleChoice roles = RoleChoice::Explicit;
};

/// Phases I-IV (Sec. 4) and how they end.
struct PhaseParams {
    PhaseSwitching switching = PhaseSwitching::Auto;
    int model_check_steps = 200;
    int model_patience = 3;
    double model_min_improvement = 0.05;
    int model_validation_samples = 300;
    int control_budget_trials = 900;
    int control_budget_steps = 2000000;
    double track_tolerance = 0.5;
    int track_min_steps = 200;
    int track_trials = 10;
    double plan_range = 1.0;
    int top_max_trials = 1000;
    TopPolicy top_policy = TopPolicy::Learn;
    /// A control for a middle level: level k (1-based, below the top) sends a plan of exactly 0
    /// throughout the top level's control phase; 0: none.
    int zero_level = 0;
};

/// Response Induction learning (Sec. 5) for level 1.
struct RiParams {
    InductionParams induction{};
    double exploration = 0.0;   ///< weight of the state-space exploration bonus in level 1's cost
    int exploration_cells = 8;  ///< cells per axis of the (x, x_dot) grid that counts visits
    double induced_delta = 0.1; ///< auto: phase II needs mean |delta_i| of at least this
};

struct ExperimentParams {
    int max_trials = 1200;      ///< trial limit (1,200 Indirect, 3,000 Direct in Table 1)
    int success_steps = 20000;  ///< a trial of this many control steps is a success
    /// A single level: the run ends (without success) once its plant steps, model pretraining
    /// included, reach this many; 0: no limit (sweep --control flat gives the hierarchy's budget).
    int max_steps = 0;
    SuccessCriterion success = SuccessCriterion::Trial;
    std::int64_t seed = 1;      ///< default seed when none is given on the command line
};

/// What a lesson says during one phase of its run (presets/lessons/): what to watch, the
/// equation at work, and what to try next. Plain text; the workbench shows it beside the run.
struct LessonStep {
    std::string phase; ///< the phase's name: "learning" (single level) or "I", "II", ...
    std::string watch;
    std::string equation;
    std::string next;
};

/// A preset's optional "lesson": {"title": ..., "steps": [{"phase", "watch", "equation",
/// "try"}, ...]}. The engine ignores it.
struct Lesson {
    std::string title;
    std::vector<LessonStep> steps;
    bool empty() const { return title.empty() && steps.empty(); }
    /// The step for a phase, or nullptr.
    const LessonStep* forPhase(const std::string& phase) const;
};

/// Each level's BAC parameters: level 1's defaults, then upperLevelDefaults() above it.
inline std::array<BacParams, kMaxLevels> defaultLevels()
{
    std::array<BacParams, kMaxLevels> l;
    for (std::size_t i = 1; i < l.size(); ++i)
        l[i] = upperLevelDefaults();
    return l;
}

struct Config {
    std::string description;
    Lesson lesson;
    Architecture architecture = Architecture::Indirect;
    CartPoleParams plant{};
    ReinforcementParams reinforcement{};
    InputScaling inputs{};
    /// levels[0] is level 1 (the only level of a single-level BAC); keys levels[i].*, with the
    /// aliases bac.*, bac2.* and bac3.* for the first three (canonicalKey).
    std::array<BacParams, kMaxLevels> levels = defaultLevels();
    HierarchyParams hierarchy{};
    PhaseParams phases{};
    RiParams ri{};
    StartParams start{};
    ExperimentParams experiment{};
};

/// A preset or parameter problem, with a message naming the key and what is valid.
class ConfigError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// One documented parameter.
struct ParamInfo {
    enum class Type { Real, Integer, Choice, Text };
    std::string key;  ///< dotted path, e.g. "plant.servo_rate_hz"
    Type type;
    std::string unit;
    double min = 0.0; ///< for Real and Integer
    double max = 0.0;
    std::vector<std::string> choices; ///< for Choice
    std::string doc;
    std::function<nlohmann::json(const Config&)> get;
    std::function<void(Config&, const nlohmann::json&)> set; // value already validated
    /// Whether an edit applies to a running experiment at the next step boundary; false for what
    /// shapes what was built (network sizes, the architecture and the hierarchy, initial weights,
    /// roles, seeds), which applies on reset. The one place that says so: appliesLive, the engines,
    /// the preset reference and the workbench all read it.
    bool live = true;
    /// What the workbench calls it ("Discount γ"); empty: words made from the key.
    std::string label{};
    /// Whether the workbench's Parameters dock shows it for a configuration (empty: never). The
    /// dock groups it by its key's prefix (the plant, each level, Response Induction, ...).
    std::function<bool(const Config&)> inPanel{};
};

/// The BAC parameters of level i (0-based).
const BacParams& levelParams(const Config& c, int i);
/// Steps of level i-1 per step of level i (0-based, i >= 1): hierarchy.periods[i-1], an entry of
/// 0 taking periods[0].
int levelPeriod(const HierarchyParams& h, int i);

/// The table's spelling of a key. The keys of formats 1-4 are aliases: bac.*, bac2.* and bac3.*
/// are levels[0].*, levels[1].* and levels[2].*; hierarchy.period and hierarchy.period3 are
/// hierarchy.periods[0] and hierarchy.periods[1]. Any other key is returned as it is.
std::string canonicalKey(const std::string& key);
/// The alias of formats 1-4 for a canonical key, or the key itself when it has none.
std::string legacyKey(const std::string& key);
/// The level (0-based) of a key levels[i].*, or -1 for a key that belongs to no level.
int levelOfKey(const std::string& key);
/// A level's key as the lists of keys name it once for every level, "levels[i].gamma" for
/// "levels[2].gamma"; any other key as it is.
std::string everyLevelKey(const std::string& key);
/// The JSON pointer of a key: "levels[1].gamma" is "/levels/1/gamma".
std::string parameterPointer(const std::string& key);
/// The leaves of a preset or configuration object (nested objects, arrays for levels and
/// periods, or dotted keys), each under its canonical key, in the order given. Throws
/// ConfigError for a lesson-free value that is not an object.
std::vector<std::pair<std::string, nlohmann::json>> configLeaves(const nlohmann::json& j);

const std::vector<ParamInfo>& parameterTable();
/// The keys of one level as the preset reference documents them, once for every level:
/// levels[i].*, reading and writing level 1.
const std::vector<ParamInfo>& levelReferenceRows();
const ParamInfo* findParameter(const std::string& key);

/// Applies a JSON object (nested objects or dotted keys) on top of `base`. Throws ConfigError.
Config configFromJson(const nlohmann::json& j, Config base = {});
/// Reads a preset file. Throws ConfigError naming the file and the problem.
Config loadPreset(const std::string& path);
/// Sets one key from its text form (as given to --set). Throws ConfigError.
void setParameter(Config& c, const std::string& key, const std::string& value);
/// Sets a key from "key=value". Throws ConfigError (also when the text is not of that form).
void applyAssignment(Config& c, const std::string& assignment);

/// The folder of the bundled presets for a program in `exeDir`: $HBAC_PRESETS when set, else the
/// first folder found of <exeDir>/../share/hbac-workbench/presets (installed),
/// <exeDir>/../../presets (the build tree) and <exeDir>/../presets, else `fallback`.
std::string findPresetsDirectory(const std::string& exeDir, const std::string& fallback);
/// `name` when it is a file, else the bundled preset <dir>/<name>, ".json" added when missing
/// (whether or not that exists).
std::string bundledPresetPath(const std::string& name, const std::string& dir);
/// Every parameter as a nested JSON object (round-trips through configFromJson).
nlohmann::json configToJson(const Config& c);
/// ParamInfo::live of this key (false for a key that is not in the table).
bool appliesLive(const std::string& key);

/// Checks cross-key constraints that single ranges cannot express. Throws ConfigError.
void validate(const Config& c);

/// The preset reference in Markdown (docs/preset-reference.md is generated from this).
std::string presetReferenceMarkdown();


} // namespace hbac
