#pragma once
// What a run is, as against what it does: its levels, from the plant up, and its phases, in
// order, worked out once from the configuration (specOf) and not changed while the run goes on.
// The engine builds its stack and its phase records from it; a level's learning parameters
// (rates, noise, k1, k2, ...) stay in the Config, where the running engine can take an edit.
//
// Levels are counted from 0 (the plant's level) in code; the window and the files name them
// from 1 ("level 1"), the paper's way.

#include "hbac/Config.hpp"
#include "hbac/Records.hpp"

#include <array>
#include <string>
#include <vector>

namespace hbac {

/// One level of the stack.
struct LevelSpec {
    LevelRole role = LevelRole::External; ///< as it runs: Auto resolved (never Auto here)
    int period = 1;  ///< plant steps per decision: the product of the periods below it
    int plans = 0;   ///< plan inputs (actions of the level above); 0 for the top level
    int actions = 1; ///< 1 for level 1 (the force), hierarchy.plans above
    /// Which state variables (x, x_dot, theta, theta_dot) the level's networks see: all for
    /// level 1, and above it all or, with hierarchy.roles = auto, the slow ones of the
    /// time-constant estimate (the others read 0).
    std::array<bool, 4> sees{true, true, true, true};
};

struct RunSpec {
    std::vector<LevelSpec> levels;
    std::vector<PhaseSpec> phases; ///< PhaseSpec is in Records.hpp, beside the phase record
};

/// The spec of a run of `c` (a valid configuration). One level has one phase, "learning"; more
/// have two phases a level, bottom-up, for the Indirect form (model, then action and critic) and
/// one a level for the Direct form. With hierarchy.roles = auto the low level's role and what the
/// levels above see come from the time-constant estimate (Roles.hpp), on its fixed data seed.
RunSpec specOf(const Config& c);

} // namespace hbac
