#pragma once
// Runs one experiment per seed on a pool of threads. Each experiment owns all of its state and
// its generators, so the results do not depend on the number of threads or on scheduling.

#include "hbac/Config.hpp"
#include "hbac/Experiment.hpp"

#include <nlohmann/json_fwd.hpp>

#include <cstdint>
#include <functional>
#include <vector>

namespace hbac {

struct SweepResult {
    std::vector<ExperimentResult> runs; ///< in seed order
    int successes() const;
    double meanTrialsToSuccess() const; ///< NaN when there is no success
    double meanStepsToSuccess() const;
};

SweepResult runSweep(const Config& config, const std::vector<std::uint64_t>& seeds, int jobs);

/// Calls task(i) for every i in [0, n) on up to `jobs` threads (this one included), each index
/// exactly once; returns when all are done.
void parallelFor(std::size_t n, int jobs, const std::function<void(std::size_t)>& task);

/// The JSON printed by `hbac-cli sweep` (runs without their per-trial lengths).
nlohmann::json sweepToJson(const SweepResult& s, const std::string& preset, double wallSeconds);

} // namespace hbac
