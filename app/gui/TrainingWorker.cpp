#include "PhaseWording.h"
#include "TrainingWorker.h"

#include "hbac/AgentFile.hpp"
#include "hbac/Files.hpp"

#include <nlohmann/json.hpp>

#include <QTimer>

#include <algorithm>
#include <cmath>

namespace {
constexpr int kTraceWindow = 400;       ///< recent steps shown in the per-step traces
constexpr qint64 kChunkNs = 8'000'000;  ///< work per timer tick at maximum speed
constexpr qint64 kPublishNs = 16'000'000; ///< at most ~60 snapshots per second
constexpr double kDeg = 180.0 / 3.14159265358979323846;
} // namespace

TrainingWorker::TrainingWorker(QObject* parent)
    : QObject(parent)
    , timer_(new QTimer(this))
{
    qRegisterMetaType<hbac::NetworkView>("hbac::NetworkView");
    connect(timer_, &QTimer::timeout, this, &TrainingWorker::tick);
    clock_.start();
    sincePublish_.start();
}

TrainingWorker::~TrainingWorker() = default;

void TrainingWorker::load(const hbac::Config& config, quint64 seed)
{
    setRunning(false);
    resetConfig_ = config;
    seed_ = seed;
    trainer_ = std::make_unique<hbac::Trainer>(config, seed);
    ++generation_;
    sentTrials_ = 0;
    steps_ = 0;
    trace_.clear();
    rate_ = 0.0;
    lastForce_ = 0.0; // a new run has pushed nothing yet

    emit loaded(config, seed);
    publish();
}

void TrainingWorker::reset()
{
    load(resetConfig_, seed_);
}

void TrainingWorker::saveAgent(const QString& path)
{
    saveAgentNow(path);
}

QString TrainingWorker::saveAgentNow(const QString& path)
{
    if (!trainer_)
        return tr("there is no agent to save");
    QString error;
    try {
        hbac::saveAgent(*trainer_, path.toStdString());
    } catch (const std::exception& e) {
        error = QString::fromUtf8(e.what());
    }
    emit agentSaved(path, error);
    return error;
}

void TrainingWorker::loadAgent(const QString& path)
{
    std::unique_ptr<hbac::Trainer> t;
    try {
        t = hbac::loadAgent(path.toStdString());
    } catch (const std::exception& e) {
        emit agentRejected(path, QString::fromUtf8(e.what()));
        return;
    }
    setRunning(false);
    trainer_ = std::move(t);
    resetConfig_ = trainer_->config();
    seed_ = trainer_->seed();
    ++generation_;
    sentTrials_ = 0;
    steps_ = trainer_->totalSteps();
    trace_.clear();
    rate_ = 0.0;
    lastForce_ = 0.0; // the file holds no force: nothing is shown pushing until it runs

    emit loaded(resetConfig_, seed_);
    publish();
}

void TrainingWorker::exportMetrics(const QString& path)
{
    if (!trainer_)
        return;
    try {
        hbac::writeFile(path.toStdString(), hbac::metricsCsv(trainer_->result()));
        emit metricsExported(path, QString());
    } catch (const std::exception& e) {
        emit metricsExported(path, QString::fromUtf8(e.what()));
    }
}

void TrainingWorker::inspect(int level, const QString& kind, const QString& sliceAxes, int gridSize)
{
    hbac::InspectRequest r;
    r.level = level;
    const auto k = hbac::networkKindFromString(kind.toStdString());
    const auto axes = hbac::sliceAxesFromString(sliceAxes.toStdString());
    r.kind = k.value_or(hbac::NetworkKind::Critic);
    r.axes = axes.value_or(hbac::SliceAxes::ThetaX);
    r.grid = std::clamp(gridSize, 0, 200);
    hbac::NetworkView v;
    if (!trainer_) {
        v.level = level;
        v.kind = r.kind;
        v.unavailable = "No run is loaded.";
    } else if (!k) {
        v.level = level;
        v.unavailable = "Unknown network \"" + kind.toStdString() + "\" (action, model or critic).";
    } else {
        // A few microseconds for a network, about 0.15 ms (Indirect) to 0.3 ms (Direct) with a
        // 41 x 41 critic slice: cheap enough to answer several times a second between chunks of
        // training at full speed.
        v = hbac::inspect(*trainer_, r);
    }
    emit networkInspected(v);
}

