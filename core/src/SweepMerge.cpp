// Merging the shards of a sweep (sweep --shard I/N): each shard's runs are checked against the
// others' and against what their spec says, and the cells are summarized again from all runs,
// so a merge gives exactly the unsharded sweep.
#include "hbac/GridSweep.hpp"

#include "SweepDetail.hpp"
#include "hbac/Files.hpp"
#include "hbac/StateJson.hpp"
#include "hbac/Statistics.hpp"
#include "hbac/SweepReport.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace hbac {

using nlohmann::json;
using sweepdetail::assemble;
using sweepdetail::configHash;
using sweepdetail::summarize;

namespace {

/// "I/N" or "A-B": two non-negative integers around `sep`, or nothing.
bool twoIntegers(const std::string& text, char sep, std::uint64_t& a, std::uint64_t& b)
{
    const auto at = text.find(sep);
    if (at == std::string::npos || at == 0 || at + 1 >= text.size() || text.size() > 40)
        return false;
    const std::string l = text.substr(0, at), r = text.substr(at + 1);
    if (l.find_first_not_of("0123456789") != std::string::npos || r.find_first_not_of("0123456789") != std::string::npos
        || l.size() > 16 || r.size() > 16)
        return false;
    if ((l.size() > 1 && l[0] == '0') || (r.size() > 1 && r[0] == '0')) // one spelling of each number
        return false;
    a = std::stoull(l);
    b = std::stoull(r);
    return true;
}

/// obj[key]: null when the run did not succeed, else an integer in [0, hi]; -1 for null.
std::int64_t nullUnlessSucceeded(const json& obj, const char* key, bool succeeded, double hi)
{
    using namespace statejson;
    return in(obj, key, [&](const json& v) -> std::int64_t {
        if (v.is_null()) {
            if (succeeded)
                fail("", "a successful run has a value here");
            return -1;
        }
        if (!succeeded)
            fail("", "only a successful run has a value here");
        return integer(v, 0, hi);
    });
}

/// One run of a sweep's output, checked against what the sweep's result JSON holds.
void checkRun(const json& r, std::uint64_t seed, std::size_t phases, const std::vector<std::string>& controls,
              bool plantStepsAlways)
{
    using namespace statejson;
    if (!r.is_object())
        fail("", "expected an object");
    const auto got = static_cast<std::uint64_t>(integer(r, "seed", 0, 9007199254740992.0));
    if (got != seed)
        fail("seed", "expected seed " + std::to_string(seed) + " here, found " + std::to_string(got));
    const bool success = boolean(r, "success");
    const auto trials = integer(r, "trials", 0, 1e9);
    const auto steps = integer(r, "steps", 0, 9e15);
    integer(r, "model_training_steps", 0, 9e15);
    // A model's error is a mean of squares (null when its pretraining diverged).
    in(r, "model_error", [&](const json& v) {
        if (v.is_null() && r.value("ended_by", json()) == "diverged")
            return 0.0;
        const double e = number(v);
        if (e < 0.0)
            fail("", "expected a number >= 0 (a mean of squares)");
        return e;
    });
    nullUnlessSucceeded(r, "trials_to_success", success, static_cast<double>(std::max<std::int64_t>(trials - 1, 0)));
    nullUnlessSucceeded(r, "steps_to_success", success, static_cast<double>(steps));
    // What ended it, and a divergence's first non-finite value and its step.
    const std::string endedBy = in(r, "ended_by", [](const json& v) { return string(v); });
    if (success != (endedBy == "success"))
        fail("ended_by", success ? "a successful run ends \"success\"" : "only a successful run ends \"success\"");
    if ((endedBy == "diverged") != r.contains("diverged"))
        fail("diverged", endedBy == "diverged" ? "missing (the run ended \"diverged\")"
                                               : "present, but the run did not end \"diverged\"");
    if (r.contains("diverged"))
        in(r, "diverged", [&](const json& d) {
            in(d, "what", [](const json& v) { return string(v); });
            integer(d, "step", 0, static_cast<double>(steps));
            return 0;
        });
    // The phases add up to the run, and a success is its last phase's.
    in(r, "phases", [&](const json& a) {
        array(a, phases);
        std::int64_t phaseTrials = 0, phaseSteps = 0;
        for (std::size_t k = 0; k < a.size(); ++k)
            at(a, k, [&](const json& p) {
                in(p, "name", [](const json& v) { return string(v); });
                phaseTrials += integer(p, "trials", 0, 1e9);
                phaseSteps += integer(p, "steps", 0, 9e15);
                const bool ok = boolean(p, "success");
                if (k + 1 == a.size() && ok != success)
                    fail("success", success ? "the run succeeded, but not its last phase" : "the run failed, but its last phase succeeded");
                if (p.contains("ended_by"))
                    in(p, "ended_by", [](const json& v) { return string(v); });
                if (p.contains("model_error") && !(number(p, "model_error") >= 0.0))
                    fail("model_error", "expected a number >= 0 (a mean of squares)");
                if (p.contains("diversity")) {
                    const double d = number(p, "diversity");
                    if (!(d >= 0.0 && d <= 1.0))
                        fail("diversity", "expected a number in [0, 1]");
                }
                return 0;
            });
        if (phaseTrials != trials)
            fail("", "its phases' trials add up to " + std::to_string(phaseTrials) + ", not the run's " + std::to_string(trials));
        if (phaseSteps != steps)
            fail("", "its phases' steps add up to " + std::to_string(phaseSteps) + ", not the run's " + std::to_string(steps));
        return 0;
    });
    // One length per trial, at least a step each; one level's trials hold every step, a
    // hierarchy's all but those of a trial cut when a model phase ends.
    if (r.contains("trial_steps"))
        in(r, "trial_steps", [&](const json& v) {
            const std::vector<int> each = ints(v, 1, 2000000000);
            if (static_cast<std::int64_t>(each.size()) != trials)
                fail("", "expected " + std::to_string(trials) + " entries (one per trial), found " + std::to_string(each.size()));
            std::int64_t sum = 0;
            for (int n : each)
                sum += n;
            if (phases == 1 ? sum != steps : sum > steps)
                fail("", "its steps add up to " + std::to_string(sum) + (phases == 1 ? ", not " : ", more than ")
                             + "the run's " + std::to_string(steps));
            return 0;
        });
    if (r.contains("success_without_top_level"))
        boolean(r, "success_without_top_level");
    // sweep --control: every control named by the sweep, each outcome consistent in itself and
    // with the run it is beside.
    const bool withTop = std::find(controls.begin(), controls.end(), "top") != controls.end();
    if (!controls.empty() || plantStepsAlways || r.contains("controls") || r.contains("plant_steps")) {
        if (controls.empty() && !plantStepsAlways)
            fail(r.contains("controls") ? "controls" : "plant_steps",
                 "the sweep names no controls, but this run has them");
        if (controls.empty() && r.contains("controls"))
            fail("controls", "the sweep names no controls, but this run has them");
        // Plant steps: at least the learning steps; to success: at most the plant steps, a number
        // exactly when the run succeeded.
        const auto outcome = [](const json& o, std::int64_t minSteps, bool succeeded) {
            const auto plant = integer(o, "plant_steps", static_cast<double>(minSteps), 9e15);
            nullUnlessSucceeded(o, "plant_steps_to_success", succeeded, static_cast<double>(plant));
            return plant;
        };
        const auto plant = outcome(r, steps, success);
        if (success && r["plant_steps_to_success"].get<std::int64_t>() < r["steps_to_success"].get<std::int64_t>())
            fail("plant_steps_to_success", "is below steps_to_success");
        if (withTop && !r.contains("success_without_top_level"))
            fail("success_without_top_level", "missing (the sweep runs the top-level control)");
        if (!controls.empty())
          in(r, "controls", [&](const json& all) {
            if (!all.is_object() || all.size() != controls.size())
                fail("", "expected an object of the sweep's " + std::to_string(controls.size()) + " controls");
            for (const std::string& name : controls) {
                if (!all.contains(name))
                    fail(name, "missing (the sweep runs this control)");
                in(all, name, [&](const json& o) {
                    if (!o.is_object())
                        fail("", "expected an object");
                    const bool ok = boolean(o, "success");
                    integer(o, "trials", 1, 1e9);
                    const auto used = outcome(o, 1, ok);
                    if (name == "flat" || name == "explore") {
                        const auto budget = integer(o, "budget", 0, 9e15);
                        if (budget != plant)
                            fail("budget", "expected the run's plant steps (" + std::to_string(plant) + ")");
                        // The budget ends the run at the step that reaches it; the flat learner's
                        // model samples come first, so a budget below them still runs one step.
                        const std::int64_t floor = Config{}.levels[0].model.train_steps + 1;
                        if (used > std::max<std::int64_t>(budget, floor))
                            fail("plant_steps", "exceeds the budget of " + std::to_string(budget) + " steps");
                    }
                    if (name == "top" && r.contains("success_without_top_level")
                        && r["success_without_top_level"].get<bool>() != ok)
                        fail("success", "differs from the run's success_without_top_level");
                    if (name == "induction" && withTop)
                        boolean(o, "success_without_top_level");
                    return 0;
                });
            }
            return 0;
        });
    }
    if (r.contains("frozen_balanced") || r.contains("frozen_starts")) {
        const auto starts = integer(r, "frozen_starts", 1, 100000);
        integer(r, "frozen_balanced", 0, static_cast<double>(starts));
    }
}

/// Which of the optional parts a run has (every run of a sweep has the same).
int optionalParts(const json& r)
{
    return (r.contains("trial_steps") ? 1 : 0) | (r.contains("success_without_top_level") ? 2 : 0)
        | (r.contains("frozen_balanced") ? 4 : 0) | (r.contains("controls") ? 8 : 0);
}

} // namespace

