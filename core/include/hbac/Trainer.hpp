#pragma once
// One interactive run of any experiment (a Run: one level or a hierarchy), for a display or a
// command line that steps it and shows what it does.

#include "hbac/Config.hpp"
#include "hbac/Records.hpp"
#include "hbac/Run.hpp"

#include <nlohmann/json_fwd.hpp>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace hbac {

/// A frozen agent's run: how long it balanced, and how well.
struct Evaluation {
    int stepsBalanced = 0;
    bool failed = false;
    double meanAbsX = 0.0;        ///< [m]
    double meanAbsThetaDeg = 0.0; ///< [deg]
};

class Trainer {
public:
    /// `restoring`: the state will be overwritten from an agent file, so skip work that only
    /// a fresh start needs (the single-level model's pretraining).
    Trainer(const Config& config, std::uint64_t seed, bool restoring = false);

    const StepInfo& step();
    bool finished() const;
    /// Ends the current phase and starts the next (hierarchies only; false otherwise).
    bool advancePhase();
    /// See Run::setParameter.
    bool setParameter(const std::string& key, const std::string& value);

    const Config& config() const;
    std::uint64_t seed() const { return run_->seed(); }
    const CartPoleState& state() const;
    int levels() const;
    int plans() const; ///< plan components seen by level 1
    int phaseIndex() const;
    const std::vector<Phase>& phases() const;
    /// The role of each level, from 0 (with hierarchy.roles = auto, as the estimate set it).
    std::vector<LevelRole> roles() const;
    int trials() const;       ///< finished trials, all phases
    int stepInTrial() const;
    std::int64_t totalSteps() const;

    /// Level 1's critic prediction p at the current state (with its plan input).
    double criticValue();
    /// Level 1's last per-step reinforcement.
    double reinforcement() const { return lastReinforcement_; }
    /// The angle level 1 is asked to hold [rad] (explicit role), or NaN.
    double planAngle() const;
    /// Plan component k in force for level 1 (0 without a level above).
    double plan(int k) const;

    /// Per-trial records (index < trials()).
    int trialSteps(int i) const;
    int trialPhase(int i) const;
    double trialDelta(int i, int k) const; ///< NaN when not measured
    /// Response diversity at the end of trial i (plans > 1; NaN when not measured).
    double trialDiversity(int i) const;

    ExperimentResult result() const;

    /// The run itself (network inspection, policy evaluation).
    const Run& run() const { return *run_; }
    Run& run() { return *run_; }

    /// The run's whole state (the engine part of an agent file), and putting one back (of a
    /// trainer built from the same configuration and seed with `restoring`). restoreState throws
    /// StateError naming the field.
    nlohmann::json saveState() const;
    void restoreState(const nlohmann::json& j);

    /// The preset the run was started from, as its user named it (kept in agent files, so that a
    /// resumed run reports what the uninterrupted one would have); may be empty.
    const std::string& preset() const { return preset_; }
    void setPreset(std::string name) { preset_ = std::move(name); }

    /// Runs the agent as it is, frozen (no learning, no exploration noise, every level acting),
    /// from a start drawn with `seed`, for up to `steps` control steps. The training run itself
    /// (its state, counters and generators) is only read.
    Evaluation evaluate(int steps, std::uint64_t seed) const;

private:
    std::unique_ptr<Run> run_;
    std::string preset_;
    GaussianNet::Vector probe_;
    double lastReinforcement_ = 0.0;
};

} // namespace hbac