void TrainingWorker::setRunning(bool on)
{
    if (running_ == on)
        return;
    running_ = on;
    if (on) {
        lastTickNs_ = clock_.nsecsElapsed();
        rateStart_ = lastTickNs_;
        rateSteps_ = 0;
        carry_ = 0.0;
        timer_->start(maximum_ ? 0 : 16);
    } else {
        timer_->stop();
    }
    emit runningChanged(on);
}

void TrainingWorker::start()
{
    if (trainer_ && !trainer_->finished())
        setRunning(true);
    publish();
}

void TrainingWorker::pause()
{
    setRunning(false);
    publish();
}

void TrainingWorker::stepOnce()
{
    setRunning(false);
    finishPretraining();
    advance(1, true);
    publish();
}

void TrainingWorker::stepTrial()
{
    setRunning(false);
    if (!trainer_)
        return;
    finishPretraining();
    const int trials = trainer_->trials();
    while (!trainer_->finished() && trainer_->trials() == trials)
        advance(1, true);
    publish();
}

void TrainingWorker::setSpeed(double factor, bool maximum)
{
    speed_ = std::clamp(factor, 0.1, 4.0);
    maximum_ = maximum;
    carry_ = 0.0;
    lastTickNs_ = clock_.nsecsElapsed();
    if (running_)
        timer_->start(maximum_ ? 0 : 16);
}

void TrainingWorker::setParameter(const QString& key, const QString& value)
{
    if (!trainer_)
        return;
    try {
        hbac::setParameter(resetConfig_, key.toStdString(), value.toStdString());
        const bool live = trainer_->setParameter(key.toStdString(), value.toStdString());
        emit configChanged(resetConfig_);
        emit parameterApplied(key, live, QString());
    } catch (const std::exception& e) {
        emit parameterApplied(key, false, QString::fromUtf8(e.what()));
    }
    publish();
}

QString TrainingWorker::engineParameter(const QString& key) const
{
    if (!trainer_)
        return {};
    const hbac::ParamInfo* p = hbac::findParameter(key.toStdString());
    return p ? QString::fromStdString(p->get(trainer_->config()).dump()) : QString();
}

void TrainingWorker::advancePhase()
{
    if (trainer_)
        trainer_->advancePhase();
    publish();
}

void TrainingWorker::shutdown()
{
    setRunning(false);
}

void TrainingWorker::advance(qint64 steps, bool trace)
{
    if (!trainer_)
        return;
    for (qint64 i = 0; i < steps && !trainer_->finished(); ++i) {
        const hbac::StepInfo& info = trainer_->step();
        lastForce_ = info.force;
        if (trace)
            recordTrace();
    }
    steps_ = trainer_->totalSteps();
}

void TrainingWorker::finishPretraining()
{
    if (!trainer_)
        return;
    while (trainer_->run().pretrainingLeft() > 0)
        trainer_->step();
}

void TrainingWorker::recordTrace()
{
    const double tau = 1.0 / trainer_->config().plant.servo_rate_hz;
    const double angle = trainer_->planAngle();
    trace_.push_back(TracePoint{static_cast<double>(trainer_->totalSteps()) * tau,
                                trainer_->criticValue(), trainer_->reinforcement(),
                                trainer_->state().theta * kDeg,
                                std::isnan(angle) ? angle : angle * kDeg, trainer_->plan(0)});
    while (trace_.size() > static_cast<std::size_t>(kTraceWindow))
        trace_.pop_front();
}

