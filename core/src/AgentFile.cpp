#include "hbac/AgentFile.hpp"

#include "hbac/Files.hpp"
#include "hbac/StateJson.hpp"
#include "hbac/Version.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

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

std::unique_ptr<Trainer> agentFromJsonUnchecked(const json& j)
{
    if (!j.is_object())
        throw AgentError("an agent file must be a JSON object");
    if (!j.contains("format") || j["format"] != "hbac-agent")
        throw AgentError("agent field 'format': this is not an HBAC agent file");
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
            if (!v.is_number_unsigned())
                statejson::fail("", "expected a non-negative integer");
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
    if (!j.contains("engine"))
        throw AgentError("agent field 'engine': missing");
    const json engine = version == 1 ? upgradeFormat1(j["engine"], c) : j["engine"];
    auto t = std::make_unique<Trainer>(c, seed, true);
    try {
        t->restoreState(engine);
    } catch (StateError& e) {
        e.prepend("engine");
        throw AgentError("agent field '" + e.path() + "': " + e.why());
    }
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

void writeFileAtomically(const std::string& path, const std::string& text)
{
    writeFile(path, text);
}

namespace {
/// The JSON pointer of the first number in `j` that is not finite (JSON writes it as null, and
/// no loader could read it back), or empty.
std::string firstNonFinite(const json& j, const std::string& at = "")
{
    if (j.is_number_float())
        return std::isfinite(j.get<double>()) ? std::string() : (at.empty() ? "/" : at);
    if (j.is_object()) {
        for (auto it = j.begin(); it != j.end(); ++it)
            if (std::string w = firstNonFinite(it.value(), at + "/" + it.key()); !w.empty())
                return w;
    } else if (j.is_array()) {
        for (std::size_t k = 0; k < j.size(); ++k)
            if (std::string w = firstNonFinite(j[k], at + "/" + std::to_string(k)); !w.empty())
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
    const json j = agentToJson(t);
    // A diverged run is not an agent: nothing is written, and a file already there stays as it was.
    if (const std::string where = firstNonFinite(j); !where.empty())
        throw AgentError("agent not saved to " + quoted(path) + ": " + where
                         + " is not a finite number (the run has diverged); the file is left as it was");
    try {
        writeFileAtomically(path, j.dump() + "\n");
    } catch (const std::runtime_error& e) {
        throw AgentError(e.what());
    }
}

std::unique_ptr<Trainer> loadAgent(const std::string& path)
{
    json j;
    try {
        j = readJsonFile(path, "agent file");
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
