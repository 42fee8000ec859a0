#include "hbac/GridSweep.hpp"

#include "hbac/Experiment.hpp"
#include "hbac/Run.hpp"
#include "hbac/Sweep.hpp"
#include "hbac/Trainer.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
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

namespace {

json specJson(const GridSweepSpec& s)
{
    json grid = json::array();
    for (const auto& a : s.grid)
        grid.push_back({{"key", a.key}, {"values", a.values}});
    return {{"preset", s.preset},
            {"seeds", std::to_string(s.firstSeed) + "-" + std::to_string(s.lastSeed)},
            {"grid", grid}};
}

json meanOrNull(double sum, int n)
{
    return n ? json(sum / n) : json(nullptr);
}

/// The summary of a cell from its runs (JSON objects, in seed order).
json summarize(const json& runs)
{
    json cell;
    int successes = 0, n = 0;
    double trials = 0.0, steps = 0.0;
    for (const auto& r : runs) {
        if (r["success"].get<bool>()) {
            ++successes;
            trials += r["trials_to_success"].get<double>();
            steps += r["steps_to_success"].get<double>();
            ++n;
        }
    }
    cell["experiments"] = runs.size();
    cell["successes"] = successes;
    cell["mean_trials_to_success"] = meanOrNull(trials, n);
    cell["mean_steps_to_success"] = meanOrNull(steps, n);
    json phases = json::array();
    if (!runs.empty()) {
        const auto& first = runs[0]["phases"];
        for (std::size_t k = 0; k < first.size(); ++k) {
            double pt = 0.0, ps = 0.0;
            int ok = 0;
            for (const auto& r : runs) {
                pt += r["phases"][k]["trials"].get<double>();
                ps += r["phases"][k]["steps"].get<double>();
                ok += r["phases"][k]["success"].get<bool>() ? 1 : 0;
            }
            const double m = static_cast<double>(runs.size());
            phases.push_back({{"name", first[k]["name"]},
                              {"mean_trials", pt / m},
                              {"mean_steps", ps / m},
                              {"successes", ok}});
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

json runGridSweep(const GridSweepSpec& spec, int jobs, SweepControl* control)
{
    if (spec.shardCount < 1 || spec.shardIndex < 1 || spec.shardIndex > spec.shardCount)
        throw ConfigError("--shard: expected I/N with 1 <= I <= N");
    checkGrid(spec.grid);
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
    parallelFor(units.size(), jobs, [&](std::size_t i) {
        if (control && control->cancel)
            return;
        Trainer t(configs[units[i].cell], units[i].seed);
        while (!t.finished()) {
            for (int step = 0; step < 4096 && !t.finished(); ++step)
                t.step();
            if (control && control->cancel)
                return; // unfinished: left out
        }
        const ExperimentResult result = t.result();
        json r = resultToJson(result, spec.preset, 0.0);
        r.erase("wall_seconds");
        r.erase("preset");
        if (spec.curves)
            r["trial_steps"] = result.trialSteps;
        units[i].result = std::move(r);
        if (control)
            ++control->finished;
    });
    std::vector<json> runsPerCell(cells.size(), json::array());
    for (auto& u : units)
        if (!u.result.is_null())
            runsPerCell[u.cell].push_back(std::move(u.result));
    json out = assemble(specJson(spec), cells, runsPerCell);
    if (control && control->cancel)
        out["cancelled"] = true;
    if (spec.shardCount > 1)
        out["shard"] = std::to_string(spec.shardIndex) + "/" + std::to_string(spec.shardCount);
    return out;
}

json mergeSweeps(const std::vector<json>& shards)
{
    if (shards.empty())
        throw std::runtime_error("merge: no files");
    const json spec = {{"preset", shards[0].value("preset", "")},
                       {"seeds", shards[0].value("seeds", "")},
                       {"grid", shards[0].value("grid", json::array())}};
    int count = 0;
    std::vector<bool> seen;
    for (const auto& s : shards) {
        if (!s.contains("shard") || !s["shard"].is_string())
            throw std::runtime_error("merge: a file is not the output of `sweep --shard`");
        const std::string id = s["shard"];
        const auto slash = id.find('/');
        const int i = std::stoi(id.substr(0, slash));
        const int n = std::stoi(id.substr(slash + 1));
        if (count == 0) {
            count = n;
            seen.assign(static_cast<std::size_t>(n), false);
        }
        if (n != count || i < 1 || i > n)
            throw std::runtime_error("merge: shard " + id + " does not belong to a sweep in " + std::to_string(count) + " shards");
        if (seen[static_cast<std::size_t>(i - 1)])
            throw std::runtime_error("merge: shard " + id + " given twice");
        seen[static_cast<std::size_t>(i - 1)] = true;
        if (s.value("preset", "") != spec["preset"] || s.value("seeds", "") != spec["seeds"]
            || s.value("grid", json::array()) != spec["grid"])
            throw std::runtime_error("merge: shard " + id + " is from a different sweep");
    }
    for (std::size_t i = 0; i < seen.size(); ++i)
        if (!seen[i])
            throw std::runtime_error("merge: shard " + std::to_string(i + 1) + "/" + std::to_string(count) + " is missing");
    // Rebuild the work list and put every run back in its place.
    std::vector<GridAxis> grid;
    for (const auto& a : spec["grid"])
        grid.push_back(GridAxis{a["key"], a["values"].get<std::vector<std::string>>()});
    const auto cells = expandGrid(grid);
    const std::string seeds = spec["seeds"];
    const std::uint64_t first = std::stoull(seeds.substr(0, seeds.find('-')));
    const std::uint64_t last = std::stoull(seeds.substr(seeds.find('-') + 1));
    const std::size_t perCell = static_cast<std::size_t>(last - first + 1);
    std::vector<json> byUnit(cells.size() * perCell);
    std::vector<std::size_t> cursor(static_cast<std::size_t>(count), 0);
    std::vector<std::vector<const json*>> shardRuns(static_cast<std::size_t>(count));
    for (const auto& s : shards) {
        const std::string id = s["shard"];
        const auto i = static_cast<std::size_t>(std::stoi(id.substr(0, id.find('/'))) - 1);
        if (spec["grid"].empty()) {
            for (const auto& r : s["runs"])
                shardRuns[i].push_back(&r);
        } else {
            for (const auto& c : s["cells"])
                for (const auto& r : c["runs"])
                    shardRuns[i].push_back(&r);
        }
    }
    for (std::size_t k = 0; k < byUnit.size(); ++k) {
        const std::size_t sh = k % static_cast<std::size_t>(count);
        if (cursor[sh] >= shardRuns[sh].size())
            throw std::runtime_error("merge: shard " + std::to_string(sh + 1) + " has too few runs");
        byUnit[k] = *shardRuns[sh][cursor[sh]++];
    }
    std::vector<json> runsPerCell(cells.size(), json::array());
    for (std::size_t k = 0; k < byUnit.size(); ++k)
        runsPerCell[k / perCell].push_back(byUnit[k]);
    return assemble(spec, cells, runsPerCell);
}

} // namespace hbac
