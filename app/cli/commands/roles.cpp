// hbac-cli roles: its options, their help, and what it does.
#include "../Command.hpp"

namespace cli {
namespace {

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
        writeFile(*o.out, text);
    return 0;
}

/// The options of `hbac-cli roles` and their help.
void rolesOptions(CLI::App& s, RolesOptions& o)
{
    s.description("Find which state variables are fast and which slow, from random-action data "
                  "(Sec. 6), as JSON");
    addPreset(s, o.preset, "the preset: ");
    addOverrides(s, o.set);
    addInteger(s, "--seed", o.seed, kSeeds, "random seed; default: the preset's experiment.seed")->type_name("N");
    addInteger(s, "--samples", o.samples, IntegerRange{100, 10000000},
               "random-action transitions to fit, default 5000")
        ->type_name("K");
    addFile(s, "--out", o.out, "also write the result to FILE");
}

} // namespace

Command addRoles(CLI::App& app) { return makeCommand(app, "roles", rolesOptions, cmdRoles); }

} // namespace cli
