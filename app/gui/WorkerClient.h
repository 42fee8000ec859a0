#pragma once
// The training worker seen from the GUI thread. The worker (TrainingWorker) lives on a thread of
// its own; call() runs one of its slots there, queued in the order of the calls, and returns at
// once; callNow() waits until it has run and gives its result. Both are typed: the arguments are
// checked against the slot's parameters at compile time and copied for the other thread. The
// worker's answers are its signals (worker()), delivered to GUI-thread receivers queued.

#include "TrainingWorker.h"

#include <QObject>
#include <QThread>

#include <type_traits>
#include <utility>

class WorkerClient : public QObject {
    Q_OBJECT
public:
    /// Makes the worker and starts its thread ("training").
    explicit WorkerClient(QObject* parent = nullptr);
    /// stop()s the worker.
    ~WorkerClient() override;

    /// The worker, for connecting to its signals (and for tests to read it).
    TrainingWorker* worker() const { return worker_; }

    /// `(worker->*slot)(args...)` on the worker's thread, after every call made before it.
    template <class... P, class... A>
    void call(void (TrainingWorker::*slot)(P...), A&&... args)
    {
        post([slot, ... a = std::decay_t<A>(std::forward<A>(args))](TrainingWorker& w) { (w.*slot)(a...); },
             Qt::QueuedConnection);
    }

    /// The same, returning when it has run, with its result (R{} once stopped).
    template <class R, class... P, class... A>
    R callNow(R (TrainingWorker::*slot)(P...), A&&... args)
    {
        if constexpr (std::is_void_v<R>) {
            post([&](TrainingWorker& w) { (w.*slot)(std::forward<A>(args)...); }, Qt::BlockingQueuedConnection);
        } else {
            R result{};
            post([&](TrainingWorker& w) { result = (w.*slot)(std::forward<A>(args)...); },
                 Qt::BlockingQueuedConnection);
            return result;
        }
    }

    /// Stops training and the thread, once; calls after it do nothing.
    void stop();
    bool stopped() const { return stopped_; }

private:
    template <class F>
    void post(F f, Qt::ConnectionType type)
    {
        if (stopped_)
            return;
        QMetaObject::invokeMethod(worker_, [w = worker_, f = std::move(f)] { f(*w); }, type);
    }

    QThread thread_;
    TrainingWorker* worker_;
    bool stopped_ = false;
};
