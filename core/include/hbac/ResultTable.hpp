#pragma once
// A results table of the docs built from sweeps (`hbac-cli table --spec FILE`): each cell that is
// not plain text names the sweep (or the time-scale estimate) it comes from and how to print it,
// so that a table comparing presets and edits is printed by one command instead of typed.
//
// The spec (JSON):
//   "description": text (optional)
//   "seeds":       [first, last]              the seeds of every sweep cell that gives none
//   "header":      ["column", ...]
//   "formats":     {"NAME": "TEMPLATE", ...}   (optional) templates a cell can name
//   "rows":        [[CELL, ...], ...]          as many cells as the header has columns
// A CELL is
//   "text"                                     printed as it is;
//   {"preset": P, "set": ["KEY=VALUE", ...], "seeds": [first, last], "evaluate": STARTS,
//    "controls": [NAME, ...], "format": TEMPLATE or NAME, "none": TEMPLATE or NAME}
//                                              a sweep of preset P (relative to the spec's folder)
//                                              with the edits, printed by "format" ("none" instead
//                                              when no run succeeded, if given);
//   {"roles": P, "set": [...], "format": ...}  the time scales of P's plant (hbac-cli roles, seed 1);
//   {"ratio": [I, J], "of": FIELD, "digits": D} cell I's FIELD over cell J's (0-based, same row);
//   {"paired": [I, J], "format": ...}          the sweeps of cells I and J seed by seed (the same
//                                              seeds): fields both, ours_only (I's successes J did
//                                              not have), its_only, neither, p (exact McNemar).
// A TEMPLATE is text with fields in braces, "{mean_trials}" or "{mean_trials:1}" (one decimal;
// numbers are rounded, grouped by thousands, and "—" where there is none). Sweep fields:
//   experiments, successes, sr ("26/30"), sr_ci ("26/30 (70–95 %)"), mean_trials,
//   median_trials, mean_steps, median_steps (N_ave and M_ave over the successful runs),
//   mean_plant_steps, median_plant_steps (plant steps to success, model training included),
//   working_frozen (with "evaluate"), without_top, needing_top (with the control "top"),
//   phaseK_trials, phaseK_steps, phaseK_successes (K = 1, 2, ...: each phase's means over the
//   runs and the runs it succeeded in), and per control C: C_successes, C_p ("p = 0.0075"),
//   C_ours_only, C_its_only.
// Roles fields: fast, slow (the pole's and the track's time scales, s), ratio, and each state
// variable's estimated time constant: x, x_dot, theta, theta_dot.

#include <nlohmann/json.hpp>

#include <string>

namespace hbac {

/// Runs every sweep the spec at `path` names (each distinct one once, on `jobs` threads; the
/// output does not depend on `jobs`) and returns the table as Markdown. Throws ConfigError naming
/// the spec, the cell and the problem.
std::string resultTable(const std::string& path, int jobs);

/// The same for a spec already read; preset paths are relative to the folder of `path`.
std::string resultTable(const nlohmann::json& spec, const std::string& path, int jobs);

} // namespace hbac
