#pragma once
// The run in the status bar: what it is doing in words (Running, Paused, Finished: ..., Diverged:
// ...), its phase, trial, step and speed. It takes each snapshot itself.

#include <QObject>

struct Snapshot;
class QLabel;
class QStatusBar;

class RunStatus : public QObject {
    Q_OBJECT
public:
    /// Adds its fields to `bar`, as permanent widgets, the run's state first.
    explicit RunStatus(QStatusBar* bar);

    void showSnapshot(const Snapshot& s);

private:
    QLabel* state_ = nullptr; ///< Running, Paused or Finished, always
    QLabel* phase_ = nullptr;
    QLabel* trial_ = nullptr;
    QLabel* step_ = nullptr;
    QLabel* rate_ = nullptr;
};
