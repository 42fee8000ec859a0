// hbac-cli keys: its options, their help, and what it does.
#include "../Command.hpp"

namespace cli {
namespace {

struct KeysOptions {
    bool markdown = false;
};


int cmdKeys(const KeysOptions& o)
{
    if (o.markdown) {
        std::cout << hbac::presetReferenceMarkdown();
        return 0;
    }
    const hbac::Config defaults;
    for (const auto& p : hbac::parameterTable())
        std::cout << p.key << " = " << p.get(defaults).dump() << (p.unit.empty() ? "" : " " + p.unit)
                  << "\n";
    return 0;
}

/// The options of `hbac-cli keys` and their help.
void keysOptions(CLI::App& s, KeysOptions& o)
{
    s.description("List every preset key with its range, unit and default");
    addFlag(s, "--markdown", o.markdown, "print the reference table (Markdown)");
}

} // namespace

Command addKeys(CLI::App& app) { return makeCommand(app, "keys", keysOptions, cmdKeys); }

} // namespace cli
