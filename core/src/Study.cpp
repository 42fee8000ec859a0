#include "hbac/Study.hpp"

#include "hbac/Files.hpp"
#include "hbac/Roles.hpp"
#include "hbac/Statistics.hpp"
#include "hbac/SweepReport.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <set>
#include <sstream>
#include <stdexcept>

namespace hbac {

using json = nlohmann::json;

namespace {

/// Each learner runs until success or its budget: no trial limit of its own.
constexpr int kNoTrialLimit = 10'000'000;
/// Samples of the time-scale estimate of each cell (estimateRoles' default), seed 1.
constexpr int kRoleSamples = 5000;

[[noreturn]] void refuse(const std::string& path, const std::string& where, const std::string& why)
{
    throw ConfigError("study " + hbac::quoted(path) + ": " + (where.empty() ? "" : where + ": ") + why);
}

const json& field(const json& j, const std::string& path, const char* key)
{
    if (!j.contains(key))
        refuse(path, key, "missing");
    return j[key];
}

std::string text(const json& v, const std::string& path, const std::string& where)
{
    if (!v.is_string() || v.get<std::string>().empty() || v.get<std::string>().size() > 1000)
        refuse(path, where, "expected a non-empty string of at most 1000 characters");
    return v.get<std::string>();
}

std::vector<std::string> texts(const json& v, const std::string& path, const std::string& where, std::size_t most)
{
    if (!v.is_array() || v.size() > most)
        refuse(path, where, "expected an array of at most " + std::to_string(most) + " strings");
    std::vector<std::string> out;
    for (std::size_t k = 0; k < v.size(); ++k)
        out.push_back(text(v[k], path, where + "[" + std::to_string(k) + "]"));
    return out;
}

std::uint64_t seed(const json& v, const std::string& path, const std::string& where)
{
    if (!v.is_number_integer() || (v.is_number_unsigned() ? v.get<std::uint64_t>() > (std::uint64_t(1) << 53)
                                                           : v.get<std::int64_t>() < 0))
        refuse(path, where, "expected an integer seed in [0, 2^53]");
    return v.get<std::uint64_t>();
}

/// The (params, runs) of each cell of a grid sweep's output: one cell, its top level, without a grid.
std::vector<std::pair<json, const json*>> cellsOf(const json& sweep)
{
    std::vector<std::pair<json, const json*>> out;
    if (sweep.contains("cells"))
        for (const auto& c : sweep["cells"])
            out.emplace_back(c["params"], &c["runs"]);
    else
        out.emplace_back(json::object(), &sweep["runs"]);
    return out;
}

/// The two time scales of each cell's plant (the first learner's configuration with the cell's
/// settings; every learner's plant is the same once the grid's plant keys are set).
json timeScales(const StudySpec& spec)
{
    json out = json::array();
    for (const auto& cell : expandGrid(spec.grid)) {
        Config c = spec.learners.front().config;
        json params = json::object();
        for (const auto& [k, v] : cell) {
            setParameter(c, k, v);
            params[k] = v;
        }
        const RoleEstimate e = estimateRoles(c, 1, kRoleSamples);
        out.push_back({{"params", params},
                       {"tau_fast_s", e.fastTime},
                       {"tau_slow_s", e.slowTime},
                       {"ratio", e.timeScaleRatio()}});
    }
    return out;
}

std::string number(double v, int precision)
{
    std::ostringstream o;
    o << std::setprecision(precision) << v;
    return o.str();
}

/// A count of steps to two significant figures: 6.7k, 83k, 1.1M.
std::string steps(double v)
{
    if (!(v >= 1000.0))
        return number(std::round(v), 3);
    const double digits = std::floor(std::log10(v)) - 1.0;
    const double r = std::round(v / std::pow(10.0, digits)) * std::pow(10.0, digits);
    const bool millions = r >= 1e6;
    const double q = r / (millions ? 1e6 : 1e3);
    std::ostringstream o;
    if (q >= 10.0)
        o << std::llround(q);
    else
        o << std::fixed << std::setprecision(1) << q;
    o << (millions ? "M" : "k");
    return o.str();
}

/// The grid's keys, as the cells' settings name them.
std::vector<std::string> gridKeys(const json& cells)
{
    std::vector<std::string> keys;
    if (!cells.empty())
        for (auto it = cells[0]["params"].begin(); it != cells[0]["params"].end(); ++it)
            keys.push_back(it.key());
    return keys;
}

std::string csvField(const std::string& s)
{
    if (s.find_first_of(",\"\n") == std::string::npos)
        return s;
    std::string q = "\"";
    for (char ch : s)
        q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
    return q + "\"";
}

} // namespace

StudySpec parseStudySpec(const json& j, const std::string& path)
{
    if (!j.is_object())
        refuse(path, "", "expected a JSON object");
    static const std::set<std::string> known = {"description", "learners", "grid", "seeds", "success", "budget", "controls"};
    for (auto it = j.begin(); it != j.end(); ++it)
        if (!known.count(it.key()))
            refuse(path, it.key(), "unknown field (expected description, learners, grid, seeds, success, budget, controls)");
    StudySpec spec;
    spec.path = path;
    spec.source = j;
    if (j.contains("description"))
        spec.description = text(j["description"], path, "description");
    const json& seeds = field(j, path, "seeds");
    if (!seeds.is_array() || seeds.size() != 2)
        refuse(path, "seeds", "expected [first, last]");
    spec.firstSeed = seed(seeds[0], path, "seeds[0]");
    spec.lastSeed = seed(seeds[1], path, "seeds[1]");
    if (spec.lastSeed < spec.firstSeed || spec.lastSeed - spec.firstSeed >= 100000)
        refuse(path, "seeds", "expected first <= last, at most 100000 seeds");
    const json& success = field(j, path, "success");
    if (success != "policy" && success != "trial")
        refuse(path, "success", "expected \"policy\" or \"trial\"");
    spec.success = success == "policy" ? SuccessCriterion::Policy : SuccessCriterion::Trial;
    const json& budget = field(j, path, "budget");
    if (!budget.is_number_integer() || budget.get<std::int64_t>() < 1 || budget.get<std::int64_t>() > 2'000'000'000)
        refuse(path, "budget", "expected an integer number of plant steps in [1, 2000000000]");
    spec.budget = budget.get<std::int64_t>();
    try {
        for (const std::string& axis : texts(field(j, path, "grid"), path, "grid", 8))
            spec.grid.push_back(parseGridAxis(axis));
        checkGrid(spec.grid);
    } catch (const ConfigError& e) {
        refuse(path, "grid", e.what());
    }
    std::size_t cells = 1;
    for (const auto& a : spec.grid)
        cells *= a.values.size();
    const std::filesystem::path folder = std::filesystem::path(path).parent_path();
    const json& learners = field(j, path, "learners");
    if (!learners.is_array() || learners.empty() || learners.size() > 32)
        refuse(path, "learners", "expected an array of 1 to 32 learners");
    if (cells * learners.size() * (spec.lastSeed - spec.firstSeed + 1) > 1'000'000)
        refuse(path, "", "more than 1,000,000 runs (learners x cells x seeds)");
    if (j.contains("controls"))
        spec.controls = texts(j["controls"], path, "controls", 8);
    for (const std::string& name : spec.controls)
        if (name != "top" && name != "induction" && name != "flat" && name != "explore" && name.find('=') == std::string::npos)
            refuse(path, "controls", "unknown control " + hbac::quoted(name) + " (expected top, induction, flat, explore, KEY=VALUE)");
    std::set<std::string> names;
    for (std::size_t k = 0; k < learners.size(); ++k) {
        const std::string where = "learners[" + std::to_string(k) + "]";
        const json& l = learners[k];
        if (!l.is_object())
            refuse(path, where, "expected an object with name, preset and set");
        for (auto it = l.begin(); it != l.end(); ++it)
            if (it.key() != "name" && it.key() != "preset" && it.key() != "set")
                refuse(path, where + "." + it.key(), "unknown field (expected name, preset, set)");
        StudyLearner learner;
        learner.name = text(field(l, path, "name"), path, where + ".name");
        if (!names.insert(learner.name).second)
            refuse(path, where + ".name", hbac::quoted(learner.name) + " is given twice");
        learner.preset = text(field(l, path, "preset"), path, where + ".preset");
        if (l.contains("set"))
            learner.set = texts(l["set"], path, where + ".set", 64);
        try {
            const std::filesystem::path p(learner.preset);
            learner.config = loadPreset(p.is_absolute() ? p.string() : (folder / p).string());
        } catch (const std::exception& e) {
            refuse(path, where + ".preset", e.what());
        }
        Config& c = learner.config;
        for (std::size_t s = 0; s < learner.set.size(); ++s) {
            try {
                applyAssignment(c, learner.set[s]);
            } catch (const ConfigError& e) {
                refuse(path, where + ".set[" + std::to_string(s) + "]", e.what());
            }
        }
        c.experiment.success = spec.success;
        c.experiment.max_steps = static_cast<int>(spec.budget);
        c.experiment.max_trials = kNoTrialLimit;
        c.phases.top_max_trials = kNoTrialLimit;
        try {
            validate(c);
            for (const auto& cell : expandGrid(spec.grid)) {
                Config d = c;
                for (const auto& [key, value] : cell)
                    setParameter(d, key, value);
                validate(d);
            }
            for (const std::string& name : spec.controls)
                if (name != "top" && name != "induction" && name != "flat" && name != "explore")
                    checkControl(c, name);
        } catch (const ConfigError& e) {
            refuse(path, where, e.what());
        }
        spec.learners.push_back(std::move(learner));
    }
    return spec;
}

StudySpec loadStudySpec(const std::string& path)
{
    json j;
    try {
        j = readJsonFile(path, "study");
    } catch (const FileError& e) {
        throw ConfigError(e.what());
    }
    return parseStudySpec(j, path);
}

StudySpec quickStudy(StudySpec spec)
{
    spec.lastSeed = std::min(spec.lastSeed, spec.firstSeed + 1);
    for (auto& axis : spec.grid)
        if (axis.values.size() > 2)
            axis.values = {axis.values.front(), axis.values.back()};
    spec.budget = std::min<std::int64_t>(spec.budget, 20000);
    for (auto& l : spec.learners)
        l.config.experiment.max_steps = static_cast<int>(spec.budget);
    spec.source["quick"] = true;
    return spec;
}

json runStudy(const StudySpec& spec, int jobs)
{
    json learners = json::array();
    for (const StudyLearner& l : spec.learners) {
        GridSweepSpec s;
        s.preset = l.preset;
        s.base = l.config;
        s.grid = spec.grid;
        s.firstSeed = spec.firstSeed;
        s.lastSeed = spec.lastSeed;
        s.shardIndex = spec.shardIndex;
        s.shardCount = spec.shardCount;
        s.plantSteps = true;
        for (const std::string& name : spec.controls) {
            try {
                checkControl(l.config, name);
                s.controls.push_back(name);
            } catch (const ConfigError&) {
                // A control that does not apply to this learner (induction beside a learner
                // without it, flat beside a flat one) is not run beside it.
            }
        }
        json sweep = runGridSweep(s, jobs);
        learners.push_back({{"name", l.name}, {"preset", l.preset}, {"set", l.set}, {"sweep", std::move(sweep)}});
    }
    json out = {{"study", spec.source},
                {"budget", spec.budget},
                {"seeds", json::array({spec.firstSeed, spec.lastSeed})},
                {"time_scales", timeScales(spec)},
                {"learners", learners}};
    if (spec.shardCount > 1)
        out["shard"] = std::to_string(spec.shardIndex) + "/" + std::to_string(spec.shardCount);
    out["cells"] = studySummary(out);
    return out;
}

json studySummary(const json& study)
{
    const json& scales = study.at("time_scales");
    const json& all = study.at("learners");
    json cells = json::array();
    for (std::size_t c = 0; c < scales.size(); ++c) {
        json cell = scales[c];
        json learners = json::object();
        std::vector<bool> reference; // the first learner's outcome on each seed
        for (std::size_t li = 0; li < all.size(); ++li) {
            const json& l = all[li];
            const auto cellsOfLearner = cellsOf(l.at("sweep"));
            if (c >= cellsOfLearner.size())
                throw std::runtime_error("learner " + hbac::quoted(l.at("name").get<std::string>()) + " has "
                                         + std::to_string(cellsOfLearner.size()) + " cells, expected " + std::to_string(scales.size()));
            if (cellsOfLearner[c].first != cell.at("params"))
                throw std::runtime_error("learner " + hbac::quoted(l.at("name").get<std::string>()) + ": cell "
                                         + std::to_string(c) + " is not the cell of its time scales");
            const json& runs = *cellsOfLearner[c].second;
            int successes = 0;
            std::vector<double> steps;
            std::vector<bool> outcome;
            for (const auto& r : runs) {
                outcome.push_back(r.at("success").get<bool>());
                if (outcome.back()) {
                    ++successes;
                    steps.push_back(r.at("plant_steps_to_success").get<double>());
                }
            }
            const int n = static_cast<int>(runs.size());
            const Interval ci = wilsonInterval(successes, n, kZ95);
            const double m = median(steps);
            json entry = {{"successes", successes},
                          {"experiments", n},
                          {"ratio_ci95", json::array({ci.lo, ci.hi})},
                          {"median_plant_steps_to_success", std::isnan(m) ? json(nullptr) : json(m)}};
            if (li == 0) {
                reference = outcome;
            } else if (outcome.size() == reference.size()) {
                // Beside the first learner on the same seeds: the paired table and McNemar's exact p.
                const json t = pairedTable(outcome, reference);
                entry["paired"] = {{"against", all[0].at("name")}, {"both", t["both"]}, {"treatment_only", t["treatment_only"]},
                                   {"control_only", t["control_only"]}, {"neither", t["neither"]}, {"p", t["p"]}};
            }
            learners[l.at("name").get<std::string>()] = std::move(entry);
        }
        cell["learners"] = learners;
        cells.push_back(cell);
    }
    return cells;
}

bool isStudyResult(const json& j)
{
    return j.is_object() && j.contains("study") && j.contains("learners");
}

json mergeStudies(const std::vector<json>& shards, const std::vector<std::string>& names)
{
    if (shards.empty())
        throw std::runtime_error("no files");
    auto nameOf = [&](std::size_t i) {
        return i < names.size() ? "shard " + hbac::quoted(names[i]) : "shard " + std::to_string(i + 1);
    };
    auto bad = [&](std::size_t i, const std::string& why) {
        throw std::runtime_error(nameOf(i) + ": " + why);
    };
    const json& first = shards[0];
    for (std::size_t i = 0; i < shards.size(); ++i) {
        const json& s = shards[i];
        if (!isStudyResult(s) || !s.contains("time_scales") || !s["time_scales"].is_array()
            || !s["learners"].is_array() || !s.contains("budget") || !s.contains("seeds"))
            bad(i, "not the output of `study` (fields 'study', 'budget', 'seeds', 'time_scales' and 'learners')");
        if (!s.contains("shard") || !s["shard"].is_string())
            bad(i, "not the output of `study --shard I/N` (no field 'shard')");
        // One study: the same spec as read (its learners' presets and edits, grid, seeds,
        // criterion, budget and controls) and the same plant time scales.
        if (s["study"] != first["study"] || s["budget"] != first["budget"] || s["seeds"] != first["seeds"])
            bad(i, "is from a different study (its spec differs from the first shard's)");
        if (s["time_scales"] != first["time_scales"])
            bad(i, "field 'time_scales' differs from the first shard's");
        if (s["learners"].size() != first["learners"].size())
            bad(i, "field 'learners': expected " + std::to_string(first["learners"].size()) + " learners");
        for (std::size_t k = 0; k < s["learners"].size(); ++k) {
            const json& l = s["learners"][k];
            const json& f = first["learners"][k];
            if (!l.is_object() || !l.contains("sweep") || !l.contains("name") || l.value("name", json()) != f.value("name", json())
                || l.value("preset", json()) != f.value("preset", json()) || l.value("set", json()) != f.value("set", json()))
                bad(i, "field 'learners[" + std::to_string(k) + "]': not the first shard's learner");
            if (l["sweep"].value("shard", json()) != s["shard"])
                bad(i, "field 'learners[" + std::to_string(k) + "].sweep.shard': not the study's shard " + s["shard"].dump());
        }
    }
    json learners = json::array();
    for (std::size_t k = 0; k < first["learners"].size(); ++k) {
        std::vector<json> sweeps;
        for (const auto& s : shards)
            sweeps.push_back(s["learners"][k]["sweep"]);
        json merged;
        try {
            merged = mergeSweeps(sweeps, names);
        } catch (const std::exception& e) {
            throw std::runtime_error(std::string(e.what()) + " (learner "
                                     + hbac::quoted(first["learners"][k]["name"].get<std::string>()) + ")");
        }
        json l = first["learners"][k];
        l["sweep"] = std::move(merged);
        learners.push_back(std::move(l));
    }
    // What a shard says of its runs must be what they give (its runs are checked above).
    for (std::size_t i = 0; i < shards.size(); ++i) {
        const json& s = shards[i];
        if (s.contains("cells")) {
            json recomputed;
            try {
                recomputed = studySummary(s);
            } catch (const std::exception& e) {
                bad(i, e.what());
            }
            if (s["cells"] != recomputed)
                bad(i, "field 'cells' is not what its runs give");
        }
    }
    json out = {{"study", first["study"]},
                {"budget", first["budget"]},
                {"seeds", first["seeds"]},
                {"time_scales", first["time_scales"]},
                {"learners", learners}};
    out["cells"] = studySummary(out);
    return out;
}

std::string studyCsv(const json& study)
{
    std::ostringstream o;
    const json& cells = study.at("cells");
    const std::vector<std::string> keys = gridKeys(cells);
    for (const auto& k : keys)
        o << csvField(k) << ",";
    o << "tau_fast_s,tau_slow_s,ratio,learner,successes,experiments,ratio_low,ratio_high,median_plant_steps_to_success,"
         "only_this,only_first,p\n";
    for (const auto& cell : cells)
        for (const auto& l : study.at("learners")) {
            const std::string name = l.at("name");
            const json& s = cell["learners"][name];
            for (const auto& k : keys)
                o << csvField(cell["params"][k].get<std::string>()) << ",";
            o << number(cell["tau_fast_s"].get<double>(), 6) << "," << number(cell["tau_slow_s"].get<double>(), 6) << ","
              << number(cell["ratio"].get<double>(), 6) << "," << csvField(name) << "," << s["successes"].get<int>() << ","
              << s["experiments"].get<int>() << "," << number(s["ratio_ci95"][0].get<double>(), 6) << ","
              << number(s["ratio_ci95"][1].get<double>(), 6) << ",";
            if (!s["median_plant_steps_to_success"].is_null())
                o << number(s["median_plant_steps_to_success"].get<double>(), 10);
            o << ",";
            if (s.contains("paired"))
                o << s["paired"]["treatment_only"].get<int>() << "," << s["paired"]["control_only"].get<int>() << ","
                  << number(s["paired"]["p"].get<double>(), 6);
            else
                o << ",,";
            o << "\n";
        }
    return o.str();
}

std::string studyMarkdown(const json& study)
{
    std::ostringstream o;
    const json& cells = study.at("cells");
    const std::vector<std::string> keys = gridKeys(cells);
    o << "|";
    for (const auto& k : keys)
        o << " " << k << " |";
    o << " τ_slow/τ_fast |";
    for (const auto& l : study.at("learners"))
        o << " " << l.at("name").get<std::string>() << " |";
    o << "\n|";
    for (std::size_t k = 0; k < keys.size() + 1 + study.at("learners").size(); ++k)
        o << "---|";
    o << "\n";
    for (const auto& cell : cells) {
        o << "|";
        for (const auto& k : keys)
            o << " " << cell["params"][k].get<std::string>() << " |";
        o << " " << number(cell["ratio"].get<double>(), 3) << " |";
        for (const auto& l : study.at("learners")) {
            const json& s = cell["learners"][l.at("name").get<std::string>()];
            o << " " << s["successes"].get<int>() << "/" << s["experiments"].get<int>();
            if (!s["median_plant_steps_to_success"].is_null())
                o << ", " << steps(s["median_plant_steps_to_success"].get<double>());
            if (s.contains("paired")) {
                const json& q = s["paired"];
                o << " (" << q["treatment_only"].get<int>() << ":" << q["control_only"].get<int>() << ", "
                  << formatP(q["p"].get<double>()) << ")";
            }
            o << " |";
        }
        o << "\n";
    }
    const std::string first = study.at("learners")[0].at("name").get<std::string>();
    o << "\nEach entry: successes / experiments, the median plant steps to success (k: thousand, M: million), and (a:b, p) beside "
      << first << " on the same seeds: a seeds on which only this learner succeeded, b on which only "
      << first << " did, McNemar's exact p.\n";
    return o.str();
}

} // namespace hbac
