#include "hbac/Config.hpp"
#include "hbac/Numbers.hpp"
#include "hbac/Roles.hpp"

#include "hbac/Files.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

namespace hbac {

using nlohmann::json;

namespace {

using Type = ParamInfo::Type;

/// Objects add ".key"; the two lists of the configuration, levels and hierarchy.periods, add
/// "[i]". Leaves keep the key's spelling (aliases are read later).
void flatten(const json& j, const std::string& prefix, std::vector<std::pair<std::string, json>>& out)
{
    if (j.is_array()) {
        for (std::size_t i = 0; i < j.size(); ++i) {
            const std::string key = prefix + "[" + std::to_string(i) + "]";
            if (j[i].is_structured())
                flatten(j[i], key, out);
            else
                out.emplace_back(key, j[i]);
        }
        return;
    }
    for (auto it = j.begin(); it != j.end(); ++it) {
        const std::string key = prefix.empty() ? it.key() : prefix + "." + it.key();
        if (it->is_object() || (it->is_array() && (key == "levels" || key == "hierarchy.periods")))
            flatten(*it, key, out);
        else
            out.emplace_back(key, *it);
    }
}

/// Whether a key is one of a level above the first (levels[1].* to levels[5].*): the lists of
/// keys name a level's keys once, as levels[i].*.
bool upperLevelKey(const std::string& key)
{
    return levelOfKey(key) > 0;
}

std::string validKeysText()
{
    std::string s;
    for (const auto& p : parameterTable()) {
        if (upperLevelKey(p.key))
            continue;
        if (!s.empty())
            s += ", ";
        s += everyLevelKey(p.key);
    }
    return s + " (levels[i] for level i + 1, i from 0 to " + std::to_string(kMaxLevels - 1)
        + "; bac, bac2 and bac3 stand for levels[0], levels[1] and levels[2])";
}

std::string rangeText(const ParamInfo& p)
{
    switch (p.type) {
    case Type::Real:
        return "a number in [" + formatNumber(p.min) + ", " + formatNumber(p.max) + "]";
    case Type::Integer:
        return "an integer in [" + formatNumber(p.min) + ", " + formatNumber(p.max) + "]";
    case Type::Choice: {
        std::string s = "one of: ";
        for (std::size_t i = 0; i < p.choices.size(); ++i)
            s += (i ? ", " : "") + p.choices[i];
        return s;
    }
    case Type::Text:
        return "a string";
    }
    return "";
}

/// A JSON value in an error message: at most kMaxQuoted characters of it.
std::string shown(const json& v)
{
    const std::string d = v.dump();
    return d.size() <= kMaxQuoted ? d : d.substr(0, kMaxQuoted) + "... (" + std::to_string(d.size()) + " characters)";
}

/// Checks a value of the key `given` (as the user spelt it, perhaps an alias of p.key) and sets it.
void checkAndSet(const ParamInfo& p, Config& c, const json& v, const std::string& given)
{
    const std::string named = given == p.key ? quoted(p.key) : quoted(given) + " (" + p.key + ")";
    auto fail = [&](const std::string& why) {
        throw ConfigError("parameter " + named + ": " + why + "; expected " + rangeText(p));
    };
    switch (p.type) {
    case Type::Real:
    case Type::Integer: {
        if (!v.is_number())
            fail("value " + shown(v) + " is not a number");
        // An integer is compared exactly (2^53 + 1 is not 2^53); the ranges are whole numbers.
        if (v.is_number_unsigned() || v.is_number_integer()) {
            const bool below = v.is_number_unsigned() ? p.min > 0 && v.get<std::uint64_t>() < static_cast<std::uint64_t>(p.min)
                                                      : static_cast<long double>(v.get<std::int64_t>()) < static_cast<long double>(p.min);
            const bool above = v.is_number_unsigned()
                ? p.max < 0 || (p.max < 1.8e19 && v.get<std::uint64_t>() > static_cast<std::uint64_t>(p.max))
                : static_cast<long double>(v.get<std::int64_t>()) > static_cast<long double>(p.max);
            if (below || above)
                fail("value " + shown(v) + " is out of range");
            break;
        }
        const double d = v.get<double>();
        if (!std::isfinite(d))
            fail("value is not finite");
        if (p.type == Type::Integer && std::floor(d) != d)
            fail("value " + shown(v) + " is not an integer");
        if (d < p.min || d > p.max)
            fail("value " + shown(v) + " is out of range");
        break;
    }
    case Type::Choice: {
        if (!v.is_string())
            fail("value " + shown(v) + " is not a string");
        const auto s = v.get<std::string>();
        bool ok = false;
        for (const auto& ch : p.choices)
            ok = ok || ch == s;
        if (!ok)
            fail("value '" + s + "' is not valid");
        break;
    }
    case Type::Text:
        if (!v.is_string())
            fail("value " + shown(v) + " is not a string");
        break;
    }
    p.set(c, v);
}

} // namespace

const LessonStep* Lesson::forPhase(const std::string& phase) const
{
    for (const auto& s : steps)
        if (s.phase == phase)
            return &s;
    return nullptr;
}

namespace {

Lesson lessonFromJson(const json& j)
{
    auto fail = [](const std::string& what) { throw ConfigError("lesson: " + what); };
    if (!j.is_object())
        fail("must be an object with \"title\" and \"steps\"");
    Lesson l;
    for (auto it = j.begin(); it != j.end(); ++it) {
        if (it.key() == "title") {
            if (!it->is_string() || it->get<std::string>().empty())
                fail("\"title\" must be a non-empty string");
            l.title = it->get<std::string>();
        } else if (it.key() == "steps") {
            if (!it->is_array() || it->empty())
                fail("\"steps\" must be a non-empty array");
            for (std::size_t k = 0; k < it->size(); ++k) {
                const json& s = (*it)[k];
                const std::string where = "steps[" + std::to_string(k) + "]";
                if (!s.is_object())
                    fail(where + " must be an object");
                LessonStep step;
                for (auto f = s.begin(); f != s.end(); ++f) {
                    if (!f->is_string())
                        fail(where + "." + f.key() + " must be a string");
                    const std::string v = f->get<std::string>();
                    if (f.key() == "phase")
                        step.phase = v;
                    else if (f.key() == "watch")
                        step.watch = v;
                    else if (f.key() == "equation")
                        step.equation = v;
                    else if (f.key() == "try")
                        step.next = v;
                    else
                        fail("unknown key '" + f.key() + "' in " + where
                             + " (valid: phase, watch, equation, try)");
                }
                if (step.phase.empty())
                    fail(where + " needs a \"phase\" (\"learning\", \"I\", \"II\", ...)");
                if (l.forPhase(step.phase))
                    fail(where + ": phase '" + step.phase + "' given twice");
                l.steps.push_back(std::move(step));
            }
        } else {
            fail("unknown key '" + it.key() + "' (valid: title, steps)");
        }
    }
    if (l.title.empty())
        fail("\"title\" is missing");
    if (l.steps.empty())
        fail("\"steps\" is missing");
    return l;
}

json lessonToJson(const Lesson& l)
{
    json steps = json::array();
    for (const auto& s : l.steps)
        steps.push_back({{"phase", s.phase}, {"watch", s.watch}, {"equation", s.equation}, {"try", s.next}});
    return {{"title", l.title}, {"steps", steps}};
}

} // namespace

std::vector<std::pair<std::string, json>> configLeaves(const json& j)
{
    if (!j.is_object())
        throw ConfigError("a preset must be a JSON object, not " + std::string(j.type_name()));
    std::vector<std::pair<std::string, json>> leaves;
    flatten(j, "", leaves);
    for (auto& leaf : leaves)
        leaf.first = canonicalKey(leaf.first);
    return leaves;
}

Config configFromJson(const json& input, Config base)
{
    if (!input.is_object())
        throw ConfigError("a preset must be a JSON object, not " + std::string(input.type_name()));
    json j = input;
    if (j.contains("lesson")) {
        base.lesson = lessonFromJson(j["lesson"]);
        j.erase("lesson");
    }
    std::vector<std::pair<std::string, json>> leaves; // as spelt
    flatten(j, "", leaves);
    // One key, one value: "plant.servo_rate_hz" beside "plant": {"servo_rate_hz"}, or "bac.gamma"
    // beside "levels[0].gamma", is refused.
    std::vector<std::string> keys;
    for (const auto& leaf : leaves)
        keys.push_back(canonicalKey(leaf.first));
    std::sort(keys.begin(), keys.end());
    if (const auto twice = std::adjacent_find(keys.begin(), keys.end()); twice != keys.end())
        throw ConfigError("key " + hbac::quoted(*twice) + " is given twice (dotted and nested, or by its alias "
                          + hbac::quoted(legacyKey(*twice)) + "); give it once");
    for (const auto& [key, value] : leaves) {
        const ParamInfo* p = findParameter(key);
        if (!p)
            throw ConfigError("unknown key " + quoted(key) + "; valid keys: " + validKeysText());
        checkAndSet(*p, base, value, key);
    }
    validate(base);
    return base;
}

Config loadPreset(const std::string& path)
{
    json j;
    try {
        j = readJsonFile(path, "preset");
    } catch (const FileError& e) {
        throw ConfigError(e.what());
    }
    try {
        return configFromJson(j);
    } catch (const ConfigError& e) {
        throw ConfigError("preset " + quoted(path) + ": " + e.what());
    }
}

void applyAssignment(Config& c, const std::string& assignment)
{
    const auto eq = assignment.find('=');
    if (eq == std::string::npos || eq == 0)
        throw ConfigError(quoted(assignment) + " is not of the form key=value");
    setParameter(c, assignment.substr(0, eq), assignment.substr(eq + 1));
}

std::string findPresetsDirectory(const std::string& exeDir, const std::string& fallback)
{
    if (const char* env = std::getenv("HBAC_PRESETS"); env && *env)
        return env;
    for (const char* rel : {"../share/hbac-workbench/presets", "../../presets", "../presets"}) {
        const auto p = std::filesystem::path(exeDir) / rel;
        std::error_code ec;
        if (std::filesystem::is_directory(p, ec))
            return std::filesystem::weakly_canonical(p, ec).string();
    }
    return fallback;
}

std::string bundledPresetPath(const std::string& name, const std::string& dir)
{
    std::error_code ec;
    if (std::filesystem::is_regular_file(name, ec))
        return name;
    std::filesystem::path bundled = std::filesystem::path(dir) / name;
    if (bundled.extension() != ".json")
        bundled += ".json";
    return bundled.string();
}

void setParameter(Config& c, const std::string& key, const std::string& value)
{
    const ParamInfo* p = findParameter(key);
    if (!p)
        throw ConfigError("unknown key " + quoted(key) + "; valid keys: " + validKeysText());
    json v;
    if (p->type == Type::Integer) {
        // The one number grammar (hbac/Numbers.hpp): decimal, exact, no spaces, no hexadecimal.
        const Reading<std::int64_t> r = readDecimalInteger(value, std::numeric_limits<std::int64_t>::min(),
                                                           std::numeric_limits<std::int64_t>::max());
        if (!r.problem.empty())
            throw ConfigError("parameter " + quoted(key) + ": " + quoted(value) + " " + r.problem + "; expected "
                              + rangeText(*p));
        v = r.value;
    } else if (p->type == Type::Real) {
        const Reading<double> r = readDecimalNumber(value);
        if (!r.problem.empty())
            throw ConfigError("parameter " + quoted(key) + ": " + quoted(value) + " " + r.problem + "; expected "
                              + rangeText(*p));
        v = r.value;
    } else {
        v = value;
    }
    Config edited = c; // a rejected edit leaves c unchanged
    checkAndSet(*p, edited, v, key);
    validate(edited);
    c = std::move(edited);
}

json configToJson(const Config& c)
{
    json flat = json::object();
    for (const auto& p : parameterTable())
        flat[parameterPointer(p.key)] = p.get(c);
    json out = flat.unflatten();
    if (!c.lesson.empty())
        out["lesson"] = lessonToJson(c.lesson);
    return out;
}

void validate(const Config& c)
{
    // A trial must be able to start inside the bounds.
    if (c.start.x >= c.plant.x_limit)
        throw ConfigError("start.x (" + formatNumber(c.start.x) + ") must be below plant.x_limit ("
                          + formatNumber(c.plant.x_limit) + ")");
    if (c.start.theta_deg >= c.plant.theta_limit_deg)
        throw ConfigError("start.theta_deg (" + formatNumber(c.start.theta_deg)
                          + ") must be below plant.theta_limit_deg ("
                          + formatNumber(c.plant.theta_limit_deg) + ")");
    // The single level's pretraining keeps every sample: bounded in memory.
    constexpr int kMaxPretrainSamples = 2'000'000;
    if (c.hierarchy.levels <= 1 && c.architecture == Architecture::Indirect
        && c.levels[0].model.train_steps > kMaxPretrainSamples)
        throw ConfigError("levels[0].model.train_steps (" + std::to_string(c.levels[0].model.train_steps)
                          + ") would keep about " + std::to_string(c.levels[0].model.train_steps * 72LL / 1000000)
                          + " MB of pretraining samples; a single level takes at most 2000000 (144 MB)");
    // Its steps are bounded too: loading a run saved during them replays their samples and
    // shuffles, which takes time in proportion.
    constexpr long long kMaxPretrainSteps = 100'000'000;
    const long long steps = static_cast<long long>(c.levels[0].model.train_steps) * (1LL + c.levels[0].model.epochs);
    if (c.hierarchy.levels <= 1 && c.architecture == Architecture::Indirect && steps > kMaxPretrainSteps)
        throw ConfigError("levels[0].model.train_steps × (1 + levels[0].model.epochs) = " + std::to_string(steps)
                          + " pretraining steps; a single level takes at most 100000000");
    if (c.phases.zero_level != 0 && (c.phases.zero_level < 2 || c.phases.zero_level >= c.hierarchy.levels))
        throw ConfigError(c.hierarchy.levels < 3
            ? "phases.zero_level = " + std::to_string(c.phases.zero_level) + " holds a level between the lowest "
              "and the top, which needs hierarchy.levels = 3 or more (it is " + std::to_string(c.hierarchy.levels)
              + "); the top level's control is phases.top_policy = zero"
            : "phases.zero_level (" + std::to_string(c.phases.zero_level) + ") must be 0 or "
              + (c.hierarchy.levels == 3 ? std::string("2 (the level") : "from 2 to " + std::to_string(c.hierarchy.levels - 1) + " (a level")
              + " between the lowest and the top); the top level's control is phases.top_policy = zero");
    // A role to be found from the time constants must be found: refused here (on opening the
    // preset, on the edit) rather than when the run is built.
    if (c.hierarchy.levels > 1 && c.hierarchy.roles == RoleChoice::Auto)
        roleFromTimeConstants(c);
}

std::string presetReferenceMarkdown()
{
    std::ostringstream os;
    os << "# Preset reference\n\n"
          "<!-- Generated by `hbac-cli keys --markdown`; a test checks that it is current. -->\n\n"
          "A preset is a JSON object. Keys may be nested objects (`{\"plant\": {\"servo_rate_hz\": "
          "25}}`) or dotted (`\"plant.servo_rate_hz\": 25`); a preset names only what it changes "
          "from the defaults below. An unknown key, a value of the wrong type or out of range is "
          "an error naming the key. `hbac-cli train --set key=value` overrides any key.\n\n"
          "A preset may also carry a `lesson`, which the engine ignores and the workbench shows "
          "beside the run (the presets in `presets/lessons/`): `{\"title\": ..., \"steps\": "
          "[{\"phase\": \"I\", \"watch\": ..., \"equation\": ..., \"try\": ...}, ...]}`, one step "
          "per phase (`learning` for a single level, `I`, `II`, ... for a hierarchy). The seed a "
          "lesson runs with is its `experiment.seed`.\n\n"
          "## Conventions\n\n"
          "- **Sign.** The reinforcement r of eq. 22 grows with the distance from the centre, so "
          "it is a cost. The critic output p predicts the discounted sum of future costs (eq. 10) "
          "and the action network is trained to *decrease* p; the paper's \"increase p\" is read "
          "as \"improve p\". The failure-driven alternative uses the same sign: r = 1 on failure, "
          "0 otherwise.\n"
          "- **Failure target.** When a trial fails at step t+1 the critic target is "
          "r_{t+1} + gamma * p_fail with p_fail = failure_value * r_{t+1} / (1 - gamma): the "
          "cost of staying at the failing state forever. With eq. 22, r >= 1 at any failure, so "
          "failing is never cheaper than staying near the bounds; a target of 0 would make early "
          "failure look attractive.\n"
          "- **Pole length.** L of eqs. cp1-cp2 is used as written (1.0 m). The classic pole.c "
          "uses the half-length 0.5 m; set `plant.pole_length` to 0.5 to match it.\n"
          "- **Force.** The action y is a scalar; the force is force_max * clip(y, -1, 1), held "
          "for one control interval. Exploration noise of std. dev. `bac.noise` is added to y; "
          "the learning feedback uses the noise-free action.\n"
          "- **Critic.** TD(0) (eqs. 20, 30). The Direct BAC's critic sees the state and the "
          "action; its target uses the next noise-free action.\n"
          "- **Indirect action update.** dp/dy is the critic's input gradient at the model's "
          "predicted next state for the noise-free action, chained through the model's "
          "input gradient with respect to the action.\n"
          "- **Hierarchy.** `hierarchy.levels` = 2 is the two-level BAC of Sec. 4; level 1 uses "
          "the `levels[0].*` keys, level 2 the `levels[1].*` keys, and so on up to 6 levels; a "
          "preset may give them as a list, `\"levels\": [{...}, {...}]`. The keys of earlier "
          "files are aliases that still load: `bac.*`, `bac2.*` and `bac3.*` for the first three "
          "levels, `hierarchy.period` and `hierarchy.period3` for `hierarchy.periods[0]` and "
          "`hierarchy.periods[1]`. Level 2 steps once every `hierarchy.periods[0]` (N) steps of "
          "level 1, level 3 once every `hierarchy.periods[1]` steps of level 2, ...; its action, the plan Y in "
          "[-1, 1], is an input of the action and critic networks of the level below, not of its "
          "model. A level's reinforcement is the mean of its per-step cost over its own interval "
          "(for level 1 that is the cost of one step). The explicit role of eq. 40 is "
          "r' = ((theta - theta_plan) / theta_r)^2 with theta_plan = Y * "
          "`hierarchy.plan_angle_deg`: dividing by theta_r (12 deg) puts it on the scale of eq. "
          "22. The failure target is `failure_value` * max(r, 1) / (1 - gamma), so a failure costs "
          "at least a unit cost forever even when the role's own cost is small at the failing "
          "state.\n"
          "- **Phases.** Indirect: I level-1 model, II level-1 action and critic under random "
          "plans (uniform in [-`phases.plan_range`, `phases.plan_range`]), III level-2 model under "
          "random plans (uniform in [-`levels[1].model.random_action`, ...]) with level 1 frozen, IV "
          "level-2 action and critic. Direct: I and II as II and IV. A phase freezes what it "
          "trained when it ends. Model phases train on each new sample and "
          "`model.replay_updates` - 1 stored ones; their first `phases.model_validation_samples` "
          "samples are held out to measure the validation error (relative to the variance of the "
          "targets) that the automatic criterion watches.\n\n"
          "- **Live edits.** A running experiment takes edits of most keys at the next step "
          "boundary, without a reset; keys marked *(applies on reset)* change the shape of what "
          "was built and take effect when the experiment is reset.\n\n"
          "## Keys\n\n"
          "A level's keys are listed once, as `levels[i].*`: `levels[0]` is level 1, up to "
          "`levels[5]`.\n\n"
          "| key | type and range | unit | default | meaning |\n"
          "|---|---|---|---|---|\n";
    const Config defaults;
    auto row = [&](const ParamInfo& p, const std::string& def) {
        // The mark, unless the text says so already.
        const std::string says = "Applies on reset.";
        const bool said = p.doc.size() >= says.size() && p.doc.compare(p.doc.size() - says.size(), says.size(), says) == 0;
        os << "| `" << p.key << "` | " << rangeText(p) << " | " << (p.unit.empty() ? "-" : p.unit)
           << " | " << def << " | " << p.doc << (p.live || said ? "" : " *(applies on reset)*") << " |\n";
    };
    auto code = [](const std::string& v) {
        std::string s(1, '`');
        s.append(v).push_back('`');
        return s;
    };
    for (const auto& p : parameterTable()) {
        if (upperLevelKey(p.key))
            continue;
        if (levelOfKey(p.key) != 0) {
            row(p, code(p.get(defaults).dump()));
            continue;
        }
        // A level's keys once, as levels[i].*: level 1's default, then the one above it.
        const std::string genericKey = everyLevelKey(p.key);
        const ParamInfo* generic = nullptr;
        for (const auto& g : levelReferenceRows())
            if (g.key == genericKey)
                generic = &g;
        const std::string low = p.get(defaults).dump();
        const std::string high = findParameter("levels[1]" + p.key.substr(p.key.find(']') + 1))->get(defaults).dump();
        row(generic ? *generic : p, low == high ? code(low) : code(low) + " (level 1), " + code(high) + " (above)");
    }
    return os.str();
}

} // namespace hbac
