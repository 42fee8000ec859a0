// The parameter table: every key of a preset, with its range, unit, documentation, whether an
// edit applies live, and how it reads and writes its field of the Config. Reading presets, --set
// and the preset reference (Config.cpp) go through it.
#include "hbac/Config.hpp"
#include "hbac/Files.hpp"
#include "hbac/Numbers.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <functional>
#include <string>
#include <vector>

namespace hbac {

using nlohmann::json;

namespace {

using Type = ParamInfo::Type;

template <class Access>
ParamInfo real(std::string key, Access access, std::string unit, double lo, double hi,
               std::string doc)
{
    ParamInfo p{std::move(key), Type::Real, std::move(unit), lo, hi, {}, std::move(doc), {}, {}};
    p.get = [access](const Config& c) { return json(access(const_cast<Config&>(c))); };
    p.set = [access](Config& c, const json& v) { access(c) = v.get<double>(); };
    return p;
}

template <class Access>
ParamInfo integer(std::string key, Access access, std::string unit, double lo, double hi,
                  std::string doc)
{
    ParamInfo p{std::move(key), Type::Integer, std::move(unit), lo, hi, {}, std::move(doc), {}, {}};
    p.get = [access](const Config& c) { return json(access(const_cast<Config&>(c))); };
    p.set = [access](Config& c, const json& v) {
        using T = std::remove_reference_t<decltype(access(c))>;
        access(c) = static_cast<T>(v.get<double>());
    };
    return p;
}

template <class Access, class ToText, class FromText>
ParamInfo choice(std::string key, Access access, std::vector<std::string> choices, ToText toText,
                 FromText fromText, std::string doc)
{
    ParamInfo p{std::move(key), Type::Choice, "", 0, 0, std::move(choices), std::move(doc), {}, {}};
    p.get = [access, toText](const Config& c) {
        return json(toText(access(const_cast<Config&>(c))));
    };
    p.set = [access, fromText](Config& c, const json& v) {
        access(c) = fromText(v.get<std::string>());
    };
    return p;
}

/// A parameter that takes one of the names of an enum (its HBAC_NAMES table, in that order).
template <class Access>
ParamInfo choice(std::string key, Access access, std::string doc)
{
    using E = std::remove_cvref_t<decltype(access(std::declval<Config&>()))>;
    ParamInfo p{std::move(key), Type::Choice, "", 0, 0, namesOf<E>(), std::move(doc), {}, {}};
    p.get = [access](const Config& c) { return json(nameOf(access(const_cast<Config&>(c)))); };
    p.set = [access, key = p.key](Config& c, const json& v) {
        const std::optional<E> e = fromString<E>(v.get<std::string>());
        if (!e)
            throw ConfigError("parameter " + quoted(key) + ": unknown value " + quoted(v.get<std::string>()));
        access(c) = *e;
    };
    return p;
}

/// A parameter whose edit applies on reset (ParamInfo::live).
ParamInfo onReset(ParamInfo p)
{
    p.live = false;
    return p;
}

/// A parameter the Parameters dock shows, under `label`, for the configurations `when` accepts.
ParamInfo panel(ParamInfo p, std::string label, std::function<bool(const Config&)> when = [](const Config&) { return true; })
{
    p.label = std::move(label);
    p.inPanel = std::move(when);
    return p;
}

/// A parameter with a label, not shown in the Parameters dock.
ParamInfo labelled(ParamInfo p, std::string label)
{
    p.label = std::move(label);
    return p;
}

bool hierarchical(const Config& c)
{
    return c.hierarchy.levels > 1;
}

/// Response Induction's keys only where it induces (an explicit role has none).
bool induces(const Config& c)
{
    return hierarchical(c) && c.ri.induction.mode != InductionMode::Off;
}

#define FIELD(expr) [](Config & c) -> auto& { return c.expr; }

using BacAccess = std::function<BacParams&(Config&)>;

/// Which of a level's keys the Parameters dock shows: the learning rates, discount and noise of
/// every level the run has; the momenta of the lowest two; the random actions of level 2's model.
struct LevelPanel {
    int level;
    std::function<bool(const Config&)> exists() const
    {
        return [i = level](const Config& c) { return c.hierarchy.levels > i; };
    }
    std::function<bool(const Config&)> lowest(int below) const
    {
        return [i = level, below](const Config& c) { return i < below && c.hierarchy.levels > i; };
    }
};

/// "Action", "Critic", "Model".
std::string capitalised(std::string s)
{
    if (!s.empty())
        s[0] = static_cast<char>(s[0] - 'a' + 'A');
    return s;
}

void addNet(std::vector<ParamInfo>& t, const std::string& prefix,
            std::function<NetParams&(Config&)> acc, const std::string& what,
            const std::string& lrDoc, const LevelPanel& shown)
{
    t.push_back(onReset(integer(prefix + ".hidden", [acc](Config& c) -> int& { return acc(c).hidden; }, "",
                        1, 64,
                        "Gaussian hidden units of the " + what
                            + " network (seven in the paper, Sec. 2.2). Applies on reset.")));
    t.push_back(panel(real(prefix + ".learning_rate", [acc](Config& c) -> double& { return acc(c).learning_rate; }, "",
                           0.0, 10.0, lrDoc),
                      capitalised(what) + " learning rate" + (what == "model" ? "" : " η"), shown.exists()));
    t.push_back(panel(real(prefix + ".momentum", [acc](Config& c) -> double& { return acc(c).momentum; }, "", 0.0,
                           0.99,
                           "Momentum alpha of the " + what
                               + " network: Delta_w(t) = -eta dE/dw + alpha Delta_w(t-1) (eq. 30)."),
                      capitalised(what) + " momentum α", shown.lowest(2)));
    t.push_back(onReset(real(prefix + ".init.input_weight",
                     [acc](Config& c) -> double& { return acc(c).init.input_weight; }, "", 0.0,
                     100.0, "Initial input-to-hidden weights of the " + what
                                + " network are uniform in [-a, a].")));
    t.push_back(onReset(real(prefix + ".init.bias", [acc](Config& c) -> double& { return acc(c).init.bias; },
                     "", 0.0, 100.0,
                     "Initial hidden biases of the " + what + " network are uniform in [-a, a].")));
    t.push_back(onReset(real(prefix + ".init.output_weight",
                     [acc](Config& c) -> double& { return acc(c).init.output_weight; }, "", 0.0,
                     100.0, "Initial hidden-to-output weights of the " + what
                                + " network are uniform in [-a, a]; output biases start at 0.")));
}

/// "levels[i]", the prefix of level i's keys (0-based).
std::string levelPrefix(int i)
{
    return "levels[" + std::to_string(i) + "]";
}

/// Every key of one level's BAC, under `prefix` ("levels[0]" for level 1, ...).
void addBac(std::vector<ParamInfo>& t, const std::string& prefix, BacAccess bac,
            const std::string& level, const LevelPanel& shown)
{
    auto R = [bac](double BacParams::*m) {
        return [bac, m](Config& c) -> double& { return bac(c).*m; };
    };
    t.push_back(onReset(choice(prefix + ".role", [bac](Config& c) -> LevelRole& { return bac(c).role; },
                       "Reinforcement of " + level + ": `external` is eq. 22; `track_theta` is the "
                       "explicit low-level role r' = ((theta - theta_plan) / theta_r)^2 of eq. 40 "
                       "with theta_plan = Y * hierarchy.plan_angle_deg; `track_x_dot` tracks a cart "
                       "velocity Y * hierarchy.plan_speed (a middle level of a three-level stack); "
                       "`balance` only balances the pole, r = (theta / theta_r)^2 with no cart "
                       "term, so that keeping the cart centred must come from the plans (for "
                       "Response Induction); `auto` is external for the top level, track_theta for level 1 and "
                       "track_x_dot for the levels between.")));
    t.push_back(panel(real(prefix + ".gamma", R(&BacParams::gamma), "", 0.0, 0.9999,
                           "Discount factor gamma of eqs. 10 and 20 for " + level + " (per step of its own)."),
                      "Discount γ", shown.exists()));
    t.push_back(panel(real(prefix + ".noise", R(&BacParams::noise), "", 0.0, 10.0,
                           "Standard deviation of the Gaussian noise added to the action of " + level
                               + "; learning feedback uses the noise-free activities (Sec. 2.2)."),
                      "Exploration noise σ", shown.exists()));
    t.push_back(onReset(integer(prefix + ".noise_hold", [bac](Config& c) -> int& { return bac(c).noise_hold; }, "steps", 1, 1e6,
                        "Exploration of " + level + " held: one draw of its action noise is added for "
                        "this many steps (a trial's start draws anew); 1 draws every step. The "
                        "temporally extended exploration that Nachum et al. (2019, \"Why does "
                        "hierarchy (sometimes) work so well in reinforcement learning?\") found to "
                        "carry much of hierarchy's gains; `sweep --control explore` is the flat "
                        "learner with it held for N = hierarchy.periods[0] steps.")));
    t.push_back(choice(prefix + ".failure_target",
                       [bac](Config& c) -> FailureTarget& { return bac(c).failure_target; },
                       "Critic target of " + level + " when a trial fails: `forever`, r + gamma * "
                       "failure_value * max(r, 1) / (1 - gamma), the cost of staying at the failing "
                       "state forever, so failing early never looks cheap; `cost`, r alone (the "
                       "trial ends there and nothing follows, the textbook terminal target); "
                       "`zero`, 0 (a failure costs nothing). The paper does not say; `cost` and "
                       "`zero` are there to measure the choice (docs/results.md)."));
    t.push_back(real(prefix + ".failure_value", R(&BacParams::failure_value), "", 1.0, 100.0,
                     "Failure target `forever`: the next prediction is replaced by "
                     "failure_value * max(r, 1) / (1 - gamma), the cost of staying at the failing "
                     "state forever, so failing early never looks cheap."));
    t.push_back(real(prefix + ".saturation_penalty", R(&BacParams::saturation_penalty), "", 0.0,
                     1e3,
                     "k of the penalty k/2 (a - clip(a, -1, 1))^2 added to the action network's "
                     "cost, which keeps the noise-free action inside [-1, 1]; learning feedback is "
                     "taken at the clipped action."));
    addNet(t, prefix + ".action", [bac](Config& c) -> NetParams& { return bac(c).action; },
           "action", "Learning rate eta of the action network, which descends the critic's p fed back through the model (Sec. 2.2; .01 for Table 1, Sec. 3.2).", shown);
    t.push_back(onReset(real(prefix + ".action.init.plan_weight",
                     [bac](Config& c) -> double& { return bac(c).action.init.plan_weight; }, "",
                     -1.0, 100.0,
                     "Initial weights from the plan inputs of the action network of " + level
                         + " (a level below the top) are uniform in [-a, a]: 0 gives the plan no "
                           "influence at first; -1 (the default) takes init.input_weight, as for "
                           "the state inputs.")));
    addNet(t, prefix + ".critic", [bac](Config& c) -> NetParams& { return bac(c).critic; },
           "critic", "Learning rate eta of the critic network, eq. 30 (.02 for Table 1, Sec. 3.2).", shown);
    addNet(t, prefix + ".model", [bac](Config& c) -> NetParams& { return bac(c).model.net; },
           "model", "Learning rate of the model network, which minimises eq. 19.", shown);
    auto M = [bac](auto ModelParams::*m) {
        return [bac, m](Config& c) -> auto& { return bac(c).model.*m; };
    };
    t.push_back(real(prefix + ".model.output_scale", M(&ModelParams::output_scale), "", 1e-6, 1e6,
                     "k_m of eq. 19: the model predicts k_m times the change of the scaled state "
                     "over one step of " + level + "."));
    t.push_back(integer(prefix + ".model.train_steps", M(&ModelParams::train_steps), "steps", 1,
                        1e7, "Plant time steps of random actions from random starts used to train "
                             "this level's model before it is frozen: 1,000 for the single level of "
                             "Table 1; in a hierarchy, the budget of the level's model phase (Table "
                             "2: 10,000 for phase I, 150,000 for phase III). Memory and time: the single level "
                        "keeps every sample (72 bytes each), so it takes at most 2,000,000 (144 MB); "
                        "its pretraining runs as steps before the first trial (one per sample, then "
                        "one per update: train_steps × (1 + epochs), at most 100,000,000), which "
                        "`train --steps` counts; a "
                        "hierarchy stores at most 200,000 samples of a model phase for replay and "
                        "learns from later ones once (peak memory and agent files in "
                        "docs/agent-files.md)."));
    t.push_back(integer(prefix + ".model.epochs", M(&ModelParams::epochs), "", 1, 10000,
                        "Single level: passes of model training over the recorded samples."));
    t.push_back(panel(real(prefix + ".model.random_action", M(&ModelParams::random_action), "", 0.0, 1.0,
                           "Random actions for model training are uniform in [-a, a] (for a high level: "
                           "the random plans of its model phase, e.g. [-.7, .7] in Sec. 5.1)."),
                      "Random actions of the model phase, ±",
                      [i = shown.level](const Config& c) { return i == 1 && c.hierarchy.levels > 1; }));
    t.push_back(integer(prefix + ".model.replay_updates", M(&ModelParams::replay_updates), "", 1,
                        1000, "Hierarchy model phases: training updates on stored samples per new "
                              "sample."));
}

std::vector<ParamInfo> buildTable()
{
    std::vector<ParamInfo> t;
    t.push_back(onReset(ParamInfo{"description", Type::Text, "", 0, 0, {},
                          "What the preset is for, shown to the user.",
                          [](const Config& c) { return json(c.description); },
                          [](Config& c, const json& v) { c.description = v.get<std::string>(); }}));
    t.push_back(onReset(choice("architecture", FIELD(architecture),
                       "BAC form: `indirect` (action, model and critic networks, Sec. 2.2) or "
                       "`direct` (critic input = state + action, no model, Sec. 2.3).")));

    // Plant (Sec. 3.1)
    t.push_back(real("plant.cart_mass", FIELD(plant.cart_mass), "kg", 1e-3, 1e3,
                     "m_c, mass of the cart (eqs. cp1-cp2)."));
    t.push_back(real("plant.pole_mass", FIELD(plant.pole_mass), "kg", 1e-4, 1e3,
                     "m_p, mass of the pole (eqs. cp1-cp2)."));
    t.push_back(real("plant.pole_length", FIELD(plant.pole_length), "m", 1e-3, 100.0,
                     "L of eqs. cp1-cp2, used as written (1.0 m in the paper; pole.c and Gymnasium "
                     "read it as the half-length 0.5 m)."));
    t.push_back(real("plant.gravity", FIELD(plant.gravity), "m/s^2", 0.0, 100.0,
                     "g, acceleration of gravity (eq. cp2)."));
    t.push_back(panel(real("plant.servo_rate_hz", FIELD(plant.servo_rate_hz), "Hz", 1.0, 1000.0,
                     "Control (servo) rate; the force is held for tau = 1/rate (50, 25 and 17 Hz in "
                     "Table 1)."), "Servo rate"));
    t.push_back(real("plant.theta_limit_deg", FIELD(plant.theta_limit_deg), "deg", 0.1, 90.0,
                     "A trial fails when |theta| exceeds this (12 deg, Sec. 3.1)."));
    t.push_back(real("plant.x_limit", FIELD(plant.x_limit), "m", 0.01, 100.0,
                     "A trial fails when |x| exceeds this (2.4 m, Sec. 3.1)."));
    t.push_back(panel(real("plant.force_max", FIELD(plant.force_max), "N", 1e-3, 1e4,
                     "Force gain: the force on the cart is force_max * clip(y, -1, 1) for action y "
                     "(\"force proportional to y\", Sec. 3.1)."), "Force gain"));
    t.push_back(choice("plant.integrator", FIELD(plant.integrator),
                       "`rk4`: classic Runge-Kutta with sub-steps of at most rk4_max_substep; "
                       "`euler`: the one-step explicit Euler of pole.c / Gymnasium."));
    t.push_back(real("plant.rk4_max_substep", FIELD(plant.rk4_max_substep), "s", 1e-5, 1.0,
                     "Longest RK4 sub-step; each control interval is split into "
                     "ceil(tau / rk4_max_substep) equal sub-steps."));

    // Reinforcement (eq. 22)
    t.push_back(choice("reinforcement.kind", FIELD(reinforcement.kind),
                       "`distance`: r = sqrt((theta/theta_r)^2 + (x/x_r)^2) (eq. 22), a cost; "
                       "`failure`: r = 1 on failure, 0 otherwise (the failure-driven alternative, "
                       "Sec. 3.1, with the sign of a cost)."));
    t.push_back(real("reinforcement.theta_range_deg", FIELD(reinforcement.theta_range_deg), "deg",
                     1e-3, 180.0, "theta_r of eq. 22."));
    t.push_back(real("reinforcement.x_range", FIELD(reinforcement.x_range), "m", 1e-3, 100.0,
                     "x_r of eq. 22."));

    // Input scaling
    t.push_back(real("inputs.x", FIELD(inputs.x), "m", 1e-6, 1e3,
                     "Network input for the cart position is x / inputs.x."));
    t.push_back(real("inputs.x_dot", FIELD(inputs.x_dot), "m/s", 1e-6, 1e3,
                     "Network input for the cart velocity is x_dot / inputs.x_dot."));
    t.push_back(real("inputs.theta_deg", FIELD(inputs.theta_deg), "deg", 1e-6, 1e3,
                     "Network input for the pole angle is theta / inputs.theta_deg."));
    t.push_back(real("inputs.theta_dot", FIELD(inputs.theta_dot), "rad/s", 1e-6, 1e3,
                     "Network input for the pole rate is theta_dot / inputs.theta_dot."));

    // BAC of each level
    for (int i = 0; i < kMaxLevels; ++i)
        addBac(t, levelPrefix(i), [i](Config& c) -> BacParams& { return c.levels[static_cast<std::size_t>(i)]; },
               "level " + std::to_string(i + 1), LevelPanel{i});

    // Hierarchy (Sec. 4)
    t.push_back(onReset(integer("hierarchy.levels", FIELD(hierarchy.levels), "", 1, kMaxLevels,
                        "Levels of BAC: 1 is the single-level BAC of Table 1; 2 the two-level BAC of "
                        "Sec. 4; each level above stacks one more on top (at most 6). Level k's BAC "
                        "is levels[k-1].*. Applies on reset.")));
    t.push_back(panel(onReset(integer("hierarchy.periods[0]", FIELD(hierarchy.periods[0]), "steps", 1, 1000,
                        "N: level 2 updates once every N steps of level 1 (N = 40 in Sec. 4; 10-50 "
                        "work); alias hierarchy.period.")), "Period N", hierarchical));
    for (int k = 1; k < kMaxLevels - 1; ++k)
        t.push_back(panel(onReset(integer("hierarchy.periods[" + std::to_string(k) + "]",
                            [k](Config& c) -> int& { return c.hierarchy.periods[static_cast<std::size_t>(k)]; }, "steps", 0, 1000,
                            "Level " + std::to_string(k + 2) + " updates once every this many steps of level "
                            + std::to_string(k + 1) + "; 0 takes hierarchy.periods[0]"
                            + (k == 1 ? " (N_2 of a three-level stack; alias hierarchy.period3)" : "")
                            + ". Applies on reset.")),
                          k == 1 ? std::string("Period N₂ of level 3") : "Period of level " + std::to_string(k + 2),
                          [k](const Config& c) { return c.hierarchy.levels > k + 1; }));
    t.push_back(onReset(integer("hierarchy.plans", FIELD(hierarchy.plans), "", 1, 8,
                        "n_p: components of a plan Y (one in the paper). Role track_theta follows "
                        "the first; response induction acts on all. Applies on reset.")));
    t.push_back(real("hierarchy.plan_angle_deg", FIELD(hierarchy.plan_angle_deg), "deg", 0.01,
                     45.0, "Pole angle asked for by the plan Y = 1 (explicit role track_theta, eq. "
                           "40): theta_plan = Y * plan_angle_deg."));
    t.push_back(real("hierarchy.plan_speed", FIELD(hierarchy.plan_speed), "m/s", 0.001, 100.0,
                     "Cart velocity asked for by the plan Y = 1 (role track_x_dot)."));
    t.push_back(choice("hierarchy.cart_limit", FIELD(hierarchy.cart_limit),
                       "While a lower level learns to follow random plans, hitting the end of the "
                       "track is not its fault: `truncation` ends the trial without the failure "
                       "target for that level; `failure` treats it as a failure."));

    t.push_back(onReset(choice("hierarchy.roles", FIELD(hierarchy.roles),
                       "How the low level's role is chosen (Sec. 6): `explicit` as levels[0].role says; "
                       "`auto` from the time constants of the state variables, estimated from "
                       "random-action data as `hbac-cli roles` does (docs/roles.md): the low level "
                       "tracks a set-point of its fastest position variable (track_theta for theta, "
                       "track_x_dot when only the cart is fast), and the levels above set it from "
                       "the slow variables alone (the fast ones are 0 in their inputs). Applies on "
                       "reset.")));

    // Phases (Sec. 4, Conclusion)
    t.push_back(choice("phases.switching", FIELD(phases.switching),
                       "How a phase other than the last ends: `budget` after its budget of steps "
                       "or trials, as the paper's experimenter did; `auto` when the engine detects "
                       "that it is done (criteria below), or at its budget at the latest."));
    t.push_back(integer("phases.model_check_steps", FIELD(phases.model_check_steps), "samples",
                        1, 1e7, "Auto: the model's validation error is measured every this many "
                                "new samples."));
    t.push_back(integer("phases.model_patience", FIELD(phases.model_patience), "checks", 1, 1000,
                        "Auto: a model phase ends when the validation error has not improved by "
                        "model_min_improvement for this many checks in a row."));
    t.push_back(real("phases.model_min_improvement", FIELD(phases.model_min_improvement), "", 0.0,
                     1.0, "Auto: relative improvement of the validation error that counts."));
    t.push_back(onReset(integer("phases.model_validation_samples", FIELD(phases.model_validation_samples),
                        "samples", 10, 1e6,
                        "Samples held out (not trained on) to measure a model's validation error.")));
    t.push_back(integer("phases.control_budget_trials", FIELD(phases.control_budget_trials),
                        "trials", 1, 1e7,
                        "Budget of a lower level's control phase (II) in trials (Table 2: 900)."));
    t.push_back(integer("phases.control_budget_steps", FIELD(phases.control_budget_steps),
                        "steps", 1, 1e9,
                        "... or in plant steps, whichever comes first (it bounds the time a phase "
                        "whose trials have grown long can take)."));
    t.push_back(real("phases.track_tolerance", FIELD(phases.track_tolerance), "", 0.0, 10.0,
                     "Auto: a trial of phase II tracks its plans when the RMS of the tracking "
                     "error (theta - theta_plan, or x_dot - x_dot_plan) over the trial is below "
                     "this fraction of the plan scale (plan_angle_deg or plan_speed)."));
    t.push_back(integer("phases.track_min_steps", FIELD(phases.track_min_steps), "steps", 1, 1e7,
                        "Auto: ... and the trial lasted at least this many plant steps without "
                        "the pole failing."));
    t.push_back(integer("phases.track_trials", FIELD(phases.track_trials), "trials", 1, 10000,
                        "Auto: phase II ends after this many consecutive tracking trials (K)."));
    t.push_back(panel(real("phases.plan_range", FIELD(phases.plan_range), "", 0.0, 1.0,
                     "Random plans for a lower level's control phase are uniform in [-a, a] "
                     "(Sec. 5.1: [-.3, .3] for RI learning)."), "Random plans of phase II, ±", hierarchical));
    t.push_back(labelled(integer("phases.top_max_trials", FIELD(phases.top_max_trials), "trials", 1, 1e7,
                        "Trial limit of the last phase (the top level learning to centre the cart; "
                        "Sec. 5.1 halts at 700)."), "Trial limit of the last phase"));
    t.push_back(onReset(choice("phases.top_policy", FIELD(phases.top_policy),
                       "What the top level does in its control phase: `learn` (the experiment); or, as "
                       "a control for what it earns, `zero` (a plan of exactly 0 throughout), "
                       "`frozen` (its initial network, noise-free, not learning) or `random` "
                       "(uniform plans in [-phases.plan_range, phases.plan_range]). For a single "
                       "level the top level is the level itself: `zero` applies no force, `frozen` "
                       "acts with the untrained action network, `random` uniformly in [-1, 1]. "
                       "Applies on reset.")));
    t.push_back(onReset(integer("phases.zero_level", FIELD(phases.zero_level), "", 0, kMaxLevels - 1,
                        "A control for a level between the lowest and the top: level k sends a plan "
                        "of exactly 0 throughout the top level's control phase, so what the levels "
                        "above it earn through it is measured (k = 2 in a three-level stack); 0: "
                        "none. The top level's own control is phases.top_policy. Applies on reset.")));
    // Response induction (Sec. 5)
    t.push_back(choice("ri.mode", FIELD(ri.induction.mode),
                       "Response induction on level 1's action network (eqs. 53-64): `critic` "
                       "induces on delta_i = dp/dY_i as the paper does, `action` on dy/dY_i (the "
                       "variant the paper found much less effective), `off` not at all. Use with "
                       "levels[0].role = external (the low level then receives the external "
                       "reinforcement)."));
    t.push_back(panel(real("ri.k1", FIELD(ri.induction.k1), "", 0.0, 10000.0,
                     "k1 of eqs. 64 and 70: the maximal degree of the plan's influence (.35 in "
                     "Sec. 5.1). With k1 = 0 the induction term vanishes. With eq. 64 as printed "
                     "the term is 2/k2^3 times smaller than the gradient of eq. 70 (729 at k2 = "
                     ".14); the regime the paper describes needs the term about 100 times stronger "
                     "than printed at k1 = .35, which ri.gain gives without changing what k1 means."), "k₁, the plan's maximal influence", induces));
    t.push_back(choice("ri.scale", FIELD(ri.induction.gradient), {"printed", "gradient"},
                       [](bool g) { return g ? "gradient" : "printed"; },
                       [](const std::string& v) { return v == "gradient"; },
                       "The induction term: `printed`, eq. 64 as the paper prints it, k1 k2 delta_i "
                       "delta_j exp(-delta_i^2/k2^2) / n_p; `gradient`, the exact gradient of eq. 70, "
                       "2 k1 / (n_p k2^2) delta_i delta_j exp(-delta_i^2/k2^2)."));
    t.push_back(panel(real("ri.k2", FIELD(ri.induction.k2), "", 1e-6, 100.0,
                     "k2 of eqs. 64 and 70: the rate at which the influence is induced (.14 in "
                     "Sec. 5.1; k2 = k1/2 also works)."), "k₂, the rate of induction", induces));
    t.push_back(panel(real("ri.gain", FIELD(ri.induction.gain), "", 0.0, 1e6,
                     "The induction term's rate relative to the action network's: eq. 64 gives "
                     "both the one eta; here the induction term is multiplied by ri.gain. 1 is eq. "
                     "64 as printed. Our critic predicts discounted cost (up to failure_value "
                     "max(r, 1) / (1 - gamma), 20 at gamma = .95) and at gain 1 the critic's own "
                     "feedback, which rejects a random plan as a disturbance, outruns the "
                     "induction: delta_i peaks near k2 and decays. At gain 100 (the RI presets, "
                     "chosen on seeds 101-120) delta_i rises to about k1 once the low level is "
                     "moderately stable, as in Figure 5, with k1 = .35 and k2 = .14 keeping their "
                     "meaning (docs/results.md, Response Induction)."), "Gain of the induction term", induces));
    t.push_back(panel(real("ri.diversity", FIELD(ri.induction.diversity), "", 0.0, 1000.0,
                     "Weight k_d of a term that rewards diverse responses to a plan of several "
                     "components (Sec. 5, n_p > 1) while response induction is on: level 1's "
                     "action network's cost gains k_d times the mean over pairs of plan "
                     "components of cos^2 between the action's sensitivities dy/dY_k at 16 probe "
                     "inputs (every corner of +-0.25 in each scaled state input). Sensitivities "
                     "that are multiples of each other make Y_k act as a multiple of Y_l, the same "
                     "response trajectory; eq. 64 alone pushes every plan input along the same "
                     "hidden deltas. 0 turns it off. Applies live."), "Weight of diverse responses", [](const Config& c) { return c.hierarchy.plans > 1; }));
    t.push_back(real("ri.exploration", FIELD(ri.exploration), "", 0.0, 10.0,
                     "Weight of a state-space exploration term in level 1's cost while it learns "
                     "(Sec. 5.2): cost = r - w / sqrt(1 + n), n the visits so far to the cell of "
                     "the (x, x_dot) grid the cart is in. 0 turns it off."));
    t.push_back(onReset(integer("ri.exploration_cells", FIELD(ri.exploration_cells), "", 1, 100,
                        "Cells per axis of that grid, over [-x_limit, x_limit] and "
                        "[-2 inputs.x_dot, 2 inputs.x_dot].")));
    t.push_back(real("ri.induced_delta", FIELD(ri.induced_delta), "", 0.0, 1e6,
                     "Auto switching with induction on: a phase-II trial counts only when the "
                     "mean |delta_i| over it reaches this (the plan has come to matter)."));

    // Trial starts
    t.push_back(real("start.x", FIELD(start.x), "m", 0.0, 100.0,
                     "Each trial starts with x uniform in [-a, a]."));
    t.push_back(real("start.x_dot", FIELD(start.x_dot), "m/s", 0.0, 100.0,
                     "Each trial starts with x_dot uniform in [-a, a]."));
    t.push_back(real("start.theta_deg", FIELD(start.theta_deg), "deg", 0.0, 90.0,
                     "Each trial starts with theta uniform in [-a, a]."));
    t.push_back(real("start.theta_dot", FIELD(start.theta_dot), "rad/s", 0.0, 100.0,
                     "Each trial starts with theta_dot uniform in [-a, a]."));

    // Experiment
    t.push_back(labelled(integer("experiment.max_trials", FIELD(experiment.max_trials), "trials", 1, 1e7,
                        "Trial limit: the experiment fails when it is reached (1,200 Indirect, "
                        "3,000 Direct, Table 1)."), "Trial limit"));
    t.push_back(integer("experiment.max_steps", FIELD(experiment.max_steps), "steps", 0, 2e9,
                        "The run's step budget: the run ends without success once its plant "
                        "steps (a single level's model pretraining samples included; a hierarchy's "
                        "phases of every level) reach this many, inside a trial or at its end; a "
                        "hierarchy then ends in the phase it was in, the later phases not run. 0 sets no "
                        "limit. `sweep --control flat` gives the flat learner the steps of the "
                        "hierarchy's run on the same seed."));
    t.push_back(panel(integer("experiment.success_steps", FIELD(experiment.success_steps), "steps", 1,
                        1e9, "A trial that lasts this many control steps is a success (20,000 in Sec. 3.2 and Table 1)."), "Steps of a successful trial"));
    t.push_back(onReset(choice("experiment.success", FIELD(experiment.success),
                       "What ends a run with success: `trial`, one trial of success_steps (the "
                       "paper's criterion, reached while the controller still learns); `policy`, "
                       "such a trial and then the frozen, noise-free policy balancing from at "
                       "least 9 of 10 random starts for success_steps steps each (checked after "
                       "every such trial; otherwise learning goes on), so that the agent saved at "
                       "success is one that works frozen. Applies on reset.")));
    t.push_back(onReset(integer("experiment.seed", FIELD(experiment.seed), "", 0, 9.007199254740992e15,
                        "Seed used when none is given on the command line.")));
    return t;
}

#undef FIELD

} // namespace

const BacParams& levelParams(const Config& c, int i)
{
    return c.levels.at(static_cast<std::size_t>(i));
}

int levelPeriod(const HierarchyParams& h, int i)
{
    const int p = h.periods.at(static_cast<std::size_t>(i - 1));
    return p > 0 ? p : h.periods[0];
}

namespace {
/// The aliases of formats 1-4, each a prefix of a key, and what it stands for.
struct Alias {
    const char* legacy;
    const char* canonical;
    bool whole; ///< the whole key, not a prefix
};
constexpr Alias kAliases[] = {{"bac.", "levels[0].", false},
                              {"bac2.", "levels[1].", false},
                              {"bac3.", "levels[2].", false},
                              {"hierarchy.period", "hierarchy.periods[0]", true},
                              {"hierarchy.period3", "hierarchy.periods[1]", true}};

std::string swapAlias(const std::string& key, bool toCanonical)
{
    for (const Alias& a : kAliases) {
        const std::string from = toCanonical ? a.legacy : a.canonical, to = toCanonical ? a.canonical : a.legacy;
        if (a.whole ? key == from : key.compare(0, from.size(), from) == 0)
            return to + key.substr(from.size());
    }
    return key;
}
} // namespace

std::string canonicalKey(const std::string& key)
{
    return swapAlias(key, true);
}

std::string legacyKey(const std::string& key)
{
    return swapAlias(key, false);
}

int levelOfKey(const std::string& key)
{
    const std::string head = "levels[";
    if (key.compare(0, head.size(), head) != 0)
        return -1;
    const std::size_t close = key.find("].", head.size());
    if (close == std::string::npos || close == head.size() || close - head.size() > 2)
        return -1;
    int i = 0;
    for (std::size_t k = head.size(); k < close; ++k) {
        if (key[k] < '0' || key[k] > '9')
            return -1;
        i = 10 * i + (key[k] - '0');
    }
    return i;
}

std::string everyLevelKey(const std::string& key)
{
    return levelOfKey(key) < 0 ? key : "levels[i]" + key.substr(key.find(']') + 1);
}

std::string parameterPointer(const std::string& key)
{
    std::string p = "/";
    for (char ch : key) {
        if (ch == '.' || ch == '[')
            p += '/';
        else if (ch == '~')
            p += "~0";
        else if (ch == '/')
            p += "~1";
        else if (ch != ']')
            p += ch;
    }
    return p;
}

const std::vector<ParamInfo>& levelReferenceRows()
{
    static const std::vector<ParamInfo> rows = [] {
        std::vector<ParamInfo> t;
        addBac(t, "levels[i]", [](Config& c) -> BacParams& { return c.levels[0]; }, "level i + 1", LevelPanel{0});
        return t;
    }();
    return rows;
}

const std::vector<ParamInfo>& parameterTable()
{
    static const std::vector<ParamInfo> table = buildTable();
    return table;
}

const ParamInfo* findParameter(const std::string& key)
{
    const std::string canonical = canonicalKey(key);
    for (const auto& p : parameterTable())
        if (p.key == canonical)
            return &p;
    return nullptr;
}

bool appliesLive(const std::string& key)
{
    const ParamInfo* p = findParameter(key);
    return p && p->live;
}

} // namespace hbac
