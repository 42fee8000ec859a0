#pragma once
// Runs one experiment per seed on a pool of threads. Each experiment owns all of its state and
// its generators, so the results do not depend on the number of threads or on scheduling.

#include "hbac/Config.hpp"
#include "hbac/Experiment.hpp"

#include <nlohmann/json_fwd.hpp>

#include <cstdint>
#include <vector>

namespace hbac {

struct SweepResult {
    std::vector<ExperimentResult> runs; ///< in seed order
    int successes() const;
    double meanTrialsToSuccess() const; ///< NaN when there is no success
    double meanStepsToSuccess() const;
};

SweepResult runSweep(const Config& config, const std::vector<std::uint64_t>& seeds, int jobs);

/// The JSON printed by `hbac-cli sweep` (runs without their per-trial lengths).
nlohmann::json sweepToJson(const SweepResult& s, const std::string& preset, double wallSeconds);

} // namespace hbac
