#pragma once
// What the grid sweep (GridSweep.cpp) and the merge of its shards (SweepMerge.cpp) share.

#include <nlohmann/json.hpp>

#include <string>
#include <utility>
#include <vector>

namespace hbac::sweepdetail {

/// 64-bit FNV-1a of the configuration's compact JSON (keys sorted), as 16 hex digits: what a
/// sweep's output and merge call its `config_hash`.
std::string configHash(const nlohmann::json& config);

/// The summary of a cell from its runs (JSON objects, in seed order). Everything in it follows
/// from the runs alone, so a merge that re-summarizes the shards' runs gives it exactly.
nlohmann::json summarize(const nlohmann::json& runs);

/// The sweep's JSON from every cell's runs; one cell without a grid keeps the plain layout.
nlohmann::json assemble(const nlohmann::json& spec,
                        const std::vector<std::vector<std::pair<std::string, std::string>>>& cells,
                        const std::vector<nlohmann::json>& runsPerCell);

} // namespace hbac::sweepdetail
