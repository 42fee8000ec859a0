#pragma once
// `hbac-cli train --plot FILE`: the steps-per-trial plot of a finished run (and, when the run
// measured response induction, the delta_i plot beside it as FILE-delta.EXT), drawn with the
// workbench's own plot widget on the offscreen platform when there is no display.

#include "hbac/Records.hpp"

#include <nlohmann/json_fwd.hpp>

#include <cstdint>
#include <string>
#include <vector>

/// Writes the plot(s); returns an empty string or the problem.
std::string plotResult(const hbac::ExperimentResult& r, const std::string& path, int width, int height);

/// One seed of Figure 5: phase II in bins, each bin's last trial (counted in the phase), its mean
/// |delta_1| and its mean steps per trial.
struct Figure5Series {
    std::uint64_t seed = 0;
    std::vector<double> trials, delta, steps;
};

/// `hbac-cli figure5`: Figure 5's layout, delta_i above steps per trial (log scale) against
/// trials, one line per seed, k1 and the band [k1/2, 3 k1/2] marked; .png, .pdf or .svg.
std::string plotFigure5(const std::vector<Figure5Series>& series, double k1, int bin, const std::string& title,
                        const std::string& path, int width, int height);

/// `hbac-cli study --figure PREFIX`: the study's figure (StudyChart) as PREFIX.png and PREFIX.svg.
std::string plotStudy(const nlohmann::json& study, const std::string& prefix, int width, int height);
