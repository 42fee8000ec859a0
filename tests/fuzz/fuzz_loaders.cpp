// Fuzz target for the preset and agent loaders (libFuzzer entry point). Any input must give a
// loaded object or a ConfigError / AgentError — never a crash, a hang or a sanitizer report.
#include "hbac/AgentFile.hpp"
#include "hbac/Config.hpp"

#include <nlohmann/json.hpp>

#include <cstddef>
#include <cstdint>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    const std::string text(reinterpret_cast<const char*>(data), size);
    const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
    if (j.is_discarded())
        return 0;
    try {
        (void)hbac::configFromJson(j);
    } catch (const hbac::ConfigError&) {
    }
    try {
        auto t = hbac::agentFromJson(j);
        (void)t->totalSteps();
    } catch (const hbac::AgentError&) {
    }
    return 0;
}
