// hbac-cli bench: its options, their help, and what it does.
#include "../Command.hpp"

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

/// Learning steps per second of one experiment of the given form, on this thread: `repeats`
/// timed stretches of `seconds / repeats` each, after a warm-up. On a shared machine the fastest
/// stretch is the best estimate of what the code does; the median shows the spread.
BenchFigure benchOne(hbac::Architecture arch, double seconds, int repeats)
{
    hbac::Config c;
    c.architecture = arch;
    // Learning never stops during the measurement: no trial limit and no success criterion, so
    // the time is spent in learning steps, not in setting up new experiments.
    c.experiment.max_trials = 1000000000;
    c.experiment.success_steps = 1000000000;
    const auto run = hbac::makeRun(c, 1);
    run->finishPretraining(); // the Indirect BAC's model first: not learning control steps
    for (int i = 0; i < 20000; ++i)
        run->step();
    return timeStretches([&run] { run->step(); }, seconds, repeats);
}

/// Plant (low-level) steps per second of the two-level Indirect BAC in phase IV: the earlier
/// phases are run briefly and advanced past, then the high level learns while it is timed.
BenchFigure benchTwoLevel(double seconds, int repeats)
{
    hbac::Config c = hbac::configFromJson(json{{"hierarchy", {{"levels", 2}}}});
    c.experiment.success_steps = 1000000000;
    c.phases.top_max_trials = 1000000000;
    const auto run = hbac::makeRun(c, 1);
    for (int p = 0; p < 3; ++p) {
        for (int i = 0; i < 5000; ++i)
            run->step();
        run->advancePhase();
    }
    for (int i = 0; i < 20000; ++i)
        run->step();
    return timeStretches([&run] { run->step(); }, seconds, repeats);
}

struct BenchOptions {
    double seconds = 5.0;
    bool markdown = false;
};

int cmdBench(const BenchOptions& o)
{
    const double seconds = o.seconds;
    const int repeats = 5;
    const BenchFigure d = benchOne(hbac::Architecture::Direct, seconds / 3, repeats);
    const BenchFigure i = benchOne(hbac::Architecture::Indirect, seconds / 3, repeats);
    const BenchFigure t = benchTwoLevel(seconds / 3, repeats);
    json j;
    j["direct_bac_steps_per_s"] = d.best;
    j["indirect_bac_steps_per_s"] = i.best;
    j["direct_bac_median_steps_per_s"] = d.median;
    j["indirect_bac_median_steps_per_s"] = i.median;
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
        row("Indirect BAC", i, "500,000");
        row("two-level Indirect, phase IV (low-level steps)", t, "400,000");
        std::cout << std::flush;
        return 0;
    }
    std::cout << j.dump(2) << "\n";
    return 0;
}


} // namespace

Command addBench(CLI::App& app)
{
    auto opts = std::make_shared<BenchOptions>();
    // bench
    CLI::App* sub = app.add_subcommand("bench", "Learning steps per second on one core for the "
                                                 "Direct and Indirect BAC");
    addNumber(*sub, "--seconds", opts->seconds, numbersUpTo(0.0, true, 600.0, "seconds"),
              "time measured in all, default 5")
        ->type_name("S");
    addFlag(*sub, "--markdown", opts->markdown, "print a table (Markdown) instead of JSON");
    sub->footer("Prints the best and the median of 5 timed stretches, as JSON.");

    return Command{sub, [opts] { return cmdBench(*opts); }};
}

} // namespace cli
