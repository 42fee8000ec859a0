// hbac-cli: headless experiments, sweeps and benchmarks.
// Exit status: 0 on success, 2 on bad usage or bad input (with a message on stderr), 1 when a
// file cannot be written.

#include "hbac/AgentFile.hpp"
#include "hbac/CartPole.hpp"
#include "hbac/Config.hpp"
#include "hbac/Experiment.hpp"
#include "hbac/Files.hpp"
#include "hbac/GridSweep.hpp"
#include "hbac/Run.hpp"
#include "hbac/PaperTables.hpp"
#include "hbac/Sweep.hpp"
#include "hbac/Version.hpp"

#include "ResultPlot.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <unistd.h>

using nlohmann::json;

namespace {

struct UsageError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

const char* kUsage =
    "usage: hbac-cli COMMAND [OPTIONS]\n"
    "\n"
    "commands (a preset is a FILE, or the name of a bundled one such as\n"
    "table1-case3-indirect-17hz or lessons/1-single-level-50hz):\n"
    "  simulate --rate HZ --state x,xdot,theta,thetadot --forces f1,f2,...\n"
    "           [--integrator rk4|euler] [--cart-mass M] [--pole-mass M] [--pole-length L]\n"
    "           [--gravity G]\n"
    "      prints CSV t,x,x_dot,theta,theta_dot: the initial state, then one row per control step\n"
    "  train --preset FILE [--seed N] [--set key=value]... [--out FILE] [--metrics FILE.csv]\n"
    "        [--binned FILE.csv [--bin-size 50]]\n"
    "      runs one experiment and prints its result as JSON; --metrics writes one row per\n"
    "      trial (phase,trial,steps,delta_1,...), --binned the same in bins of trials;\n"
    "      --plot FILE.png|pdf|svg [--plot-size 1200x700] draws steps per trial (and delta_i)\n"
    "  train --resume AGENT.json [--steps K] [--save-agent FILE] ...\n"
    "      continues a saved agent exactly where it stopped (K more steps, or to the end);\n"
    "      --save-agent FILE saves the agent at the end of any train run\n"
    "  evaluate --agent FILE [--steps K] [--seed N] [--out FILE]\n"
    "      runs the saved agent frozen and prints steps_balanced and failed as JSON\n"
    "  sweep --preset FILE --seeds A-B [--jobs J] [--set key=value]... [--out FILE]\n"
    "        [--grid key=v1,v2,...]... [--shard I/N] [--curves]\n"
    "      runs one experiment per seed (and grid cell) in parallel and prints the summary as\n"
    "      JSON; --shard runs only every Nth experiment, for merging; --curves keeps every\n"
    "      run's trial lengths (trial_steps), for learning curves across seeds\n"
    "  merge SHARD.json... [--out FILE]\n"
    "      combines the outputs of sweep --shard 1/N ... N/N into the unsharded result\n"
    "  reproduce [--table 1|2|ri|all] [--jobs J]\n"
    "      runs the paper's experiments and prints ours beside the paper's, as Markdown\n"
    "  bench [--seconds S]\n"
    "      learning steps per second on one core for the Direct and Indirect BAC (best and\n"
    "      median of 5 timed stretches; S seconds in all, 5 by default)\n"
    "  keys [--markdown]\n"
    "      lists every preset key with its range, unit and default\n"
    "  --version, --help\n";

double parseNumber(const std::string& text, const std::string& what)
{
    std::size_t used = 0;
    double v = 0.0;
    try {
        v = std::stod(text, &used);
    } catch (const std::exception&) {
        used = 0;
    }
    if (used == 0 || used != text.size() || !std::isfinite(v))
        throw UsageError(what + ": '" + text + "' is not a number");
    return v;
}

std::vector<double> parseList(const std::string& text, const std::string& what)
{
    std::vector<double> out;
    std::stringstream ss(text);
    std::string item;
    while (std::getline(ss, item, ','))
        out.push_back(parseNumber(item, what));
    if (out.empty())
        throw UsageError(what + ": empty list");
    return out;
}

std::uint64_t parseSeed(const std::string& text)
{
    const double v = parseNumber(text, "--seed");
    if (v < 0 || v > 9.007199254740992e15 || std::floor(v) != v)
        throw UsageError("--seed: '" + text + "' is not a non-negative integer");
    return static_cast<std::uint64_t>(v);
}

/// Options of the form --name value; flags listed in `flags` take no value.
struct Args {
    std::vector<std::pair<std::string, std::string>> items;
    Args(int argc, char** argv, int first, const std::vector<std::string>& valued,
         const std::vector<std::string>& flags)
    {
        for (int i = first; i < argc; ++i) {
            const std::string a = argv[i];
            bool isFlag = false;
            for (const auto& f : flags)
                isFlag = isFlag || f == a;
            if (isFlag) {
                items.emplace_back(a, "");
                continue;
            }
            bool known = false;
            for (const auto& v : valued)
                known = known || v == a;
            if (!known) {
                std::string valid;
                for (const auto& v : valued)
                    valid += " " + v;
                for (const auto& f : flags)
                    valid += " " + f;
                throw UsageError("unknown option '" + a + "' (valid:" + valid + ")");
            }
            if (i + 1 >= argc)
                throw UsageError("option " + a + " needs a value");
            items.emplace_back(a, argv[++i]);
        }
    }
    bool has(const std::string& k) const
    {
        for (const auto& [n, v] : items)
            if (n == k)
                return true;
        return false;
    }
    std::string get(const std::string& k) const
    {
        std::string out;
        for (const auto& [n, v] : items)
            if (n == k)
                out = v;
        return out;
    }
    std::vector<std::string> all(const std::string& k) const
    {
        std::vector<std::string> out;
        for (const auto& [n, v] : items)
            if (n == k)
                out.push_back(v);
        return out;
    }
    std::string require(const std::string& k) const
    {
        if (!has(k))
            throw UsageError("missing required option " + k);
        return get(k);
    }
};

using hbac::writeFileAtomically;

/// Prints the result, then writes it to --out: a result whose file cannot be written is still
/// shown (and the exit status says the write failed).
void emit(const json& j, const Args& args)
{
    const std::string text = j.dump(2) + "\n";
    std::cout << text << std::flush;
    if (args.has("--out"))
        writeFileAtomically(args.get("--out"), text);
}

/// Every output file the options name can be written: checked before any work starts.
void checkOutputs(const Args& args, std::initializer_list<const char*> options)
{
    for (const char* o : options)
        if (args.has(o))
            hbac::checkWritable(args.get(o));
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
    return std::filesystem::exists(bundled) ? bundled : name;
}

hbac::Config configFrom(const Args& args)
{
    hbac::Config c = hbac::loadPreset(resolvePreset(args.require("--preset")));
    for (const auto& kv : args.all("--set")) {
        const auto eq = kv.find('=');
        if (eq == std::string::npos || eq == 0)
            throw UsageError("--set: '" + kv + "' is not of the form key=value");
        hbac::setParameter(c, kv.substr(0, eq), kv.substr(eq + 1));
    }
    return c;
}

double secondsSince(std::chrono::steady_clock::time_point t0)
{
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

int cmdSimulate(const Args& args)
{
    hbac::CartPoleParams p;
    p.servo_rate_hz = parseNumber(args.require("--rate"), "--rate");
    if (!(p.servo_rate_hz >= 1.0 && p.servo_rate_hz <= 1000.0))
        throw UsageError("--rate: must be in [1, 1000] Hz");
    if (args.has("--integrator")) {
        try {
            p.integrator = hbac::integratorFromString(args.get("--integrator"));
        } catch (const std::invalid_argument& e) {
            throw UsageError(std::string("--integrator: ") + e.what());
        }
    }
    auto positive = [&](const char* opt, double& field) {
        if (!args.has(opt))
            return;
        field = parseNumber(args.get(opt), opt);
        if (!(field > 0.0))
            throw UsageError(std::string(opt) + ": must be positive");
    };
    positive("--cart-mass", p.cart_mass);
    positive("--pole-mass", p.pole_mass);
    positive("--pole-length", p.pole_length);
    if (args.has("--gravity")) {
        p.gravity = parseNumber(args.get("--gravity"), "--gravity");
        if (p.gravity < 0.0)
            throw UsageError("--gravity: must not be negative");
    }
    const auto s = parseList(args.require("--state"), "--state");
    if (s.size() != 4)
        throw UsageError("--state: expected 4 values x,xdot,theta,thetadot, got "
                         + std::to_string(s.size()));
    const auto forces = parseList(args.require("--forces"), "--forces");
    const hbac::CartPole plant(p);
    hbac::CartPoleState st{s[0], s[1], s[2], s[3]};
    std::printf("t,x,x_dot,theta,theta_dot\n");
    auto row = [](double t, const hbac::CartPoleState& x) {
        std::printf("%.17g,%.17g,%.17g,%.17g,%.17g\n", t, x.x, x.x_dot, x.theta, x.theta_dot);
    };
    row(0.0, st);
    for (std::size_t k = 0; k < forces.size(); ++k) {
        st = plant.step(st, forces[k]);
        row(static_cast<double>(k + 1) * plant.tau(), st);
    }
    return 0;
}

int binSize(const Args& args)
{
    if (!args.has("--bin-size"))
        return 50;
    const double b = parseNumber(args.get("--bin-size"), "--bin-size");
    if (b < 1 || b > 1e6 || std::floor(b) != b)
        throw UsageError("--bin-size: must be a positive integer");
    return static_cast<int>(b);
}

void writeMetrics(const Args& args, const hbac::ExperimentResult& r, int bin)
{
    if (args.has("--metrics"))
        writeFileAtomically(args.get("--metrics"), hbac::metricsCsv(r));
    if (args.has("--binned"))
        writeFileAtomically(args.get("--binned"), hbac::binnedMetricsCsv(r, bin));
}

struct PlotOptions {
    std::string path;
    int width = 1200, height = 700;
};

PlotOptions plotOptions(const Args& args)
{
    PlotOptions o;
    if (args.has("--plot-size")) {
        if (!args.has("--plot"))
            throw UsageError("--plot-size goes with --plot FILE");
        const std::string sz = args.get("--plot-size");
        const auto x = sz.find('x');
        if (x == std::string::npos)
            throw UsageError("--plot-size: expected WIDTHxHEIGHT, e.g. 1200x700");
        const double pw = parseNumber(sz.substr(0, x), "--plot-size");
        const double ph = parseNumber(sz.substr(x + 1), "--plot-size");
        if (pw < 100 || pw > 8000 || ph < 100 || ph > 8000 || std::floor(pw) != pw || std::floor(ph) != ph)
            throw UsageError("--plot-size: width and height must be integers in [100, 8000]");
        o.width = static_cast<int>(pw);
        o.height = static_cast<int>(ph);
    }
    if (args.has("--plot")) {
        o.path = args.get("--plot");
        const auto dot = o.path.rfind('.');
        const std::string ext = dot == std::string::npos ? "" : o.path.substr(dot + 1);
        if (ext != "png" && ext != "pdf" && ext != "svg")
            throw UsageError("--plot: " + hbac::quoted(o.path) + " must end in .png, .pdf or .svg");
    }
    return o;
}

int cmdTrain(const Args& args)
{
    // Everything is checked before the run is built (building one trains the single level's
    // model): a run never trains and then refuses.
    std::int64_t limit = -1;
    if (args.has("--steps")) {
        const double k = parseNumber(args.get("--steps"), "--steps");
        if (k < 0 || k > 9e15 || std::floor(k) != k)
            throw UsageError("--steps: must be a non-negative integer");
        limit = static_cast<std::int64_t>(k);
    }
    const int bin = binSize(args);
    const PlotOptions plot = plotOptions(args);
    std::unique_ptr<hbac::Trainer> t;
    std::string preset;
    if (args.has("--resume")) {
        if (args.has("--preset") || args.has("--set") || args.has("--seed"))
            throw UsageError("--resume continues an agent as it was saved; it takes no --preset, "
                             "--set or --seed");
        checkOutputs(args, {"--out", "--save-agent", "--metrics", "--binned", "--plot"});
        try {
            t = hbac::loadAgent(args.get("--resume"));
        } catch (const hbac::AgentError& e) {
            throw UsageError(e.what());
        }
        // The result names the preset the run was started from, as the uninterrupted run's does.
        preset = t->preset().empty() ? args.get("--resume") : t->preset();
    } else {
        const hbac::Config c = configFrom(args);
        const std::uint64_t seed = args.has("--seed") ? parseSeed(args.get("--seed"))
                                                      : static_cast<std::uint64_t>(c.experiment.seed);
        checkOutputs(args, {"--out", "--save-agent", "--metrics", "--binned", "--plot"});
        t = std::make_unique<hbac::Trainer>(c, seed);
        preset = args.get("--preset");
        t->setPreset(preset);
    }
    const auto t0 = std::chrono::steady_clock::now();
    for (std::int64_t k = 0; !t->finished() && (limit < 0 || k < limit); ++k)
        t->step();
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
    if (args.has("--save-agent"))
        attempt([&] { hbac::saveAgent(*t, args.get("--save-agent")); });
    attempt([&] { writeMetrics(args, r, bin); });
    if (!plot.path.empty())
        attempt([&] {
            const std::string err = plotResult(r, plot.path, plot.width, plot.height);
            if (!err.empty())
                throw std::runtime_error(err);
        });
    json j = hbac::resultToJson(r, preset, secondsSince(t0));
    j["finished"] = t->finished();
    attempt([&] { emit(j, args); });
    if (!failed.empty())
        throw std::runtime_error(failed);
    return 0;
}

int cmdEvaluate(const Args& args)
{
    checkOutputs(args, {"--out"});
    std::unique_ptr<hbac::Trainer> t;
    try {
        t = hbac::loadAgent(args.require("--agent"));
    } catch (const hbac::AgentError& e) {
        throw UsageError(e.what());
    }
    int steps = t->config().experiment.success_steps;
    if (args.has("--steps")) {
        const double k = parseNumber(args.get("--steps"), "--steps");
        if (k < 1 || k > 1e9 || std::floor(k) != k)
            throw UsageError("--steps: must be an integer in [1, 1e9]");
        steps = static_cast<int>(k);
    }
    const std::uint64_t seed = args.has("--seed") ? parseSeed(args.get("--seed")) : 1;
    const hbac::Evaluation ev = t->evaluate(steps, seed);
    json j;
    j["agent"] = args.get("--agent");
    j["seed"] = seed;
    j["steps"] = steps;
    j["steps_balanced"] = ev.stepsBalanced;
    j["failed"] = ev.failed;
    j["mean_abs_x"] = ev.meanAbsX;
    j["mean_abs_theta_deg"] = ev.meanAbsThetaDeg;
    emit(j, args);
    return 0;
}

std::vector<std::uint64_t> parseSeeds(const std::string& text)
{
    // A, or A-B with A <= B; seeds are non-negative integers.
    const auto dash = text.find('-');
    auto seed = [&text](const std::string& part) {
        try {
            return parseSeed(part);
        } catch (const UsageError&) {
            throw UsageError("--seeds: " + hbac::quoted(text)
                             + " is not a seed or a range A-B of non-negative integers");
        }
    };
    std::uint64_t a, b;
    if (dash == std::string::npos) {
        a = b = seed(text);
    } else {
        a = seed(text.substr(0, dash));
        b = seed(text.substr(dash + 1));
    }
    if (b < a)
        throw UsageError("--seeds: '" + text + "' is an empty range");
    if (b - a >= 100000)
        throw UsageError("--seeds: at most 100000 seeds");
    std::vector<std::uint64_t> out;
    for (std::uint64_t s = a; s <= b; ++s)
        out.push_back(s);
    return out;
}

int parseJobs(const Args& args)
{
    int jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    if (args.has("--jobs")) {
        const double j = parseNumber(args.get("--jobs"), "--jobs");
        if (j < 1 || j > 1024 || std::floor(j) != j)
            throw UsageError("--jobs: must be an integer in [1, 1024]");
        jobs = static_cast<int>(j);
    }
    return jobs;
}

int cmdSweep(const Args& args)
{
    hbac::GridSweepSpec spec;
    spec.base = configFrom(args);
    spec.preset = resolvePreset(args.get("--preset"));
    const auto seeds = parseSeeds(args.require("--seeds"));
    spec.firstSeed = seeds.front();
    spec.lastSeed = seeds.back();
    for (const auto& g : args.all("--grid"))
        spec.grid.push_back(hbac::parseGridAxis(g));
    if (args.has("--shard")) {
        const std::string sh = args.get("--shard");
        const auto slash = sh.find('/');
        if (slash == std::string::npos)
            throw UsageError("--shard: expected I/N, e.g. 2/3");
        const double i = parseNumber(sh.substr(0, slash), "--shard");
        const double n = parseNumber(sh.substr(slash + 1), "--shard");
        if (std::floor(i) != i || std::floor(n) != n || n < 1 || n > 100000 || i < 1 || i > n)
            throw UsageError("--shard: expected I/N with 1 <= I <= N");
        spec.shardIndex = static_cast<int>(i);
        spec.shardCount = static_cast<int>(n);
    }
    spec.curves = args.has("--curves");
    checkOutputs(args, {"--out"});
    const auto t0 = std::chrono::steady_clock::now();
    const json out = hbac::runGridSweep(spec, parseJobs(args));
    std::cerr << "hbac-cli sweep: " << secondsSince(t0) << " s\n";
    emit(out, args);
    return 0;
}

int cmdMerge(int argc, char** argv)
{
    std::vector<json> shards;
    std::vector<std::string> names;
    std::string outPath;
    for (int i = 2; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--out") {
            if (i + 1 >= argc)
                throw UsageError("option --out needs a value");
            outPath = argv[++i];
            continue;
        }
        json j;
        try {
            j = hbac::readJsonFile(a, "shard");
        } catch (const hbac::FileError& e) {
            throw UsageError(e.what());
        }
        if (!j.is_object())
            throw UsageError(hbac::quoted(a) + " is not a sweep output (not a JSON object)");
        shards.push_back(std::move(j));
        names.push_back(a);
    }
    if (shards.empty())
        throw UsageError("merge needs the output files of `sweep --shard I/N`");
    if (!outPath.empty())
        hbac::checkWritable(outPath);
    json merged;
    try {
        merged = hbac::mergeSweeps(shards, names);
    } catch (const std::exception& e) {
        throw UsageError(e.what());
    }
    const std::string text = merged.dump(2) + "\n";
    std::cout << text << std::flush;
    if (!outPath.empty())
        writeFileAtomically(outPath, text);
    return 0;
}

int cmdReproduce(const Args& args, const char* argv0)
{
    const std::string table = args.has("--table") ? args.get("--table") : "all";
    if (table != "1" && table != "2" && table != "ri" && table != "all")
        throw UsageError("--table: expected 1, 2, ri or all");
    const std::string dir = presetsDirectory(argv0);
    const int jobs = parseJobs(args);
    const auto t0 = std::chrono::steady_clock::now();
    std::ostringstream md;
    md << "| experiment | seeds | paper SR | paper N_ave | paper M_ave | our SR | our N_ave | our M_ave |\n"
       << "|---|---|---|---|---|---|---|---|\n";
    for (const hbac::PaperRow& row : hbac::paperRows()) {
        if (table != "all" && table != row.table)
            continue;
        hbac::GridSweepSpec spec;
        spec.preset = dir + "/" + row.preset;
        spec.base = hbac::loadPreset(spec.preset);
        spec.firstSeed = 1;
        spec.lastSeed = static_cast<std::uint64_t>(row.seeds);
        const json r = hbac::runGridSweep(spec, jobs);
        auto fmt = [](const json& v) {
            if (v.is_null())
                return std::string("—");
            std::ostringstream os;
            os.imbue(std::locale::classic());
            os << static_cast<long long>(std::llround(v.get<double>()));
            return os.str();
        };
        md << "| " << row.label << " | " << row.seeds << " | " << row.successRatio << " | "
           << row.meanTrials << " | " << row.meanSteps << " | " << r["successes"].get<int>() << "/" << row.seeds << " | "
           << fmt(r["mean_trials_to_success"]) << " | " << fmt(r["mean_steps_to_success"]) << " |\n";
    }
    md << "\nN_ave: trials before the successful one (last phase for hierarchies); M_ave: steps "
          "before the successful trial (all phases for hierarchies). Took "
       << std::llround(secondsSince(t0)) << " s with " << jobs << " jobs.\n";
    std::cout << md.str();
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

int cmdBench(const Args& args)
{
    double seconds = 5.0;
    if (args.has("--seconds")) {
        seconds = parseNumber(args.get("--seconds"), "--seconds");
        if (!(seconds > 0.0 && seconds <= 600.0))
            throw UsageError("--seconds: must be in (0, 600]");
    }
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
    std::cout << j.dump(2) << "\n";
    return 0;
}

int cmdKeys(const Args& args)
{
    if (args.has("--markdown")) {
        std::cout << hbac::presetReferenceMarkdown();
        return 0;
    }
    const hbac::Config defaults;
    for (const auto& p : hbac::parameterTable())
        std::cout << p.key << " = " << p.get(defaults).dump() << (p.unit.empty() ? "" : " " + p.unit)
                  << "\n";
    return 0;
}

} // namespace

int main(int argc, char** argv)
{
    g_argv0 = argv[0];
    hbac::removeTemporaryFilesOnSignals(); // an interrupted save leaves nothing behind
    if (argc < 2) {
        std::cerr << kUsage;
        return 2;
    }
    const std::string cmd = argv[1];
    try {
        if (cmd == "--version") {
            std::cout << "hbac-cli " << hbac::kVersion << "\n";
            return 0;
        }
        if (cmd == "--help" || cmd == "-h" || cmd == "help") {
            std::cout << kUsage;
            return 0;
        }
        if (cmd == "simulate")
            return cmdSimulate(Args(argc, argv, 2,
                                    {"--rate", "--integrator", "--state", "--forces", "--cart-mass",
                                     "--pole-mass", "--pole-length", "--gravity"},
                                    {}));
        if (cmd == "train")
            return cmdTrain(
                Args(argc, argv, 2, {"--preset", "--seed", "--set", "--out", "--metrics", "--binned",
                                     "--bin-size", "--save-agent", "--resume", "--steps", "--plot",
                                     "--plot-size"}, {}));
        if (cmd == "sweep")
            return cmdSweep(Args(argc, argv, 2,
                                 {"--preset", "--seeds", "--jobs", "--set", "--out", "--grid", "--shard"},
                                 {"--curves"}));
        if (cmd == "merge")
            return cmdMerge(argc, argv);
        if (cmd == "reproduce")
            return cmdReproduce(Args(argc, argv, 2, {"--table", "--jobs"}, {}), argv[0]);
        if (cmd == "evaluate")
            return cmdEvaluate(Args(argc, argv, 2, {"--agent", "--steps", "--seed", "--out"}, {}));
        if (cmd == "bench")
            return cmdBench(Args(argc, argv, 2, {"--seconds"}, {}));
        if (cmd == "keys")
            return cmdKeys(Args(argc, argv, 2, {}, {"--markdown"}));
        std::cerr << "hbac-cli: unknown command '" << cmd << "'\n" << kUsage;
        return 2;
    } catch (const UsageError& e) {
        std::cerr << "hbac-cli " << cmd << ": " << e.what() << "\n";
        return 2;
    } catch (const hbac::ConfigError& e) {
        std::cerr << "hbac-cli " << cmd << ": " << e.what() << "\n";
        return 2;
    } catch (const std::exception& e) {
        std::cerr << "hbac-cli " << cmd << ": " << e.what() << "\n";
        return 1;
    }
}
