// hbac-cli reproduce: its options, their help, and what it does.
#include "../Command.hpp"

namespace cli {
namespace {

struct ReproduceOptions {
    std::string table = "all";
    int jobs = defaultJobs();
    bool asJson = false; ///< --json: every row as JSON instead of the Markdown table
};

const CLI::Validator kTable(
    [](std::string& text) {
        return text == "1" || text == "2" || text == "ri" || text == "all"
            ? std::string()
            : hbac::quoted(text) + " is not a table; expected 1, 2, ri or all";
    },
    "");

int cmdReproduce(const ReproduceOptions& o, const char* argv0)
{
    const std::string dir = presetsDirectory(argv0);
    const auto t0 = std::chrono::steady_clock::now();
    // A mean or median of the successful runs, rounded; a dash when none succeeded.
    auto whole = [](const json& v) {
        if (v.is_null())
            return std::string("—");
        std::ostringstream os;
        os.imbue(std::locale::classic());
        os << static_cast<long long>(std::llround(v.get<double>()));
        return os.str();
    };
    // "mean (median)", or a dash.
    auto meanMedian = [&whole](const json& mean, const json& median) {
        return mean.is_null() ? whole(mean) : whole(mean) + " (" + whole(median) + ")";
    };
    std::ostringstream md;
    md << "| experiment | seeds | paper SR | paper N_ave | paper M_ave | our SR (95 % CI) | our N_ave (median) "
          "| our M_ave (median) | ours beside each control: its successes (ours only : its only, exact p) | ours in the paper's setting: SR (95 % CI), N_ave |\n"
       << "|---|---|---|---|---|---|---|---|---|---|\n";
    json rows = json::array();
    for (const hbac::PaperRow& row : hbac::paperRows()) {
        if (o.table != "all" && o.table != row.table)
            continue;
        hbac::GridSweepSpec spec;
        spec.preset = dir + "/" + row.preset;
        spec.base = hbac::loadPreset(spec.preset);
        spec.firstSeed = 1;
        spec.lastSeed = static_cast<std::uint64_t>(row.seeds);
        // The hierarchies beside their controls on the same seeds: the top level held at zero,
        // the flat learner at the same budget, and under Response Induction the induction off.
        spec.controls = hbac::reproductionControls(spec.base);
        const json r = hbac::runGridSweep(spec, o.jobs);
        const std::string control = hbac::controlsSummary(hbac::sweepReport(r).rows.front());
        const auto ratio = [&row](const json& summary) {
            return hbac::successRatio(summary["successes"].get<int>(), row.seeds, summary["successes_ci95"][0].get<double>(),
                                      summary["successes_ci95"][1].get<double>());
        };
        const std::string ours = ratio(r);
        // The same seeds with only what the paper specifies (presets/paper/).
        json paperSetting = nullptr;
        std::string paperColumn = "—";
        if (row.paperSetting) {
            hbac::GridSweepSpec p;
            p.preset = dir + "/" + row.paperSetting;
            p.base = hbac::loadPreset(p.preset);
            p.firstSeed = spec.firstSeed;
            p.lastSeed = spec.lastSeed;
            p.controls = spec.controls;
            const json q = hbac::runGridSweep(p, o.jobs);
            paperColumn = ratio(q) + ", " + whole(q["mean_trials_to_success"]);
            paperSetting = {{"preset", row.paperSetting}, {"ours", q}};
        }
        md << "| " << row.label << " | " << row.seeds << " | " << row.successRatio << " | " << row.meanTrials << " | "
           << row.meanSteps << " | " << ours << " | "
           << meanMedian(r["mean_trials_to_success"], r["median_trials_to_success"]) << " | "
           << meanMedian(r["mean_steps_to_success"], r["median_steps_to_success"]) << " | " << control << " | "
           << paperColumn << " |\n";
        // The JSON row: the paper's figures as printed there, and our sweep as `sweep` prints it.
        rows.push_back({{"table", row.table},
                        {"label", row.label},
                        {"preset", row.preset},
                        {"seeds", row.seeds},
                        {"paper", {{"success_ratio", row.successRatio},
                                   {"mean_trials_to_success", row.meanTrials},
                                   {"mean_steps_to_success", row.meanSteps}}},
                        {"ours", r},
                        {"paper_setting", paperSetting}});
    }
    const double seconds = secondsSince(t0);
    if (o.asJson) {
        emit(json{{"table", o.table}, {"jobs", o.jobs}, {"rows", rows}, {"wall_seconds", seconds}}, std::nullopt);
        return 0;
    }
    md << "\nN_ave: trials before the successful one (last phase for hierarchies); M_ave: steps "
          "before the successful trial (all phases for hierarchies); medians in brackets, over the "
          "successful experiments; SR with its 95 % Wilson score interval; controls on the same seeds: "
          "top, the top level held at zero (phases.top_policy = zero); flat, Table 1's single-level "
          "learner with the hierarchy's plant steps as its budget; induction, ri.mode = off; for each "
          "its successes, the seeds only ours solved : only the control solved, and the exact two-sided "
          "McNemar p; the paper's setting: the same seeds with only what the paper specifies "
          "(presets/paper/, docs/results.md).\n";
    std::cout << md.str() << std::flush;
    // The time on stderr: the table is the same on every machine (docs/generate.sh checks it).
    std::cerr << "hbac-cli reproduce: " << std::llround(seconds) << " s with " << o.jobs << " jobs\n";
    return 0;
}

/// The options of `hbac-cli reproduce` and their help.
void reproduceOptions(CLI::App& s, ReproduceOptions& o)
{
    s.description("Run the paper's experiments and print ours beside the paper's, as Markdown (or "
                  "JSON)");
    s.add_option("--table", o.table,
                 "which: Table 1, Table 2, the RI experiment or all, default all")
        ->type_name("1|2|ri|all")
        ->check(kTable);
    addJobs(s, o.jobs, "experiments run at once; default: one per core");
    addFlag(s, "--json", o.asJson,
            "print every row as one JSON object (the paper's figures and our sweep) instead of Markdown");
}

} // namespace

int runReproduce(const ReproduceOptions& o)
{
    return cmdReproduce(o, g_argv0);
}

Command addReproduce(CLI::App& app) { return makeCommand(app, "reproduce", reproduceOptions, runReproduce); }

} // namespace cli
