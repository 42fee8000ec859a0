// hbac-cli figure5: its options, their help, and what it does.
#include "../Command.hpp"
#include "../ResultPlot.h"

namespace cli {
namespace {

struct Figure5Options {
    std::string preset;
    SeedRange seeds{1, 3};
    std::vector<std::string> set;
    int bin = 50;
    std::optional<std::string> out;
    std::optional<std::string> csv;
    PlotSize plotSize{1000, 700};
    int jobs = defaultJobs();
    bool markdown = false;
};

/// Figure 5 of one seed: phase II of a run in bins, and what the figure is read for.
struct Figure5Seed {
    Figure5Series series;
    double finalDelta = 0.0;         ///< mean |delta_1| over phase II's last `bin` trials
    std::optional<double> stepsRise; ///< first bin (its last trial) of 4x the first bin's steps
    std::optional<double> deltaRise; ///< first bin whose delta reaches k1 / 2
    std::string csv;                 ///< the run's binned metrics (train --binned)
};

Figure5Seed figure5Seed(const hbac::ExperimentResult& r, int bin, double k1)
{
    Figure5Seed f;
    f.series.seed = r.seed;
    f.csv = hbac::binnedMetricsCsv(r, bin);
    int phase = -1;
    for (std::size_t k = 0; k < r.phases.size(); ++k)
        if (r.phases[k].name == "II")
            phase = static_cast<int>(k);
    std::vector<double> steps, delta; // phase II's trials
    for (std::size_t t = 0; t < r.trialSteps.size(); ++t)
        if (r.trialPhase[t] == phase) {
            steps.push_back(r.trialSteps[t]);
            delta.push_back(r.trialDelta[t * static_cast<std::size_t>(r.plans)]);
        }
    const auto meanOf = [](const std::vector<double>& v, std::size_t b, std::size_t e) {
        double sum = 0.0;
        int n = 0;
        for (std::size_t k = b; k < e; ++k)
            if (!std::isnan(v[k])) {
                sum += v[k];
                ++n;
            }
        return n ? sum / n : std::nan("");
    };
    for (std::size_t b = 0; b < steps.size(); b += static_cast<std::size_t>(bin)) {
        const std::size_t e = std::min(steps.size(), b + static_cast<std::size_t>(bin));
        f.series.trials.push_back(static_cast<double>(e));
        f.series.steps.push_back(meanOf(steps, b, e));
        f.series.delta.push_back(meanOf(delta, b, e));
        const double last = static_cast<double>(e);
        if (!f.stepsRise && f.series.steps.back() >= 4.0 * f.series.steps.front())
            f.stepsRise = last;
        if (!f.deltaRise && f.series.delta.back() >= 0.5 * k1)
            f.deltaRise = last;
    }
    const std::size_t n = steps.size();
    f.finalDelta = n ? meanOf(delta, n - std::min(n, static_cast<std::size_t>(bin)), n) : std::nan("");
    return f;
}

int cmdFigure5(const Figure5Options& o)
{
    const hbac::Config c = configFrom(o.preset, o.set);
    if (c.hierarchy.levels < 2 || c.ri.induction.mode == hbac::InductionMode::Off)
        throw UsageError("figure5 needs a Response Induction preset (hierarchy.levels >= 2, ri.mode not off)");
    if (o.seeds.last - o.seeds.first >= 20)
        throw UsageError("--seeds: Figure 5 draws at most 20 seeds");
    std::vector<PathOption> outputs{{"--out", o.out}};
    if (o.csv)
        for (std::uint64_t s = o.seeds.first; s <= o.seeds.last; ++s)
            outputs.push_back({"--csv (seed " + std::to_string(s) + ")", *o.csv + std::to_string(s) + ".csv"});
    checkOutputs(outputs, {{"--preset", resolvePreset(o.preset)}});
    std::vector<std::uint64_t> seeds;
    for (std::uint64_t s = o.seeds.first; s <= o.seeds.last; ++s)
        seeds.push_back(s);
    std::vector<hbac::ExperimentResult> results(seeds.size());
    hbac::parallelFor(seeds.size(), o.jobs, [&](std::size_t i) { results[i] = hbac::runAnyExperiment(c, seeds[i]); });
    const double k1 = c.ri.induction.k1;
    std::vector<Figure5Series> series;
    json list = json::array();
    int inBand = 0;
    for (std::size_t i = 0; i < seeds.size(); ++i) {
        const Figure5Seed f = figure5Seed(results[i], o.bin, k1);
        series.push_back(f.series);
        const bool band = f.finalDelta >= 0.5 * k1 && f.finalDelta <= 1.5 * k1;
        inBand += band;
        const auto orNull = [](const std::optional<double>& v) { return v ? json(*v) : json(nullptr); };
        list.push_back({{"seed", seeds[i]},
                        {"success", results[i].success},
                        {"phase_ii_trials", f.series.trials.empty() ? 0.0 : f.series.trials.back()},
                        {"final_delta", f.finalDelta},
                        {"final_delta_over_k1", f.finalDelta / k1},
                        {"within_band", band},
                        {"steps_rise_trial", orNull(f.stepsRise)},
                        {"delta_rise_trial", orNull(f.deltaRise)},
                        {"delta_rises_after_steps", f.stepsRise && f.deltaRise && *f.deltaRise >= *f.stepsRise}});
        if (o.csv)
            writeFile(*o.csv + std::to_string(seeds[i]) + ".csv", f.csv);
    }
    const std::string title = "Response induction, phase II (" + std::filesystem::path(resolvePreset(o.preset)).filename().string()
        + "), " + std::to_string(o.bin) + "-trial bins";
    if (o.out) {
        const std::string err = plotFigure5(series, k1, o.bin, title, *o.out, o.plotSize.width, o.plotSize.height);
        if (!err.empty())
            throw std::runtime_error(err);
    }
    if (o.markdown) {
        std::ostringstream md;
        md.imbue(std::locale::classic());
        md << "| seed | phase II trials | final mean \\|δ_i\\| | / k1 | in [k1/2, 3 k1/2] | steps per trial ×4 by trial | δ_i ≥ k1/2 by trial | run |\n"
           << "|---|---|---|---|---|---|---|---|\n";
        const auto trialOf = [](const json& v) { return v.is_null() ? std::string("never") : std::to_string(v.get<long long>()); };
        for (const json& s : list)
            md << "| " << s["seed"].get<std::uint64_t>() << " | " << s["phase_ii_trials"].get<long long>() << " | "
               << std::fixed << std::setprecision(3) << s["final_delta"].get<double>() << " | " << std::setprecision(2)
               << s["final_delta_over_k1"].get<double>() << " | " << (s["within_band"].get<bool>() ? "yes" : "no") << " | "
               << trialOf(s["steps_rise_trial"]) << " | " << trialOf(s["delta_rise_trial"]) << " | "
               << (s["success"].get<bool>() ? "success" : "failure") << " |\n";
        md << "\n" << inBand << " of " << list.size() << " seeds end phase II with δ_i within [k1/2, 3 k1/2] (k1 = "
           << std::defaultfloat << k1 << ").\n";
        std::cout << md.str() << std::flush;
        return 0;
    }
    emit(json{{"preset", o.preset}, {"k1", k1}, {"k2", c.ri.induction.k2}, {"gain", c.ri.induction.gain},
              {"bin", o.bin}, {"band", {0.5 * k1, 1.5 * k1}}, {"seeds", list}, {"within_band", inBand}},
         std::nullopt);
    return 0;
}

/// The options of `hbac-cli figure5` and their help.
void figure5Options(CLI::App& s, Figure5Options& o)
{
    s.description("Draw Figure 5: delta_i and steps per trial in phase II, in bins, for a few "
                  "seeds, and print what it shows as JSON");
    addPreset(s, o.preset, "a Response Induction preset: ");
    addValue(s, "--seeds", o.seeds, seedsValue, "seed A, or seeds A to B (at most 20), default 1-3")->type_name("A-B");
    addOverrides(s, o.set);
    addInteger(s, "--bin-size", o.bin, IntegerRange{1, 1000000}, "trials per bin, default 50 (the paper's)")
        ->type_name("N");
    addFile(s, "--out", o.out, "the figure: .png, .pdf or .svg (none without it)")->check(kPlotFile);
    addFile(s, "--csv", o.csv, "also write each seed's binned metrics to PREFIX<seed>.csv (train --binned)")
        ->type_name("PREFIX");
    addValue(s, "--plot-size", o.plotSize, plotSizeValue, "size in pixels, default 1000x700")->type_name("WxH");
    addJobs(s, o.jobs, "runs at once, default one per core");
    addFlag(s, "--markdown", o.markdown, "print the seeds' figures as a Markdown table instead of JSON");
    s.footer("The JSON gives per seed the mean |delta_i| over phase II's last bin-size trials against k1 "
             "(within_band: in [k1/2, 3 k1/2]), the trial at which steps per trial first reach four "
             "times the first bin's and the trial at which delta_i first reaches k1/2.");
}

} // namespace

Command addFigure5(CLI::App& app) { return makeCommand(app, "figure5", figure5Options, cmdFigure5); }

} // namespace cli
