#include "WorkerClient.h"

WorkerClient::WorkerClient(QObject* parent) : QObject(parent), worker_(new TrainingWorker)
{
    worker_->moveToThread(&thread_);
    connect(&thread_, &QThread::finished, worker_, &QObject::deleteLater);
    thread_.setObjectName("training");
    thread_.start();
}

WorkerClient::~WorkerClient()
{
    stop();
}

void WorkerClient::stop()
{
    if (stopped_ || !thread_.isRunning())
        return;
    callNow(&TrainingWorker::shutdown);
    stopped_ = true;
    thread_.quit();
    thread_.wait();
}
