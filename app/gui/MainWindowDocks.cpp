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
#include "EventLog.h"
#include "RunStatus.h"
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
    docks_.plots = new TrainingPlots(this);
    auto* plotDock = new QDockWidget(tr("Plots"), this);
    plotDock->setObjectName("plotsDock");
    plotDock->setWidget(scrolled(docks_.plots)); // on a small screen the plots scroll, the window fits
    addDockWidget(Qt::BottomDockWidgetArea, plotDock);
    docks_.experiments = new ExperimentsPanel(this);
    docks_.experiments->setPresetsDirectory(presetsDirectory());
    auto* expDock = new QDockWidget(tr("Experiments"), this);
    expDock->setObjectName("experimentsDock");
    expDock->setWidget(scrolled(docks_.experiments)); // no minimum of its own: small screens
    addDockWidget(Qt::BottomDockWidgetArea, expDock);
    tabifyDockWidget(plotDock, expDock);
    docks_.inspector = new NetworkInspector(this);
    auto* inspectorDock = new QDockWidget(tr("Network inspector"), this);
    inspectorDock->setObjectName("inspectorDock");
    inspectorDock->setWidget(scrolled(docks_.inspector));
    addDockWidget(Qt::BottomDockWidgetArea, inspectorDock);
    tabifyDockWidget(expDock, inspectorDock);
    docks_.eventLog = new EventLog(this);
    connect(docks_.eventLog, &EventLog::runEnded, this, [this](const QString& divergence) {
        if (!divergence.isEmpty())
            showStatus(tr("Lower a learning rate and Reset (Ctrl+R): a diverged run's agent cannot be saved"), 0);
    });
    auto* logDock = new QDockWidget(tr("Event log"), this);
    logDock->setObjectName("eventLogDock");
    logDock->setWidget(docks_.eventLog);
    addDockWidget(Qt::BottomDockWidgetArea, logDock);
    tabifyDockWidget(inspectorDock, logDock);
    connect(docks_.inspector, &NetworkInspector::inspectionRequested, this,
            [this](int level, const QString& kind, const QString& axes, int grid) {
                client_.call(&TrainingWorker::inspect, level, kind, axes, grid);
            });
    connect(worker(), &TrainingWorker::networkInspected, docks_.inspector, &NetworkInspector::setView);
    plotDock->raise();
    connect(docks_.experiments, &ExperimentsPanel::finished, this, [this](bool cancelled) {
        const int n = docks_.experiments->historyCount();
        logEvent(tr("sweep %1: %2").arg(cancelled ? tr("cancelled") : tr("done"),
                                        n > 0 ? docks_.experiments->historyTitle(n - 1) : QString()));
    });
    connect(docks_.experiments, &ExperimentsPanel::commandLineCopied, this,
            [this](const QString& lines) { logEvent(tr("copied the sweep's command line: %1").arg(lines)); });
    connect(docks_.experiments, &ExperimentsPanel::configurationRequested, this,
            [this, plotDock](const QString& preset, const QStringList& overrides, quint64 seed) {
                if (openPreset(preset, seed, true, overrides)) {
                    plotDock->raise();
                    showStatus(tr("Opened %1 with %2 — press Start")
                                                 .arg(QFileInfo(preset).completeBaseName(), overrides.join(", ")),
                                             10000);
                }
            });

    docks_.phases = new PhaseStepper(this);
    auto* phaseDock = new QDockWidget(tr("Phases"), this);
    phaseDock->setObjectName("phasesDock");
    // The stepper scrolls its phases itself; its buttons stay in view.
    phaseDock->setWidget(docks_.phases);
    addDockWidget(Qt::RightDockWidgetArea, phaseDock);
    connect(docks_.phases, &PhaseStepper::advanceRequested, this, [this] { client_.call(&TrainingWorker::advancePhase); });
    connect(docks_.phases, &PhaseStepper::automaticChanged, this, [this](bool on) {
        requestParameter(QStringLiteral("phases.switching"), on ? QStringLiteral("auto") : QStringLiteral("budget"));
    });

    docks_.params = new ParameterPanel(this);
    auto* paramDock = new QDockWidget(tr("Parameters"), this);
    paramDock->setObjectName("parametersDock");
    auto* scroll = new QScrollArea;
    scroll->setWidget(docks_.params);
    scroll->setWidgetResizable(true);
    paramDock->setWidget(scroll);
    addDockWidget(Qt::RightDockWidgetArea, paramDock);
    connect(docks_.params, &ParameterPanel::edited, this, &MainWindow::requestParameter);

    docks_.description = new QLabel(this);
    docks_.description->setWordWrap(true);
    docks_.description->setMargin(6);
    docks_.description->setAlignment(Qt::AlignTop | Qt::AlignLeft);
    auto* descScroll = new QScrollArea;
    descScroll->setWidget(docks_.description);
    descScroll->setWidgetResizable(true);
    auto* descDock = new QDockWidget(tr("Preset"), this);
    descDock->setObjectName("presetDock");
    descDock->setWidget(descScroll);
    addDockWidget(Qt::RightDockWidgetArea, descDock);
    docks_.lesson = new LessonPanel(this);
    docks_.lessonDock = new QDockWidget(tr("Lesson"), this);
    docks_.lessonDock->setObjectName("lessonDock");
    docks_.lessonDock->setWidget(docks_.lesson);
    addDockWidget(Qt::RightDockWidgetArea, docks_.lessonDock);
    // On a screen of 900 px or less (a 1024×768 projector, a 1280×720 laptop) the right column
    // has room for one panel to be read: Preset, Lesson, Phases and Parameters are tabs of it,
    // each the column's whole height. On a larger one the three are stacked.
    const QScreen* screen = this->screen();
    const bool small = screen && screen->availableGeometry().height() <= 900;
    if (small) {
        tabifyDockWidget(descDock, docks_.lessonDock);
        tabifyDockWidget(docks_.lessonDock, phaseDock);
    } else {
        splitDockWidget(descDock, docks_.lessonDock, Qt::Vertical);
        splitDockWidget(docks_.lessonDock, phaseDock, Qt::Vertical);
    }
    tabifyDockWidget(phaseDock, paramDock);
    phaseDock->raise();
    resizeDocks({descDock, docks_.lessonDock, phaseDock}, {120, 200, 420}, Qt::Vertical);
    resizeDocks({phaseDock}, {460}, Qt::Horizontal);
    // On a small screen the plots take half the height: the other half is the cart-pole and the
    // panel beside it, with room for eight lines of a lesson.
    resizeDocks({plotDock}, {small ? screen->availableGeometry().height() / 2 - 15 : 420}, Qt::Vertical);

    connect(this, &MainWindow::snapshotArrived, new RunStatus(statusBar()), &RunStatus::showSnapshot);
    // After the status bar's fields: a message the log's news brings (a divergence) fits beside
    // the figures of the same snapshot.
    connect(this, &MainWindow::snapshotArrived, docks_.eventLog, &EventLog::showSnapshot);
}

QStringList MainWindow::panelNames()
{
    return {"plots", "experiments", "table", "curves", "heatmap", "inspector", "phases", "parameters", "lesson", "log"};
}

bool MainWindow::showPanel(const QString& name)
{
    const auto view = static_cast<int>(QStringList{"table", "curves", "heatmap"}.indexOf(name));
    if (!panelNames().contains(name))
        return false;
    const QString dock = view >= 0 ? QStringLiteral("experiments") : name == "log" ? QStringLiteral("eventLog") : name;
    auto* d = findChild<QDockWidget*>(dock + "Dock");
    if (!d)
        return false;
    d->show();
    d->raise();
    if (view >= 0)
        docks_.experiments->views()->setCurrentIndex(view);
    return true;
}

void MainWindow::requestParameter(const QString& key, const QString& value)
{
    // Every edit, from any panel (a number field, the phase stepper's switch, a text key), is
    // logged with the value it replaces.
    if (const hbac::ParamInfo* info = hbac::findParameter(key.toStdString()))
        session_.editBefore[key] = ParameterPanel::formatValue(info->get(session_.config));
    client_.call(&TrainingWorker::setParameter, key, value);
}
