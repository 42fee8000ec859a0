// hbac-cli: headless experiments, sweeps and benchmarks.
// Exit status: 0 on success, 2 on bad usage or bad input (with a message on stderr), 1 when a
// file cannot be written.
//
// The command line is read by CLI11: one subcommand per command, each with its options. Every
// numeric option goes through the helpers under "Numbers" below, the one place that decides
// which text is a number, which values an option takes and how a refusal is worded (the option,
// the value and what it takes). Their values are never converted by CLI11 itself, which would
// read "010" as octal, wrap "-5" into a huge unsigned number, clamp "99999999999999999999" and
// accept "nan" or "1e400".

#include "hbac/AgentFile.hpp"
#include "hbac/CartPole.hpp"
#include "hbac/Config.hpp"
#include "hbac/Experiment.hpp"
#include "hbac/Files.hpp"
#include "hbac/GridSweep.hpp"
#include "hbac/Numbers.hpp"
#include "hbac/Roles.hpp"
#include "hbac/Run.hpp"
#include "hbac/StateJson.hpp"
#include "hbac/PaperTables.hpp"
#include "hbac/ResultTable.hpp"
#include "hbac/Parallel.hpp"
#include "hbac/Study.hpp"
#include "hbac/SweepReport.hpp"
#include "hbac/Version.hpp"

#include "ResultPlot.h"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <iomanip>
#include <iostream>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <system_error>
#include <thread>
#include <vector>

using nlohmann::json;

namespace {

/// Bad usage found once the command line is read (exit status 2).
struct UsageError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// ---------------------------------------------------------------------------------------------
// Numbers: what text every numeric option takes, and how a refusal is worded.
// ---------------------------------------------------------------------------------------------

/// 2^53: every integer up to it is exactly a double (the largest seed, and the most steps).
constexpr std::int64_t kMaxExactInteger = std::int64_t(1) << 53;

/// The integers an option takes: [low, high].
using hbac::Reading;

struct IntegerRange {
    std::int64_t low = 0;
    std::int64_t high = kMaxExactInteger;

    std::string describe() const
    {
        return "an integer in [" + std::to_string(low) + ", " + std::to_string(high) + "]";
    }
};

/// `v` in the shortest text that reads back as the same double ("1000", "0.5").
std::string shortest(double v)
{
    char buffer[32];
    const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, v);
    return ec == std::errc() ? std::string(buffer, end) : std::to_string(v);
}

/// The numbers an option takes: finite, above (or from) `low`, up to `high`.
struct NumberRange {
    double low = -std::numeric_limits<double>::infinity();
    bool lowOpen = false; ///< `low` itself is excluded
    double high = std::numeric_limits<double>::infinity();
    std::string unit;     ///< said after the range ("Hz")

    bool contains(double v) const { return (lowOpen ? v > low : v >= low) && v <= high; }

    std::string describe() const
    {
        std::string d;
        if (std::isinf(low) && std::isinf(high))
            d = "a finite number";
        else if (std::isinf(high))
            d = std::string("a number ") + (lowOpen ? "> " : ">= ") + shortest(low);
        else
            d = std::string("a number in ") + (lowOpen ? "(" : "[") + shortest(low) + ", "
                + shortest(high) + "]";
        return unit.empty() ? d : d + " " + unit;
    }
};

/// The numbers in [low, high] (or (low, high] when `lowOpen`), in `unit`.
NumberRange numbersUpTo(double low, bool lowOpen, double high, std::string unit)
{
    NumberRange r;
    r.low = low;
    r.lowOpen = lowOpen;
    r.high = high;
    r.unit = std::move(unit);
    return r;
}

Reading<std::int64_t> readInteger(std::string_view text, const IntegerRange& range)
{
    return hbac::readDecimalInteger(text, range.low, range.high);
}

Reading<double> readNumber(std::string_view text, const NumberRange& range)
{
    Reading<double> r = hbac::readDecimalNumber(text);
    if (r.problem.empty() && !range.contains(r.value))
        r.problem = "is out of range";
    return r;
}

/// The error for a value an option does not take: "--jobs: '0' is out of range; expected ...".
CLI::ValidationError badValue(const std::string& option, const std::string& text,
                              const std::string& what)
{
    return CLI::ValidationError(option, hbac::quoted(text) + " " + what);
}

std::int64_t integerValue(const std::string& option, const std::string& text, const IntegerRange& range)
{
    const Reading<std::int64_t> r = readInteger(text, range);
    if (!r.problem.empty())
        throw badValue(option, text, r.problem + "; expected " + range.describe());
    return r.value;
}

double numberValue(const std::string& option, const std::string& text, const NumberRange& range)
{
    const Reading<double> r = readNumber(text, range);
    if (!r.problem.empty())
        throw badValue(option, text, r.problem + "; expected " + range.describe());
    return r.value;
}