void TrainingWorker::tick()
{
    if (!trainer_ || trainer_->finished()) {
        setRunning(false);
        publish();
        return;
    }
    const qint64 now = clock_.nsecsElapsed();
    if (trainer_->run().pretrainingLeft() > 0) {
        // The model's pretraining is not the run's plant time: it goes at full speed whatever
        // the playback speed, a chunk of time per tick so that the window stays responsive.
        while (clock_.nsecsElapsed() - now < kChunkNs && trainer_->run().pretrainingLeft() > 0)
            advance(std::min<qint64>(512, trainer_->run().pretrainingLeft()), false);
        lastTickNs_ = clock_.nsecsElapsed();
        carry_ = 0.0;
        if (sincePublish_.nsecsElapsed() >= kPublishNs || trainer_->run().pretrainingLeft() == 0)
            publish();
        return;
    }
    const qint64 before = trainer_->totalSteps();
    if (maximum_) {
        // Untraced steps for one chunk of time, then a traced window for the display.
        while (clock_.nsecsElapsed() - now < kChunkNs && !trainer_->finished())
            advance(512, false);
        if (sincePublish_.nsecsElapsed() >= kPublishNs)
            advance(kTraceWindow, true);
    } else {
        const double tau = 1.0 / trainer_->config().plant.servo_rate_hz;
        carry_ += speed_ * static_cast<double>(now - lastTickNs_) * 1e-9 / tau;
        const auto n = static_cast<qint64>(carry_);
        carry_ -= static_cast<double>(n);
        advance(std::min<qint64>(n, 10000), true);
    }
    lastTickNs_ = now;
    rateSteps_ += trainer_->totalSteps() - before;
    const qint64 span = clock_.nsecsElapsed() - rateStart_;
    if (span > 250'000'000) {
        rate_ = static_cast<double>(rateSteps_) / (static_cast<double>(span) * 1e-9);
        rateSteps_ = 0;
        rateStart_ = clock_.nsecsElapsed();
    }
    if (trainer_->finished())
        setRunning(false);
    if (sincePublish_.nsecsElapsed() >= kPublishNs || !running_)
        publish();
}

void TrainingWorker::publish()
{
    if (!trainer_)
        return;
    sincePublish_.restart();
    Snapshot s;
    s.generation = generation_;
    s.state = trainer_->state();
    s.force = lastForce_;
    s.planAngle = trainer_->planAngle();
    s.plans = trainer_->plans();
    s.phaseIndex = trainer_->phaseIndex();
    s.phases = trainer_->phases();
    const std::vector<hbac::LevelRole> roles = trainer_->roles();
    for (const hbac::Phase& p : s.phases) {
        s.phaseDescriptions << phaseDescription(trainer_->config(), roles, p);
        s.phaseCriteria << phaseCriterion(trainer_->config(), static_cast<int>(roles.size()), p);
    }
    s.automatic = trainer_->config().phases.switching == hbac::PhaseSwitching::Auto;
    s.hierarchical = trainer_->levels() > 1;
    s.trials = trainer_->trials();
    s.stepInTrial = trainer_->stepInTrial();
    s.totalSteps = trainer_->totalSteps();
    s.pretrainingLeft = trainer_->run().pretrainingLeft();
    s.stepsPerSecond = running_ ? rate_ : 0.0;
    s.running = running_;
    s.finished = trainer_->finished();
    if (s.finished) {
        const hbac::ExperimentResult r = trainer_->result();
        s.success = r.success;
        s.endedBy = QString::fromStdString(r.endedBy());
        if (r.diverged)
            s.divergence = QObject::tr("%1 not finite at step %L2")
                               .arg(QString::fromStdString(r.diverged->what))
                               .arg(r.diverged->step);
    }
    s.firstTrial = sentTrials_;
    const int n = trainer_->trials();
    s.trialSteps.reserve(n - sentTrials_);
    s.trialDeltas.resize(s.plans);
    for (int i = sentTrials_; i < n; ++i) {
        s.trialSteps.push_back(trainer_->trialSteps(i));
        for (int k = 0; k < s.plans; ++k)
            s.trialDeltas[k].push_back(trainer_->trialDelta(i, k));
        if (s.plans > 1)
            s.trialDiversity.push_back(trainer_->trialDiversity(i));
    }
    sentTrials_ = n;
    for (const auto& p : trace_) {
        s.t.push_back(p.t);
        s.p.push_back(p.p);
        s.r.push_back(p.r);
        s.theta.push_back(p.theta);
        s.plan.push_back(p.plan);
        s.planY.push_back(p.planY);
    }
    emit snapshotReady(s);
}
