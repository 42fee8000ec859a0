#pragma once
// `hbac-cli train --plot FILE`: the steps-per-trial plot of a finished run (and, when the run
// measured response induction, the delta_i plot beside it as FILE-delta.EXT), drawn with the
// workbench's own plot widget on the offscreen platform when there is no display.

#include "hbac/Experiment.hpp"

#include <string>

/// Writes the plot(s); returns an empty string or the problem.
std::string plotResult(const hbac::ExperimentResult& r, const std::string& path, int width, int height);
