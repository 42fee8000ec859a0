#include "TrainingPlots.h"

#include <qcustomplot.h>

#include <QCheckBox>
#include <QGridLayout>
#include <QTimer>
#include <QVBoxLayout>

#include <cmath>

namespace {
constexpr int kBin = 50;
const QColor kColors[] = {QColor(31, 119, 180), QColor(214, 39, 40), QColor(44, 160, 44),
                          QColor(148, 103, 189), QColor(255, 127, 14), QColor(140, 86, 75),
                          QColor(227, 119, 194), QColor(127, 127, 127)};
} // namespace

TrainingPlots::TrainingPlots(QWidget* parent)
    : QWidget(parent)
    , replotTimer_(new QTimer(this))
{
    replotTimer_->setSingleShot(true);
    replotTimer_->setInterval(40);
    connect(replotTimer_, &QTimer::timeout, this, &TrainingPlots::replotNow);
    steps_ = makePlot(tr("Steps per trial"));
    steps_->xAxis->setLabel(tr("trial"));
    steps_->yAxis->setLabel(tr("steps per trial [control steps]"));
    delta_ = makePlot(tr("Response induction δ_i (Fig. 5)"));
    delta_->xAxis->setLabel(tr("trial"));
    delta_->yAxis->setLabel(tr("mean |δ_i| = |∂p/∂Y_i| per trial"));
    value_ = makePlot(tr("Critic and reinforcement, recent steps"));
    value_->xAxis->setLabel(tr("simulated time [s]"));
    value_->yAxis->setLabel(tr("critic prediction p [cost]"));
    value_->yAxis2->setVisible(true);
    value_->yAxis2->setLabel(tr("reinforcement r [cost per step]"));
    angle_ = makePlot(tr("Pole angle and plan, recent steps"));
    angle_->xAxis->setLabel(tr("simulated time [s]"));
    angle_->yAxis->setLabel(tr("angle [deg]"));

    auto* g = value_->addGraph(value_->xAxis, value_->yAxis);
    g->setName(tr("p (critic)"));
    g->setPen(QPen(kColors[0], 1.5));
    g = value_->addGraph(value_->xAxis, value_->yAxis2);
    g->setName(tr("r (reinforcement)"));
    g->setPen(QPen(kColors[1], 1.5));
    g = angle_->addGraph();
    g->setName(tr("θ"));
    g->setPen(QPen(kColors[4], 1.5));
    g = angle_->addGraph();
    g->setName(tr("θ asked for by the plan"));
    g->setPen(QPen(kColors[2], 1.5, Qt::DashLine));
    g = angle_->addGraph(angle_->xAxis, angle_->yAxis2);
    g->setName(tr("plan Y_1"));
    g->setPen(QPen(kColors[3], 1.2));
    angle_->yAxis2->setLabel(tr("plan Y_1"));
    angle_->yAxis2->setRange(-1.05, 1.05);
    for (auto* p : {value_, angle_})
        p->legend->setVisible(true);

    log_ = new QCheckBox(tr("Log scale for steps per trial"), this);
    log_->setChecked(true);
    log_->setToolTip(tr("Show steps per trial on a logarithmic axis"));
    connect(log_, &QCheckBox::toggled, this, &TrainingPlots::setLogSteps);

    auto* grid = new QGridLayout;
    grid->addWidget(steps_, 0, 0);
    grid->addWidget(delta_, 0, 1);
    grid->addWidget(value_, 1, 0);
    grid->addWidget(angle_, 1, 1);
    auto* v = new QVBoxLayout(this);
    v->setContentsMargins(2, 2, 2, 2);
    v->addLayout(grid, 1);
    v->addWidget(log_);
    reset(0);
    setLogSteps(true);
}

