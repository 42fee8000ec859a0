#pragma once
// What the training worker publishes to the GUI, at a bounded rate: the latest plant state, the
// trials finished since the last snapshot, and the recent per-step traces. Each dock that shows
// the run takes it itself (showSnapshot), from the window's snapshotArrived.

#include "hbac/CartPole.hpp"
#include "hbac/Trainer.hpp"

#include <QMetaType>
#include <QString>
#include <QStringList>
#include <QVector>

#include <vector>

struct Snapshot {
    quint64 generation = 0; ///< changes on every reset or load: the receiver starts afresh
    hbac::CartPoleState state;
    double force = 0.0;
    double planAngle = 0.0; ///< rad, NaN without an explicit role
    int plans = 0;
    int phaseIndex = 0;
    std::vector<hbac::Phase> phases;
    QStringList phaseDescriptions; ///< per phase: what learns in it (PhaseWording)
    QStringList phaseCriteria;     ///< per phase: what ends it
    bool automatic = true;
    bool hierarchical = false;
    int trials = 0;
    int stepInTrial = 0;
    qint64 totalSteps = 0;
    qint64 pretrainingLeft = 0; ///< steps of the model's pretraining still to run (one level)
    double stepsPerSecond = 0.0;
    bool running = false;
    bool finished = false;
    bool success = false;
    QString endedBy;    ///< a finished run's: "success", "trial limit", "step limit", "diverged", ...
    QString divergence; ///< endedBy "diverged": what was not finite, and at which step
    // Trials [firstTrial, firstTrial + trialSteps.size()) finished since the last snapshot.
    int firstTrial = 0;
    QVector<double> trialSteps;
    QVector<QVector<double>> trialDeltas; ///< [component][trial]
    QVector<double> trialDiversity;       ///< plans > 1: response diversity per trial
    // Recent steps: simulated time [s], critic p, reinforcement r, theta [deg], the angle the
    // plan asks for [deg] (NaN without an explicit role), and plan component Y_1.
    QVector<double> t, p, r, theta, plan, planY;

    /// The one trial figure every part of the window shows (view, status bar, event log,
    /// prompts, suggested file names): the trial under way, 1-based; a finished run's last trial.
    int trialShown() const { return trials + (finished ? 0 : 1); }
    /// The name of the phase under way ("learning", "I", ...); empty before the first snapshot.
    QString phaseName() const
    {
        return phases.empty() ? QString() : QString::fromStdString(phases[static_cast<std::size_t>(phaseIndex)].name);
    }
};

Q_DECLARE_METATYPE(Snapshot)
