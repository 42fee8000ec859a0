#include "ResultPlot.h"

#include "TrainingPlots.h"

#include <QApplication>
#include <QDir>
#include <QFileInfo>

#include <cmath>
#include <memory>

std::string plotResult(const hbac::ExperimentResult& r, const std::string& path, int width, int height)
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
