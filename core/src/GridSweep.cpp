#include "hbac/GridSweep.hpp"
#include "SweepDetail.hpp"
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
            f.levels[0].noise_hold = config.hierarchy.periods[0];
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


} // namespace

namespace sweepdetail {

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

} // namespace sweepdetail

namespace {

using sweepdetail::configHash;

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

} // namespace

namespace sweepdetail {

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

} // namespace sweepdetail

using sweepdetail::assemble;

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

} // namespace hbac