/// Comma-separated numbers ("0,0.1,-3"); `count` of them unless it is 0. `form` shows them
/// ("x,xdot,theta,thetadot").
std::vector<double> numberListValue(const std::string& option, const std::string& text,
                                    std::size_t count, const std::string& form, const NumberRange& any = NumberRange())
{
    const std::string expected = "; expected "
        + (count > 0 ? std::to_string(count) + " numbers " : std::string("numbers ")) + form;
    if (text.empty())
        throw badValue(option, text, "is an empty list" + expected);
    std::vector<double> out;
    std::size_t from = 0;
    while (true) {
        const std::size_t comma = std::min(text.find(',', from), text.size());
        const std::string item = text.substr(from, comma - from);
        const Reading<double> r = readNumber(item, any);
        if (!r.problem.empty())
            throw badValue(option, text, "has " + hbac::quoted(item) + ", which " + r.problem + expected);
        out.push_back(r.value);
        if (comma == text.size())
            break;
        from = comma + 1;
    }
    if (count > 0 && out.size() != count)
        throw badValue(option, text, "has " + std::to_string(out.size()) + " numbers; expected "
                                         + std::to_string(count) + " values " + form);
    return out;
}

/// Two integers of `range` around `separator` ("1200x700", "2/3"), or nothing.
std::optional<std::pair<std::int64_t, std::int64_t>> integerPair(std::string_view text, char separator,
                                                                  const IntegerRange& range)
{
    const auto at = text.find(separator);
    if (at == std::string_view::npos)
        return std::nullopt;
    const Reading<std::int64_t> a = readInteger(text.substr(0, at), range);
    const Reading<std::int64_t> b = readInteger(text.substr(at + 1), range);
    if (!a.problem.empty() || !b.problem.empty())
        return std::nullopt;
    return std::pair{a.value, b.value};
}

/// `train --plot-size`: pixels, WIDTHxHEIGHT.
struct PlotSize {
    int width = 1200;
    int height = 700;
};

const IntegerRange kPlotSide{100, 8000};

PlotSize plotSizeValue(const std::string& option, const std::string& text)
{
    const auto wh = integerPair(text, 'x', kPlotSide);
    if (!wh)
        throw badValue(option, text, "is not a plot size; expected WIDTHxHEIGHT (e.g. 1200x700), each "
                                         + kPlotSide.describe());
    return PlotSize{static_cast<int>(wh->first), static_cast<int>(wh->second)};
}

/// `sweep --shard`: the I-th of N shards.
struct Shard {
    int index = 0;
    int count = 0;
};

constexpr std::int64_t kMaxShards = 100000;

Shard shardValue(const std::string& option, const std::string& text)
{
    const auto in = integerPair(text, '/', IntegerRange{1, kMaxShards});
    if (!in || in->first > in->second)
        throw badValue(option, text, "is not a shard; expected I/N (e.g. 2/3) with 1 <= I <= N <= "
                                         + std::to_string(kMaxShards));
    return Shard{static_cast<int>(in->first), static_cast<int>(in->second)};
}

/// `sweep --seeds`: A, or A-B with A <= B.
struct SeedRange {
    std::uint64_t first = 0;
    std::uint64_t last = 0;
};

constexpr std::int64_t kMaxSeeds = 100000;
const IntegerRange kSeeds{0, kMaxExactInteger};

SeedRange seedsValue(const std::string& option, const std::string& text)
{
    // Seeds are non-negative, so a dash only ever separates A from B: "-5" is refused, not 5.
    const auto range = text.find('-') == std::string::npos ? integerPair(text + "-" + text, '-', kSeeds)
                                                           : integerPair(text, '-', kSeeds);
    if (!range)
        throw badValue(option, text, "is not a seed or a range A-B of seeds; expected A or A-B, each "
                                         + kSeeds.describe());
    if (range->second < range->first)
        throw badValue(option, text, "is an empty range; expected A-B with A <= B");
    if (range->second - range->first >= kMaxSeeds)
        throw badValue(option, text, "is " + std::to_string(range->second - range->first + 1)
                                         + " seeds; expected at most " + std::to_string(kMaxSeeds));
    return SeedRange{static_cast<std::uint64_t>(range->first), static_cast<std::uint64_t>(range->second)};
}

// ---------------------------------------------------------------------------------------------
// Options: adding them to a (sub)command.
// ---------------------------------------------------------------------------------------------

template <class T>
struct ValueOf {
    using type = T;
};
template <class T>
struct ValueOf<std::optional<T>> {
    using type = T;
};

/// Adds an option whose text `read(option, text)` turns into the value stored in `target` (a
/// value, or a std::optional that says whether the option was given); `read` throws
/// CLI::ValidationError for text it refuses. Given twice, the last one counts.
template <class Target, class Read>
CLI::Option* addValue(CLI::App& app, const std::string& name, Target& target, Read read,
                      const std::string& help)
{
    return app.add_option_function<std::string>(
        name, [&target, read, name](const std::string& text) { target = read(name, text); }, help);
}

