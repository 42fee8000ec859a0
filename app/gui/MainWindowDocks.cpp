// The main window's docks: the view, plots, experiments, inspector, phases, parameters, preset,
// lesson and event log, and bringing a panel to the front.
#include "MainWindow.h"
#include "ShellWord.h"

#include "CartPoleView.h"
#include "ExperimentsPanel.h"
#include "LessonPanel.h"
#include "NetworkInspector.h"
#include "ParameterPanel.h"
#include "PlotStyle.h"
#include "PhaseStepper.h"
#include "TrainingPlots.h"
#include "TrainingWorker.h"

#include "hbac/Files.hpp"
#include "hbac/AgentFile.hpp"
#include "hbac/Version.hpp"

#include <qcustomplot.h>

#include <QFile>

#include <nlohmann/json.hpp>

#include <QAction>
#include <QDragEnterEvent>
#include <QDropEvent>
#include <QMimeData>
#include <QSettings>
#include <QUrl>
#include <QApplication>
#include <QCloseEvent>
#include <QComboBox>
#include <QCoreApplication>
#include <QActionGroup>
#include <QDialog>
#include <QDialogButtonBox>
#include <QDir>
#include <QDockWidget>
#include <QHeaderView>
#include <QStyle>
#include <QStyleFactory>
#include <QTableWidget>
#include <QTextBrowser>
#include <QTabWidget>
#include <QFileDialog>
#include <QFileInfo>
#include <QClipboard>
#include <QGuiApplication>
#include <QLabel>
#include <QPlainTextEdit>
#include <QRegularExpression>
#include <QLineEdit>
#include <QUndoStack>
#include <QMenuBar>
#include <QMessageBox>
#include <QScreen>
#include <QScrollArea>
#include <QStatusBar>
#include <QTimer>
#include <QToolBar>
#include <QVBoxLayout>

#include <cmath>

namespace {
/// A dock's content in a scroll area, so that the dock's minimum size is not the content's.
QScrollArea* scrolled(QWidget* content)
{
    auto* area = new QScrollArea;
    area->setWidget(content);
    area->setWidgetResizable(true);
    area->setFrameShape(QFrame::NoFrame);
    return area;
}
} // namespace

