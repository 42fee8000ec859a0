#pragma once
// A parameter edited while a run goes on (Run::setParameter): the one rule both engines follow.

#include "hbac/Config.hpp"

#include <optional>
#include <string>

namespace hbac {

/// Applies `key` = `value` to a running configuration. A key that applies live changes `config`
/// (and the pending configuration for the next reset, when there is one) and the function
/// returns true: the engine then takes the new values. A key that applies on reset changes only
/// `pendingReset` (made from `config` at the first such edit, so that every edit is kept) and
/// the function returns false. A bad key or value throws ConfigError and changes nothing.
bool applyEdit(Config& config, std::optional<Config>& pendingReset, const std::string& key, const std::string& value);

} // namespace hbac
