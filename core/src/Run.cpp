#include "hbac/Run.hpp"

#include "hbac/Edits.hpp"

#include "hbac/HierarchicalBac.hpp"
#include "hbac/Fields.hpp"
#include "hbac/StateJson.hpp"

#include <cmath>
#include <vector>

namespace hbac {

Level::State Level::state() const
{
    State s;
    static_cast<LevelProgress&>(s) = *this;
    s.bac = bac->state();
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
    static_cast<LevelProgress&>(*this) = s;
}

void to_json(nlohmann::json& j, const Level::State& s)
{
    j = fields::toJson(s);
}

void from_json(const nlohmann::json& j, Level::State& s)
{
    fields::fromJson(j, s);
}

void Run::run()
{
    while (!finished())
        step();
}

void Run::scaleForLevel(int, const CartPoleState& s, GaussianNet::Vector& out) const
{
    scaleState(config().inputs, s, out);
}

bool applyEdit(Config& config, std::optional<Config>& pendingReset, const std::string& key, const std::string& value)
{
    if (!appliesLive(key)) {
        Config edited = pendingReset ? *pendingReset : config;
        hbac::setParameter(edited, key, value);
        pendingReset = std::move(edited);
        return false;
    }
    Config edited = config;
    hbac::setParameter(edited, key, value);
    if (pendingReset)
        hbac::setParameter(*pendingReset, key, value);
    config = std::move(edited);
    return true;
}

Conduct conductOf(const Config& c, int n, const Phase* ph, int i)
{
    const bool top = i == n - 1;
    const bool held = c.phases.top_policy != TopPolicy::Learn;
    // A level held as a control (the top one) acts by phases.top_policy.
    auto heldConduct = [&] {
        switch (c.phases.top_policy) {
        case TopPolicy::Zero:
            return Conduct::Zero;
        case TopPolicy::Frozen:
            return Conduct::Act;
        case TopPolicy::Random:
            return n > 1 ? Conduct::RandomPlan : Conduct::RandomForce;
        case TopPolicy::Learn:
            break;
        }
        return Conduct::Learn;
    };
    if (!ph) {
        if (i + 1 == c.phases.zero_level)
            return Conduct::Zero;
        return top && held ? heldConduct() : Conduct::Act;
    }
    if (ph->kind == PhaseKind::Control && ph->level == n - 1 && i + 1 == c.phases.zero_level)
        return Conduct::Zero; // a control for a middle level: its plan is held at zero
    if (i > ph->level)
        return Conduct::RandomPlan; // the levels above the learning one
    if (i < ph->level)
        return Conduct::Act; // the frozen levels below it
    if (ph->kind == PhaseKind::Model)
        return Conduct::ModelProbe;
    return top && held ? heldConduct() : Conduct::Learn;
}

void drawUniform(Rng& rng, double range, GaussianNet::Vector& out)
{
    for (Eigen::Index k = 0; k < out.size(); ++k)
        out(k) = rng.uniform(-range, range);
}

PolicyRollout rollOutPolicy(const Run& run, CartPoleState s, int steps, Rng& rng)
{
    const Config& c = run.config();
    const CartPole plant(c.plant);
    const int n = run.levelCount();
    constexpr int kStates = 4;
    // The rollout's own buffers: the run is only read.
    std::vector<GaussianNet::Vector> inputs, actions;
    std::vector<GaussianNet::Activity> scratch;
    for (int i = 0; i < n; ++i) {
        const Level& L = run.level(i);
        inputs.push_back(GaussianNet::Vector::Zero(kStates + L.plans));
        actions.push_back(GaussianNet::Vector::Zero(L.actions));
        scratch.emplace_back(L.bac->actionNetwork().net());
    }
    // A run held as a control is judged as it runs: the held level gives 0, a random top level
    // random plans (or forces); the others act noise-free.
    std::vector<Conduct> conduct;
    for (int i = 0; i < n; ++i)
        conduct.push_back(conductOf(c, n, nullptr, i));
    PolicyRollout out;
    for (; out.steps < steps; ++out.steps) {
        for (int i = n - 1; i >= 0; --i) {
            const Level& L = run.level(i);
            if (out.steps % L.period != 0)
                continue;
            auto& in = inputs[static_cast<std::size_t>(i)];
            run.scaleForLevel(i, s, in);
            if (i + 1 < n)
                in.tail(L.plans) = actions[static_cast<std::size_t>(i + 1)];
            auto& y = actions[static_cast<std::size_t>(i)];
            switch (conduct[static_cast<std::size_t>(i)]) {
            case Conduct::Zero:
                y.setZero();
                break;
            case Conduct::RandomPlan:
                drawUniform(rng, c.phases.plan_range, y);
                break;
            case Conduct::RandomForce:
                drawUniform(rng, 1.0, y);
                break;
            default:
                y = L.bac->policy(in, scratch[static_cast<std::size_t>(i)]);
                break;
            }
        }
        s = plant.step(s, plant.force(actions[0](0)));
        if (plant.failed(s)) {
            out.failed = true;
            break;
        }
        out.sumAbsX += std::abs(s.x);
        out.sumAbsThetaDeg += std::abs(s.theta) * 180.0 / 3.14159265358979323846;
    }
    return out;
}

PolicyEvaluation evaluatePolicy(const Run& run, int starts, int steps, std::uint64_t seed)
{
    PolicyEvaluation ev;
    ev.starts = starts;
    double sumX = 0.0, sumTheta = 0.0;
    std::int64_t lasted = 0;
    Rng rng(Rng::mix(seed, 7));
    for (int k = 0; k < starts; ++k) {
        const CartPoleState start = randomStart(run.config().start, rng);
        const PolicyRollout r = rollOutPolicy(run, start, steps, rng);
        ev.balanced += r.steps == steps;
        lasted += r.steps;
        sumX += r.sumAbsX;
        sumTheta += r.sumAbsThetaDeg;
    }
    if (starts > 0)
        ev.meanSteps = static_cast<double>(lasted) / starts;
    if (lasted > 0) {
        ev.meanAbsX = sumX / static_cast<double>(lasted);
        ev.meanAbsThetaDeg = sumTheta / static_cast<double>(lasted);
    }
    return ev;
}

bool longTrialSucceeds(const Run& run, std::uint64_t trial)
{
    const ExperimentParams& e = run.config().experiment;
    return e.success == SuccessCriterion::Trial
        || evaluatePolicy(run, kPolicyStarts, e.success_steps, Rng::mix(run.seed(), 1000 + trial)).balanced
        >= kPolicyBalanced;
}

void Run::finishPretraining()
{
    while (pretrainingLeft() > 0)
        step();
}

std::unique_ptr<Run> makeRun(const Config& config, std::uint64_t seed, bool restoring)
{
    return std::make_unique<HierarchicalBac>(config, seed, !restoring);
}

ExperimentResult runAnyExperiment(const Config& config, std::uint64_t seed)
{
    auto r = makeRun(config, seed);
    r->run();
    return r->result();
}

} // namespace hbac