void MainWindow::buildDocks()
{
    plots_ = new TrainingPlots(this);
    auto* plotDock = new QDockWidget(tr("Plots"), this);
    plotDock->setObjectName("plotsDock");
    plotDock->setWidget(scrolled(plots_)); // on a small screen the plots scroll, the window fits
    addDockWidget(Qt::BottomDockWidgetArea, plotDock);
    experiments_ = new ExperimentsPanel(this);
    experiments_->setPresetsDirectory(presetsDirectory());
    auto* expDock = new QDockWidget(tr("Experiments"), this);
    expDock->setObjectName("experimentsDock");
    expDock->setWidget(scrolled(experiments_)); // no minimum of its own: small screens
    addDockWidget(Qt::BottomDockWidgetArea, expDock);
    tabifyDockWidget(plotDock, expDock);
    inspector_ = new NetworkInspector(this);
    auto* inspectorDock = new QDockWidget(tr("Network inspector"), this);
    inspectorDock->setObjectName("inspectorDock");
    inspectorDock->setWidget(scrolled(inspector_));
    addDockWidget(Qt::BottomDockWidgetArea, inspectorDock);
    tabifyDockWidget(expDock, inspectorDock);
    eventLog_ = new QPlainTextEdit(this);
    eventLog_->setObjectName("eventLog");
    eventLog_->setReadOnly(true);
    eventLog_->setMaximumBlockCount(10000);
    auto* logDock = new QDockWidget(tr("Event log"), this);
    logDock->setObjectName("eventLogDock");
    logDock->setWidget(eventLog_);
    addDockWidget(Qt::BottomDockWidgetArea, logDock);
    tabifyDockWidget(inspectorDock, logDock);
    connect(inspector_, &NetworkInspector::inspectionRequested, worker_, &TrainingWorker::inspect);
    connect(worker_, &TrainingWorker::networkInspected, inspector_, &NetworkInspector::setView);
    plotDock->raise();
    connect(experiments_, &ExperimentsPanel::finished, this, [this](bool cancelled) {
        const int n = experiments_->historyCount();
        logEvent(tr("sweep %1: %2").arg(cancelled ? tr("cancelled") : tr("done"),
                                        n > 0 ? experiments_->historyTitle(n - 1) : QString()));
    });
    connect(experiments_, &ExperimentsPanel::commandLineCopied, this,
            [this](const QString& lines) { logEvent(tr("copied the sweep's command line: %1").arg(lines)); });
    connect(experiments_, &ExperimentsPanel::configurationRequested, this,
            [this, plotDock](const QString& preset, const QStringList& overrides, quint64 seed) {
                if (openPreset(preset, seed, true, overrides)) {
                    plotDock->raise();
                    showStatus(tr("Opened %1 with %2 — press Start")
                                                 .arg(QFileInfo(preset).completeBaseName(), overrides.join(", ")),
                                             10000);
                }
            });

    phases_ = new PhaseStepper(this);
    auto* phaseDock = new QDockWidget(tr("Phases"), this);
    phaseDock->setObjectName("phasesDock");
    // The stepper scrolls its phases itself; its buttons stay in view.
    phaseDock->setWidget(phases_);
    addDockWidget(Qt::RightDockWidgetArea, phaseDock);
    connect(phases_, &PhaseStepper::advanceRequested, worker_, &TrainingWorker::advancePhase);
    connect(phases_, &PhaseStepper::automaticChanged, this, [this](bool on) {
        emit parameterRequested(QStringLiteral("phases.switching"), on ? QStringLiteral("auto") : QStringLiteral("budget"));
    });

    params_ = new ParameterPanel(this);
    auto* paramDock = new QDockWidget(tr("Parameters"), this);
    paramDock->setObjectName("parametersDock");
    auto* scroll = new QScrollArea;
    scroll->setWidget(params_);
    scroll->setWidgetResizable(true);
    paramDock->setWidget(scroll);
    addDockWidget(Qt::RightDockWidgetArea, paramDock);
    connect(params_, &ParameterPanel::edited, this, &MainWindow::parameterRequested);
    // Every edit, from any panel (a number field, the phase stepper's switch, a text key), is
    // logged with the value it replaces.
    connect(this, &MainWindow::parameterRequested, this, [this](const QString& k, const QString&) {
        if (const hbac::ParamInfo* info = hbac::findParameter(k.toStdString()))
            editBefore_[k] = ParameterPanel::formatValue(info->get(config_));
    });

    description_ = new QLabel(this);
    description_->setWordWrap(true);
    description_->setMargin(6);
    description_->setAlignment(Qt::AlignTop | Qt::AlignLeft);
    auto* descScroll = new QScrollArea;
    descScroll->setWidget(description_);
    descScroll->setWidgetResizable(true);
    auto* descDock = new QDockWidget(tr("Preset"), this);
    descDock->setObjectName("presetDock");
    descDock->setWidget(descScroll);
    addDockWidget(Qt::RightDockWidgetArea, descDock);
    lesson_ = new LessonPanel(this);
    lessonDock_ = new QDockWidget(tr("Lesson"), this);
    lessonDock_->setObjectName("lessonDock");
    lessonDock_->setWidget(lesson_);
    addDockWidget(Qt::RightDockWidgetArea, lessonDock_);
    // On a screen of 900 px or less (a 1024×768 projector, a 1280×720 laptop) the right column
    // has room for one panel to be read: Preset, Lesson, Phases and Parameters are tabs of it,
    // each the column's whole height. On a larger one the three are stacked.
    const QScreen* screen = this->screen();
    const bool small = screen && screen->availableGeometry().height() <= 900;
    if (small) {
        tabifyDockWidget(descDock, lessonDock_);
        tabifyDockWidget(lessonDock_, phaseDock);
    } else {
        splitDockWidget(descDock, lessonDock_, Qt::Vertical);
        splitDockWidget(lessonDock_, phaseDock, Qt::Vertical);
    }
    tabifyDockWidget(phaseDock, paramDock);
    phaseDock->raise();
    resizeDocks({descDock, lessonDock_, phaseDock}, {120, 200, 420}, Qt::Vertical);
    resizeDocks({phaseDock}, {460}, Qt::Horizontal);
    // On a small screen the plots take half the height: the other half is the cart-pole and the
    // panel beside it, with room for eight lines of a lesson.
    resizeDocks({plotDock}, {small ? screen->availableGeometry().height() / 2 - 15 : 420}, Qt::Vertical);

    statusState_ = new QLabel(this);
    statusState_->setObjectName("runState");
    statusBar()->addPermanentWidget(statusState_);
    statusPhase_ = new QLabel(this);
    statusTrial_ = new QLabel(this);
    statusTrial_->setObjectName("statusTrial");
    statusStep_ = new QLabel(this);
    statusRate_ = new QLabel(this);
    for (auto* l : {statusPhase_, statusTrial_, statusStep_, statusRate_})
        statusBar()->addPermanentWidget(l);
}

QStringList MainWindow::panelNames()
{
    return {"plots", "experiments", "table", "curves", "heatmap", "inspector", "phases", "parameters", "lesson"};
}

bool MainWindow::showPanel(const QString& name)
{
    const auto view = static_cast<int>(QStringList{"table", "curves", "heatmap"}.indexOf(name));
    const QString dock = view >= 0 ? QStringLiteral("experiments") : name;
    if (!panelNames().contains(name))
        return false;
    auto* d = findChild<QDockWidget*>(dock + "Dock");
    if (!d)
        return false;
    d->show();
    d->raise();
    if (view >= 0)
        experiments_->views()->setCurrentIndex(view);
    return true;
}