json pairedTable(const std::vector<bool>& treatment, const std::vector<bool>& control)
{
    int both = 0, onlyT = 0, onlyC = 0, neither = 0;
    for (std::size_t k = 0; k < treatment.size(); ++k) {
        both += treatment[k] && control[k];
        onlyT += treatment[k] && !control[k];
        onlyC += !treatment[k] && control[k];
        neither += !treatment[k] && !control[k];
    }
    return {{"treatment", both + onlyT}, {"control", both + onlyC}, {"both", both}, {"treatment_only", onlyT},
            {"control_only", onlyC}, {"neither", neither}, {"p", mcnemarExactP(onlyT, onlyC)}};
}

json mergeSweeps(const std::vector<json>& shards, const std::vector<std::string>& names)
{
    if (shards.empty())
        throw std::runtime_error("no files");
    auto nameOf = [&](std::size_t i) {
        return i < names.size() ? "shard " + quoted(names[i]) : "shard " + std::to_string(i + 1);
    };
    auto bad = [&](std::size_t i, const std::string& why) {
        throw std::runtime_error(nameOf(i) + ": " + why);
    };
    // Every shard is of one sweep: the same preset, seeds and grid, its index of the same count.
    for (std::size_t i = 0; i < shards.size(); ++i) {
        const json& s = shards[i];
        if (!s.is_object() || !s.contains("shard") || !s["shard"].is_string())
            bad(i, "not the output of `sweep --shard I/N` (no field 'shard')");
        if (s.contains("error"))
            bad(i, "is incomplete: " + (s["error"].is_string() ? s["error"].get<std::string>() : s["error"].dump()));
        if (!s.contains("preset") || !s["preset"].is_string() || !s.contains("seeds") || !s["seeds"].is_string()
            || !s.contains("grid") || !s["grid"].is_array())
            bad(i, "not a sweep output (fields 'preset', 'seeds' and 'grid')");
    }
    json spec = {{"preset", shards[0]["preset"]}, {"seeds", shards[0]["seeds"]}, {"grid", shards[0]["grid"]}};
    // What was run, and by what: the same in every shard, the hash the configuration's own.
    for (std::size_t i = 0; i < shards.size(); ++i) {
        const json& s = shards[i];
        if (!s.contains("config") || !s["config"].is_object() || !s.contains("config_hash")
            || !s["config_hash"].is_string() || !s.contains("program_version") || !s["program_version"].is_string())
            bad(i, "fields 'config', 'config_hash' and 'program_version' are missing (not a sweep output of "
                   "this program; rerun the shard)");
        if (s["config_hash"].get<std::string>() != configHash(s["config"]))
            bad(i, "field 'config_hash' " + s["config_hash"].dump() + " is not the hash of its 'config' ("
                       + configHash(s["config"]) + ")");
        if (s["program_version"] != shards[0]["program_version"])
            bad(i, "was written by version " + s["program_version"].get<std::string>() + ", the first shard by "
                       + shards[0]["program_version"].get<std::string>());
        if (s["config"] != shards[0]["config"]) {
            std::string key;
            const json a = s["config"].flatten(), b = shards[0]["config"].flatten();
            for (auto it = a.begin(); it != a.end() && key.empty(); ++it)
                if (!b.contains(it.key()) || b[it.key()] != it.value())
                    key = it.key();
            for (auto it = b.begin(); it != b.end() && key.empty(); ++it)
                if (!a.contains(it.key()))
                    key = it.key();
            bad(i, "is from a different experiment: its configuration differs from the first shard's (at "
                       + key + ", config_hash " + s["config_hash"].get<std::string>() + " against "
                       + shards[0]["config_hash"].get<std::string>() + ")");
        }
    }
    spec["config"] = shards[0]["config"];
    spec["config_hash"] = shards[0]["config_hash"];
    spec["program_version"] = shards[0]["program_version"];
    const bool plantStepsAlways = shards[0].value("plant_steps", json(false)) == json(true);
    if (shards[0].contains("plant_steps") && !plantStepsAlways)
        bad(0, "field 'plant_steps': expected true or no field");
    if (plantStepsAlways)
        spec["plant_steps"] = true;
    std::vector<std::string> controls;
    if (shards[0].contains("controls")) {
        const json& list = shards[0]["controls"];
        if (!list.is_array() || list.empty() || list.size() > 16)
            bad(0, "field 'controls': expected an array of 1 to 16 control names");
        for (const auto& v : list) {
            if (!v.is_string() || v.get<std::string>().empty() || v.get<std::string>().size() > 200)
                bad(0, "field 'controls': expected control names (top, induction, flat, explore, level=K, KEY=VALUE)");
            const std::string name = v.get<std::string>();
            if (name != "top" && name != "induction" && name != "flat" && name != "explore" && name.find('=') == std::string::npos)
                bad(0, "field 'controls': unknown control " + quoted(name));
            if (std::find(controls.begin(), controls.end(), name) != controls.end())
                bad(0, "field 'controls': " + quoted(name) + " is given twice");
            controls.push_back(name);
        }
        spec["controls"] = list;
    }
    std::uint64_t first = 0, last = 0;
    if (!twoIntegers(spec["seeds"].get<std::string>(), '-', first, last) || last < first || last - first >= 100000)
        bad(0, "field 'seeds': expected A-B with A <= B, at most 100000 seeds");
    std::vector<GridAxis> grid;
    for (const auto& a : spec["grid"]) {
        if (!a.is_object() || !a.contains("key") || !a["key"].is_string() || !a.contains("values") || !a["values"].is_array()
            || a["values"].empty() || a["values"].size() > 10000)
            bad(0, "field 'grid': expected [{\"key\": ..., \"values\": [...]}, ...]");
        GridAxis axis;
        axis.key = a["key"];
        for (const auto& v : a["values"]) {
            if (!v.is_string())
                bad(0, "field 'grid': values are strings");
            axis.values.push_back(v);
        }
        grid.push_back(axis);
    }
    try {
        checkGrid(grid);
    } catch (const ConfigError& e) {
        bad(0, e.what());
    }
    double cellCount = 1.0;
    for (const auto& a : grid)
        cellCount *= static_cast<double>(a.values.size());
    const std::size_t perCell = static_cast<std::size_t>(last - first + 1);
    if (cellCount * static_cast<double>(perCell) > static_cast<double>(kMaxSweepExperiments))
        bad(0, "too many experiments (a sweep runs at most " + groupedNumber(static_cast<double>(kMaxSweepExperiments)) + ")");
    const auto cells = expandGrid(grid);
    std::uint64_t count = 0;
    std::vector<int> shardOf(shards.size(), 0);
    std::vector<bool> seen;
    for (std::size_t i = 0; i < shards.size(); ++i) {
        const json& s = shards[i];
        const std::string id = s["shard"];
        std::uint64_t k = 0, n = 0;
        if (!twoIntegers(id, '/', k, n) || n < 1 || n > 100000 || k < 1 || k > n)
            bad(i, "field 'shard': " + quoted(id) + " is not I/N with 1 <= I <= N <= 100000");
        if (i == 0) {
            count = n;
            seen.assign(static_cast<std::size_t>(n), false);
        }
        if (n != count)
            bad(i, "is shard " + id + ", not of a sweep in " + std::to_string(count) + " shards");
        if (seen[static_cast<std::size_t>(k - 1)])
            bad(i, "shard " + id + " is given twice");
        seen[static_cast<std::size_t>(k - 1)] = true;
        shardOf[i] = static_cast<int>(k - 1);
        if (s["preset"] != spec["preset"] || s["seeds"] != spec["seeds"] || s["grid"] != spec["grid"]
            || s.value("controls", json()) != spec.value("controls", json())
            || s.value("plant_steps", json()) != spec.value("plant_steps", json()))
            bad(i, "is from a different sweep (preset, seeds, grid or controls differ from the first shard's)");
    }
    for (std::size_t k = 0; k < seen.size(); ++k)
        if (!seen[k])
            throw std::runtime_error("shard " + std::to_string(k + 1) + "/" + std::to_string(count) + " is missing");
    // Every (cell, seed) exactly once, where its shard puts it, and every run well-formed.
    std::vector<json> runsPerCell(cells.size(), json::array());
    std::vector<const json*> placed(cells.size() * perCell, nullptr);
    std::size_t phases = std::numeric_limits<std::size_t>::max();
    int parts = -1; // the optional parts of the first run: every run must have the same
    for (std::size_t i = 0; i < shards.size(); ++i) {
        const json& s = shards[i];
        const auto sh = static_cast<std::size_t>(shardOf[i]);
        std::vector<const json*> lists;
        if (grid.empty()) {
            if (!s.contains("runs") || !s["runs"].is_array())
                bad(i, "field 'runs': expected an array");
            lists.push_back(&s["runs"]);
        } else {
            if (!s.contains("cells") || !s["cells"].is_array() || s["cells"].size() != cells.size())
                bad(i, "field 'cells': expected " + std::to_string(cells.size()) + " cells");
            for (std::size_t c = 0; c < cells.size(); ++c) {
                const json& cell = s["cells"][c];
                if (!cell.is_object() || !cell.contains("runs") || !cell["runs"].is_array())
                    bad(i, "field 'cells[" + std::to_string(c) + "].runs': expected an array");
                lists.push_back(&cell["runs"]);
            }
        }
        for (std::size_t c = 0; c < lists.size(); ++c) {
            const json& runs = *lists[c];
            std::size_t r = 0;
            for (std::size_t u = 0; u < perCell; ++u) {
                const std::size_t unit = c * perCell + u;
                if (unit % static_cast<std::size_t>(count) != sh)
                    continue;
                const std::string where = grid.empty() ? "runs[" + std::to_string(r) + "]"
                                                       : "cells[" + std::to_string(c) + "].runs[" + std::to_string(r) + "]";
                if (r >= runs.size())
                    bad(i, "field '" + where + "' is missing: too few runs for its shard");
                const json& run = runs[r];
                if (phases == std::numeric_limits<std::size_t>::max() && run.is_object() && run.contains("phases")
                    && run["phases"].is_array())
                    phases = run["phases"].size();
                try {
                    checkRun(run, first + u, phases, controls, plantStepsAlways);
                } catch (const StateError& e) {
                    bad(i, "field '" + where + (e.path().empty() ? "" : "." + e.path()) + "': " + e.why());
                }
                if (parts < 0)
                    parts = optionalParts(run);
                else if (optionalParts(run) != parts)
                    bad(i, "field '" + where + "': its runs are not all of one kind (trial_steps, "
                           "success_without_top_level, frozen_balanced, controls: all or none)");
                placed[unit] = &run;
                ++r;
            }
            if (r != runs.size())
                bad(i, "has " + std::to_string(runs.size() - r) + " runs more than its shard holds"
                           + (grid.empty() ? std::string() : " in cell " + std::to_string(c)));
            // What the shard says of its runs must be what they give: a doctored count, paired
            // table or p is refused, not silently replaced (a figure it leaves out is computed).
            const json stated = grid.empty() ? s : s["cells"][c];
            const json recomputed = summarize(runs);
            for (auto it = recomputed.begin(); it != recomputed.end(); ++it) {
                if (it.key() == "runs")
                    continue;
                const std::string where = grid.empty() ? it.key() : "cells[" + std::to_string(c) + "]." + it.key();
                if (stated.contains(it.key()) && stated[it.key()] != it.value())
                    bad(i, "field '" + where + "' is not what its runs give (" + it.value().dump() + ")");
            }
        }
    }
    for (std::size_t unit = 0; unit < placed.size(); ++unit)
        runsPerCell[unit / perCell].push_back(*placed[unit]);
    return assemble(spec, cells, runsPerCell);
}

} // namespace hbac
