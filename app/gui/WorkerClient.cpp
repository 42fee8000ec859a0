#include "WorkerClient.h"

WorkerClient::WorkerClient() : worker_(new TrainingWorker)
{
    worker_->moveToThread(&thread_);
    QObject::connect(&thread_, &QThread::finished, worker_, &QObject::deleteLater);
    thread_.setObjectName("training");
    thread_.start();
}

WorkerClient::~WorkerClient()
{
    stop();
}

void WorkerClient::stop()
{
    if (stopped_)
        return;
    if (thread_.isRunning())
        callNow(&TrainingWorker::shutdown);
    stopped_ = true; // a thread that ended by itself is stopped too: nothing would run a call
    thread_.quit();
    thread_.wait();
}
