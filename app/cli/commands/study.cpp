// hbac-cli study: its options, their help, and what it does.
#include "../Command.hpp"
#include "../ResultPlot.h"

namespace cli {
namespace {

struct StudyOptions {
    std::optional<std::string> spec;
    std::optional<std::string> result;
    int jobs = defaultJobs();
    std::optional<Shard> shard;
    bool quick = false;
    bool markdown = false;
    std::optional<std::string> out;
    std::optional<std::string> csv;
    std::optional<std::string> figure;
    PlotSize plotSize{1500, 800};
};

/// A study (hbac/Study.hpp): its learners on its grid and seeds, or the output of one read back,
/// written as JSON, CSV and a figure.
int cmdStudy(const StudyOptions& o)
{
    if (o.spec.has_value() == o.result.has_value())
        throw UsageError("study needs --spec FILE (run a study) or --result FILE (a study's output, merged or not)");
    if (o.result && (o.shard || o.quick))
        throw UsageError("--shard and --quick run a study: they go with --spec, not --result");
    std::optional<std::string> svg, png;
    if (o.figure) {
        png = *o.figure + ".png";
        svg = *o.figure + ".svg";
    }
    checkOutputs({{"--out", o.out}, {"--csv", o.csv}, {"--figure (.png)", png}, {"--figure (.svg)", svg}},
                 {{"--spec", o.spec ? std::optional(resolvePreset(*o.spec)) : std::nullopt}, {"--result", o.result}});
    json out;
    if (o.spec) {
        hbac::StudySpec spec = hbac::loadStudySpec(resolvePreset(*o.spec));
        if (o.quick)
            spec = hbac::quickStudy(std::move(spec));
        if (o.shard) {
            spec.shardIndex = o.shard->index;
            spec.shardCount = o.shard->count;
        }
        const auto t0 = std::chrono::steady_clock::now();
        out = hbac::runStudy(spec, o.jobs);
        std::cerr << "hbac-cli study: " << secondsSince(t0) << " s\n";
    } else {
        try {
            out = hbac::readJsonFile(*o.result, "study result");
        } catch (const hbac::FileError& e) {
            throw UsageError(e.what());
        }
        if (!hbac::isStudyResult(out))
            throw UsageError(hbac::quoted(*o.result) + " is not a study's output (fields 'study' and 'learners')");
        try {
            if (!out.contains("cells") || out["cells"] != hbac::studySummary(out))
                throw std::runtime_error("field 'cells' is not what its runs give");
        } catch (const std::exception& e) {
            throw UsageError(hbac::quoted(*o.result) + ": " + e.what());
        }
    }
    if (o.csv)
        writeFile(*o.csv, hbac::studyCsv(out));
    if (o.figure) {
        const std::string err = plotStudy(out, *o.figure, o.plotSize.width, o.plotSize.height);
        if (!err.empty())
            throw std::runtime_error(err);
    }
    if (o.markdown) {
        if (o.out)
            writeFile(*o.out, out.dump(2) + "\n");
        std::cout << hbac::studyMarkdown(out) << std::flush;
        return 0;
    }
    emit(out, o.out);
    return 0;
}

/// The options of `hbac-cli study` and their help.
void studyOptions(CLI::App& s, StudyOptions& o)
{
    s.description("Run several learners on a grid of plant settings and seeds, each with the same "
                  "step budget, and print the result as JSON");
    addFile(s, "--spec", o.spec, "the study: learners (preset and edits), grid, seeds, success, budget "
                                 "(presets/studies/time-scales.json, docs/results.md)");
    addFile(s, "--result", o.result, "instead of running: a study's output (merged or not), for its CSV, "
                                     "figure or table");
    addJobs(s, o.jobs, "experiments run at once, default one per core; the results are the same for any J");
    addShard(s, o.shard, "run only shard I of N of every learner's sweep");
    addFlag(s, "--quick", o.quick,
            "a check in seconds: the first two seeds, each axis's first and last value, at most 20,000 steps");
    addFlag(s, "--markdown", o.markdown, "print the summary as a Markdown table (the JSON goes to --out)");
    addFile(s, "--out", o.out, "write the JSON here");
    addFile(s, "--csv", o.csv, "write a row per cell and learner here");
    addFile(s, "--figure", o.figure, "write the figure to PREFIX.png and PREFIX.svg")->type_name("PREFIX");
    addValue(s, "--plot-size", o.plotSize, plotSizeValue, "the figure's size in pixels, default 1500x800")
        ->type_name("WxH");
    s.footer("Each cell gives the plant's time scales (the pole's time constant, the track's crossing "
             "time: hbac-cli roles) and per learner its successes with the 95 % Wilson interval and the "
             "median plant steps to success. `merge` combines the shards.");
}

} // namespace

Command addStudy(CLI::App& app) { return makeCommand(app, "study", studyOptions, cmdStudy); }

} // namespace cli
