#include "hbac/AgentFile.hpp"

#include "hbac/Files.hpp"
#include "hbac/StateJson.hpp"
#include "hbac/Version.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <set>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <vector>

#include <unistd.h>

namespace hbac {

using nlohmann::json;

namespace {

/// Format 1 kept no BAC's last input or actions. The level's own record of its last decision
/// holds them (its input and applied action; the noise-free action is recomputed from the input
/// with the unchanged weights), and a single level acts and learns within one step, so nothing is
/// lost for it.
json upgradeFormat1(json engine, const Config& c)
{
    if (!engine.is_object())
        return engine;
    auto fill = [](json& bac, const json& input, const json& applied) {
        if (!bac.is_object())
            return;
        bac["input"] = input;
        bac["clean"] = nullptr;
        bac["applied"] = applied;
    };
    if (c.hierarchy.levels <= 1) {
        if (engine.contains("bac"))
            fill(engine["bac"], json::array({0.0, 0.0, 0.0, 0.0}), json::array({0.0}));
        return engine;
    }
    if (engine.contains("levels") && engine["levels"].is_array())
        for (auto& L : engine["levels"])
            if (L.is_object() && L.contains("bac") && L.contains("input") && L.contains("action"))
                fill(L["bac"], L["input"], L["action"]);
    return engine;
}

/// Files of format 1 to 5 hold a single level's state in a layout of its own (the engine Table 1
/// had then): the counters at the top, "trial" for the trials run, the BAC under "bac", no levels
/// or phases. It reads into the one engine's layout: `fresh` (the state of the run just built,
/// which gives what that layout did not keep: the generators a single level does not draw from,
/// its level's record of the last decision, which its next step rewrites) with the file's fields
/// in their places and its one phase, "learning", worked out from them as that engine did.
json upgradeSingleLevel(const json& engine, json out, const Config& c)
{
    if (!engine.is_object())
        return engine;
    static const std::vector<std::string> keys{"rng", "state", "trial", "step_in_trial", "total_steps", "finished",
                                               "success", "steps_before_trial", "model_steps", "model_error",
                                               "trial_steps", "bac"};
    for (const auto& key : keys)
        if (!engine.contains(key))
            throw AgentError("agent field 'engine." + key + "': missing");
    const json fresh = out;
    out.erase("pretraining_done");
    for (auto it = engine.begin(); it != engine.end(); ++it) {
        if (it.key() != "pretraining_done" && std::find(keys.begin(), keys.end(), it.key()) == keys.end())
            throw AgentError("agent field 'engine." + it.key() + "': unknown key");
        if (it.key() == "pretraining_done" && c.architecture != Architecture::Indirect)
            continue; // 0 for the Direct form, which has no pretraining: the engine writes none
        if (it.key() == "trial")
            out["total_trials"] = it.value();
        else if (it.key() == "bac")
            out["levels"][0]["bac"] = it.value();
        else
            out[it.key()] = it.value();
    }
    if (engine["rng"].is_object())
        for (const char* unused : {"plan", "model"})
            if (!engine["rng"].contains(unused))
                out["rng"][unused] = fresh["rng"][unused];
    const json& trials = engine["trial"];
    const json& steps = engine["total_steps"];
    if (!trials.is_number_integer() || !steps.is_number_integer() || !engine["finished"].is_boolean()
        || !engine["success"].is_boolean() || !engine["trial_steps"].is_array()
        || !engine["model_steps"].is_number_integer())
        return out; // the field that is wrong is named when the state is read
    json& phase = out["phases"][0];
    const bool finished = engine["finished"].get<bool>(), success = engine["success"].get<bool>();
    const bool budget = c.experiment.max_steps > 0
        && steps.get<std::int64_t>() + engine["model_steps"].get<std::int64_t>()
            >= static_cast<std::int64_t>(c.experiment.max_steps);
    phase["trials"] = trials;
    phase["steps"] = steps;
    phase["finished"] = finished;
    phase["success"] = success;
    phase["ended_by"] = success ? "success" : !finished ? "" : budget ? "step limit" : "trial limit";
    // The engine freezes what a phase trained when it ends; that engine left a finished run's
    // networks marked as learning, though nothing learnt after.
    if (finished && out["levels"][0]["bac"].is_object())
        for (const char* key : {"action_learning", "critic_learning"})
            if (out["levels"][0]["bac"].contains(key))
                out["levels"][0]["bac"][key] = false;
    out["trial_phase"] = json::array();
    for (std::size_t k = 0; k < engine["trial_steps"].size(); ++k)
        out["trial_phase"].push_back(0);
    return out;
}

/// A path of the one engine's layout as a format 1 to 5 file of a single level spells it.
std::string singleLevelPath(std::string path)
{
    for (const auto& [now, then] : {std::pair<std::string, std::string>{"levels[0].bac", "bac"}, {"total_trials", "trial"}})
        for (const std::string& head : {std::string(), std::string("engine.")})
            if (path.compare(0, head.size() + now.size(), head + now) == 0)
                return head + then + path.substr(head.size() + now.size());
    return path;
}

/// The keys an agent file has at its top level (read twice: by the pass that builds nothing and
/// by the loader).
const std::vector<std::string>& agentKeys()
{
    static const std::vector<std::string> keys{"format", "format_version", "program_version", "seed",
                                               "preset", "config", "engine"};
    return keys;
}

/// The first key of `given` (a dotted path from `at`) that `known` does not have, comparing
/// objects key by key and arrays element by element where their elements are objects or arrays.
std::string firstUnknownKey(const json& given, const json& known, const std::string& at)
{
    if (given.is_object() && known.is_object()) {
        for (auto it = given.begin(); it != given.end(); ++it) {
            const std::string here = at.empty() ? it.key() : at + "." + it.key();
            const auto k = known.find(it.key());
            if (k == known.end())
                return here;
            if (std::string w = firstUnknownKey(it.value(), *k, here); !w.empty())
                return w;
        }
    } else if (given.is_array() && known.is_array()) {
        for (std::size_t i = 0; i < given.size() && i < known.size(); ++i)
            if (given[i].is_structured())
                if (std::string w = firstUnknownKey(given[i], known[i], at + "[" + std::to_string(i) + "]"); !w.empty())
                    return w;
    }
    return {};
}

std::unique_ptr<Trainer> agentFromJsonUnchecked(const json& j)
{
    if (!j.is_object())
        throw AgentError("an agent file must be a JSON object");
    if (!j.contains("format") || j["format"] != "hbac-agent")
        throw AgentError("agent field 'format': this is not an HBAC agent file");
    for (auto it = j.begin(); it != j.end(); ++it)
        if (std::find(agentKeys().begin(), agentKeys().end(), it.key()) == agentKeys().end())
            throw AgentError("agent field '" + it.key() + "': unknown key (an agent has format, format_version, "
                             "program_version, seed, preset, config and engine)");
    std::int64_t version = 0;
    std::uint64_t seed = 0;
    std::string preset;
    try {
        version = statejson::integer(j, "format_version", 1, 1e6);
        if (version > kAgentFormatVersion)
            throw AgentError("agent field 'format_version': the file has format version "
                             + std::to_string(version) + ", newer than this program's "
                             + std::to_string(kAgentFormatVersion) + "; it was written by a newer "
                             "HBAC Workbench");
        seed = statejson::in(j, "seed", [](const json& v) {
            if (!v.is_number_unsigned() || v.get<std::uint64_t>() > (std::uint64_t{1} << 53))
                statejson::fail("", "expected an integer in [0, 2^53] (the seeds the command line takes)");
            return v.get<std::uint64_t>();
        });
        if (j.contains("preset"))
            preset = statejson::in(j, "preset", [](const json& v) { return statejson::string(v); });
    } catch (const StateError& e) {
        throw AgentError("agent field '" + e.path() + "': " + e.why());
    }
    if (!j.contains("config"))
        throw AgentError("agent field 'config': missing");
    Config c;
    try {
        c = configFromJson(j["config"]);
    } catch (const ConfigError& e) {
        throw AgentError(std::string("agent field 'config': ") + e.what());
    }
    // From format 4 an agent states its whole configuration (earlier ones took the defaults of
    // keys added since, which are what those files ran with) and where each level belongs.
    if (version >= 4) {
        std::set<std::string> given;
        for (const auto& leaf : configLeaves(j["config"]))
            given.insert(leaf.first);
        for (const auto& p : parameterTable()) {
            // Format 4 had three levels and two periods, under the names it is read by.
            if (version == 4 && (levelOfKey(p.key) >= 0 || p.key.compare(0, 18, "hierarchy.periods[") == 0)
                && legacyKey(p.key) == p.key)
                continue;
            if (!given.count(p.key))
                throw AgentError("agent field 'config." + (version == 4 ? legacyKey(p.key) : p.key)
                                 + "': missing (an agent of format " + std::to_string(version)
                                 + " states every key of its configuration)");
        }
    }
    if (!j.contains("engine"))
        throw AgentError("agent field 'engine': missing");
    json engine = version == 1 ? upgradeFormat1(j["engine"], c) : j["engine"];
    if (version >= 4 && c.hierarchy.levels > 1 && engine.is_object() && engine.contains("levels") && engine["levels"].is_array())
        for (std::size_t k = 0; k < engine["levels"].size(); ++k)
            for (const char* key : {"level", "role"})
                if (engine["levels"][k].is_object() && !engine["levels"][k].contains(key))
                    throw AgentError("agent field 'engine.levels[" + std::to_string(k) + "]." + key
                                     + "': missing (an agent of format 4 states each level's place and role)");
    auto t = std::make_unique<Trainer>(c, seed, true);
    const bool singleLevelLayout = version <= 5 && c.hierarchy.levels == 1;
    auto spelt = [singleLevelLayout](const std::string& path) {
        return singleLevelLayout ? singleLevelPath(path) : path;
    };
    if (singleLevelLayout)
        engine = upgradeSingleLevel(engine, t->saveState(), c);
    try {
        t->restoreState(engine);
    } catch (StateError& e) {
        e.prepend("engine");
        throw AgentError("agent field '" + spelt(e.path()) + "': " + e.why());
    }
    // Nothing is read loosely: a key the state does not have is refused, not ignored.
    if (const std::string w = firstUnknownKey(engine, t->saveState(), "engine"); !w.empty())
        throw AgentError("agent field '" + spelt(w) + "': unknown key");
    t->setPreset(preset);
    return t;
}

} // namespace

json agentToJson(const Trainer& t)
{
    json j;
    j["format"] = "hbac-agent";
    j["format_version"] = kAgentFormatVersion;
    j["program_version"] = kVersion;
    j["seed"] = t.seed();
    if (!t.preset().empty())
        j["preset"] = t.preset();
    j["config"] = configToJson(t.config());
    j["engine"] = t.saveState();
    return j;
}

std::unique_ptr<Trainer> agentFromJson(const json& j)
{
    try {
        return agentFromJsonUnchecked(j);
    } catch (const json::exception& e) {
        throw AgentError(std::string("agent file: ") + e.what());
    } catch (const ConfigError& e) {
        throw AgentError(std::string("agent field 'config': ") + e.what());
    }
}


namespace {
/// The JSON pointer of the first number in `j` that no loader would read back: not finite (JSON
/// writes it as null) or, under "engine", beyond the loader's bound kMaxStateMagnitude (a run
/// about to diverge); empty when there is none.
std::string firstUnreadable(const json& j, const std::string& at = "")
{
    if (j.is_number_float()) {
        const double v = j.get<double>();
        const bool bounded = at.rfind("/engine/", 0) != 0 || std::abs(v) <= statejson::kMaxStateMagnitude;
        return std::isfinite(v) && bounded ? std::string() : (at.empty() ? "/" : at);
    }
    if (j.is_object()) {
        for (auto it = j.begin(); it != j.end(); ++it)
            if (std::string w = firstUnreadable(it.value(), at + "/" + it.key()); !w.empty())
                return w;
    } else if (j.is_array()) {
        for (std::size_t k = 0; k < j.size(); ++k)
            if (std::string w = firstUnreadable(j[k], at + "/" + std::to_string(k)); !w.empty())
                return w;
    }
    return {};
}
} // namespace

void saveAgent(const Trainer& t, const std::string& path)
{
    if (const auto& d = t.run().divergence())
        throw AgentError("agent not saved to " + quoted(path) + ": the run diverged (" + d->what
                         + " not finite at step " + std::to_string(d->step) + "); the file is left as it was");
    if (const std::string why = t.run().plant().beyondReach(t.run().state()); !why.empty())
        throw AgentError("agent not saved to " + quoted(path) + ": the plant state's " + why
                         + "; the file is left as it was");
    const json j = agentToJson(t);
    // A diverged run is not an agent: nothing is written, and a file already there stays as it was.
    if (const std::string where = firstUnreadable(j); !where.empty()) {
        const json& v = j.at(json::json_pointer(where));
        const bool finite = v.is_number() && std::isfinite(v.get<double>());
        throw AgentError("agent not saved to " + quoted(path) + ": " + where
                         + (finite ? " is " + v.dump() + ", beyond the 1e6 no trained network reaches (the run is diverging)"
                                   : " is not a finite number (the run has diverged)")
                         + "; the file is left as it was");
    }
    try {
        writeFile(path, j.dump() + "\n");
    } catch (const std::runtime_error& e) {
        throw AgentError(e.what());
    }
}

std::unique_ptr<Trainer> loadAgent(const std::string& path)
{
    json j;
    try {
        j = readJsonFile(path, "agent file",
                         JsonShape{JsonShape{}.maxValues, agentKeys()});
    } catch (const FileError& e) {
        throw AgentError(e.what());
    }
    try {
        return agentFromJson(j);
    } catch (const AgentError& e) {
        throw AgentError("agent file " + quoted(path) + ": " + e.what());
    } catch (const json::exception& e) {
        throw AgentError("agent file " + quoted(path) + ": " + e.what());
    }
}

Evaluation evaluateAgent(Trainer& t, int steps, std::uint64_t seed)
{
    return t.evaluate(steps, seed);
}


} // namespace hbac
