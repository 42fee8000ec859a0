#pragma once
// One hbac-cli subcommand: add<Name>(app) adds it to the CLI11 app with its options and help and
// returns it with what runs it once the line is parsed (its exit status), through makeCommand.
// Each is in commands/<name>.cpp; main.cpp adds them in the order the help lists them.

#include "Support.hpp"

#include <functional>
#include <memory>

namespace cli {

struct Command {
    CLI::App* app = nullptr;   ///< the subcommand
    std::function<int()> run;  ///< runs it with the options as parsed
};

/// The subcommand `name` of `app`: `addOptions` adds its description, options and help, each
/// option bound to a field of an Options of its own, and `run` runs it with them as parsed.
template <class Options>
Command makeCommand(CLI::App& app, const std::string& name, void (*addOptions)(CLI::App&, Options&),
                    int (*run)(const Options&))
{
    auto options = std::make_shared<Options>();
    CLI::App* sub = app.add_subcommand(name);
    addOptions(*sub, *options);
    return Command{sub, [options, run] { return run(*options); }};
}

/// The subcommands, in the order `hbac-cli --help` lists them; each NAME's add<NAME> is in
/// commands/<name>.cpp.
#define HBAC_CLI_COMMANDS(X) \
    X(Simulate) X(Train) X(Evaluate) X(Sweep) X(Merge) X(Reproduce) X(Bench) X(Keys) X(Roles) X(Figure5) X(Study) X(Table)

#define HBAC_CLI_DECLARE(Name) Command add##Name(CLI::App& app);
HBAC_CLI_COMMANDS(HBAC_CLI_DECLARE)
#undef HBAC_CLI_DECLARE

} // namespace cli
