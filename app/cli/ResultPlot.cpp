#include "ResultPlot.h"

#include "StudyChart.h"
#include "TrainingPlots.h"

#include <nlohmann/json.hpp>

#include <QApplication>
#include <qcustomplot.h>
#include <QDir>
#include <QFileInfo>

#include <algorithm>
#include <cmath>
#include <memory>

namespace {
/// The offscreen platform when there is no display, and an application for the plot widgets.
std::unique_ptr<QApplication> ensureApplication()
{
    if (qEnvironmentVariableIsEmpty("DISPLAY") && qEnvironmentVariableIsEmpty("WAYLAND_DISPLAY")
        && qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM"))
        qputenv("QT_QPA_PLATFORM", "offscreen");
    std::unique_ptr<QApplication> app;
    if (!QApplication::instance()) {
        static int argc = 1;
        static char name[] = "hbac-cli";
        static char* argv[] = {name, nullptr};
        app = std::make_unique<QApplication>(argc, argv);
    }
    return app;
}
} // namespace

std::string plotResult(const hbac::ExperimentResult& r, const std::string& path, int width, int height)
{
    const auto app = ensureApplication();
    TrainingPlots plots;
    plots.reset(r.plans);
    const int n = static_cast<int>(r.trialSteps.size());
    QVector<double> trial(n), steps(n);
    QVector<QVector<double>> deltas(r.plans, QVector<double>(n));
    for (int i = 0; i < n; ++i) {
        trial[i] = i + 1;
        steps[i] = r.trialSteps[static_cast<std::size_t>(i)];
        for (int k = 0; k < r.plans; ++k)
            deltas[k][i] = r.trialDelta[static_cast<std::size_t>(i * r.plans + k)];
    }
    plots.addTrials(trial, steps, deltas);
    const QString file = QString::fromStdString(path);
    QString error;
    if (!TrainingPlots::exportPlot(plots.stepsPlot(), file, width, height, &error))
        return error.toStdString();
    if (r.plans > 0) {
        const QFileInfo fi(file);
        const QString deltaFile = fi.dir().filePath(fi.completeBaseName() + "-delta." + fi.suffix());
        if (!TrainingPlots::exportPlot(plots.deltaPlot(), deltaFile, width, height, &error))
            return error.toStdString();
    }
    return {};
}

std::string plotFigure5(const std::vector<Figure5Series>& series, double k1, int bin, const std::string& title,
                        const std::string& path, int width, int height)
{
    const auto app = ensureApplication();
    QCustomPlot plot;
    plot.plotLayout()->insertRow(0);
    auto* heading = new QCPTextElement(&plot, QString::fromStdString(title), QFont("DejaVu Sans", 11, QFont::Bold));
    plot.plotLayout()->addElement(0, 0, heading);
    QCPAxisRect* top = plot.axisRect(0);
    auto* bottom = new QCPAxisRect(&plot);
    plot.plotLayout()->addElement(2, 0, bottom);
    // The two panels share the trial axis and the left margin.
    auto* margins = new QCPMarginGroup(&plot);
    top->setMarginGroup(QCP::msLeft | QCP::msRight, margins);
    bottom->setMarginGroup(QCP::msLeft | QCP::msRight, margins);
    const QList<QColor> colours{QColor(0, 114, 178), QColor(213, 94, 0), QColor(0, 158, 115), QColor(204, 121, 167),
                                QColor(230, 159, 0), QColor(86, 180, 233)};
    double lastTrial = 1.0, maxDelta = 1.5 * k1, maxSteps = 10.0;
    auto* legend = new QCPLegend;
    top->insetLayout()->addElement(legend, Qt::AlignTop | Qt::AlignRight);
    legend->setLayer("legend");
    legend->setBrush(QColor(255, 255, 255, 220));
    for (std::size_t k = 0; k < series.size(); ++k) {
        const Figure5Series& s = series[k];
        const QPen pen(colours[static_cast<int>(k) % colours.size()], 2);
        QVector<double> x(s.trials.begin(), s.trials.end()), d(s.delta.begin(), s.delta.end()),
            st(s.steps.begin(), s.steps.end());
        QCPGraph* gd = plot.addGraph(top->axis(QCPAxis::atBottom), top->axis(QCPAxis::atLeft));
        gd->setData(x, d, true);
        gd->setPen(pen);
        gd->setScatterStyle(QCPScatterStyle(QCPScatterStyle::ssCircle, 5));
        gd->setName(QString("seed %1").arg(s.seed));
        legend->addItem(new QCPPlottableLegendItem(legend, gd));
        QCPGraph* gs = plot.addGraph(bottom->axis(QCPAxis::atBottom), bottom->axis(QCPAxis::atLeft));
        gs->setData(x, st, true);
        gs->setPen(pen);
        gs->setScatterStyle(QCPScatterStyle(QCPScatterStyle::ssCircle, 5));
        for (double t : s.trials)
            lastTrial = std::max(lastTrial, t);
        for (double v : s.delta)
            maxDelta = std::max(maxDelta, v);
        for (double v : s.steps)
            maxSteps = std::max(maxSteps, v);
    }
    // k1, the maximal induction, and the band [k1/2, 3 k1/2] around it.
    auto* band = new QCPItemRect(&plot);
    band->setClipAxisRect(top);
    band->topLeft->setAxes(top->axis(QCPAxis::atBottom), top->axis(QCPAxis::atLeft));
    band->bottomRight->setAxes(top->axis(QCPAxis::atBottom), top->axis(QCPAxis::atLeft));
    band->topLeft->setCoords(0.0, 1.5 * k1);
    band->bottomRight->setCoords(lastTrial * 1.02, 0.5 * k1);
    band->setPen(Qt::NoPen);
    band->setBrush(QColor(0, 0, 0, 22));
    auto* line = new QCPItemStraightLine(&plot);
    line->setClipAxisRect(top);
    line->point1->setAxes(top->axis(QCPAxis::atBottom), top->axis(QCPAxis::atLeft));
    line->point2->setAxes(top->axis(QCPAxis::atBottom), top->axis(QCPAxis::atLeft));
    line->point1->setCoords(0.0, k1);
    line->point2->setCoords(1.0, k1);
    line->setPen(QPen(Qt::black, 1, Qt::DashLine));
    auto* label = new QCPItemText(&plot);
    label->setClipAxisRect(top);
    label->position->setAxes(top->axis(QCPAxis::atBottom), top->axis(QCPAxis::atLeft));
    label->position->setCoords(lastTrial * 0.01, k1);
    label->setPositionAlignment(Qt::AlignLeft | Qt::AlignBottom);
    label->setText(QString::fromUtf8("k\u2081 = %1").arg(k1));
    top->axis(QCPAxis::atLeft)->setLabel(QString::fromUtf8("mean |\u03b4\u1d62| = |\u2202p/\u2202Y|"));
    top->axis(QCPAxis::atLeft)->setRange(0.0, maxDelta * 1.05);
    top->axis(QCPAxis::atBottom)->setRange(0.0, lastTrial * 1.02);
    bottom->axis(QCPAxis::atBottom)->setRange(0.0, lastTrial * 1.02);
    bottom->axis(QCPAxis::atBottom)->setLabel(QString("trials in phase II (end of each %1-trial bin)").arg(bin));
    QCPAxis* steps = bottom->axis(QCPAxis::atLeft);
    steps->setScaleType(QCPAxis::stLogarithmic);
    steps->setTicker(QSharedPointer<QCPAxisTickerLog>(new QCPAxisTickerLog));
    steps->setRange(1.0, maxSteps * 1.5);
    steps->setLabel("steps per trial");
    plot.setBackground(Qt::white);
    const QString file = QString::fromStdString(path);
    QString error;
    if (!TrainingPlots::exportPlot(&plot, file, width, height, &error))
        return error.toStdString();
    return {};
}

std::string plotStudy(const nlohmann::json& study, const std::string& prefix, int width, int height)
{
    const auto app = ensureApplication();
    StudyChart chart;
    QString error;
    if (!chart.setStudy(study, &error))
        return error.toStdString();
    chart.resize(width, height);
    for (const char* ext : {".png", ".svg"})
        if (!TrainingPlots::exportPlot(chart.plot(), QString::fromStdString(prefix + ext), width, height, &error))
            return error.toStdString();
    return {};
}
