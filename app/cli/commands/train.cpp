// hbac-cli train: its options, their help, and what it does.
#include "../Command.hpp"
#include "../ResultPlot.h"

namespace cli {
namespace {

struct TrainOptions {
    std::optional<std::string> preset;
    std::optional<std::uint64_t> seed;
    std::vector<std::string> set;
    std::optional<std::string> resume;
    std::optional<std::int64_t> steps;
    std::optional<std::string> out;
    std::optional<std::string> metrics;
    std::optional<std::string> binned;
    int binSize = 50;
    std::optional<std::string> saveAgent;
    std::optional<std::string> plot;
    PlotSize plotSize;
    std::optional<std::string> trace;
};

/// `train --trace`: one CSV row per control step, kept in memory up to kMaxTraceRows.
constexpr std::int64_t kMaxTraceRows = 2'000'000;

std::string traceHeader(const hbac::Trainer& t)
{
    std::string h = "phase,trial,step,x,x_dot,theta,theta_dot,y";
    for (int k = 0; k < t.run().level(0).plans; ++k)
        h += ",Y_" + std::to_string(k + 1);
    return h + ",r,p\n";
}

/// The control step just run: its phase, trial (from 1) and step in the trial (from 1), the
/// plant state after it, level 1's action, the plan in force, the reinforcement and level 1's
/// critic prediction p at the new state.
struct TracePlace {
    int phase = 0, trial = 0, step = 0; ///< as they were before the step, plus one
};

void appendTraceRow(hbac::Trainer& t, const TracePlace& at, const hbac::StepInfo& info, std::string& out)
{
    char buf[64];
    auto num = [&](double v) {
        std::snprintf(buf, sizeof buf, ",%.9g", v);
        out += buf;
    };
    out += t.run().phases()[static_cast<std::size_t>(at.phase)].name;
    out += "," + std::to_string(at.trial) + "," + std::to_string(at.step);
    num(info.state.x);
    num(info.state.x_dot);
    num(info.state.theta);
    num(info.state.theta_dot);
    num(info.action);
    for (int k = 0; k < t.run().level(0).plans; ++k)
        num(t.plan(k));
    num(info.reinforcement);
    num(t.criticValue());
    out += "\n";
}

void writeMetrics(const TrainOptions& o, const hbac::ExperimentResult& r)
{
    if (o.metrics)
        writeFile(*o.metrics, hbac::metricsCsv(r));
    if (o.binned)
        writeFile(*o.binned, hbac::binnedMetricsCsv(r, o.binSize));
}

std::vector<PathOption> trainOutputs(const TrainOptions& o)
{
    return {{"--out", o.out},       {"--save-agent", o.saveAgent}, {"--metrics", o.metrics},
            {"--binned", o.binned}, {"--plot", o.plot},        {"--trace", o.trace}};
}

int cmdTrain(const TrainOptions& o)
{
    // Everything is checked before the run is built (building one trains the single level's
    // model): a run never trains and then refuses.
    std::unique_ptr<hbac::Trainer> t;
    std::string preset;
    if (o.resume) {
        if (o.preset || !o.set.empty() || o.seed)
            throw UsageError("--resume continues an agent as it was saved; it takes no --preset, "
                             "--set or --seed");
        checkOutputs(trainOutputs(o), {{"--resume", o.resume}}, {"--resume", "--save-agent"});
        try {
            t = hbac::loadAgent(*o.resume);
        } catch (const hbac::AgentError& e) {
            throw UsageError(e.what());
        }
        // The result names the preset the run was started from, as the uninterrupted run's does.
        preset = t->preset().empty() ? *o.resume : t->preset();
    } else {
        if (!o.preset)
            throw UsageError("--preset is required (or --resume AGENT.json to continue a saved agent)");
        const hbac::Config c = configFrom(*o.preset, o.set);
        const std::uint64_t seed = o.seed.value_or(static_cast<std::uint64_t>(c.experiment.seed));
        checkOutputs(trainOutputs(o), {{"--preset", resolvePreset(*o.preset)}});
        t = std::make_unique<hbac::Trainer>(c, seed);
        preset = *o.preset;
        t->setPreset(preset);
    }
    const std::int64_t limit = o.steps.value_or(-1);
    const auto t0 = std::chrono::steady_clock::now();
    std::string trace;
    std::int64_t traced = 0;
    if (o.trace)
        trace = traceHeader(*t);
    for (std::int64_t k = 0; !t->finished() && (limit < 0 || k < limit); ++k) {
        const bool pretraining = t->run().pretrainingLeft() > 0; // not a control step
        const TracePlace at{t->phaseIndex(), t->trials() + 1, t->stepInTrial() + 1};
        const hbac::StepInfo& info = t->step();
        if (o.trace && !pretraining && traced < kMaxTraceRows) {
            appendTraceRow(*t, at, info, trace);
            if (++traced == kMaxTraceRows)
                std::cerr << "hbac-cli train: --trace holds the first " << kMaxTraceRows
                          << " control steps only\n";
        }
    }
    const hbac::ExperimentResult r = t->result();
    // Every output is attempted, the agent first (the training is the costliest thing to lose);
    // a write that fails leaves its old file intact, the others still happen, and the result is
    // still printed before the exit status says what failed.
    std::string failed;
    auto attempt = [&failed](const std::function<void()>& write) {
        try {
            write();
        } catch (const std::exception& e) {
            if (failed.empty())
                failed = e.what();
        }
    };
    if (o.saveAgent)
        attempt([&] { hbac::saveAgent(*t, *o.saveAgent); });
    attempt([&] { writeMetrics(o, r); });
    if (o.trace)
        attempt([&] { writeFile(*o.trace, trace); });
    if (o.plot)
        attempt([&] {
            const std::string err = plotResult(r, *o.plot, o.plotSize.width, o.plotSize.height);
            if (!err.empty())
                throw std::runtime_error(err);
        });
    json j = hbac::resultToJson(r, preset, secondsSince(t0));
    j["finished"] = t->finished();
    attempt([&] { emit(j, o.out); });
    if (r.diverged) {
        // The agent's refusal (first of the failures) is part of the divergence, not a write
        // that failed: the exit status is the divergence's.
        if (!failed.empty())
            std::cerr << "hbac-cli train: " << failed << "\n";
        std::cerr << "hbac-cli train: the run diverged: " << r.diverged->what << " was not a finite number at step "
                  << r.diverged->step << "\n";
        return kExitDiverged;
    }
    if (!failed.empty())
        throw std::runtime_error(failed);
    return 0;
}

/// The options of `hbac-cli train` and their help.
void trainOptions(CLI::App& s, TrainOptions& o)
{
    s.description("Run one experiment, or continue a saved agent, and print its result as JSON");
    s.add_option("--preset", o.preset,
                 std::string("the preset: ") + kPresetHelp + "; required unless --resume")
        ->type_name("FILE");
    addInteger(s, "--seed", o.seed, kSeeds, "random seed; default: the preset's experiment.seed")
        ->type_name("N");
    addOverrides(s, o.set, "override a preset key by its dotted path (repeatable; `hbac-cli keys` lists them)");
    addFile(s, "--resume", o.resume,
            "continue a saved agent exactly where it stopped (to the end of its run, or --steps "
            "more); takes no --preset, --set or --seed");
    addInteger(s, "--steps", o.steps, IntegerRange{0, kMaxExactInteger},
               "train at most K more steps, the single level's model pretraining steps included; default: to the end of the run")
        ->type_name("K");
    addFile(s, "--out", o.out, "also write the result to FILE");
    addFile(s, "--trace", o.trace,
            "write one row per control step: phase,trial,step,x,x_dot,theta,theta_dot,y,Y_1,...,r,p "
            "(the state after the step, level 1's action, the plan, the reinforcement and level 1's "
            "critic p; the first 2000000 steps)")
        ->type_name("FILE.csv");
    addFile(s, "--metrics", o.metrics, "write one row per trial: phase,trial,steps,delta_1,...")
        ->type_name("FILE.csv");
    addFile(s, "--binned", o.binned, "write the same in bins of --bin-size trials")
        ->type_name("FILE.csv");
    addInteger(s, "--bin-size", o.binSize, IntegerRange{1, 1000000},
               "trials per row of --binned, default 50")
        ->type_name("N");
    addFile(s, "--save-agent", o.saveAgent,
            "save the agent at the end of the run (train --resume and evaluate read it)");
    CLI::Option* plot = addFile(s, "--plot", o.plot,
                                "draw steps per trial (and delta_i, as FILE-delta.EXT) to .png, "
                                ".pdf or .svg")
                            ->check(kPlotFile);
    addValue(s, "--plot-size", o.plotSize, plotSizeValue,
             "size of --plot in pixels, default 1200x700 (each " + kPlotSide.describe() + ")")
        ->type_name("WxH")
        ->needs(plot);
    s.footer("Every option and output file is checked before training starts.");
}

} // namespace

Command addTrain(CLI::App& app) { return makeCommand(app, "train", trainOptions, cmdTrain); }

} // namespace cli
