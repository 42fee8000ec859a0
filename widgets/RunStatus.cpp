#include "RunStatus.h"

#include "Snapshot.h"

#include <QLabel>
#include <QStatusBar>

RunStatus::RunStatus(QStatusBar* bar)
    : QObject(bar)
{
    state_ = new QLabel(bar);
    state_->setObjectName("runState");
    phase_ = new QLabel(bar);
    trial_ = new QLabel(bar);
    trial_->setObjectName("statusTrial");
    step_ = new QLabel(bar);
    rate_ = new QLabel(bar);
    for (auto* l : {state_, phase_, trial_, step_, rate_})
        bar->addPermanentWidget(l);
}

void RunStatus::showSnapshot(const Snapshot& s)
{
    phase_->setText(tr("phase %1").arg(s.phaseName()));
    trial_->setText(tr("trial %1").arg(s.trialShown()));
    if (s.pretrainingLeft > 0)
        step_->setText(tr("model pretraining: %L1 steps left").arg(s.pretrainingLeft));
    else
        step_->setText(tr("step %1 (total %2)").arg(s.stepInTrial).arg(s.totalSteps));
    rate_->setText(tr("%1 steps/s").arg(s.stepsPerSecond, 0, 'f', 0));
    // What the run is doing, always in words.
    QString state;
    if (s.running)
        state = tr("Running");
    else if (s.finished && s.success)
        state = tr("Finished: success in trial %1").arg(s.trials);
    else if (s.finished && !s.divergence.isEmpty())
        state = tr("Diverged: %1").arg(s.divergence);
    else if (s.finished)
        state = tr("Finished: no success, %1 reached (%2 trials)").arg(s.endedBy).arg(s.trials);
    else
        state = s.totalSteps == 0 && s.trials == 0 ? tr("Paused (not started)") : tr("Paused");
    state_->setText("<b>" + state.toHtmlEscaped() + "</b>");
}