QCustomPlot* TrainingPlots::makePlot(const QString& title)
{
    auto* p = new QCustomPlot(this);
    p->setMinimumSize(260, 170);
    p->plotLayout()->insertRow(0);
    auto* t = new QCPTextElement(p, title, QFont(font().family(), font().pointSize(), QFont::Bold));
    p->plotLayout()->addElement(0, 0, t);
    p->setInteractions(QCP::iRangeDrag | QCP::iRangeZoom);
    p->setNoAntialiasingOnDrag(true);
    p->setToolTip(tr("Drag to pan, wheel to zoom, double-click to follow the data again"));
    if (title.startsWith(tr("Steps")) || title.startsWith(tr("Response"))) {
        connect(p, &QCustomPlot::mousePress, this, [this] { follow_ = false; });
        connect(p, &QCustomPlot::mouseWheel, this, [this] { follow_ = false; });
        connect(p, &QCustomPlot::mouseDoubleClick, this, [this] {
            follow_ = true;
            addTrials({}, {}, {});
            steps_->xAxis->setRange(0, maxTrial_ * 1.02 + 1);
            steps_->yAxis->setRange(log_->isChecked() ? 1 : 0, maxSteps_ * 1.1);
            delta_->xAxis->setRange(0, maxTrial_ * 1.02 + 1);
            delta_->yAxis->setRange(0, maxDelta_ * 1.1);
            trialsChanged_ = true;
            replot();
        });
    }
    return p;
}

void TrainingPlots::reset(int plans)
{
    steps_->clearGraphs();
    stepsEach_ = steps_->addGraph();
    stepsEach_->setName(tr("each trial"));
    stepsEach_->setLineStyle(QCPGraph::lsNone);
    stepsEach_->setScatterStyle(QCPScatterStyle(QCPScatterStyle::ssDisc, QColor(31, 119, 180, 110), 3));
    stepsEach_->setAdaptiveSampling(true);
    stepsBins_ = steps_->addGraph();
    stepsBins_->setName(tr("mean of 50 trials"));
    stepsBins_->setPen(QPen(QColor(214, 39, 40), 2));
    steps_->legend->setVisible(true);
    steps_->legend->setBrush(QColor(255, 255, 255, 200));

    delta_->clearGraphs();
    deltaGraphs_.clear();
    for (int k = 0; k < plans; ++k) {
        auto* g = delta_->addGraph();
        g->setName(tr("δ_%1 (plan component %2)").arg(4 + k + 1).arg(k + 1));
        g->setPen(QPen(kColors[k % 8], 1.2));
        g->setLineStyle(QCPGraph::lsLine);
        g->setAdaptiveSampling(true);
        deltaGraphs_.push_back(g);
    }
    delta_->legend->setVisible(plans > 0);
    for (int i = 0; i < value_->graphCount(); ++i)
        value_->graph(i)->data()->clear();
    for (int i = 0; i < angle_->graphCount(); ++i)
        angle_->graph(i)->data()->clear();
    angle_->yAxis2->setVisible(false);
    follow_ = true;
    maxSteps_ = 10.0;
    maxTrial_ = 10.0;
    maxDelta_ = 1e-3;
    binCount_ = 0;
    binSum_ = 0.0;
    trialsChanged_ = tracesChanged_ = true;
    steps_->xAxis->setRange(0, maxTrial_);
    steps_->yAxis->setRange(log_->isChecked() ? 1 : 0, maxSteps_);
    delta_->xAxis->setRange(0, maxTrial_);
    delta_->yAxis->setRange(0, 0.1);
    replot();
}

void TrainingPlots::flushBin(bool partial)
{
    if (binCount_ == 0 || (!partial && binCount_ < kBin))
        return;
    stepsBins_->addData(binLast_ - (binCount_ - 1) / 2.0, binSum_ / binCount_);
    binCount_ = 0;
    binSum_ = 0.0;
}