/// Adds an integer option taking the integers of `range` (said in its help).
template <class Target>
CLI::Option* addInteger(CLI::App& app, const std::string& name, Target& target, IntegerRange range,
                        const std::string& help)
{
    using Value = typename ValueOf<Target>::type;
    return addValue(app, name, target,
                    [range](const std::string& option, const std::string& text) {
                        return static_cast<Value>(integerValue(option, text, range));
                    },
                    help + " (" + range.describe() + ")");
}

/// Adds a numeric option taking the numbers of `range` (said in its help).
template <class Target>
CLI::Option* addNumber(CLI::App& app, const std::string& name, Target& target, NumberRange range,
                       const std::string& help)
{
    const std::string described = help + " (" + range.describe() + ")";
    return addValue(app, name, target,
                    [range = std::move(range)](const std::string& option, const std::string& text) {
                        return numberValue(option, text, range);
                    },
                    described);
}

/// Adds an option naming a file; std::optional keeps "not given" apart from "given as ''".
CLI::Option* addFile(CLI::App& app, const std::string& name, std::optional<std::string>& target,
                     const std::string& help)
{
    return app.add_option(name, target, help)->type_name("FILE");
}

/// Adds a repeatable option: one value each time it is given ("--set a=1 --set b=2").
CLI::Option* addRepeatable(CLI::App& app, const std::string& name, std::vector<std::string>& target,
                           const std::string& help)
{
    return app.add_option(name, target, help)->allow_extra_args(false);
}

/// Adds a flag (an option without a value).
CLI::Option* addFlag(CLI::App& app, const std::string& name, bool& target, const std::string& help)
{
    return app.add_flag(name, target, help)->disable_flag_override();
}

/// key=value with a non-empty key, split at the first '='.
std::optional<std::pair<std::string, std::string>> keyValue(const std::string& text)
{
    const auto eq = text.find('=');
    if (eq == std::string::npos || eq == 0)
        return std::nullopt;
    return std::pair{text.substr(0, eq), text.substr(eq + 1)};
}

const CLI::Validator kKeyValue(
    [](std::string& text) {
        return keyValue(text) ? std::string() : hbac::quoted(text) + " is not of the form key=value";
    },
    "");

/// `train --plot`: the file's extension says its format.
const CLI::Validator kPlotFile(
    [](std::string& path) {
        const auto dot = path.rfind('.');
        const std::string ext = dot == std::string::npos ? "" : path.substr(dot + 1);
        return ext == "png" || ext == "pdf" || ext == "svg"
            ? std::string()
            : hbac::quoted(path) + " must end in .png, .pdf or .svg";
    },
    "");

/// What --preset takes (see resolvePreset).
const char* kPresetHelp = "a FILE, or the name of a bundled preset such as "
                          "table1-case3-indirect-17hz or lessons/1-single-level-50hz";

// ---------------------------------------------------------------------------------------------
// The commands.
// ---------------------------------------------------------------------------------------------

using hbac::writeFileAtomically;

/// Prints the result, then writes it to `out`: a result whose file cannot be written is still
/// shown (and the exit status says the write failed).
void emit(const json& j, const std::optional<std::string>& out)
{
    // The file first: a standard output closed early (`| head`) never costs it.
    const std::string text = j.dump(2) + "\n";
    if (out)
        writeFileAtomically(*out, text);
    std::cout << text << std::flush;
}

/// A file a command reads or writes, by the option that names it.
struct PathOption {
    std::string option; ///< "--out", "--preset", ...
    std::optional<std::string> path;
};

/// Checked before any work starts: every output file the options name can be written, no two
/// outputs are one file, and no output is one of the inputs (symbolic links, hard links, `.` and
/// `..` resolved; devices such as /dev/null may take several) — except `allowed`, a pair of an
/// input and an output options that may name one file (`--resume F --save-agent F`).
void checkOutputs(const std::vector<PathOption>& outputs, const std::vector<PathOption>& inputs = {},
                  const std::pair<std::string, std::string>& allowed = {})
{
    for (const PathOption& o : outputs)
        if (o.path)
            hbac::checkWritable(*o.path);
    for (std::size_t i = 0; i < outputs.size(); ++i) {
        if (!outputs[i].path)
            continue;
        for (std::size_t k = i + 1; k < outputs.size(); ++k)
            if (outputs[k].path && hbac::sameFile(*outputs[i].path, *outputs[k].path))
                throw UsageError(outputs[i].option + " and " + outputs[k].option + " name the same file ("
                                 + hbac::quoted(*outputs[k].path) + "): each output needs a file of its own");
        for (const PathOption& in : inputs)
            if (in.path && hbac::sameFile(*outputs[i].path, *in.path)
                && !(in.option == allowed.first && outputs[i].option == allowed.second))
                throw UsageError(outputs[i].option + " " + hbac::quoted(*outputs[i].path) + " is the input of "
                                 + in.option + ": writing it would destroy what is read");
    }
}

std::string presetsDirectory(const char* argv0)
{
    // The executable itself, also when it was started through PATH (argv[0] is then a bare name).
    std::error_code ec;
    std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
    if (ec)
        exe = std::filesystem::weakly_canonical(std::filesystem::path(argv0));
    return hbac::findPresetsDirectory(exe.parent_path().string(), HBAC_SOURCE_PRESETS);
}

