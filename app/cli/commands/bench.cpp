// hbac-cli bench: its options, their help, and what it does.
#include "../Command.hpp"
#include "FusedDirectBac.hpp"

namespace cli {
namespace {

struct BenchFigure {
    double best = 0.0;   ///< fastest of the repetitions
    double median = 0.0; ///< median of the repetitions
};

/// Steps per second of `step` over `repeats` timed stretches of `seconds / repeats` each.
template <class Step>
BenchFigure timeStretches(Step step, double seconds, int repeats)
{
    std::vector<double> rates;
    for (int r = 0; r < repeats; ++r) {
        std::int64_t steps = 0;
        const auto t0 = std::chrono::steady_clock::now();
        double elapsed = 0.0;
        while (elapsed < seconds / repeats) {
            for (int i = 0; i < 20000; ++i)
                step();
            steps += 20000;
            elapsed = secondsSince(t0);
        }
        rates.push_back(static_cast<double>(steps) / elapsed);
    }
    std::sort(rates.begin(), rates.end());
    return BenchFigure{rates.back(), rates[rates.size() / 2]};
}

/// A run that finished (diverged, or ended its last phase) while it was timed was not stepping:
/// the figure would be of step() returning at once.
void requireRunning(const hbac::Run& run, const char* what)
{
    if (run.finished())
        throw std::runtime_error(std::string("bench: the ") + what + " run finished while it was timed");
}

/// The bench's single-level configuration: learning never stops during the measurement (no
/// trial limit and no success criterion), so the time is spent in learning steps.
hbac::Config benchConfig(hbac::Architecture arch)
{
    hbac::Config c;
    c.architecture = arch;
    c.experiment.max_trials = 1000000000;
    c.experiment.success_steps = 1000000000;
    return c;
}

/// Learning steps per second of one experiment of the given form, on this thread: `repeats`
/// timed stretches of `seconds / repeats` each, after a warm-up. On a shared machine the fastest
/// stretch is the best estimate of what the code does; the median shows the spread.
BenchFigure benchOne(hbac::Architecture arch, double seconds, int repeats)
{
    const hbac::Config c = benchConfig(arch);
    const auto run = hbac::makeRun(c, 1);
    run->finishPretraining(); // the Indirect BAC's model first: not learning control steps
    for (int i = 0; i < 20000; ++i)
        run->step();
    const BenchFigure f = timeStretches([&run] { run->step(); }, seconds, repeats);
    requireRunning(*run, hbac::nameOf(arch).c_str());
    return f;
}

/// The Direct BAC's engine beside the same step hand-fused (FusedDirectBac.hpp), in turns:
/// `repeats` pairs of stretches, each of `seconds / (2 repeats)`, so that both see the machine
/// alike. The ratio is the median of the pairs' engine / fused.
struct BesideFused {
    BenchFigure engine, fused;
    double ratio = 0.0;
};

BesideFused benchDirectBesideFused(double seconds, int repeats)
{
    const hbac::Config c = benchConfig(hbac::Architecture::Direct);
    const auto run = hbac::makeRun(c, 1);
    FusedDirectBac fused(c, 1);
    for (int i = 0; i < 20000; ++i)
        run->step(), fused.step();
    std::vector<double> engine, loop, ratios;
    for (int r = 0; r < repeats; ++r) {
        engine.push_back(timeStretches([&run] { run->step(); }, seconds / 2 / repeats, 1).best);
        loop.push_back(timeStretches([&fused] { fused.step(); }, seconds / 2 / repeats, 1).best);
        ratios.push_back(engine.back() / loop.back());
    }
    auto figure = [](std::vector<double> v) {
        std::sort(v.begin(), v.end());
        return BenchFigure{v.back(), v[v.size() / 2]};
    };
    requireRunning(*run, "direct");
    std::sort(ratios.begin(), ratios.end());
    return BesideFused{figure(engine), figure(loop), ratios[ratios.size() / 2]};
}

/// Plant (low-level) steps per second of the two-level Indirect BAC in phase IV: the earlier
/// phases are run briefly and advanced past (a model phase may end by its criterion on its own,
/// so the phase reached decides, not a count of advances), then the high level learns while it
/// is timed. The run must not finish before or while it is timed: a finished run's step() is not
/// a step.
BenchFigure benchTwoLevel(double seconds, int repeats)
{
    hbac::Config c = hbac::configFromJson(json{{"hierarchy", {{"levels", 2}}}});
    c.experiment.success_steps = 1000000000;
    c.phases.top_max_trials = 1000000000;
    const auto run = hbac::makeRun(c, 1);
    auto inTopPhase = [&run] {
        const hbac::Phase& ph = run->currentPhase();
        return ph.kind == hbac::PhaseKind::Control && ph.level == run->levelCount() - 1;
    };
    while (!inTopPhase()) {
        for (int i = 0; i < 5000 && !inTopPhase(); ++i)
            run->step();
        if (!inTopPhase())
            run->advancePhase();
    }
    requireRunning(*run, "two-level"); // not ended before phase IV
    for (int i = 0; i < 20000; ++i)
        run->step();
    const BenchFigure f = timeStretches([&run] { run->step(); }, seconds, repeats);
    requireRunning(*run, "two-level"); // phase IV is the last: leaving it ends the run
    return f;
}

struct BenchOptions {
    double seconds = 5.0;
    bool markdown = false;
};

int cmdBench(const BenchOptions& o)
{
    const double seconds = o.seconds;
    const int repeats = 5;
    const BesideFused df = benchDirectBesideFused(seconds / 3, repeats);
    const BenchFigure& d = df.engine;
    const BenchFigure i = benchOne(hbac::Architecture::Indirect, seconds / 3, repeats);
    const BenchFigure t = benchTwoLevel(seconds / 3, repeats);
    json j;
    j["direct_bac_steps_per_s"] = d.best;
    j["indirect_bac_steps_per_s"] = i.best;
    j["direct_bac_median_steps_per_s"] = d.median;
    j["indirect_bac_median_steps_per_s"] = i.median;
    j["fused_direct_bac_steps_per_s"] = df.fused.best;
    j["fused_direct_bac_median_steps_per_s"] = df.fused.median;
    j["direct_bac_over_fused"] = df.ratio;
    j["two_level_steps_per_s"] = t.best;
    j["two_level_median_steps_per_s"] = t.median;
    j["repetitions"] = repeats;
    j["seconds"] = seconds;
    j["threads"] = 1;
    j["configuration"] = "defaults (50 Hz, rk4 with 4 sub-steps, 7 hidden units per network); "
                         "two-level: Indirect, N = 40, phase IV, low-level steps";
    if (o.markdown) {
        // The targets of the brief: millions of learning steps per second in C++.
        auto row = [](const char* form, const BenchFigure& f, const char* target) {
            std::cout << "| " << form << " | " << hbac::groupedNumber(f.best) << " | " << hbac::groupedNumber(f.median) << " | " << target
                      << " |\n";
        };
        std::cout << "| form | best of " << repeats << " | median of " << repeats << " | target |\n|---|---|---|---|\n";
        row("Direct BAC", d, "1,000,000");
        row("Direct BAC, the same step hand-fused (FusedDirectBac.hpp)", df.fused, "—");
        row("Indirect BAC", i, "500,000");
        row("two-level Indirect, phase IV (low-level steps)", t, "400,000");
        std::cout << "\nThe Direct BAC's engine runs at " << hbac::groupedNumber(df.ratio, 2)
                  << " of the hand-fused loop (median of " << repeats << " stretches in turns).\n" << std::flush;
        return 0;
    }
    std::cout << j.dump(2) << "\n";
    return 0;
}

/// The options of `hbac-cli bench` and their help.
void benchOptions(CLI::App& s, BenchOptions& o)
{
    s.description("Learning steps per second on one core for the Direct and Indirect BAC");
    addNumber(s, "--seconds", o.seconds, numbersUpTo(0.0, true, 600.0, "seconds"),
              "time measured in all, default 5")
        ->type_name("S");
    addFlag(s, "--markdown", o.markdown, "print a table (Markdown) instead of JSON");
    s.footer("Prints the best and the median of 5 timed stretches, as JSON; the Direct BAC is timed in "
                "turns with the same step hand-fused (direct_bac_over_fused: the engine's ratio to it).");
}

} // namespace

Command addBench(CLI::App& app) { return makeCommand(app, "bench", benchOptions, cmdBench); }

} // namespace cli
