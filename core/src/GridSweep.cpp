#include "hbac/GridSweep.hpp"
#include "hbac/Version.hpp"

#include "hbac/Records.hpp"
#include "hbac/Run.hpp"
#include "hbac/StateJson.hpp"
#include "hbac/Statistics.hpp"
#include "hbac/Parallel.hpp"
#include "hbac/SweepReport.hpp"
#include "hbac/Files.hpp"
#include "hbac/Trainer.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <cmath>
#include <atomic>
#include <new>
#include <cstdlib>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace hbac {

using nlohmann::json;

GridAxis parseGridAxis(const std::string& text)
{
    const auto eq = text.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 >= text.size())
        throw ConfigError("--grid: '" + text + "' is not of the form key=v1,v2,...");
    GridAxis a;
    a.key = text.substr(0, eq);
    std::stringstream ss(text.substr(eq + 1));
    std::string v;
    while (std::getline(ss, v, ','))
        a.values.push_back(v);
    if (a.values.empty())
        throw ConfigError("--grid: no values for '" + a.key + "'");
    Config probe;
    for (const auto& value : a.values)
        setParameter(probe, a.key, value); // throws for an unknown key or a bad value
    return a;
}

void checkGrid(const std::vector<GridAxis>& grid)
{
    for (std::size_t i = 0; i < grid.size(); ++i)
        for (std::size_t j = 0; j < i; ++j)
            if (grid[i].key == grid[j].key)
                throw ConfigError("--grid: key '" + grid[i].key + "' is on two axes");
}

std::vector<std::vector<std::pair<std::string, std::string>>> expandGrid(const std::vector<GridAxis>& grid)
{
    std::vector<std::vector<std::pair<std::string, std::string>>> cells{{}};
    for (const auto& axis : grid) {
        std::vector<std::vector<std::pair<std::string, std::string>>> next;
        for (const auto& cell : cells)
            for (const auto& v : axis.values) {
                auto c = cell;
                c.emplace_back(axis.key, v);
                next.push_back(std::move(c));
            }
        cells = std::move(next);
    }
    return cells;
}

void checkControl(const Config& config, const std::string& name)
{
    const int levels = config.hierarchy.levels;
    const std::string known = "top, induction, flat, explore, level=K, KEY=VALUE";
    if (name == "top")
        return;
    if (name == "induction") {
        if (config.ri.induction.mode == InductionMode::Off)
            throw ConfigError("--control induction: this preset has no Response Induction to switch off (ri.mode is off)");
        return;
    }
    if (name == "flat" || name == "explore") {
        if (levels < 2)
            throw ConfigError("--control " + name + ": this preset is a single level already (the control is "
                              "the flat learner beside a hierarchy)");
        return;
    }
    if (name.rfind("level=", 0) == 0) {
        const std::string k = name.substr(6);
        if (k.empty() || k.size() > 2 || k[0] == '0' || k.find_first_not_of("0123456789") != std::string::npos)
            throw ConfigError("--control " + quoted(name) + ": expected level=K with K a level from 2 to "
                              + std::to_string(levels));
        const int level = std::stoi(k);
        if (level < 2 || level > levels)
            throw ConfigError("--control " + name + ": level " + std::to_string(level) + " has no plan to hold at "
                              "zero; K goes from 2 to hierarchy.levels (" + std::to_string(levels) + ")");
        return;
    }
    // KEY=VALUE: the same run with one parameter changed.
    if (name.find('=') != std::string::npos) {
        Config probe = config;
        try {
            applyAssignment(probe, name);
            validate(probe);
        } catch (const ConfigError& e) {
            throw ConfigError("--control " + quoted(name) + ": " + e.what());
        }
        return;
    }
    throw ConfigError("--control: unknown control " + quoted(name) + "; expected one of " + known);
}

std::vector<std::string> applicableControls(const Config& config)
{
    std::vector<std::string> out{"top"};
    if (config.ri.induction.mode != InductionMode::Off)
        out.push_back("induction");
    if (config.hierarchy.levels > 1) {
        out.push_back("flat");
        out.push_back("explore");
    }
    return out;
}

