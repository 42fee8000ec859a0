#pragma once
// Sweeps over seeds and a grid of parameter values, in shards that separate machines can run:
// the work is the list of (grid cell, seed) pairs in a fixed order, shard I of N takes every Nth
// pair starting at I - 1, and merging the shards' outputs gives exactly the unsharded result.

#include "hbac/Config.hpp"
#include "hbac/Records.hpp"

#include <nlohmann/json_fwd.hpp>

#include <atomic>
#include <mutex>
#include <cstdint>
#include <string>
#include <vector>

namespace hbac {

struct GridAxis {
    std::string key;
    std::vector<std::string> values;
};

/// The most experiments (grid cells x seeds) one sweep runs, all shards together: about 2 kB of
/// results each, so a sweep's output stays within a few GB.
inline constexpr long long kMaxSweepExperiments = 1'000'000;

struct GridSweepSpec {
    std::string preset;                 ///< path, as given
    Config base;
    std::vector<GridAxis> grid;         ///< empty: one cell, the preset itself
    std::uint64_t firstSeed = 1, lastSeed = 1;
    int shardIndex = 1, shardCount = 1; ///< 1-based
    bool curves = false;                ///< keep every run's trial lengths ("trial_steps")
    /// Controls run beside every seed (sweep --control NAME, see controlConfig), in this order;
    /// each run reports each control's outcome and each cell the paired table and test.
    std::vector<std::string> controls;
    /// Every run with plant_steps and plant_steps_to_success (as with controls; a study's runs).
    bool plantSteps = false;
    /// Runs each finished run's frozen policy from this many random starts (0: not at all).
    int evaluateStarts = 0;
};

/// Parses "key=v1,v2,..." (the key and every value are checked against the parameter table).
GridAxis parseGridAxis(const std::string& text);
/// Throws ConfigError when a key is on more than one axis.
void checkGrid(const std::vector<GridAxis>& grid);
/// Every combination of the axes' values, the last axis varying fastest.
std::vector<std::vector<std::pair<std::string, std::string>>> expandGrid(const std::vector<GridAxis>& grid);

/// The controls a run can be put beside (`sweep --control NAME`):
/// - `top`: the top level held at zero (phases.top_policy = zero; one level: its untrained
///   network, frozen);
/// - `induction`: Response Induction switched off (ri.mode = off); with `top` also run, this
///   control runs its own top-level control, and the cell compares the successes that need the
///   top level with induction and without it;
/// - `flat`: Table 1's single-level learner (the defaults of `bac`) on the preset's plant,
///   architecture, reinforcement, inputs, starts and success criterion, with the plant steps of
///   the hierarchy's run on that seed as its budget (experiment.max_steps);
/// - `explore`: `flat` with its exploration noise held for N = hierarchy.periods[0] steps
///   (bac.noise_hold);
/// - `level=K`: level K's plan held at zero (K = hierarchy.levels: the same as `top`);
/// - `KEY=VALUE` (any other key): the same run with that one parameter changed.
/// Throws ConfigError naming the control and what applies when `name` does not fit `config`.
void checkControl(const Config& config, const std::string& name);
/// The controls `sweep --controls` runs: `top`; `induction` under Response Induction; `flat` and
/// `explore` for a hierarchy.
std::vector<std::string> applicableControls(const Config& config);
/// The controls beside a row of the paper's reproduction (`reproduce`, the Experiments panel):
/// for a hierarchy `top` and `flat`, and `induction` under Response Induction; none for one level.
std::vector<std::string> reproductionControls(const Config& config);
/// The configuration of control `name` beside a run of `config` that used `budget` plant steps.
Config controlConfig(const Config& config, const std::string& name, std::int64_t budget);
/// Plant steps before the successful trial: a hierarchy's steps_to_success, a single level's
/// with its model's pretraining samples added (what a step budget counts).
std::int64_t plantStepsToSuccess(const ExperimentResult& r, const Config& config);

/// The paired table of two outcomes over the same seeds: treatment, control, both,
/// treatment_only, control_only, neither, and McNemar's exact p.
nlohmann::json pairedTable(const std::vector<bool>& treatment, const std::vector<bool>& control);

/// Shared with a caller on another thread: progress, and a request to stop.
struct SweepControl {
    std::atomic<bool> cancel{false};  ///< set to stop: running experiments stop within ~4,096 steps
    std::atomic<int> finished{0};     ///< experiments finished so far
    std::atomic<int> total{0};        ///< experiments in this shard
    /// An experiment as it finishes, for a caller that shows results before the sweep ends
    /// (the workbench's heatmap fills in cell by cell).
    struct Finished {
        std::size_t cell = 0;         ///< index into expandGrid(spec.grid)
        std::uint64_t seed = 0;
        bool success = false;
        double trialsToSuccess = 0.0; ///< as the summary's mean_trials_to_success counts them
    };
    /// Takes the experiments finished since the last call, in the order they finished.
    std::vector<Finished> takeFinished();
    void recordFinished(const Finished& f);

private:
    std::mutex finishedLock_;
    std::vector<Finished> finished_;
};

/// Runs this shard's experiments on `jobs` threads and returns the sweep's JSON (see "What a
/// sweep prints" in docs/results.md): the summary of each cell (successes with their 95 % Wilson
/// interval; mean, median and standard deviation of the trials and steps to success; phase means)
/// and its runs. Deterministic for any `jobs`.
/// Cancelled through `control`, it returns the experiments that finished (a cell's runs keep
/// seed order) and "cancelled": true.
nlohmann::json runGridSweep(const GridSweepSpec& spec, int jobs, SweepControl* control = nullptr);

/// Combines the outputs of the shards 1..N of one sweep into the unsharded output.
/// Throws std::runtime_error naming the problem (different sweeps, a missing or repeated shard).
/// Checks every shard (the sweep-result layout, one sweep's preset, seeds and grid in each, every
/// (cell, seed) exactly once, numbers finite and in range) and merges them, summarizing every
/// cell again from its runs (a summary a shard states, its paired tables included, must be
/// what its runs give, or the shard is refused); `names` (the files)
/// name the shard in errors. Throws std::runtime_error naming the shard and the field.
nlohmann::json mergeSweeps(const std::vector<nlohmann::json>& shards, const std::vector<std::string>& names = {});

} // namespace hbac
