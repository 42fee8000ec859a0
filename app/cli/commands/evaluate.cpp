// hbac-cli evaluate: its options, their help, and what it does.
#include "../Command.hpp"

namespace cli {
namespace {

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
    // What the evaluation gives: from several random starts, or from the run's own state.
    double meanAbsX = 0.0, meanAbsThetaDeg = 0.0;
    if (o.starts) {
        const hbac::PolicyEvaluation p = hbac::evaluatePolicy(t->run(), *o.starts, steps, o.seed);
        j.update({{"starts", p.starts}, {"balanced", p.balanced}, {"mean_steps", p.meanSteps}});
        meanAbsX = p.meanAbsX, meanAbsThetaDeg = p.meanAbsThetaDeg;
    } else {
        const hbac::Evaluation ev = t->evaluate(steps, o.seed);
        j.update({{"steps_balanced", ev.stepsBalanced}, {"failed", ev.failed}});
        meanAbsX = ev.meanAbsX, meanAbsThetaDeg = ev.meanAbsThetaDeg;
    }
    j["mean_abs_x"] = meanAbsX;
    j["mean_abs_theta_deg"] = meanAbsThetaDeg;
    emit(j, o.out);
    return 0;
}

/// The options of `hbac-cli evaluate` and their help.
void evaluateOptions(CLI::App& s, EvaluateOptions& o)
{
    s.description("Run a saved agent frozen and print steps_balanced and failed as JSON");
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

} // namespace

Command addEvaluate(CLI::App& app) { return makeCommand(app, "evaluate", evaluateOptions, cmdEvaluate); }

} // namespace cli
