#pragma once
// The training worker seen from the GUI thread. The worker (TrainingWorker) lives on a thread of
// its own; call() runs one of its slots there, queued in the order of the calls, and returns at
// once; callNow() waits until it has run and gives its result. Both are typed: the arguments are
// checked against the slot's parameters at compile time; call() converts them to the slot's
// parameter types here and copies those to the other thread (callNow, which waits, passes them
// as they are). The worker's answers are its signals (worker()), delivered to GUI-thread
// receivers queued.

#include "TrainingWorker.h"

#include <QThread>

#include <optional>
#include <type_traits>
#include <utility>

class WorkerClient {
public:
    /// Makes the worker and starts its thread ("training").
    WorkerClient();
    WorkerClient(const WorkerClient&) = delete;
    WorkerClient& operator=(const WorkerClient&) = delete;
    /// stop()s the worker.
    ~WorkerClient();

    /// The worker, for connecting to its signals (and for tests to read it).
    TrainingWorker* worker() const { return worker_; }

    /// `(worker->*slot)(args...)` on the worker's thread, after every call made before it. Each
    /// argument is made a value of its parameter's type first (a `const char*` for a `const
    /// QString&` becomes a QString here, not on the other thread).
    template <class... P, class... A>
    void call(void (TrainingWorker::*slot)(P...), A&&... args)
    {
        post([slot, ... a = std::decay_t<P>(std::forward<A>(args))](TrainingWorker& w) { (w.*slot)(a...); },
             Qt::QueuedConnection);
    }

    /// The same, returning when it has run: whether it ran (false once stopped).
    template <class... P, class... A>
    bool callNow(void (TrainingWorker::*slot)(P...), A&&... args)
    {
        return post([&](TrainingWorker& w) { (w.*slot)(std::forward<A>(args)...); }, Qt::BlockingQueuedConnection);
    }

    /// The same for a slot with a result: the result, none once stopped (it did not run).
    template <class R, class... P, class... A>
        requires(!std::is_void_v<R>)
    std::optional<R> callNow(R (TrainingWorker::*slot)(P...), A&&... args)
    {
        std::optional<R> result;
        post([&](TrainingWorker& w) { result = (w.*slot)(std::forward<A>(args)...); }, Qt::BlockingQueuedConnection);
        return result;
    }

    /// Stops training and the thread, once; calls after it do nothing.
    void stop();
    bool stopped() const { return stopped_; }

private:
    /// Whether `f(worker)` was posted (not once stopped).
    template <class F>
    bool post(F f, Qt::ConnectionType type)
    {
        if (stopped_)
            return false;
        return QMetaObject::invokeMethod(worker_, [w = worker_, f = std::move(f)] { f(*w); }, type);
    }

    QThread thread_;
    TrainingWorker* worker_;
    bool stopped_ = false;
};
