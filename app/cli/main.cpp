// hbac-cli: headless experiments, sweeps and benchmarks.
// Exit status: 0 on success, 2 on bad usage or bad input (with a message on stderr), 1 when a
// file cannot be written, 3 when a run diverged.
//
// The command line is read by CLI11: one subcommand per command, each in commands/<name>.cpp
// with its options and what it runs (Command.hpp); what they share is in Support.hpp.

#include "Command.hpp"

using namespace cli;

namespace {
// ---------------------------------------------------------------------------------------------
// The command line: every command with its options, help and errors.
// ---------------------------------------------------------------------------------------------

class CommandLine {
public:
    CommandLine();
    CommandLine(const CommandLine&) = delete; // the options refer to the members
    CommandLine& operator=(const CommandLine&) = delete;

    /// Reads argv; throws CLI::ParseError (help and version included).
    void parse(int argc, char** argv) { app_.parse(argc, argv); }
    /// The command given, once parsed (nullptr if none).
    const CLI::App* command() const;
    /// Runs the command given.
    int run() const;
    /// The help of the command given, or the overview.
    std::string help() const { return app_.help(); }
    /// Whether --help was given, also when something else on the line was wrong.
    bool helpRequested() const;
    /// A parse error in words, as "unknown option '--speed'".
    std::string explain(const CLI::ParseError& e) const;

private:
    CLI::App app_{"The HBAC Workbench without a display: experiments, sweeps and benchmarks.",
                  "hbac-cli"};
    std::vector<Command> commands_;
};

CommandLine::CommandLine()
{
    app_.set_version_flag("--version", std::string("hbac-cli ") + hbac::kVersion,
                          "Print the version and exit");
    app_.require_subcommand(0, 1); // one command; a second name is an argument of the first
    app_.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
    app_.get_formatter()->column_width(34);

#define HBAC_CLI_ADD(Name) add##Name,
    for (auto add : {HBAC_CLI_COMMANDS(HBAC_CLI_ADD)})
        commands_.push_back(add(app_));
#undef HBAC_CLI_ADD

    // Set last: a subcommand takes over its parent's footer when it is made.
    app_.footer(std::string("A preset is ") + kPresetHelp + ".\n"
                "`hbac-cli COMMAND --help` lists the options of a command.\n"
                "Exit status: 0 on success, 2 on bad usage or bad input (said on stderr), 1 when an "
                "output file cannot be written, 3 when train's run diverged (or simulate's plant state).");
}

const CLI::App* CommandLine::command() const
{
    const std::vector<CLI::App*> given = app_.get_subcommands();
    return given.empty() ? nullptr : given.front();
}

int CommandLine::run() const
{
    const CLI::App* c = command();
    for (const Command& k : commands_)
        if (k.app == c)
            return k.run();
    throw UsageError("no command given");
}

bool CommandLine::helpRequested() const
{
    auto asked = [](const CLI::App* a) {
        return a != nullptr && a->get_help_ptr() != nullptr && a->get_help_ptr()->count() > 0;
    };
    return asked(&app_) || asked(command());
}

/// Whether an argument nothing took is meant as an option ("--speed", "-x"; not "-5" or "-").
bool looksLikeOption(const std::string& arg)
{
    return arg.size() > 1 && arg.front() == '-' && readNumber(arg, NumberRange()).problem != "";
}

/// The option names of `app`, for telling which ones it has.
std::string optionNames(const CLI::App& app)
{
    std::string names;
    for (const CLI::Option* o : app.get_options()) {
        if (o == app.get_help_ptr() || o->get_lnames().empty())
            continue;
        names += (names.empty() ? "" : ", ") + o->get_name();
    }
    return names;
}

std::string CommandLine::explain(const CLI::ParseError& e) const
{
    // What no option took is the first problem to tell: a mistyped option also leaves its value
    // behind, and the errors it causes (a required option "missing") are not the point.
    const CLI::App* c = command();
    std::vector<std::string> unused = c != nullptr ? c->remaining() : std::vector<std::string>{};
    for (const std::string& arg : app_.remaining())
        unused.push_back(arg);
    unused.erase(std::remove(unused.begin(), unused.end(), "--"), unused.end());
    if (!unused.empty()) {
        const std::string& arg = unused.front();
        const std::string help = c != nullptr ? "hbac-cli " + c->get_name() + " --help" : "hbac-cli --help";
        if (looksLikeOption(arg)) {
            const std::string name = arg.substr(0, arg.find('='));
            if (c == nullptr)
                return "unknown option " + hbac::quoted(name) + " (see " + help + ")";
            const std::string known = optionNames(*c);
            return "unknown option " + hbac::quoted(name)
                + (known.empty() ? "" : " (options: " + known + ")");
        }
        if (c == nullptr) {
            std::string commands;
            for (const CLI::App* s : app_.get_subcommands([](const CLI::App*) { return true; }))
                commands += (commands.empty() ? "" : ", ") + s->get_name();
            return "unknown command " + hbac::quoted(arg) + " (commands: " + commands + "; see " + help + ")";
        }
        return "unexpected argument " + hbac::quoted(arg) + " (see " + help + ")";
    }
    // CLI11's own wording, made plainer where it is obscure.
    const std::string what = e.what();
    if (dynamic_cast<const CLI::ArgumentMismatch*>(&e) != nullptr) {
        if (what.size() > 8 && what.compare(what.size() - 8, 8, " missing") == 0)
            return what.substr(0, what.find(':')) + " needs a value";
        if (what.find("flag override") != std::string::npos) { // "curves was given a ..."
            const std::string name = what.substr(0, what.find(' '));
            return (name.size() > 1 ? "--" : "-") + name + " takes no value";
        }
    }
    return what;
}

} // namespace

int main(int argc, char** argv)
{
    g_argv0 = argv[0];
    hbac::removeTemporaryFilesOnSignals(); // an interrupted save leaves nothing behind
    CommandLine line;
    if (argc < 2) {
        std::cerr << line.help();
        return 2;
    }
    if (argc == 2 && std::string_view(argv[1]) == "help") { // as --help
        std::cout << line.help();
        return 0;
    }
    try {
        line.parse(argc, argv);
    } catch (const CLI::CallForHelp&) {
        std::cout << line.help();
        return 0;
    } catch (const CLI::CallForVersion& e) {
        std::cout << e.what() << "\n";
        return 0;
    } catch (const CLI::ParseError& e) {
        if (line.helpRequested()) { // help comes first, whatever else the line has
            std::cout << line.help();
            return 0;
        }
        const CLI::App* c = line.command();
        std::cerr << "hbac-cli" << (c != nullptr ? " " + c->get_name() : "") << ": " << line.explain(e)
                  << "\n";
        return 2;
    }
    const CLI::App* c = line.command();
    if (c == nullptr) { // only "--": no command
        std::cerr << line.help();
        return 2;
    }
    const std::string prefix = "hbac-cli " + c->get_name() + ": ";
    try {
        return line.run();
    } catch (const UsageError& e) {
        std::cerr << prefix << e.what() << "\n";
        return 2;
    } catch (const hbac::ConfigError& e) {
        std::cerr << prefix << e.what() << "\n";
        return 2;
    } catch (const std::exception& e) {
        std::cerr << prefix << e.what() << "\n";
        return 1;
    }
}
