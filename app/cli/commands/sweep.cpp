// hbac-cli sweep: its options, their help, and what it does.
#include "../Command.hpp"

namespace cli {
namespace {

struct SweepOptions {
    std::string preset;
    SeedRange seeds;
    int jobs = defaultJobs();
    std::vector<std::string> set;
    std::vector<std::string> grid;
    std::optional<Shard> shard;
    bool curves = false;
    bool controls = false;
    std::vector<std::string> control;
    int evaluate = 0;
    bool markdown = false;
    std::optional<std::string> out;
};

/// The controls of --controls (every one that applies) and of each --control NAME, once each,
/// checked against the preset.
std::vector<std::string> sweepControls(const hbac::Config& config, bool all, const std::vector<std::string>& named)
{
    std::vector<std::string> out;
    if (all)
        out = hbac::applicableControls(config);
    for (const std::string& name : named) {
        hbac::checkControl(config, name);
        if (std::find(out.begin(), out.end(), name) == out.end())
            out.push_back(name);
    }
    return out;
}

int cmdSweep(const SweepOptions& o)
{
    hbac::GridSweepSpec spec;
    spec.base = configFrom(o.preset, o.set);
    spec.preset = resolvePreset(o.preset);
    spec.firstSeed = o.seeds.first;
    spec.lastSeed = o.seeds.last;
    for (const std::string& g : o.grid)
        spec.grid.push_back(hbac::parseGridAxis(g));
    if (o.shard) {
        spec.shardIndex = o.shard->index;
        spec.shardCount = o.shard->count;
    }
    spec.curves = o.curves;
    spec.controls = sweepControls(spec.base, o.controls, o.control);
    spec.evaluateStarts = o.evaluate;
    checkOutputs({{"--out", o.out}}, {{"--preset", resolvePreset(spec.preset)}});
    const auto t0 = std::chrono::steady_clock::now();
    const json out = hbac::runGridSweep(spec, o.jobs);
    std::cerr << "hbac-cli sweep: " << secondsSince(t0) << " s\n";
    if (o.markdown) { // the table on stdout, the whole result in --out
        if (o.out)
            writeFile(*o.out, out.dump(2) + "\n");
        std::cout << hbac::sweepMarkdown(out) << std::flush;
    } else {
        emit(out, o.out);
    }
    // What finished is written; the exit status says that not everything did.
    if (out.contains("error"))
        throw std::runtime_error(out["error"].get<std::string>());
    return 0;
}

/// The options of `hbac-cli sweep` and their help.
void sweepOptions(CLI::App& s, SweepOptions& o)
{
    s.description("Run one experiment per seed (and grid cell) in parallel and print the summary "
                  "as JSON");
    addPreset(s, o.preset, "the preset: ");
    addValue(s, "--seeds", o.seeds, seedsValue,
             "seed A, or seeds A to B (at most " + std::to_string(kMaxSeeds) + "; each "
                 + kSeeds.describe() + ")")
        ->type_name("A-B")
        ->required();
    addJobs(s, o.jobs, "experiments run at once, default one per core; the results are the same for any J");
    addOverrides(s, o.set);
    addRepeatable(s, "--grid", o.grid,
                  "run every combination of these values of KEY with the other --grid keys "
                  "(repeatable, one key each)")
        ->type_name("KEY=V1,V2,...");
    addShard(s, o.shard, "run only every Nth experiment, starting with the Ith");
    addFlag(s, "--curves", o.curves,
            "keep every run's trial lengths (trial_steps), for learning curves across seeds");
    addFlag(s, "--controls", o.controls,
            "run every seed also beside every control that applies to the preset: top; "
            "induction under Response Induction; flat and explore for a hierarchy");
    addRepeatable(s, "--control", o.control,
                  "run every seed also beside this control (repeatable): top (the top level "
                  "held at zero; one level: its untrained network, frozen), induction "
                  "(ri.mode = off), flat (Table 1's single-level learner with the hierarchy's "
                  "plant steps as its budget), explore (flat with its noise held for N steps), "
                  "level=K (level K's plan held at zero), KEY=VALUE (the same run with that "
                  "key changed, e.g. ri.diversity=0). Each run's controls, and per control "
                  "the paired table, the exact McNemar p and the median paired difference of "
                  "steps to success in the summary")
        ->type_name("NAME");
    addInteger(s, "--evaluate", o.evaluate, IntegerRange{1, 100000},
               "run each finished run's frozen policy from K random starts for "
               "experiment.success_steps steps: each run's frozen_balanced, and "
               "runs_working_frozen (at least 9 in 10 starts) in the summary")
        ->type_name("K");
    addFlag(s, "--markdown", o.markdown,
            "print the summary as a Markdown table (each control with its paired test) instead of "
            "JSON; --out still writes the JSON");
    addFile(s, "--out", o.out, "also write the summary to FILE");
}

} // namespace

Command addSweep(CLI::App& app) { return makeCommand(app, "sweep", sweepOptions, cmdSweep); }

} // namespace cli
