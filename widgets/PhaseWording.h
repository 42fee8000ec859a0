#pragma once
// What the Phases dock says of a phase: what learns in it, and what ends it. The engine records
// phases (hbac::Phase); the wording is the window's.

#include "hbac/Config.hpp"
#include "hbac/Records.hpp"

#include <QString>

#include <vector>

/// What learns in phase `p` of a run of `c` whose levels (from 0) have `roles`.
QString phaseDescription(const hbac::Config& c, const std::vector<hbac::LevelRole>& roles, const hbac::Phase& p);

/// What ends phase `p` of a run of `c` with `levels` levels.
QString phaseCriterion(const hbac::Config& c, int levels, const hbac::Phase& p);