const char* g_argv0 = "hbac-cli";

/// A preset file as given, or else one of the bundled presets by name ("table1-case3-indirect-17hz"
/// or "lessons/1-single-level-50hz", with or without .json), wherever the program is installed.
std::string resolvePreset(const std::string& name)
{
    const std::string bundled = hbac::bundledPresetPath(name, presetsDirectory(g_argv0));
    std::error_code e; // a name too long for the file system is no bundled preset; the loader says why
    return std::filesystem::exists(bundled, e) ? bundled : name;
}

/// The preset with every --set applied, in order.
hbac::Config configFrom(const std::string& preset, const std::vector<std::string>& sets)
{
    hbac::Config c = hbac::loadPreset(resolvePreset(preset));
    for (const std::string& kv : sets) {
        const auto [key, value] = keyValue(kv).value(); // the form was checked with the options
        hbac::setParameter(c, key, value);
    }
    return c;
}

double secondsSince(std::chrono::steady_clock::time_point t0)
{
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// One experiment per core unless --jobs says otherwise.
int defaultJobs()
{
    return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

/// The exit status of a run that diverged (`train`) or a plant that did (`simulate`): README.
constexpr int kExitDiverged = 3;

struct SimulateOptions {
    hbac::CartPoleParams plant;
    std::vector<double> state;
    std::vector<double> forces;
};

int cmdSimulate(const SimulateOptions& o)
{
    const hbac::CartPole plant(o.plant);
    hbac::CartPoleState st{o.state[0], o.state[1], o.state[2], o.state[3]};
    std::printf("t,x,x_dot,theta,theta_dot\n");
    auto row = [](double t, const hbac::CartPoleState& x) {
        std::printf("%.17g,%.17g,%.17g,%.17g,%.17g\n", t, x.x, x.x_dot, x.theta, x.theta_dot);
    };
    row(0.0, st);
    for (std::size_t k = 0; k < o.forces.size(); ++k) {
        st = plant.step(st, o.forces[k]);
        if (const char* bad = hbac::nonFiniteState(st)) {
            std::fflush(stdout);
            std::cerr << "hbac-cli simulate: " << bad << " is not a finite number after step " << k + 1
                      << "; no row is printed for it\n";
            return kExitDiverged;
        }
        row(static_cast<double>(k + 1) * plant.tau(), st);
    }
    return 0;
}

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
        writeFileAtomically(*o.metrics, hbac::metricsCsv(r));
    if (o.binned)
        writeFileAtomically(*o.binned, hbac::binnedMetricsCsv(r, o.binSize));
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
        attempt([&] { writeFileAtomically(*o.trace, trace); });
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

struct EvaluateOptions {
    std::string agent;
    std::optional<int> steps;
    std::optional<int> starts;
    std::uint64_t seed = 1;
    std::optional<std::string> out;
};

int cmdEvaluate(const EvaluateOptions& o)
{
    checkOutputs({{"--out", o.out}}, {{"--agent", o.agent}});
    std::unique_ptr<hbac::Trainer> t;
    try {
        t = hbac::loadAgent(o.agent);
    } catch (const hbac::AgentError& e) {
        throw UsageError(e.what());
    }
    const int steps = o.steps.value_or(t->config().experiment.success_steps);
    json j;
    j["agent"] = o.agent;
    j["seed"] = o.seed;
    j["steps"] = steps;
    if (o.starts) { // the frozen policy from several random starts
        const hbac::PolicyEvaluation p = hbac::evaluatePolicy(t->run(), *o.starts, steps, o.seed);
        j["starts"] = p.starts;
        j["balanced"] = p.balanced;
        j["mean_steps"] = p.meanSteps;
        j["mean_abs_x"] = p.meanAbsX;
        j["mean_abs_theta_deg"] = p.meanAbsThetaDeg;
        emit(j, o.out);
        return 0;
    }
    const hbac::Evaluation ev = t->evaluate(steps, o.seed);
    j["steps_balanced"] = ev.stepsBalanced;
    j["failed"] = ev.failed;
    j["mean_abs_x"] = ev.meanAbsX;
    j["mean_abs_theta_deg"] = ev.meanAbsThetaDeg;
    emit(j, o.out);
    return 0;
}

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
            writeFileAtomically(*o.out, out.dump(2) + "\n");
        std::cout << hbac::sweepMarkdown(out) << std::flush;
    } else {
        emit(out, o.out);
    }
    // What finished is written; the exit status says that not everything did.
    if (out.contains("error"))
        throw std::runtime_error(out["error"].get<std::string>());
    return 0;
}

struct MergeOptions {
    std::vector<std::string> shards;
    std::optional<std::string> out;
};

