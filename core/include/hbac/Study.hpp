#pragma once
// A study: several learners on one grid of plant settings and one set of seeds, each learner with
// the same total step budget and the same success criterion, so that a cell compares them fairly
// (`hbac-cli study --spec FILE`, docs/results.md "When does the hierarchy pay?").
//
// The spec (JSON):
//   "description": text (optional)
//   "learners":    [{"name": ..., "preset": path relative to the spec's folder, "set": ["KEY=VALUE", ...]}, ...]
//   "grid":        ["KEY=v1,v2,...", ...]   as `sweep --grid`: every combination is a cell
//   "seeds":       [first, last]
//   "success":     "policy" or "trial"     experiment.success of every learner
//   "budget":      plant steps               experiment.max_steps of every learner
//   "controls":    [NAME, ...] (optional)  run beside every learner they apply to (sweep --control)
// Each learner is its preset with its edits, then the study's success criterion and budget, and no
// trial limit of its own (experiment.max_trials and phases.top_max_trials at their largest): a
// learner ends at success or when its budget is spent, or at a budget its preset's phases set.
//
// The work is each learner's grid sweep (hbac/GridSweep.hpp) in the learners' order; shard I of N
// is shard I of N of every one of them, and mergeStudies gives exactly the unsharded result.

#include "hbac/Config.hpp"
#include "hbac/GridSweep.hpp"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace hbac {

struct StudyLearner {
    std::string name;
    std::string preset;            ///< as written in the spec
    std::vector<std::string> set;  ///< as written in the spec
    Config config;                 ///< the preset, its edits, the study's criterion and budget
};

struct StudySpec {
    std::string path;              ///< the spec file, as given
    nlohmann::json source;         ///< the spec as read (kept in the result; shards must agree)
    std::string description;
    std::vector<StudyLearner> learners;
    std::vector<GridAxis> grid;
    std::uint64_t firstSeed = 1, lastSeed = 1;
    SuccessCriterion success = SuccessCriterion::Policy;
    std::int64_t budget = 0;
    std::vector<std::string> controls;
    int shardIndex = 1, shardCount = 1;
};

/// Reads a spec; preset paths are relative to the folder of `path`. Throws ConfigError naming
/// the field ("study 'f.json': learners[2].set[0]: ...").
StudySpec parseStudySpec(const nlohmann::json& j, const std::string& path);
StudySpec loadStudySpec(const std::string& path);

/// The spec cut down to a check that runs in seconds (`study --quick`): the first two seeds, the
/// first and last value of each axis, a budget of at most 20,000 steps.
StudySpec quickStudy(StudySpec spec);

/// Runs this shard of the study on `jobs` threads (deterministic for any `jobs`) and returns its
/// JSON: "study" (the spec as read, with "quick" when cut down), "learners" (each its name,
/// preset, edits and its grid sweep's output, every run with plant_steps and
/// plant_steps_to_success), and "cells" (studySummary).
nlohmann::json runStudy(const StudySpec& spec, int jobs);

/// Per grid cell: its settings; the plant's two time scales and their ratio (estimateRoles at the
/// cell's plant: the pole's time constant and the track's crossing time); per learner its
/// successes of its experiments, the 95 % Wilson interval of the ratio and the median plant steps
/// to success (null with no success), and for every learner after the first its paired table
/// beside the first on the same seeds with McNemar's exact p ("paired"). Computed from the
/// learners' runs alone.
nlohmann::json studySummary(const nlohmann::json& study);

/// Combines the outputs of shards 1..N of one study. Throws std::runtime_error naming the shard
/// and the problem (a different study, a missing or repeated shard, a learner's sweep that does
/// not merge, a summary that is not what the runs give).
nlohmann::json mergeStudies(const std::vector<nlohmann::json>& shards, const std::vector<std::string>& names = {});

/// Whether `j` is a study's output (it has "study" and "learners").
bool isStudyResult(const nlohmann::json& j);

/// One row per (cell, learner): the cell's settings, tau_fast_s, tau_slow_s, ratio, learner,
/// successes, experiments, ratio_low, ratio_high, median_plant_steps_to_success, only_this,
/// only_first, p (the paired test beside the first learner; empty for the first).
std::string studyCsv(const nlohmann::json& study);

/// The summary as a Markdown table: a row per cell, a column per learner ("s/n, median steps").
std::string studyMarkdown(const nlohmann::json& study);

} // namespace hbac
