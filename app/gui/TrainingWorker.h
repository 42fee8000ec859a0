#pragma once
// The training worker: a QObject living in its own QThread that owns the run (hbac::Trainer). It
// steps the run in chunks; commands from the GUI arrive as queued slot calls, so they are applied
// between chunks, at a step boundary. It never touches a widget: the GUI receives Snapshot
// values, at most about 60 per second.

#include "Snapshot.h"

#include "hbac/Config.hpp"
#include "hbac/Inspect.hpp"
#include "hbac/Trainer.hpp"

#include <QElapsedTimer>
#include <QObject>

#include <atomic>
#include <deque>
#include <memory>

class QTimer;

class TrainingWorker : public QObject {
    Q_OBJECT
public:
    explicit TrainingWorker(QObject* parent = nullptr);
    ~TrainingWorker() override;

    /// Steps run so far (safe to read from any thread).
    qint64 stepsDone() const { return steps_.load(); }

    /// A parameter of the running engine, as JSON text (call on the worker's thread, e.g. with
    /// a blocking queued invocation).
    Q_INVOKABLE QString engineParameter(const QString& key) const;

public slots:
    void load(const hbac::Config& config, quint64 seed);
    void start();
    void pause();
    void stepOnce();
    void stepTrial();
    void reset();
    /// Real-time playback at `factor` times the plant's own clock, or as fast as it goes.
    void setSpeed(double factor, bool maximum);
    void setParameter(const QString& key, const QString& value);
    void advancePhase();
    /// Stops the timer; called before the thread quits.
    void shutdown();
    /// Saves the agent atomically; answers with agentSaved.
    void saveAgent(const QString& path);
    /// saveAgent, returning the error (empty when saved); on the worker's thread.
    QString saveAgentNow(const QString& path);
    /// Replaces the run by a saved agent; answers with loaded, or agentRejected (the current
    /// run is then untouched).
    void loadAgent(const QString& path);
    /// Writes the per-trial metrics as CSV; answers with metricsExported.
    void exportMetrics(const QString& path);
    /// Looks inside one network of the run at its current state (see hbac::inspect): level is
    /// 1-based, kind "action", "model" or "critic", sliceAxes "theta-x" or "theta-theta_dot",
    /// gridSize the critic slice's points per axis (0: none). Answers with networkInspected,
    /// between two chunks of training; reads the run without changing it.
    void inspect(int level, const QString& kind, const QString& sliceAxes, int gridSize);

signals:
    void snapshotReady(const Snapshot& s);
    void parameterApplied(const QString& key, bool live, const QString& error);
    void runningChanged(bool running);
    void loaded(const hbac::Config& config, quint64 seed);
    /// The configuration the next reset will use, after an accepted edit.
    void configChanged(const hbac::Config& config);
    void agentSaved(const QString& path, const QString& error);
    void agentRejected(const QString& path, const QString& error);
    void metricsExported(const QString& path, const QString& error);
    /// The answer to inspect(); view.available is false (with the reason) for a network the run
    /// does not have.
    void networkInspected(const hbac::NetworkView& view);

private:
    void tick();
    void advance(qint64 steps, bool trace);
    /// Runs the rest of the model's pretraining (before a single step is shown).
    void finishPretraining();
    void recordTrace();
    void publish();
    void setRunning(bool on);

    std::unique_ptr<hbac::Trainer> trainer_;
    hbac::Config resetConfig_; ///< the configuration with every edit, for the next reset
    quint64 seed_ = 1;
    quint64 generation_ = 0;
    QTimer* timer_;
    QElapsedTimer clock_;
    QElapsedTimer sincePublish_;
    bool running_ = false;
    bool maximum_ = false;
    double speed_ = 1.0;
    double carry_ = 0.0; ///< fractional steps owed to real-time playback
    qint64 lastTickNs_ = 0;
    int sentTrials_ = 0;
    double lastForce_ = 0.0;
    std::atomic<qint64> steps_{0};
    // Steps/s over the last second.
    qint64 rateSteps_ = 0;
    qint64 rateStart_ = 0;
    double rate_ = 0.0;
    // Ring of recent steps for the traces.
    struct TracePoint {
        double t, p, r, theta, plan, planY;
    };
    std::deque<TracePoint> trace_;
};

Q_DECLARE_METATYPE(hbac::NetworkView)
