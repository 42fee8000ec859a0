#pragma once
// The event log (its dock): what happened to the run, one line each, with the trial and step of
// the latest snapshot: opens, resets, phase changes, edits (old → new), saves, sweeps, errors. It
// takes each snapshot itself and logs the phases' starts and the run's end from them.

#include <QPlainTextEdit>
#include <QStringList>

struct Snapshot;

class EventLog : public QPlainTextEdit {
    Q_OBJECT
public:
    explicit EventLog(QWidget* parent = nullptr);

    /// "[trial T, step S] what", at the latest snapshot's trial and step.
    void log(const QString& what);
    /// Every line logged, the oldest first (the view keeps the last 10,000).
    const QStringList& events() const { return events_; }
    /// A new run (opened or reset) is shown from its first snapshot: its first phase and its end
    /// are logged again.
    void startRun();

    void showSnapshot(const Snapshot& s);

signals:
    /// The run's end has just been logged; `divergence` says why it diverged (empty otherwise).
    void runEnded(const QString& divergence);

private:
    QStringList events_;
    int trial_ = 1;
    long long step_ = 0;
    int loggedPhase_ = -1;
    bool loggedFinish_ = false;
};
