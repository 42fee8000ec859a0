// Fuzz target for the loaders (libFuzzer entry point): presets and lessons, agents, sweep shards
// and --set assignments. Any input must give a loaded object or the loader's own error (ConfigError,
// AgentError, FileError, a merge error) — never a crash, a hang or a sanitizer report.
#include "hbac/AgentFile.hpp"
#include "hbac/Config.hpp"
#include "hbac/Files.hpp"
#include "hbac/GridSweep.hpp"

#include <nlohmann/json.hpp>

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    const std::string text(reinterpret_cast<const char*>(data), size);
    // --set assignments take any text.
    try {
        hbac::Config c;
        hbac::applyAssignment(c, text.substr(0, 400));
    } catch (const hbac::ConfigError&) {
    }
    // What the window asks of every file it opens: its kind, by the quick walk or the full scan.
    std::optional<std::string> kind;
    bool kindRefused = false;
    try {
        kind = hbac::topLevelString(text, "format", "input");
    } catch (const hbac::FileError&) {
        kindRefused = true;
    }
    nlohmann::json j;
    try {
        j = hbac::parseJson(text, "input"); // the loaders' parser, with its nesting limit
    } catch (const hbac::FileError&) {
        return 0;
    }
    // On a document the loaders parse, the walk answers as the document does.
    if (kindRefused)
        __builtin_trap();
    if (j.is_object()) {
        const auto f = j.find("format");
        const std::optional<std::string> actual
            = f != j.end() && f->is_string() ? std::optional<std::string>(f->get<std::string>()) : std::nullopt;
        if (kind != actual && !(j.count("format") == 0 && !kind))
            __builtin_trap();
    }
    try {
        (void)hbac::configFromJson(j);
    } catch (const hbac::ConfigError&) {
    }
    try {
        auto t = hbac::agentFromJson(j);
        (void)t->totalSteps();
    } catch (const hbac::AgentError&) {
    }
    // Shards of a sweep: alone, and as two shards of one.
    try {
        (void)hbac::mergeSweeps({j});
    } catch (const std::runtime_error&) {
    }
    try {
        (void)hbac::mergeSweeps({j, j});
    } catch (const std::runtime_error&) {
    }
    return 0;
}
