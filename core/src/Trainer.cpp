#include "hbac/Trainer.hpp"


#include <nlohmann/json.hpp>

#include <cmath>
#include <limits>

namespace hbac {


Trainer::Trainer(const Config& config, std::uint64_t seed, bool restoring)
    : run_(makeRun(config, seed, restoring))
    , probe_(GaussianNet::Vector::Zero(4 + run_->level(0).plans))
{
}

const StepInfo& Trainer::step()
{
    const StepInfo& info = run_->step();
    lastReinforcement_ = info.reinforcement;
    return info;
}

bool Trainer::finished() const
{
    return run_->finished();
}

bool Trainer::advancePhase()
{
    return run_->advancePhase();
}

bool Trainer::setParameter(const std::string& key, const std::string& value)
{
    return run_->setParameter(key, value);
}

const Config& Trainer::config() const
{
    return run_->config();
}

const CartPoleState& Trainer::state() const
{
    return run_->state();
}

int Trainer::levels() const
{
    return run_->levelCount();
}

int Trainer::plans() const
{
    return run_->level(0).plans;
}

int Trainer::phaseIndex() const
{
    return run_->phaseIndex();
}

const std::vector<Phase>& Trainer::phases() const
{
    return run_->phases();
}

std::vector<LevelRole> Trainer::roles() const
{
    std::vector<LevelRole> out;
    for (int i = 0; i < run_->levelCount(); ++i)
        out.push_back(run_->level(i).role);
    return out;
}

int Trainer::trials() const
{
    return run_->totalTrials();
}

int Trainer::stepInTrial() const
{
    return run_->stepInTrial();
}

std::int64_t Trainer::totalSteps() const
{
    return run_->totalSteps();
}

double Trainer::criticValue()
{
    scaleState(config().inputs, state(), probe_);
    Level& L = run_->level(0);
    if (L.plans)
        probe_.tail(L.plans) = run_->level(1).action;
    return L.bac->value(probe_);
}

double Trainer::planAngle() const
{
    if (run_->level(0).role != LevelRole::TrackTheta)
        return std::numeric_limits<double>::quiet_NaN();
    return run_->planTarget(0);
}

double Trainer::plan(int k) const
{
    if (k >= run_->level(0).plans)
        return 0.0;
    return run_->level(1).action(k);
}

int Trainer::trialSteps(int i) const
{
    return run_->trialSteps()[static_cast<std::size_t>(i)];
}

int Trainer::trialPhase(int i) const
{
    return run_->trialPhases()[static_cast<std::size_t>(i)];
}

double Trainer::trialDiversity(int i) const
{
    const auto& d = run_->trialDiversities();
    return static_cast<std::size_t>(i) < d.size() ? d[static_cast<std::size_t>(i)]
                                                   : std::numeric_limits<double>::quiet_NaN();
}

double Trainer::trialDelta(int i, int k) const
{
    if (k >= plans())
        return std::numeric_limits<double>::quiet_NaN();
    return run_->trialDeltas()[static_cast<std::size_t>(i * plans() + k)];
}

nlohmann::json Trainer::saveState() const
{
    return run_->saveState();
}

void Trainer::restoreState(const nlohmann::json& j)
{
    run_->restoreState(j);
}

Evaluation Trainer::evaluate(int steps, std::uint64_t seed) const
{
    Rng rng(Rng::mix(seed, 6));
    const CartPoleState start = randomStart(config().start, rng);
    const PolicyRollout r = rollOutPolicy(*run_, start, steps, rng);
    Evaluation ev;
    ev.stepsBalanced = r.steps;
    ev.failed = r.failed;
    if (r.steps > 0) {
        ev.meanAbsX = r.sumAbsX / r.steps;
        ev.meanAbsThetaDeg = r.sumAbsThetaDeg / r.steps;
    }
    return ev;
}

ExperimentResult Trainer::result() const
{
    return run_->result();
}

} // namespace hbac
