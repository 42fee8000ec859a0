// hbac-cli table: its options, their help, and what it does.
#include "../Command.hpp"

namespace cli {
namespace {

struct TableOptions {
    std::optional<std::string> spec;
    int jobs = defaultJobs();
};

/// A results table of the docs from the sweeps its spec names (hbac/ResultTable.hpp), as Markdown.
int cmdTable(const TableOptions& o)
{
    if (!o.spec)
        throw UsageError("table needs --spec FILE");
    std::cout << hbac::resultTable(resolvePreset(*o.spec), o.jobs) << std::flush;
    return 0;
}

/// The options of `hbac-cli table` and their help.
void tableOptions(CLI::App& s, TableOptions& o)
{
    s.description("Print a results table of the docs from the sweeps its spec names, as Markdown");
    addFile(s, "--spec", o.spec, "the table: header, rows of cells, each a text, a sweep (preset, edits, "
                                      "seeds) or a time-scale estimate with its format (docs/tables/)");
    addJobs(s, o.jobs, "experiments run at once, default one per core; the table is the same for any J");
    s.footer("The spec's format is in core/include/hbac/ResultTable.hpp; docs/generate.sh prints the "
             "tables of docs/results.md with it.");
}

} // namespace

Command addTable(CLI::App& app) { return makeCommand(app, "table", tableOptions, cmdTable); }

} // namespace cli
