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

Command addSimulate(CLI::App& app);
Command addTrain(CLI::App& app);
Command addEvaluate(CLI::App& app);
Command addSweep(CLI::App& app);
Command addMerge(CLI::App& app);
Command addReproduce(CLI::App& app);
Command addBench(CLI::App& app);
Command addKeys(CLI::App& app);
Command addRoles(CLI::App& app);
Command addFigure5(CLI::App& app);
Command addStudy(CLI::App& app);
Command addTable(CLI::App& app);

} // namespace cli
