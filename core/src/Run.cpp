#include "hbac/Run.hpp"

#include "hbac/Experiment.hpp"
#include "hbac/HierarchicalBac.hpp"
#include "hbac/StateJson.hpp"

namespace hbac {

std::string Phase::description() const
{
    const std::string lv = "level " + std::to_string(level + 1);
    if (kind == PhaseKind::Model)
        return lv + " model learns the change of state for random actions";
    return lv + " action and critic learn";
}

void to_json(nlohmann::json& j, const Phase& p)
{
    j = {{"name", p.name},         {"trials", p.trials},     {"steps", p.steps},
         {"success", p.success},   {"finished", p.finished}, {"ended_by", p.endedBy},
         {"model_error", statejson::nullable(p.modelError)}};
}

void from_json(const nlohmann::json& j, Phase& p)
{
    using namespace statejson;
    p.name = in(j, "name", [](const json& v) { return string(v); });
    p.trials = static_cast<int>(integer(j, "trials", 0, static_cast<double>(kMaxEntries)));
    p.steps = integer(j, "steps", 0, 9e15);
    p.success = boolean(j, "success");
    p.finished = boolean(j, "finished");
    p.endedBy = in(j, "ended_by", [](const json& v) { return string(v); });
    p.modelError = in(j, "model_error", [](const json& v) { return nullableNumber(v); });
}

Level::State Level::state() const
{
    State s;
    s.bac = bac->state();
    s.input = input;
    s.action = action;
    s.stateAtDecision = stateAtDecision;
    s.costSum = costSum;
    s.intervalSteps = intervalSteps;
    s.deciding = deciding;
    return s;
}

void Level::setState(const State& s)
{
    using statejson::fail;
    using statejson::requireSize;
    requireSize(s.input, input.size(), "input");
    requireSize(s.action, action.size(), "action");
    if (s.intervalSteps < 0 || s.intervalSteps > period)
        fail("interval_steps", "expected an integer in [0, " + std::to_string(period) + "]");
    try {
        bac->setState(s.bac);
    } catch (StateError& e) {
        e.prepend("bac");
        throw;
    }
    input = s.input;
    action = s.action;
    stateAtDecision = s.stateAtDecision;
    costSum = s.costSum;
    intervalSteps = s.intervalSteps;
    deciding = s.deciding;
}

void to_json(nlohmann::json& j, const Level::State& s)
{
    using statejson::vector;
    j = {{"bac", s.bac},
         {"input", vector(s.input)},
         {"action", vector(s.action)},
         {"state_at_decision", statejson::state(s.stateAtDecision)},
         {"cost_sum", s.costSum},
         {"interval_steps", s.intervalSteps},
         {"deciding", s.deciding}};
}

void from_json(const nlohmann::json& j, Level::State& s)
{
    using namespace statejson;
    s.bac = in(j, "bac", [](const json& v) { return v.get<Bac::State>(); });
    s.input = in(j, "input", [](const json& v) { return vectorFrom(v); });
    s.action = in(j, "action", [](const json& v) { return vectorFrom(v); });
    s.stateAtDecision = in(j, "state_at_decision", [](const json& v) { return stateFrom(v); });
    s.costSum = number(j, "cost_sum");
    s.intervalSteps = static_cast<int>(integer(j, "interval_steps", 0, 2e9));
    s.deciding = boolean(j, "deciding");
}

void Run::run()
{
    while (!finished())
        step();
}

void Run::finishPretraining()
{
    while (pretrainingLeft() > 0)
        step();
}

std::unique_ptr<Run> makeRun(const Config& config, std::uint64_t seed, bool restoring)
{
    if (config.hierarchy.levels > 1)
        return std::make_unique<HierarchicalBac>(config, seed);
    return std::make_unique<Experiment>(config, seed, !restoring);
}

ExperimentResult runAnyExperiment(const Config& config, std::uint64_t seed)
{
    auto r = makeRun(config, seed);
    r->run();
    return r->result();
}

} // namespace hbac
