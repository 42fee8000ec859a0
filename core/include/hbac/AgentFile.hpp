#pragma once
// Agent files: a trained agent — every network of every level (weights and momentum terms), the
// phase and what is frozen, all parameters, the random-number state, the trial and step counters
// and the metric history — in one versioned JSON file. Loading it and continuing gives, bit for
// bit, the agent and metrics that running on without the save would have given.
//
// Loading validates everything (format version, the size of every matrix against the declared
// architecture, finite numbers, parameter ranges, sane sizes) and throws AgentError naming the
// field. Saving is atomic: the file is written beside the target and renamed over it, so a failed
// or interrupted save leaves the previous file intact.

#include "hbac/Trainer.hpp"

#include <nlohmann/json_fwd.hpp>

#include <memory>
#include <stdexcept>
#include <string>

namespace hbac {

/// Format 6: the configuration, every key of it, with the levels as a list (levels[i].*,
/// hierarchy.periods), and the run's State (Run::saveState) in the one engine's layout whatever
/// the number of levels, with each BAC's last input and actions, each level's place and role,
/// the preset's name and (one Indirect level) how far the model's pretraining has run. Read
/// strictly: an unknown key anywhere, a missing configuration key or a seed above 2^53 is
/// refused. Format 1 to 5 files still load (format 2's runs were saved after pretraining; keys
/// added since take their defaults; format 4 names the first three levels bac, bac2 and bac3, and
/// must state every key it had; up to format 5 a single level's state has a layout of its own,
/// read into the engine's, and its errors are named as that layout spells them).
inline constexpr int kAgentFormatVersion = 6;

class AgentError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// The whole agent as JSON.
nlohmann::json agentToJson(const Trainer& t);
/// A trainer restored from JSON. Throws AgentError.
std::unique_ptr<Trainer> agentFromJson(const nlohmann::json& j);

/// Writes the agent atomically. Throws AgentError when the file cannot be written, or when any
/// of its numbers is not finite (a diverged run: the error names the field by its JSON pointer,
/// and nothing is written).
void saveAgent(const Trainer& t, const std::string& path);
/// Reads an agent file. Throws AgentError (not JSON, wrong version, bad field, ...).
std::unique_ptr<Trainer> loadAgent(const std::string& path);


/// Runs the agent frozen (see Trainer::evaluate).
Evaluation evaluateAgent(Trainer& t, int steps, std::uint64_t seed);

} // namespace hbac
