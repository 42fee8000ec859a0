#pragma once
// What every command of hbac-cli shares: how numeric options are read and refused, how options
// are added to a subcommand, the outputs checked before any work, presets by name, and how a
// result is printed. One subcommand per file under commands/ (see Command.hpp).
//
// Every numeric option goes through the helpers under "Numbers" below, the one place that decides
// which text is a number, which values an option takes and how a refusal is worded (the option,
// the value and what it takes). Their values are never converted by CLI11 itself, which would
// read "010" as octal, wrap "-5" into a huge unsigned number, clamp "99999999999999999999" and
// accept "nan" or "1e400".

#include "hbac/AgentFile.hpp"
#include "hbac/CartPole.hpp"
#include "hbac/Config.hpp"
#include "hbac/Records.hpp"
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


namespace cli {

using nlohmann::json;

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
inline std::string shortest(double v)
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
inline NumberRange numbersUpTo(double low, bool lowOpen, double high, std::string unit)
{
    NumberRange r;
    r.low = low;
    r.lowOpen = lowOpen;
    r.high = high;
    r.unit = std::move(unit);
    return r;
}

inline Reading<std::int64_t> readInteger(std::string_view text, const IntegerRange& range)
{
    return hbac::readDecimalInteger(text, range.low, range.high);
}

inline Reading<double> readNumber(std::string_view text, const NumberRange& range)
{
    Reading<double> r = hbac::readDecimalNumber(text);
    if (r.problem.empty() && !range.contains(r.value))
        r.problem = "is out of range";
    return r;
}

/// The error for a value an option does not take: "--jobs: '0' is out of range; expected ...".
inline CLI::ValidationError badValue(const std::string& option, const std::string& text,
                              const std::string& what)
{
    return CLI::ValidationError(option, hbac::quoted(text) + " " + what);
}

inline std::int64_t integerValue(const std::string& option, const std::string& text, const IntegerRange& range)
{
    const Reading<std::int64_t> r = readInteger(text, range);
    if (!r.problem.empty())
        throw badValue(option, text, r.problem + "; expected " + range.describe());
    return r.value;
}

inline double numberValue(const std::string& option, const std::string& text, const NumberRange& range)
{
    const Reading<double> r = readNumber(text, range);
    if (!r.problem.empty())
        throw badValue(option, text, r.problem + "; expected " + range.describe());
    return r.value;
}

/// Comma-separated numbers ("0,0.1,-3"); `count` of them unless it is 0. `form` shows them
/// ("x,xdot,theta,thetadot").
inline std::vector<double> numberListValue(const std::string& option, const std::string& text,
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
inline std::optional<std::pair<std::int64_t, std::int64_t>> integerPair(std::string_view text, char separator,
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

inline PlotSize plotSizeValue(const std::string& option, const std::string& text)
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

inline Shard shardValue(const std::string& option, const std::string& text)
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

inline SeedRange seedsValue(const std::string& option, const std::string& text)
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
inline CLI::Option* addFile(CLI::App& app, const std::string& name, std::optional<std::string>& target,
                     const std::string& help)
{
    return app.add_option(name, target, help)->type_name("FILE");
}

/// Adds a repeatable option: one value each time it is given ("--set a=1 --set b=2").
inline CLI::Option* addRepeatable(CLI::App& app, const std::string& name, std::vector<std::string>& target,
                           const std::string& help)
{
    return app.add_option(name, target, help)->allow_extra_args(false);
}

/// Adds a flag (an option without a value).
inline CLI::Option* addFlag(CLI::App& app, const std::string& name, bool& target, const std::string& help)
{
    return app.add_flag(name, target, help)->disable_flag_override();
}

/// key=value with a non-empty key, split at the first '='.
inline std::optional<std::pair<std::string, std::string>> keyValue(const std::string& text)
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
inline const char* kPresetHelp = "a FILE, or the name of a bundled preset such as "
                          "table1-case3-indirect-17hz or lessons/1-single-level-50hz";

/// The options several commands share, spelled and explained alike.
/// --preset FILE, required: `what` says what it must be ("the preset: ", ...).
inline CLI::Option* addPreset(CLI::App& app, std::string& preset, const std::string& what)
{
    return app.add_option("--preset", preset, what + kPresetHelp)->type_name("FILE")->required();
}

/// --set KEY=VALUE, repeatable; `help` as the command explains it.
inline CLI::Option* addOverrides(CLI::App& app, std::vector<std::string>& set,
                                 const std::string& help = "override a preset key by its dotted path (repeatable)")
{
    return addRepeatable(app, "--set", set, help)->type_name("KEY=VALUE")->check(kKeyValue);
}

/// --jobs J, 1 to 1024: `help` says what runs at once and what is the same for any J.
inline CLI::Option* addJobs(CLI::App& app, int& jobs, const std::string& help)
{
    return addInteger(app, "--jobs", jobs, IntegerRange{1, 1024}, help)->type_name("J");
}

/// --shard I/N: `what` says what of the work shard I of N is.
inline CLI::Option* addShard(CLI::App& app, std::optional<Shard>& shard, const std::string& what)
{
    return addValue(app, "--shard", shard, shardValue,
                    what + ", for merge (1 <= I <= N <= " + std::to_string(kMaxShards) + ")")
        ->type_name("I/N");
}

// ---------------------------------------------------------------------------------------------
// The commands.
// ---------------------------------------------------------------------------------------------

using hbac::writeFile;

/// Prints the result, then writes it to `out`: a result whose file cannot be written is still
/// shown (and the exit status says the write failed).
inline void emit(const json& j, const std::optional<std::string>& out)
{
    // The file first: a standard output closed early (`| head`) never costs it.
    const std::string text = j.dump(2) + "\n";
    if (out)
        writeFile(*out, text);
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
inline void checkOutputs(const std::vector<PathOption>& outputs, const std::vector<PathOption>& inputs = {},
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

inline std::string presetsDirectory(const char* argv0)
{
    // The executable itself, also when it was started through PATH (argv[0] is then a bare name).
    std::error_code ec;
    std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
    if (ec)
        exe = std::filesystem::weakly_canonical(std::filesystem::path(argv0));
    return hbac::findPresetsDirectory(exe.parent_path().string(), HBAC_SOURCE_PRESETS);
}

inline const char* g_argv0 = "hbac-cli";

/// A preset file as given, or else one of the bundled presets by name ("table1-case3-indirect-17hz"
/// or "lessons/1-single-level-50hz", with or without .json), wherever the program is installed.
inline std::string resolvePreset(const std::string& name)
{
    const std::string bundled = hbac::bundledPresetPath(name, presetsDirectory(g_argv0));
    std::error_code e; // a name too long for the file system is no bundled preset; the loader says why
    return std::filesystem::exists(bundled, e) ? bundled : name;
}

/// The preset with every --set applied, in order.
inline hbac::Config configFrom(const std::string& preset, const std::vector<std::string>& sets)
{
    hbac::Config c = hbac::loadPreset(resolvePreset(preset));
    for (const std::string& kv : sets) {
        const auto [key, value] = keyValue(kv).value(); // the form was checked with the options
        hbac::setParameter(c, key, value);
    }
    return c;
}

inline double secondsSince(std::chrono::steady_clock::time_point t0)
{
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// One experiment per core unless --jobs says otherwise.
inline int defaultJobs()
{
    return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

/// The exit status of a run that diverged (`train`) or a plant that did (`simulate`): README.
constexpr int kExitDiverged = 3;


} // namespace cli
