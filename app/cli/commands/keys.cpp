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



} // namespace

Command addKeys(CLI::App& app)
{
    auto opts = std::make_shared<KeysOptions>();
    // keys
    CLI::App* sub = app.add_subcommand("keys", "List every preset key with its range, unit and default");
    addFlag(*sub, "--markdown", opts->markdown, "print the reference table (Markdown)");

    return Command{sub, [opts] { return cmdKeys(*opts); }};
}

} // namespace cli