int cmdMerge(const MergeOptions& o)
{
    std::vector<json> shards;
    for (const std::string& name : o.shards) {
        json j;
        try {
            j = hbac::readJsonFile(name, "shard");
        } catch (const hbac::FileError& e) {
            throw UsageError(e.what());
        }
        if (!j.is_object())
            throw UsageError(hbac::quoted(name) + " is not a sweep output (not a JSON object)");
        shards.push_back(std::move(j));
    }
    if (shards.empty())
        throw UsageError("merge needs the output files of `sweep --shard I/N`");
    std::vector<PathOption> inputs;
    for (const std::string& name : o.shards)
        inputs.push_back({"the shard", name});
    checkOutputs({{"--out", o.out}}, inputs);
    json merged;
    try {
        merged = hbac::isStudyResult(shards.front()) ? hbac::mergeStudies(shards, o.shards)
                                                     : hbac::mergeSweeps(shards, o.shards);
    } catch (const std::exception& e) {
        throw UsageError(e.what());
    }
    emit(merged, o.out);
    return 0;
}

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
        writeFileAtomically(*o.csv, hbac::studyCsv(out));
    if (o.figure) {
        const std::string err = plotStudy(out, *o.figure, o.plotSize.width, o.plotSize.height);
        if (!err.empty())
            throw std::runtime_error(err);
    }
    if (o.markdown) {
        if (o.out)
            writeFileAtomically(*o.out, out.dump(2) + "\n");
        std::cout << hbac::studyMarkdown(out) << std::flush;
        return 0;
    }
    emit(out, o.out);
    return 0;
}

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
            writeFileAtomically(*o.csv + std::to_string(seeds[i]) + ".csv", f.csv);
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

struct KeysOptions {
    bool markdown = false;
};

struct RolesOptions {
    std::string preset;
    std::vector<std::string> set;
    std::optional<std::uint64_t> seed;
    std::int64_t samples = 5000;
    std::optional<std::string> out;
};

/// Which state variables are fast and which slow, from random-action data (Sec. 6).
int cmdRoles(const RolesOptions& o)
{
    const hbac::Config c = configFrom(o.preset, o.set);
    const std::uint64_t seed = o.seed.value_or(static_cast<std::uint64_t>(c.experiment.seed));
    checkOutputs({{"--out", o.out}}, {{"--preset", resolvePreset(o.preset)}});
    const hbac::RoleEstimate e = hbac::estimateRoles(c, seed, static_cast<int>(o.samples));
    nlohmann::json variables = nlohmann::json::array(), modes = nlohmann::json::array();
    nlohmann::json low = nlohmann::json::array(), high = nlohmann::json::array();
    for (const auto& v : e.variables) {
        variables.push_back({{"name", v.name},
                             {"time_constant_s", v.timeConstant},
                             {"role", v.fast ? "fast" : "slow"},
                             {"mode", v.mode},
                             {"participation", v.participation}});
        (v.fast ? low : high).push_back(v.name);
    }
    for (const auto& m : e.modes)
        modes.push_back({{"eigenvalue", {m.re, m.im}}, {"time_constant_s", m.timeConstant}, {"growing", m.growing}});
    const nlohmann::json result = {
        {"preset", o.preset},
        {"seed", seed},
        {"method", "least-squares linear model of random-action transitions; modes of its transition "
                   "matrix; each variable takes the time constant of the mode it takes part in most; "
                   "split at the widest gap (docs/roles.md)"},
        {"samples", e.samples},
        {"control_interval_s", e.tau},
        {"fit_rms", e.fitRms},
        {"time_scales", {{"fast_s", e.fastTime},
                         {"slow_s", e.slowTime},
                         {"slow_over_fast", e.timeScaleRatio()},
                         {"slow_is", "the track's crossing time sqrt(2 x_limit / (g tan theta_limit)); "
                                     "the cart's modes are an integrator's (docs/roles.md)"}}},
        {"variables", variables},
        {"modes", modes},
        {"assignment", {{"low", low}, {"high", high}}}};
    const std::string text = result.dump(2) + "\n";
    std::cout << text;
    if (o.out)
        writeFileAtomically(*o.out, text);
    return 0;
}

int cmdKeys(const KeysOptions& o)
{
    if (o.markdown) {
        std::cout << hbac::presetReferenceMarkdown();
        return 0;
    }
    const hbac::Config defaults;
    for (const auto& p : hbac::parameterTable())
        std::cout << p.key << " = " << p.get(defaults).dump() << (p.unit.empty() ? "" : " " + p.unit)
                  << "\n";
    return 0;
}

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
    CLI::App* simulateCommand_ = nullptr;
    CLI::App* trainCommand_ = nullptr;
    CLI::App* evaluateCommand_ = nullptr;
    CLI::App* sweepCommand_ = nullptr;
    CLI::App* mergeCommand_ = nullptr;
    CLI::App* reproduceCommand_ = nullptr;
    CLI::App* benchCommand_ = nullptr;
    CLI::App* keysCommand_ = nullptr;
    SimulateOptions simulate_;
    TrainOptions train_;
    EvaluateOptions evaluate_;
    SweepOptions sweep_;
    MergeOptions merge_;
    ReproduceOptions reproduce_;
    BenchOptions bench_;
    KeysOptions keys_;
    CLI::App* rolesCommand_ = nullptr;
    RolesOptions roles_;
    CLI::App* figure5Command_ = nullptr;
    CLI::App* studyCommand_ = nullptr;
    StudyOptions study_;
    CLI::App* tableCommand_ = nullptr;
    TableOptions table_;
    Figure5Options figure5_;
};

