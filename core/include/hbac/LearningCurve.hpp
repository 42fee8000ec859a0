#pragma once
// Learning curves across seeds: for every trial number, the median and the interquartile range of
// the trial lengths of a set of runs. Runs end after different numbers of trials (a run stops at
// its successful trial, or at its trial limit); from its last trial on, a run counts with the
// length of that last trial, so that a run that succeeded keeps counting as a success and the
// band does not narrow to the runs still learning.

#include <cstddef>
#include <vector>

namespace hbac {

struct CurveBand {
    std::vector<double> trial;  ///< 1-based trial numbers (of a bin: its middle trial)
    std::vector<double> median;
    std::vector<double> lower;  ///< first quartile
    std::vector<double> upper;  ///< third quartile
    std::size_t runs = 0;       ///< runs the band is taken over
    int bin = 1;                ///< trials per bin
};

/// Quantile q in [0, 1] of `values` by linear interpolation between order statistics (the
/// "type 7" definition of Hyndman & Fan, 1996, the default of R and NumPy). Sorts `values`.
/// NaN for no values.
double quantile(std::vector<double>& values, double q);

/// The band over `runs` (each the lengths of its trials, in order), for trials 1 up to the
/// longest run. Runs with no trial are left out. With `bin` > 1 each run's lengths are first
/// averaged over bins of `bin` trials (the last bin may be shorter), and the band is taken over
/// those means.
CurveBand learningCurve(const std::vector<std::vector<double>>& runs, int bin = 1);
/// A bin that keeps a curve of `longestRun` trials to at most `points` points.
int binFor(std::size_t longestRun, std::size_t points);

} // namespace hbac