std::vector<std::string> reproductionControls(const Config& config)
{
    std::vector<std::string> out;
    if (config.hierarchy.levels > 1) {
        out = {"top", "flat"};
        if (config.ri.induction.mode != InductionMode::Off)
            out.push_back("induction");
    }
    return out;
}

Config controlConfig(const Config& config, const std::string& name, std::int64_t budget)
{
    checkControl(config, name);
    Config c = config;
    const int levels = config.hierarchy.levels;
    if (name == "top" || name == "level=" + std::to_string(levels)) {
        c.phases.top_policy = levels > 1 ? TopPolicy::Zero : TopPolicy::Frozen;
    } else if (name == "induction") {
        c.ri.induction.mode = InductionMode::Off;
    } else if (name == "flat" || name == "explore") {
        Config f; // Table 1's single-level learner
        f.description = "flat learner beside: " + config.description;
        f.architecture = config.architecture;
        f.plant = config.plant;
        f.reinforcement = config.reinforcement;
        f.inputs = config.inputs;
        f.start = config.start;
        f.experiment.success = config.experiment.success;
        f.experiment.success_steps = config.experiment.success_steps;
        f.experiment.seed = config.experiment.seed;
        f.experiment.max_trials = 10'000'000;
        f.experiment.max_steps = static_cast<int>(std::clamp<std::int64_t>(budget, 1, 2'000'000'000));
        if (name == "explore")
            f.bac.noise_hold = config.hierarchy.period;
        c = f;
    } else if (name.rfind("level=", 0) == 0) { // level=K below the top
        c.phases.zero_level = std::stoi(name.substr(6));
    } else { // KEY=VALUE
        applyAssignment(c, name);
    }
    validate(c);
    return c;
}

namespace {

/// The plant steps a run spent outside its counted steps: a single level's model pretraining
/// samples (a hierarchy counts its model phases among its steps).
std::int64_t uncountedPlantSteps(const ExperimentResult& r, const Config& config)
{
    return config.hierarchy.levels > 1 ? 0 : r.modelTrainingSteps;
}

/// All plant steps of a run: a hierarchy's steps, a single level's with its model's samples.
std::int64_t plantSteps(const ExperimentResult& r, const Config& config)
{
    return r.steps + uncountedPlantSteps(r, config);
}

} // namespace

std::int64_t plantStepsToSuccess(const ExperimentResult& r, const Config& config)
{
    return r.stepsToSuccess ? *r.stepsToSuccess + uncountedPlantSteps(r, config) : -1;
}

namespace {

json orNull(std::int64_t v)
{
    return v < 0 ? json(nullptr) : json(v);
}


/// 64-bit FNV-1a of the configuration's compact JSON (keys sorted), as 16 hex digits: what a
/// sweep's output and merge call its `config_hash`.
std::string configHash(const json& config)
{
    std::uint64_t h = 14695981039346656037ull;
    for (const unsigned char c : config.dump()) {
        h ^= c;
        h *= 1099511628211ull;
    }
    char buf[17];
    std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
    return buf;
}

json specJson(const GridSweepSpec& s)
{
    json grid = json::array();
    for (const auto& a : s.grid)
        grid.push_back({{"key", a.key}, {"values", a.values}});
    json out = {{"preset", s.preset},
                {"seeds", std::to_string(s.firstSeed) + "-" + std::to_string(s.lastSeed)},
                {"grid", grid}};
    if (!s.controls.empty())
        out["controls"] = s.controls;
    if (s.plantSteps)
        out["plant_steps"] = true;
    // What was run: the configuration in force (the preset with every --set), and by what.
    out["config"] = configToJson(s.base);
    out["config_hash"] = configHash(out["config"]);
    out["program_version"] = kVersion;
    return out;
}

/// A statistic of the successful runs as JSON: null where it is undefined (NaN).
json numberOrNull(double v)
{
    return std::isnan(v) ? json(nullptr) : json(v);
}

json meanOrNull(double sum, int n)
{
    return n ? json(sum / n) : json(nullptr);
}

/// The summary of a cell from its runs (JSON objects, in seed order). Everything in it follows
/// from the runs alone, so a merge that re-summarizes the shards' runs gives it exactly.
json summarize(const json& runs)
{
    json cell;
    int successes = 0, n = 0, diverged = 0;
    double trials = 0.0, steps = 0.0;
    std::vector<double> trialsEach, stepsEach; // of the successful runs, in seed order
    for (const auto& r : runs) {
        diverged += r.value("ended_by", "") == "diverged";
        if (r["success"].get<bool>()) {
            ++successes;
            trialsEach.push_back(r["trials_to_success"].get<double>());
            stepsEach.push_back(r["steps_to_success"].get<double>());
            trials += trialsEach.back();
            steps += stepsEach.back();
            ++n;
        }
    }
    cell["experiments"] = runs.size();
    cell["successes"] = successes;
    cell["diverged"] = diverged;
    const Interval ci = wilsonInterval(successes, static_cast<int>(runs.size()), kZ95);
    cell["successes_ci95"] = json::array({ci.lo, ci.hi});
    cell["mean_trials_to_success"] = meanOrNull(trials, n);
    cell["mean_steps_to_success"] = meanOrNull(steps, n);
    cell["median_trials_to_success"] = numberOrNull(median(trialsEach));
    cell["median_steps_to_success"] = numberOrNull(median(stepsEach));
    cell["sd_trials_to_success"] = numberOrNull(sampleSd(trialsEach));
    cell["sd_steps_to_success"] = numberOrNull(sampleSd(stepsEach));
    // sweep --controls: the successes the top level earned.
    if (!runs.empty() && runs[0].contains("success_without_top_level")) {
        int without = 0, needing = 0;
        for (const auto& r : runs) {
            const bool alone = r["success_without_top_level"].get<bool>();
            without += alone;
            needing += r["success"].get<bool>() && !alone;
        }
        cell["successes_without_top_level"] = without;
        cell["successes_needing_top_level"] = needing;
    }
    // sweep --control NAME: each control's paired table against the runs.
    if (!runs.empty() && runs[0].contains("controls")) {
        json controls = json::object();
        for (auto it = runs[0]["controls"].begin(); it != runs[0]["controls"].end(); ++it) {
            const std::string name = it.key();
            std::vector<bool> t, c, tNeeding, cNeeding;
            std::vector<double> differences; // treatment - control, where both succeed
            const bool needing = it.value().contains("success_without_top_level") && runs[0].contains("success_without_top_level");
            for (const auto& r : runs) {
                const json& o = r["controls"][name];
                t.push_back(r["success"].get<bool>());
                c.push_back(o["success"].get<bool>());
                if (t.back() && c.back())
                    differences.push_back(r["plant_steps_to_success"].get<double>()
                                          - o["plant_steps_to_success"].get<double>());
                if (needing) {
                    tNeeding.push_back(t.back() && !r["success_without_top_level"].get<bool>());
                    cNeeding.push_back(c.back() && !o["success_without_top_level"].get<bool>());
                }
            }
            json summary = pairedTable(t, c);
            summary["median_paired_steps_difference"] = numberOrNull(median(differences));
            if (needing)
                summary["needing_top_level"] = pairedTable(tNeeding, cNeeding);
            controls[name] = summary;
        }
        cell["paired"] = controls;
    }
    // sweep --evaluate K: the runs whose frozen policy balances from at least 9 in 10 starts.
    if (!runs.empty() && runs[0].contains("frozen_balanced")) {
        int working = 0;
        for (const auto& r : runs)
            working += 10 * r["frozen_balanced"].get<int>() >= 9 * r["frozen_starts"].get<int>();
        cell["runs_working_frozen"] = working;
    }
    json phases = json::array();
    if (!runs.empty()) {
        const auto& first = runs[0]["phases"];
        for (std::size_t k = 0; k < first.size(); ++k) {
            double pt = 0.0, ps = 0.0, pd = 0.0;
            int ok = 0, measured = 0;
            for (const auto& r : runs) {
                pt += r["phases"][k]["trials"].get<double>();
                ps += r["phases"][k]["steps"].get<double>();
                ok += r["phases"][k]["success"].get<bool>() ? 1 : 0;
                if (r["phases"][k].contains("diversity")) {
                    pd += r["phases"][k]["diversity"].get<double>();
                    ++measured;
                }
            }
            const double m = static_cast<double>(runs.size());
            json summary = {{"name", first[k]["name"]},
                            {"mean_trials", pt / m},
                            {"mean_steps", ps / m},
                            {"successes", ok}};
            // n_p > 1: the mean response diversity at the phase's end, over the runs that measured it.
            if (measured)
                summary["mean_diversity"] = pd / measured;
            phases.push_back(summary);
        }
    }
    cell["phases"] = phases;
    cell["runs"] = runs;
    return cell;
}

/// The sweep's JSON from every cell's runs; one cell without a grid keeps the plain layout.
json assemble(const json& spec, const std::vector<std::vector<std::pair<std::string, std::string>>>& cells,
              const std::vector<json>& runsPerCell)
{
    json out = spec;
    if (spec["grid"].empty()) {
        json cell = summarize(runsPerCell[0]);
        for (auto it = cell.begin(); it != cell.end(); ++it)
            out[it.key()] = it.value();
        return out;
    }
    json list = json::array();
    for (std::size_t c = 0; c < cells.size(); ++c) {
        json cell = summarize(runsPerCell[c]);
        json params = json::object();
        for (const auto& [k, v] : cells[c])
            params[k] = v;
        cell["params"] = params;
        list.push_back(cell);
    }
    out["cells"] = list;
    return out;
}

} // namespace

std::vector<SweepControl::Finished> SweepControl::takeFinished()
{
    const std::lock_guard<std::mutex> hold(finishedLock_);
    std::vector<Finished> out;
    out.swap(finished_);
    return out;
}

void SweepControl::recordFinished(const Finished& f)
{
    const std::lock_guard<std::mutex> hold(finishedLock_);
    finished_.push_back(f);
}

json runGridSweep(const GridSweepSpec& spec, int jobs, SweepControl* control)
{
    if (spec.shardCount < 1 || spec.shardIndex < 1 || spec.shardIndex > spec.shardCount)
        throw ConfigError("--shard: expected I/N with 1 <= I <= N");
    checkGrid(spec.grid);
    // A bound on the work before anything is built: each cell holds a configuration and each
    // experiment its result.
    double cellCount = 1.0;
    for (const auto& a : spec.grid)
        cellCount *= static_cast<double>(a.values.size());
    const double seeds = static_cast<double>(spec.lastSeed - spec.firstSeed) + 1.0;
    if (cellCount * seeds > static_cast<double>(kMaxSweepExperiments))
        throw ConfigError("the sweep has " + groupedNumber(cellCount) + " grid cells x " + groupedNumber(seeds)
                          + " seeds = " + groupedNumber(cellCount * seeds) + " experiments (about "
                          + groupedNumber(cellCount * seeds * 2e3 / 1e9, 1) + " GB of results); a sweep runs at most "
                          + groupedNumber(static_cast<double>(kMaxSweepExperiments)) + ": narrow the grid or the seeds");
    const auto cells = expandGrid(spec.grid);
    std::vector<Config> configs;
    for (const auto& cell : cells) {
        Config c = spec.base;
        for (const auto& [k, v] : cell)
            setParameter(c, k, v);
        configs.push_back(c);
    }
    // The work list: (cell, seed) in a fixed order; this shard's share.
    struct Unit {
        std::size_t cell;
        std::uint64_t seed;
        json result;
    };
    std::vector<Unit> units;
    std::size_t k = 0;
    for (std::size_t c = 0; c < cells.size(); ++c)
        for (std::uint64_t s = spec.firstSeed; s <= spec.lastSeed; ++s, ++k)
            if (static_cast<int>(k % static_cast<std::size_t>(spec.shardCount)) == spec.shardIndex - 1)
                units.push_back(Unit{c, s, {}});
    if (control)
        control->total = static_cast<int>(units.size());
    // An experiment that runs out of memory is left out and said so in the output (its
    // "error"), the others still run: never an abort. HBAC_TEST_OUT_OF_MEMORY_AT=K makes unit K
    // fail so (tests).
    std::atomic<int> outOfMemory{0};
    const char* failAt = std::getenv("HBAC_TEST_OUT_OF_MEMORY_AT");
    const long long failUnit = failAt ? std::atoll(failAt) : -1;
    parallelFor(units.size(), jobs, [&](std::size_t i) {
      try {
        if (static_cast<long long>(i) == failUnit)
            throw std::bad_alloc();
        if (control && control->cancel)
            return;
        // Runs `t` to its end; false when the sweep was cancelled first (the unit is left out).
        auto runToEnd = [control](Trainer& t) {
            while (!t.finished()) {
                for (int step = 0; step < 4096 && !t.finished(); ++step)
                    t.step();
                if (control && control->cancel)
                    return false;
            }
            return true;
        };
        Trainer t(configs[units[i].cell], units[i].seed);
        if (!runToEnd(t))
            return;
        const ExperimentResult result = t.result();
        json r = resultToJson(result, spec.preset, 0.0);
        r.erase("wall_seconds");
        r.erase("preset");
        if (spec.curves)
            r["trial_steps"] = result.trialSteps;
        const Config& config = configs[units[i].cell];
        if (spec.evaluateStarts > 0) {
            const PolicyEvaluation ev = evaluatePolicy(t.run(), spec.evaluateStarts,
                                                       config.experiment.success_steps, units[i].seed);
            r["frozen_starts"] = ev.starts;
            r["frozen_balanced"] = ev.balanced;
        }
        if (!spec.controls.empty() || spec.plantSteps) {
            r["plant_steps"] = plantSteps(result, config);
            r["plant_steps_to_success"] = orNull(plantStepsToSuccess(result, config));
        }
        if (!spec.controls.empty()) {
            const std::int64_t budget = plantSteps(result, config);
            const bool withTop = std::find(spec.controls.begin(), spec.controls.end(), "top") != spec.controls.end();
            json controls = json::object();
            for (const std::string& name : spec.controls) {
                const Config cc = controlConfig(config, name, budget);
                Trainer c(cc, units[i].seed);
                if (!runToEnd(c))
                    return;
                const ExperimentResult cr = c.result();
                json o = {{"success", cr.success},
                          {"trials", cr.trials},
                          {"plant_steps", plantSteps(cr, cc)},
                          {"plant_steps_to_success", orNull(plantStepsToSuccess(cr, cc))}};
                if (name == "flat" || name == "explore")
                    o["budget"] = budget;
                if (name == "top")
                    r["success_without_top_level"] = cr.success;
                // The induction switched off, beside its own top-level control.
                if (name == "induction" && withTop) {
                    Trainer ct(controlConfig(cc, "top", 0), units[i].seed);
                    if (!runToEnd(ct))
                        return;
                    o["success_without_top_level"] = ct.result().success;
                }
                controls[name] = o;
            }
            r["controls"] = controls;
        }
        if (control) {
            SweepControl::Finished f;
            f.cell = units[i].cell;
            f.seed = units[i].seed;
            f.success = r["success"].get<bool>();
            f.trialsToSuccess = f.success ? r["trials_to_success"].get<double>() : 0.0;
            control->recordFinished(f);
        }
        units[i].result = std::move(r);
        if (control)
            ++control->finished;
      } catch (const std::bad_alloc&) {
        units[i].result = json();
        ++outOfMemory;
      }
    });
    std::vector<json> runsPerCell(cells.size(), json::array());
    for (auto& u : units)
        if (!u.result.is_null())
            runsPerCell[u.cell].push_back(std::move(u.result));
    json out = assemble(specJson(spec), cells, runsPerCell);
    if (control && control->cancel)
        out["cancelled"] = true;
    if (outOfMemory > 0)
        out["error"] = "out of memory in " + std::to_string(outOfMemory.load()) + " of " + std::to_string(units.size())
            + " experiments, which are left out: run fewer at once (--jobs) or with a smaller configuration";
    if (spec.shardCount > 1)
        out["shard"] = std::to_string(spec.shardIndex) + "/" + std::to_string(spec.shardCount);
    return out;
}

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
                        const std::int64_t floor = Config{}.bac.model.train_steps + 1;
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