CommandLine::CommandLine()
{
    app_.set_version_flag("--version", std::string("hbac-cli ") + hbac::kVersion,
                          "Print the version and exit");
    app_.require_subcommand(0, 1); // one command; a second name is an argument of the first
    app_.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
    app_.get_formatter()->column_width(34);

    // simulate
    simulateCommand_ = app_.add_subcommand("simulate", "Plant only: print the cart-pole's states "
                                                       "under given forces as CSV");
    {
        CLI::App& s = *simulateCommand_;
        hbac::CartPoleParams& p = simulate_.plant;
        const hbac::CartPoleParams d;
        // The parameter table's ranges, as a preset's plant takes them.
        const auto table = [](const char* key) {
            const hbac::ParamInfo* info = hbac::findParameter(key);
            return numbersUpTo(info->min, false, info->max, info->unit);
        };
        addNumber(s, "--rate", p.servo_rate_hz, table("plant.servo_rate_hz"),
                  "control (servo) rate; the force is held for 1/HZ s")
            ->type_name("HZ")
            ->required();
        addValue(s, "--state", simulate_.state,
                 [](const std::string& option, const std::string& text) {
                     return numberListValue(option, text, 4, "x,xdot,theta,thetadot",
                                            numbersUpTo(-hbac::statejson::kMaxStateMagnitude, false, hbac::statejson::kMaxStateMagnitude,
                                                        "(a plant state's bound, as agent files')"));
                 },
                 "initial state: cart position [m] and velocity [m/s], pole angle [rad] and rate "
                 "[rad/s]")
            ->type_name("X,XDOT,THETA,THETADOT")
            ->required();
        addValue(s, "--forces", simulate_.forces,
                 [](const std::string& option, const std::string& text) {
                     const hbac::ParamInfo* force = hbac::findParameter("plant.force_max");
                     return numberListValue(option, text, 0, "f1,f2,...",
                                            numbersUpTo(-force->max, false, force->max, "N (plant.force_max's range)"));
                 },
                 "the force [N] of each control step, one output row each")
            ->type_name("F1,F2,...")
            ->required();
        addValue(s, "--integrator", p.integrator,
                 [](const std::string& option, const std::string& text) {
                     try {
                         return hbac::integratorFromString(text);
                     } catch (const std::invalid_argument& e) {
                         throw CLI::ValidationError(option, e.what());
                     }
                 },
                 "rk4 (fourth-order Runge-Kutta, the default) or euler")
            ->type_name("rk4|euler");
        addNumber(s, "--cart-mass", p.cart_mass, table("plant.cart_mass"),
                  "cart mass m_c [kg], default " + shortest(d.cart_mass))
            ->type_name("M");
        addNumber(s, "--pole-mass", p.pole_mass, table("plant.pole_mass"),
                  "pole mass m_p [kg], default " + shortest(d.pole_mass))
            ->type_name("M");
        addNumber(s, "--pole-length", p.pole_length, table("plant.pole_length"),
                  "pole length L of eqs. cp1-cp2 [m], default " + shortest(d.pole_length))
            ->type_name("L");
        addNumber(s, "--gravity", p.gravity, table("plant.gravity"),
                  "gravity g [m/s^2], default " + shortest(d.gravity))
            ->type_name("G");
        s.footer("Prints CSV t,x,x_dot,theta,theta_dot: the initial state, then one row per control "
                 "step.");
    }

    // train
    trainCommand_ = app_.add_subcommand("train", "Run one experiment, or continue a saved agent, and "
                                                 "print its result as JSON");
    {
        CLI::App& s = *trainCommand_;
        TrainOptions& o = train_;
        s.add_option("--preset", o.preset,
                     std::string("the preset: ") + kPresetHelp + "; required unless --resume")
            ->type_name("FILE");
        addInteger(s, "--seed", o.seed, kSeeds, "random seed; default: the preset's experiment.seed")
            ->type_name("N");
        addRepeatable(s, "--set", o.set,
                      "override a preset key by its dotted path (repeatable; `hbac-cli keys` lists them)")
            ->type_name("KEY=VALUE")
            ->check(kKeyValue);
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

    // evaluate
    evaluateCommand_ = app_.add_subcommand("evaluate", "Run a saved agent frozen and print "
                                                       "steps_balanced and failed as JSON");
    {
        CLI::App& s = *evaluateCommand_;
        EvaluateOptions& o = evaluate_;
        s.add_option("--agent", o.agent, "an agent saved by train --save-agent")
            ->type_name("FILE")
            ->required();
        addInteger(s, "--steps", o.steps, IntegerRange{1, 1000000000},
                   "steps to run; default: the preset's experiment.success_steps")
            ->type_name("K");
        addInteger(s, "--seed", o.seed, kSeeds, "random seed of the evaluation, default 1")
            ->type_name("N");
        addInteger(s, "--starts", o.starts, IntegerRange{1, 100000},
                   "run the frozen, noise-free policy from K random starts (the preset's start "
                   "distribution) and print starts, balanced (starts that lasted --steps), "
                   "mean_steps, mean_abs_x and mean_abs_theta_deg")
            ->type_name("K");
        addFile(s, "--out", o.out, "also write the result to FILE");
    }

    // sweep
    sweepCommand_ = app_.add_subcommand("sweep", "Run one experiment per seed (and grid cell) in "
                                                 "parallel and print the summary as JSON");
    {
        CLI::App& s = *sweepCommand_;
        SweepOptions& o = sweep_;
        s.add_option("--preset", o.preset, std::string("the preset: ") + kPresetHelp)
            ->type_name("FILE")
            ->required();
        addValue(s, "--seeds", o.seeds, seedsValue,
                 "seed A, or seeds A to B (at most " + std::to_string(kMaxSeeds) + "; each "
                     + kSeeds.describe() + ")")
            ->type_name("A-B")
            ->required();
        addInteger(s, "--jobs", o.jobs, IntegerRange{1, 1024},
                   "experiments run at once, default one per core; the results are the same for "
                   "any J")
            ->type_name("J");
        addRepeatable(s, "--set", o.set, "override a preset key by its dotted path (repeatable)")
            ->type_name("KEY=VALUE")
            ->check(kKeyValue);
        addRepeatable(s, "--grid", o.grid,
                      "run every combination of these values of KEY with the other --grid keys "
                      "(repeatable, one key each)")
            ->type_name("KEY=V1,V2,...");
        addValue(s, "--shard", o.shard, shardValue,
                 "run only every Nth experiment, starting with the Ith, for merge (1 <= I <= N <= "
                     + std::to_string(kMaxShards) + ")")
            ->type_name("I/N");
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

    // merge
    mergeCommand_ = app_.add_subcommand("merge", "Combine the outputs of sweep --shard 1/N ... N/N "
                                                 "into the unsharded result");
    {
        CLI::App& s = *mergeCommand_;
        s.add_option("SHARD.json", merge_.shards, "the outputs of sweep --shard I/N, in any order")
            ->type_name("");
        addFile(s, "--out", merge_.out, "also write the merged result to FILE");
    }

    // reproduce
    reproduceCommand_ = app_.add_subcommand("reproduce", "Run the paper's experiments and print ours "
                                                         "beside the paper's, as Markdown (or JSON)");
    {
        CLI::App& s = *reproduceCommand_;
        s.add_option("--table", reproduce_.table,
                     "which: Table 1, Table 2, the RI experiment or all, default all")
            ->type_name("1|2|ri|all")
            ->check(kTable);
        addInteger(s, "--jobs", reproduce_.jobs, IntegerRange{1, 1024},
                   "experiments run at once; default: one per core")
            ->type_name("J");
        addFlag(s, "--json", reproduce_.asJson,
                "print every row as one JSON object (the paper's figures and our sweep) instead of Markdown");
    }

    // bench
    benchCommand_ = app_.add_subcommand("bench", "Learning steps per second on one core for the "
                                                 "Direct and Indirect BAC");
    addNumber(*benchCommand_, "--seconds", bench_.seconds, numbersUpTo(0.0, true, 600.0, "seconds"),
              "time measured in all, default 5")
        ->type_name("S");
    addFlag(*benchCommand_, "--markdown", bench_.markdown, "print a table (Markdown) instead of JSON");
    benchCommand_->footer("Prints the best and the median of 5 timed stretches, as JSON.");

    // keys
    keysCommand_ = app_.add_subcommand("keys", "List every preset key with its range, unit and default");
    addFlag(*keysCommand_, "--markdown", keys_.markdown, "print the reference table (Markdown)");

    // roles
    rolesCommand_ = app_.add_subcommand("roles", "Find which state variables are fast and which slow, "
                                                 "from random-action data (Sec. 6), as JSON");
    {
        CLI::App& s = *rolesCommand_;
        RolesOptions& o = roles_;
        s.add_option("--preset", o.preset, std::string("the preset: ") + kPresetHelp)->type_name("FILE")->required();
        addRepeatable(s, "--set", o.set, "override a preset key by its dotted path (repeatable)")
            ->type_name("KEY=VALUE")
            ->check(kKeyValue);
        addInteger(s, "--seed", o.seed, kSeeds, "random seed; default: the preset's experiment.seed")->type_name("N");
        addInteger(s, "--samples", o.samples, IntegerRange{100, 10000000},
                   "random-action transitions to fit, default 5000")
            ->type_name("K");
        addFile(s, "--out", o.out, "also write the result to FILE");
    }

    // figure5
    figure5Command_ = app_.add_subcommand("figure5", "Draw Figure 5: delta_i and steps per trial in phase II, "
                                                     "in bins, for a few seeds, and print what it shows as JSON");
    {
        CLI::App& s = *figure5Command_;
        Figure5Options& o = figure5_;
        s.add_option("--preset", o.preset, std::string("a Response Induction preset: ") + kPresetHelp)
            ->type_name("FILE")
            ->required();
        addValue(s, "--seeds", o.seeds, seedsValue, "seed A, or seeds A to B (at most 20), default 1-3")->type_name("A-B");
        addRepeatable(s, "--set", o.set, "override a preset key by its dotted path (repeatable)")
            ->type_name("KEY=VALUE")
            ->check(kKeyValue);
        addInteger(s, "--bin-size", o.bin, IntegerRange{1, 1000000}, "trials per bin, default 50 (the paper's)")
            ->type_name("N");
        addFile(s, "--out", o.out, "the figure: .png, .pdf or .svg (none without it)")->check(kPlotFile);
        addFile(s, "--csv", o.csv, "also write each seed's binned metrics to PREFIX<seed>.csv (train --binned)")
            ->type_name("PREFIX");
        addValue(s, "--plot-size", o.plotSize, plotSizeValue, "size in pixels, default 1000x700")->type_name("WxH");
        addInteger(s, "--jobs", o.jobs, IntegerRange{1, 1024}, "runs at once, default one per core")->type_name("J");
        addFlag(s, "--markdown", o.markdown, "print the seeds' figures as a Markdown table instead of JSON");
        s.footer("The JSON gives per seed the mean |delta_i| over phase II's last bin-size trials against k1 "
                 "(within_band: in [k1/2, 3 k1/2]), the trial at which steps per trial first reach four "
                 "times the first bin's and the trial at which delta_i first reaches k1/2.");
    }

    // study
    studyCommand_ = app_.add_subcommand("study", "Run several learners on a grid of plant settings and seeds, each "
                                                 "with the same step budget, and print the result as JSON");
    {
        CLI::App& s = *studyCommand_;
        StudyOptions& o = study_;
        addFile(s, "--spec", o.spec, "the study: learners (preset and edits), grid, seeds, success, budget "
                                     "(presets/studies/time-scales.json, docs/results.md)");
        addFile(s, "--result", o.result, "instead of running: a study's output (merged or not), for its CSV, "
                                         "figure or table");
        addInteger(s, "--jobs", o.jobs, IntegerRange{1, 1024},
                   "experiments run at once, default one per core; the results are the same for any J")
            ->type_name("J");
        addValue(s, "--shard", o.shard, shardValue,
                 "run only shard I of N of every learner's sweep, for merge (1 <= I <= N <= "
                     + std::to_string(kMaxShards) + ")")
            ->type_name("I/N");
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

    // table
    tableCommand_ = app_.add_subcommand("table", "Print a results table of the docs from the sweeps its spec "
                                                 "names, as Markdown");
    {
        CLI::App& s = *tableCommand_;
        addFile(s, "--spec", table_.spec, "the table: header, rows of cells, each a text, a sweep (preset, edits, "
                                          "seeds) or a time-scale estimate with its format (docs/tables/)");
        addInteger(s, "--jobs", table_.jobs, IntegerRange{1, 1024},
                   "experiments run at once, default one per core; the table is the same for any J")
            ->type_name("J");
        s.footer("The spec's format is in core/include/hbac/ResultTable.hpp; docs/generate.sh prints the "
                 "tables of docs/results.md with it.");
    }

    // Set last: a subcommand takes over its parent's footer when it is made.
    app_.footer(std::string("A preset is ") + kPresetHelp + ".\n"
                "`hbac-cli COMMAND --help` lists the options of a command.\n"
                "Exit status: 0 on success, 2 on bad usage or bad input (said on stderr), 1 when an "
                "output file cannot be written.");
}

const CLI::App* CommandLine::command() const
{
    const std::vector<CLI::App*> given = app_.get_subcommands();
    return given.empty() ? nullptr : given.front();
}

int CommandLine::run() const
{
    const CLI::App* c = command();
    if (c == simulateCommand_)
        return cmdSimulate(simulate_);
    if (c == trainCommand_)
        return cmdTrain(train_);
    if (c == evaluateCommand_)
        return cmdEvaluate(evaluate_);
    if (c == sweepCommand_)
        return cmdSweep(sweep_);
    if (c == mergeCommand_)
        return cmdMerge(merge_);
    if (c == reproduceCommand_)
        return cmdReproduce(reproduce_, g_argv0);
    if (c == benchCommand_)
        return cmdBench(bench_);
    if (c == keysCommand_)
        return cmdKeys(keys_);
    if (c == figure5Command_)
        return cmdFigure5(figure5_);
    if (c == studyCommand_)
        return cmdStudy(study_);
    if (c == tableCommand_)
        return cmdTable(table_);
    if (c == rolesCommand_)
        return cmdRoles(roles_);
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
