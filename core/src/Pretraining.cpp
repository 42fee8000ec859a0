// A single level's model pretraining (eq. 19) as steps of the run, and the limits that depend on
// the number of levels: the step budget, the top level's trial limit, how a level is named.
#include "hbac/HierarchicalBac.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace hbac {

namespace {
constexpr int kStates = 4;
} // namespace

std::int64_t HierarchicalBac::pretrainingUnits() const
{
    if (levelCount() != 1 || config_.architecture != Architecture::Indirect)
        return 0;
    const ModelParams& mp = config_.levels[0].model;
    return static_cast<std::int64_t>(mp.train_steps) * (1 + mp.epochs);
}

void HierarchicalBac::startPretraining(std::int64_t done, bool learn)
{
    const ModelParams& mp = config_.levels[0].model;
    pre_ = Pretraining{};
    pre_.samples = mp.train_steps;
    pre_.units = pretrainingUnits();
    pre_.inputs.resize(kStates, mp.train_steps);
    pre_.actions.resize(1, mp.train_steps);
    pre_.deltas.resize(kStates, mp.train_steps);
    pre_.order.resize(static_cast<std::size_t>(mp.train_steps));
    for (int t = 0; t < mp.train_steps; ++t)
        pre_.order[static_cast<std::size_t>(t)] = t;
    pre_.in = GaussianNet::Vector::Zero(kStates);
    pre_.next = GaussianNet::Vector::Zero(kStates);
    pre_.rng = Rng(Rng::mix(seed_, 4));
    pre_.x = randomStart(config_.start, pre_.rng);
    while (pre_.done < done)
        pretrainUnit(learn);
}

void HierarchicalBac::pretrainUnit(bool learn)
{
    // Eq. 19: random actions from random starts, then several passes over the samples.
    ModelNet& model = *levels_[0].model();
    const int n = pre_.samples;
    const std::int64_t u = pre_.done++;
    if (u < n) {
        const int t = static_cast<int>(u);
        const double a = config_.levels[0].model.random_action;
        const double y = pre_.rng.uniform(-a, a);
        const CartPoleState next = plant_.step(pre_.x, plant_.force(y));
        scale(pre_.x, pre_.in);
        scale(next, pre_.next);
        pre_.inputs.col(t) = pre_.in;
        pre_.actions(0, t) = y;
        pre_.deltas.col(t) = pre_.next - pre_.in;
        const bool failed = plant_.failed(next);
        info_ = StepInfo{};
        info_.state = next;
        info_.action = y;
        info_.force = plant_.force(y);
        info_.failed = failed;
        pre_.x = failed ? randomStart(config_.start, pre_.rng) : next;
    } else {
        const std::int64_t k = u - n;
        if (k % n == 0) { // a new pass: Fisher-Yates shuffle
            for (int t = n - 1; t > 0; --t) {
                const int v = static_cast<int>(pre_.rng.uniform() * (t + 1));
                std::swap(pre_.order[static_cast<std::size_t>(t)], pre_.order[static_cast<std::size_t>(v)]);
            }
        }
        if (learn) {
            const int t = pre_.order[static_cast<std::size_t>(k % n)];
            model.learn(pre_.inputs.col(t), pre_.actions.col(t), pre_.deltas.col(t));
        }
    }
    if (pre_.done == pre_.units) {
        double err = 0.0;
        for (int t = 0; t < n; ++t)
            err += model.error(pre_.inputs.col(t), pre_.actions.col(t), pre_.deltas.col(t));
        s_.modelError = err / n;
        s_.modelSteps = n;
        // The samples are not needed any more: their memory goes back.
        pre_.inputs.resize(0, 0);
        pre_.actions.resize(0, 0);
        pre_.deltas.resize(0, 0);
        pre_.order = std::vector<int>();
        if (learn && (levels_[0].bac->nonFiniteNetwork() || !std::isfinite(s_.modelError)))
            diverge("model network weights (pretraining)");
    }
}

int HierarchicalBac::topTrialLimit() const
{
    return levelCount() == 1 ? config_.experiment.max_trials : config_.phases.top_max_trials;
}

std::string HierarchicalBac::ofLevel(int i) const
{
    return levelCount() == 1 ? std::string() : " of level " + std::to_string(i + 1);
}

} // namespace hbac