void TrainingPlots::addTrials(const QVector<double>& trial, const QVector<double>& steps,
                              const QVector<QVector<double>>& deltas)
{
    if (trial.isEmpty())
        return;
    trialsChanged_ = true;
    stepsEach_->addData(trial, steps, true);
    for (int i = 0; i < trial.size(); ++i) {
        maxSteps_ = std::max(maxSteps_, steps[i]);
        binSum_ += steps[i];
        binLast_ = trial[i];
        if (++binCount_ == kBin)
            flushBin(false);
    }
    maxTrial_ = std::max(maxTrial_, trial.last());
    for (int k = 0; k < deltas.size() && k < deltaGraphs_.size(); ++k) {
        QVector<double> x, y;
        for (int i = 0; i < trial.size() && i < deltas[k].size(); ++i)
            if (!std::isnan(deltas[k][i])) {
                x.push_back(trial[i]);
                y.push_back(deltas[k][i]);
                maxDelta_ = std::max(maxDelta_, deltas[k][i]);
            }
        deltaGraphs_[k]->addData(x, y, true);
    }
    // Follow the data unless the user has zoomed in.
    if (!follow_)
        return;
    steps_->xAxis->setRange(0, maxTrial_ * 1.02 + 1);
    steps_->yAxis->setRange(log_->isChecked() ? 1 : 0, maxSteps_ * 1.1);
    delta_->xAxis->setRange(0, maxTrial_ * 1.02 + 1);
    delta_->yAxis->setRange(0, maxDelta_ * 1.1);
}

void TrainingPlots::setTraces(const QVector<double>& t, const QVector<double>& p,
                              const QVector<double>& r, const QVector<double>& theta,
                              const QVector<double>& plan, const QVector<double>& planY)
{
    tracesChanged_ = true;
    value_->graph(0)->setData(t, p, true);
    value_->graph(1)->setData(t, r, true);
    angle_->graph(0)->setData(t, theta, true);
    QVector<double> pt, pv;
    for (int i = 0; i < t.size() && i < plan.size(); ++i)
        if (!std::isnan(plan[i])) {
            pt.push_back(t[i]);
            pv.push_back(plan[i]);
        }
    angle_->graph(1)->setData(pt, pv, true);
    angle_->graph(2)->setData(planY.isEmpty() ? QVector<double>() : t, planY, true);
    angle_->yAxis2->setVisible(!planY.isEmpty());
    if (!t.isEmpty()) {
        value_->xAxis->setRange(t.first(), std::max(t.last(), t.first() + 0.1));
        angle_->xAxis->setRange(t.first(), std::max(t.last(), t.first() + 0.1));
        value_->graph(0)->rescaleValueAxis(false, true);
        value_->graph(1)->rescaleValueAxis(false, true);
        angle_->yAxis->setRange(-13, 13);
    }
}

void TrainingPlots::setLogSteps(bool on)
{
    trialsChanged_ = true;
    if (log_->isChecked() != on)
        log_->setChecked(on);
    steps_->yAxis->setScaleType(on ? QCPAxis::stLogarithmic : QCPAxis::stLinear);
    if (on) {
        steps_->yAxis->setTicker(QSharedPointer<QCPAxisTickerLog>(new QCPAxisTickerLog));
        steps_->yAxis->setRange(1, maxSteps_ * 1.1);
    } else {
        steps_->yAxis->setTicker(QSharedPointer<QCPAxisTicker>(new QCPAxisTicker));
        steps_->yAxis->setRange(0, maxSteps_ * 1.1);
    }
    replot();
}

void TrainingPlots::replot()
{
    if (!replotTimer_->isActive())
        replotTimer_->start();
}

void TrainingPlots::replotNow()
{
    if (trialsChanged_) {
        steps_->replot(QCustomPlot::rpQueuedReplot);
        delta_->replot(QCustomPlot::rpQueuedReplot);
    }
    if (tracesChanged_) {
        value_->replot(QCustomPlot::rpQueuedReplot);
        angle_->replot(QCustomPlot::rpQueuedReplot);
    }
    trialsChanged_ = tracesChanged_ = false;
}

int TrainingPlots::trialPoints() const
{
    return stepsEach_ ? stepsEach_->dataCount() : 0;
}
