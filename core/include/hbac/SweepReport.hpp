#pragma once
// A sweep's results as rows of numbers, one per grid cell (or one for a sweep without a grid):
// what the Experiments panel's table and its exports show, read from the sweep's JSON (see
// "What a sweep prints" in docs/results.md) and nothing else.

#include <nlohmann/json_fwd.hpp>

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace hbac {

struct SweepReportRow {
    /// The cell's grid values ("key", "value"), sorted by key; empty without a grid.
    std::vector<std::pair<std::string, std::string>> params;
    int experiments = 0;
    int successes = 0;
    int diverged = 0; ///< failures that ended "diverged" (a non-finite number), apart from the others
    double ciLow = 0.0, ciHigh = 1.0; ///< 95 % Wilson interval of successes / experiments
    /// Over the successful experiments; empty without a success (sd: with fewer than two).
    std::optional<double> meanTrials, sdTrials, medianTrials;
    std::optional<double> meanSteps, sdSteps, medianSteps;
    struct Phase {
        std::string name;
        double meanTrials = 0.0, meanSteps = 0.0;
    };
    std::vector<Phase> phases;
    /// With sweep --controls: successes with the top level held at zero, and those that needed it.
    std::optional<int> successesWithoutTopLevel, successesNeedingTopLevel;
    /// With sweep --control NAME: each control's paired outcome against the runs, in the
    /// sweep's order.
    struct Control {
        std::string name;
        int successes = 0;     ///< of the control
        int treatmentOnly = 0; ///< seeds the runs solved and the control did not
        int controlOnly = 0;   ///< seeds the control solved and the runs did not
        double p = 1.0;        ///< exact two-sided McNemar p
        std::optional<double> medianDifference; ///< plant steps to success, runs − control
        /// `induction` beside `top`: the successes that need the top level, with induction
        /// (the runs) and without it (this control), their discordant seeds and exact p.
        struct Needing {
            int treatment = 0, control = 0, treatmentOnly = 0, controlOnly = 0;
            double p = 1.0;
        };
        std::optional<Needing> needingTopLevel;
    };
    std::vector<Control> controls;

    /// "key=value key=value" of params, empty without a grid.
    std::string cellText() const;
};

struct SweepReport {
    std::vector<SweepReportRow> rows;
    bool cancelled = false;
};

/// The report of a sweep's output (runGridSweep or mergeSweeps). Throws std::runtime_error
/// naming the field when the output lacks one it needs.
SweepReport sweepReport(const nlohmann::json& sweep);

/// A sweep's summary as a Markdown table (`sweep --markdown`, the generated tables of
/// docs/results.md): per cell its successes with the 95 % Wilson interval, N_ave and M_ave as
/// mean (median), and beside each control its successes, the discordant seeds (ours only : its
/// only), the exact McNemar p and the median paired difference of plant steps to success.
std::string sweepMarkdown(const nlohmann::json& sweep);

/// Each control of a row as the reproduction and the Experiments table show it, "; " between
/// them: "top 0/10 (10 : 0, p = 0.00195)" (its successes, ours only : its only, the exact p);
/// "—" without controls.
std::string controlsSummary(const SweepReportRow& row);

/// A success ratio with its 95 % Wilson interval [lo, hi] (proportions) in whole percentages, as
/// every table prints it: "26/30 (70–95 %)".
std::string successRatio(int successes, int experiments, double lo, double hi);

/// A number as the docs' tables print it: rounded to `digits` decimals, thousands grouped by
/// commas, a minus sign (U+2212) when negative: 120,321 and 0.91.
std::string groupedNumber(double v, int digits = 0);

/// An exact p as tables print it: "p = " and three significant digits, or "p < 0.001".
std::string formatP(double p);

} // namespace hbac
