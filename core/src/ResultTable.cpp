#include "hbac/ResultTable.hpp"

#include "hbac/Config.hpp"
#include "hbac/Files.hpp"
#include "hbac/GridSweep.hpp"
#include "hbac/Roles.hpp"
#include "hbac/Statistics.hpp"
#include "hbac/SweepReport.hpp"

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <set>

namespace hbac {

using json = nlohmann::json;

namespace {

/// A cell's printable values: a number (nullopt: none, printed "—") or a text.
struct Fields {
    std::map<std::string, std::optional<double>> numbers;
    std::map<std::string, std::string> texts;
    std::string seeds;             ///< a sweep's seeds ("1-30") and each one's success, for "paired"
    std::vector<bool> success;
};

struct Context {
    std::string path;           ///< the spec, as given
    std::filesystem::path folder;
    json formats = json::object();
    std::uint64_t firstSeed = 1, lastSeed = 1;
    int jobs = 1;
    std::map<std::string, Fields> done; ///< each distinct sweep or estimate, by its description
};

[[noreturn]] void refuse(const Context& c, const std::string& where, const std::string& why)
{
    throw ConfigError("table " + hbac::quoted(c.path) + ": " + (where.empty() ? "" : where + ": ") + why);
}

std::string text(const Context& c, const json& v, const std::string& where)
{
    if (!v.is_string() || v.get<std::string>().size() > 2000)
        refuse(c, where, "expected a string of at most 2000 characters");
    return v.get<std::string>();
}

std::vector<std::string> texts(const Context& c, const json& v, const std::string& where)
{
    if (!v.is_array() || v.size() > 64)
        refuse(c, where, "expected an array of at most 64 strings");
    std::vector<std::string> out;
    for (std::size_t k = 0; k < v.size(); ++k)
        out.push_back(text(c, v[k], where + "[" + std::to_string(k) + "]"));
    return out;
}

/// Whether `v` is an integer >= 0 (JSON from a file reads as unsigned, from code as signed).
bool whole(const json& v)
{
    return v.is_number_unsigned() || (v.is_number_integer() && v.get<std::int64_t>() >= 0);
}

std::pair<std::uint64_t, std::uint64_t> seedRange(const Context& c, const json& v, const std::string& where)
{
    auto one = [&](const json& s) {
        if (!whole(s) || s.get<std::uint64_t>() > (std::uint64_t(1) << 53))
            refuse(c, where, "expected [first, last], integer seeds in [0, 2^53]");
        return s.get<std::uint64_t>();
    };
    if (!v.is_array() || v.size() != 2)
        refuse(c, where, "expected [first, last]");
    const auto first = one(v[0]), last = one(v[1]);
    if (last < first || last - first >= 10000)
        refuse(c, where, "expected first <= last, at most 10000 seeds");
    return {first, last};
}

void onlyKeys(const Context& c, const json& cell, const std::set<std::string>& known, const std::string& where)
{
    for (auto it = cell.begin(); it != cell.end(); ++it)
        if (!known.count(it.key())) {
            std::string list;
            for (const auto& k : known)
                list += (list.empty() ? "" : ", ") + k;
            refuse(c, where + "." + it.key(), "unknown field (expected " + list + ")");
        }
}

Config presetWithEdits(const Context& c, const std::string& preset, const std::vector<std::string>& set,
                       const std::string& where)
{
    Config config;
    try {
        const std::filesystem::path p(preset);
        config = loadPreset(p.is_absolute() ? p.string() : (c.folder / p).string());
    } catch (const std::exception& e) {
        refuse(c, where, e.what());
    }
    for (std::size_t s = 0; s < set.size(); ++s) {
        try {
            applyAssignment(config, set[s]);
        } catch (const ConfigError& e) {
            refuse(c, where + ".set[" + std::to_string(s) + "]", e.what());
        }
    }
    try {
        validate(config);
    } catch (const ConfigError& e) {
        refuse(c, where, e.what());
    }
    return config;
}

std::optional<double> numberOf(const json& v)
{
    if (v.is_number())
        return v.get<double>();
    return std::nullopt;
}

/// The fields of a sweep's one cell (runGridSweep without a grid).
Fields sweepFields(const json& s, const std::vector<std::string>& controls)
{
    Fields f;
    f.seeds = s["seeds"].get<std::string>();
    for (const auto& r : s["runs"])
        f.success.push_back(r["success"].get<bool>());
    const int n = s["experiments"].get<int>(), k = s["successes"].get<int>();
    f.numbers["experiments"] = n;
    f.numbers["successes"] = k;
    f.texts["sr"] = std::to_string(k) + "/" + std::to_string(n);
    const auto& ci = s["successes_ci95"];
    f.texts["sr_ci"] = successRatio(k, n, ci[0].get<double>(), ci[1].get<double>());
    f.numbers["mean_trials"] = numberOf(s["mean_trials_to_success"]);
    f.numbers["median_trials"] = numberOf(s["median_trials_to_success"]);
    f.numbers["mean_steps"] = numberOf(s["mean_steps_to_success"]);
    f.numbers["median_steps"] = numberOf(s["median_steps_to_success"]);
    std::vector<double> plant;
    for (const auto& r : s["runs"])
        if (r["success"].get<bool>() && r["plant_steps_to_success"].is_number())
            plant.push_back(r["plant_steps_to_success"].get<double>());
    if (plant.empty()) {
        f.numbers["mean_plant_steps"] = std::nullopt;
        f.numbers["median_plant_steps"] = std::nullopt;
    } else {
        double sum = 0.0;
        for (double v : plant)
            sum += v;
        f.numbers["mean_plant_steps"] = sum / static_cast<double>(plant.size());
        f.numbers["median_plant_steps"] = median(plant);
    }
    if (s.contains("runs_working_frozen"))
        f.numbers["working_frozen"] = s["runs_working_frozen"].get<double>();
    const auto& phases = s["phases"];
    for (std::size_t p = 0; p < phases.size(); ++p) {
        const std::string name = "phase" + std::to_string(p + 1) + "_";
        f.numbers[name + "trials"] = phases[p]["mean_trials"].get<double>();
        f.numbers[name + "steps"] = phases[p]["mean_steps"].get<double>();
        f.numbers[name + "successes"] = phases[p]["successes"].get<double>();
    }
    for (const std::string& c : controls) {
        const json& p = s["paired"][c];
        f.numbers[c + "_successes"] = p["control"].get<double>();
        f.numbers[c + "_ours_only"] = p["treatment_only"].get<double>();
        f.numbers[c + "_its_only"] = p["control_only"].get<double>();
        f.texts[c + "_p"] = formatP(p["p"].get<double>());
        // Beside `top`: the successes without the top level are the control's, and those that
        // need it the ones only the runs have.
        if (c == "top") {
            f.numbers["without_top"] = p["control"].get<double>();
            f.numbers["needing_top"] = p["treatment_only"].get<double>();
        }
    }
    return f;
}

Fields rolesFields(const Config& config)
{
    const RoleEstimate e = estimateRoles(config, 1, 5000);
    Fields f;
    f.numbers["fast"] = e.fastTime;
    f.numbers["slow"] = e.slowTime;
    f.numbers["ratio"] = e.timeScaleRatio();
    for (const auto& v : e.variables)
        f.numbers[v.name] = v.timeConstant;
    return f;
}

std::string templateOf(const Context& c, const json& v, const std::string& where)
{
    const std::string t = text(c, v, where);
    if (c.formats.contains(t))
        return c.formats[t].get<std::string>();
    return t;
}

std::string render(const Context& c, const std::string& t, const Fields& f, const std::string& where)
{
    std::string out;
    for (std::size_t i = 0; i < t.size();) {
        if (t[i] != '{') {
            out += t[i++];
            continue;
        }
        const auto close = t.find('}', i);
        if (close == std::string::npos)
            refuse(c, where, "a '{' without its '}' in " + hbac::quoted(t));
        std::string name = t.substr(i + 1, close - i - 1);
        int digits = 0;
        if (const auto colon = name.find(':'); colon != std::string::npos) {
            const std::string d = name.substr(colon + 1);
            if (d.size() != 1 || d[0] < '0' || d[0] > '6')
                refuse(c, where, "expected {field:D} with D in 0..6, got " + hbac::quoted("{" + name + "}"));
            digits = d[0] - '0';
            name = name.substr(0, colon);
        }
        if (const auto it = f.texts.find(name); it != f.texts.end())
            out += it->second;
        else if (const auto n = f.numbers.find(name); n != f.numbers.end())
            out += n->second ? groupedNumber(*n->second, digits) : "—";
        else {
            std::string known;
            for (const auto& [k, v] : f.texts)
                known += (known.empty() ? "" : ", ") + k;
            for (const auto& [k, v] : f.numbers)
                known += ", " + k;
            refuse(c, where, "no field " + hbac::quoted(name) + " (this cell has " + known + ")");
        }
        i = close + 1;
    }
    return out;
}

/// A cell's fields, computed once for every cell that describes the same work.
const Fields& fieldsOf(Context& c, const json& cell, const std::string& where)
{
    std::vector<std::string> set;
    if (cell.contains("set"))
        set = texts(c, cell["set"], where + ".set");
    if (cell.contains("roles")) {
        onlyKeys(c, cell, {"roles", "set", "format"}, where);
        const std::string preset = text(c, cell["roles"], where + ".roles");
        const std::string key = json{{"roles", preset}, {"set", set}}.dump();
        if (!c.done.count(key))
            c.done[key] = rolesFields(presetWithEdits(c, preset, set, where + ".roles"));
        return c.done[key];
    }
    onlyKeys(c, cell, {"preset", "set", "seeds", "evaluate", "controls", "format", "none"}, where);
    const std::string preset = text(c, cell["preset"], where + ".preset");
    auto [first, last] = cell.contains("seeds") ? seedRange(c, cell["seeds"], where + ".seeds")
                                                : std::pair{c.firstSeed, c.lastSeed};
    int evaluate = 0;
    if (cell.contains("evaluate")) {
        if (!whole(cell["evaluate"]) || cell["evaluate"].get<int>() < 1 || cell["evaluate"].get<int>() > 1000)
            refuse(c, where + ".evaluate", "expected a number of starts in [1, 1000]");
        evaluate = cell["evaluate"].get<int>();
    }
    std::vector<std::string> controls;
    if (cell.contains("controls"))
        controls = texts(c, cell["controls"], where + ".controls");
    const std::string key = json{{"preset", preset}, {"set", set}, {"seeds", {first, last}},
                                 {"evaluate", evaluate}, {"controls", controls}}.dump();
    if (const auto it = c.done.find(key); it != c.done.end())
        return it->second;
    GridSweepSpec spec;
    spec.preset = preset;
    spec.base = presetWithEdits(c, preset, set, where + ".preset");
    spec.firstSeed = first;
    spec.lastSeed = last;
    spec.controls = controls;
    spec.plantSteps = true;
    spec.evaluateStarts = evaluate;
    try {
        for (const std::string& name : controls)
            checkControl(spec.base, name);
    } catch (const ConfigError& e) {
        refuse(c, where + ".controls", e.what());
    }
    return c.done[key] = sweepFields(runGridSweep(spec, c.jobs), controls);
}

/// The fields of the two cells of `row` that the cell at `where` names by their columns, its
/// `key` ("ratio" or "paired": [I, J], 0-based): each a sweep of this row or, where `estimates`,
/// also a time-scale estimate.
std::pair<const Fields*, const Fields*> namedColumns(Context& c, const json& row, const json& cell, const char* key,
                                                     bool estimates, const std::string& where)
{
    const json& r = cell[key];
    auto usable = [&](const json& v) {
        if (!whole(v) || v.get<std::size_t>() >= row.size())
            return false;
        const json& named = row[v.get<std::size_t>()];
        return named.is_object() && (named.contains("preset") || (estimates && named.contains("roles")));
    };
    if (!r.is_array() || r.size() != 2 || !usable(r[0]) || !usable(r[1]))
        refuse(c, where + "." + key, "expected [I, J], the 0-based columns of two sweeps of this row");
    const std::string rowWhere = where.substr(0, where.rfind('['));
    auto fields = [&](const json& v) {
        const std::size_t col = v.get<std::size_t>();
        return &fieldsOf(c, row[col], rowWhere + "[" + std::to_string(col) + "]");
    };
    const Fields* a = fields(r[0]);
    return {a, fields(r[1])};
}

std::string cellText(Context& c, const json& row, std::size_t k, const std::string& where)
{
    const json& cell = row[k];
    if (cell.is_string())
        return cell.get<std::string>();
    if (!cell.is_object())
        refuse(c, where, "expected a text or an object (a sweep, \"roles\", \"ratio\" or \"paired\")");
    if (cell.contains("ratio")) {
        onlyKeys(c, cell, {"ratio", "of", "digits"}, where);
        const std::string of = text(c, cell.value("of", json()), where + ".of");
        int digits = 2;
        if (cell.contains("digits")) {
            if (!whole(cell["digits"]) || cell["digits"].get<int>() > 6)
                refuse(c, where + ".digits", "expected 0..6");
            digits = cell["digits"].get<int>();
        }
        const auto [first, second] = namedColumns(c, row, cell, "ratio", true, where);
        auto value = [&](const Fields& f, std::size_t column) -> std::optional<double> {
            const auto it = f.numbers.find(of);
            if (it == f.numbers.end())
                refuse(c, where + ".of", "no number " + hbac::quoted(of) + " in column " + std::to_string(column));
            return it->second;
        };
        const auto a = value(*first, cell["ratio"][0].get<std::size_t>()),
                   b = value(*second, cell["ratio"][1].get<std::size_t>());
        if (!a || !b || *b == 0.0)
            return "—";
        return groupedNumber(*a / *b, digits);
    }
    if (cell.contains("paired")) {
        onlyKeys(c, cell, {"paired", "format"}, where);
        const auto [pa, pb] = namedColumns(c, row, cell, "paired", false, where);
        const Fields& a = *pa;
        const Fields& b = *pb;
        if (a.seeds != b.seeds || a.success.size() != b.success.size())
            refuse(c, where + ".paired", "the two sweeps do not run the same seeds");
        const json t = pairedTable(a.success, b.success);
        Fields f;
        for (const char* name : {"both", "treatment_only", "control_only", "neither"})
            f.numbers[name] = t[name].get<double>();
        f.numbers["ours_only"] = t["treatment_only"].get<double>();
        f.numbers["its_only"] = t["control_only"].get<double>();
        f.texts["p"] = formatP(t["p"].get<double>());
        if (!cell.contains("format"))
            refuse(c, where + ".format", "missing");
        return render(c, templateOf(c, cell["format"], where + ".format"), f, where);
    }
    if (!cell.contains("roles") && !cell.contains("preset"))
        refuse(c, where, "a cell object needs \"preset\" (a sweep), \"roles\", \"ratio\" or \"paired\"");
    if (!cell.contains("format"))
        refuse(c, where + ".format", "missing");
    const Fields& f = fieldsOf(c, cell, where);
    std::string t = templateOf(c, cell["format"], where + ".format");
    if (cell.contains("none") && f.numbers.count("successes") && *f.numbers.at("successes") == 0.0)
        t = templateOf(c, cell["none"], where + ".none");
    return render(c, t, f, where);
}

} // namespace

std::string resultTable(const json& spec, const std::string& path, int jobs)
{
    Context c;
    c.path = path;
    c.folder = std::filesystem::path(path).parent_path();
    c.jobs = jobs;
    if (!spec.is_object())
        refuse(c, "", "expected a JSON object");
    onlyKeys(c, spec, {"description", "seeds", "header", "formats", "rows"}, "");
    if (spec.contains("description"))
        text(c, spec["description"], "description");
    if (spec.contains("seeds"))
        std::tie(c.firstSeed, c.lastSeed) = seedRange(c, spec["seeds"], "seeds");
    if (spec.contains("formats")) {
        if (!spec["formats"].is_object())
            refuse(c, "formats", "expected an object of NAME: TEMPLATE");
        for (auto it = spec["formats"].begin(); it != spec["formats"].end(); ++it)
            text(c, it.value(), "formats." + it.key());
        c.formats = spec["formats"];
    }
    if (!spec.contains("header"))
        refuse(c, "header", "missing");
    const std::vector<std::string> header = texts(c, spec["header"], "header");
    if (header.empty())
        refuse(c, "header", "expected at least one column");
    if (!spec.contains("rows") || !spec["rows"].is_array() || spec["rows"].empty() || spec["rows"].size() > 200)
        refuse(c, "rows", "expected an array of 1 to 200 rows");
    std::string out = "|";
    std::string rule = "|";
    for (const auto& h : header) {
        out += " " + h + " |";
        rule += "---|";
    }
    out += "\n" + rule + "\n";
    const json& rows = spec["rows"];
    for (std::size_t r = 0; r < rows.size(); ++r) {
        const std::string where = "rows[" + std::to_string(r) + "]";
        if (!rows[r].is_array() || rows[r].size() != header.size())
            refuse(c, where, "expected " + std::to_string(header.size()) + " cells, as the header has columns");
        out += "|";
        for (std::size_t k = 0; k < rows[r].size(); ++k) {
            const std::string cell = cellText(c, rows[r], k, where + "[" + std::to_string(k) + "]");
            out += cell.empty() ? " |" : " " + cell + " |";
        }
        out += "\n";
    }
    return out;
}

std::string resultTable(const std::string& path, int jobs)
{
    json j;
    try {
        j = readJsonFile(path, "table");
    } catch (const FileError& e) {
        throw ConfigError(e.what());
    }
    return resultTable(j, path, jobs);
}

} // namespace hbac
