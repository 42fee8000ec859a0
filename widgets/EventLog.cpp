#include "EventLog.h"

#include "Snapshot.h"

EventLog::EventLog(QWidget* parent) : QPlainTextEdit(parent)
{
    setObjectName("eventLog");
    setReadOnly(true);
    setMaximumBlockCount(10000);
}

void EventLog::log(const QString& what)
{
    const QString line = tr("[trial %1, step %2] %3").arg(trial_).arg(step_).arg(what);
    events_ << line;
    appendPlainText(line);
}

void EventLog::startRun()
{
    loggedPhase_ = -1;
    loggedFinish_ = false;
}

void EventLog::showSnapshot(const Snapshot& s)
{
    trial_ = s.trialShown();
    step_ = s.totalSteps;
    if (s.phaseIndex != loggedPhase_ && s.phaseIndex >= 0 && static_cast<std::size_t>(s.phaseIndex) < s.phases.size()) {
        // A single level's one phase is not news; a hierarchy's first is.
        if (loggedPhase_ >= 0 || s.phases.size() > 1)
            log(tr("phase %1 started").arg(s.phaseName()));
        loggedPhase_ = s.phaseIndex;
    }
    if (s.finished && !loggedFinish_) {
        loggedFinish_ = true;
        if (!s.divergence.isEmpty())
            log(tr("diverged: %1").arg(s.divergence));
        else
            log(s.success ? tr("finished: success") : tr("finished: no success (%1)").arg(s.endedBy));
        emit runEnded(s.divergence);
    }
}
