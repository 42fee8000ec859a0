// The main window's run: the run toolbar and speed, parameter edits, the command line, and showing
// each snapshot of the worker.
#include "MainWindow.h"
#include "RolesDialog.h"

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
#include <limits>

void MainWindow::buildActions()
{
    QMenu* file = menuBar()->addMenu(tr("&File"));
    QAction* open = file->addAction(tr("&Open preset or agent…"), this, [this] {
        const QString path = QFileDialog::getOpenFileName(
            this, tr("Open preset or agent"), QSettings().value("files/last", presetsDirectory()).toString(),
            tr("Presets and agents (*.json)"));
        if (!path.isEmpty()) {
            QSettings().setValue("files/last", QFileInfo(path).absolutePath());
            openFile(path, true);
        }
    });
    open->setShortcut(QKeySequence::Open);
    controls_.presetsMenu = file->addMenu(tr("&Presets"));
    fillPresetsMenu();
    controls_.recentMenu = file->addMenu(tr("&Recent files"));
    fillRecentMenu();
    file->addSeparator();
    QAction* save = file->addAction(tr("&Save agent as…"), this, [this] {
        // The agent saved is the one shown when the dialog opened: the run pauses meanwhile, and
        // the window shows the paused state before the dialog names it.
        const bool wasRunning = pauseAndShow();
        const QString path = QFileDialog::getSaveFileName(this, tr("Save agent — %1").arg(successCriterionText()),
                                                          suggestedAgentPath(), tr("Agents (*.json)"));
        if (!path.isEmpty()) {
            QSettings().setValue("files/last", QFileInfo(path).absolutePath());
            saveAgent(path);
        }
        if (wasRunning)
            client_.call(&TrainingWorker::start);
    });
    save->setShortcut(QKeySequence::Save);
    file->addSeparator();
    QAction* exportAllAction = file->addAction(tr("&Export all…"), this, [this] {
        const QString dir = QFileDialog::getExistingDirectory(
            this, tr("Export plots and data into"), QSettings().value("export/folder").toString());
        if (!dir.isEmpty())
            exportAll(dir);
    });
    exportAllAction->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_E));
    connect(docks_.plots, &TrainingPlots::exportAllRequested, exportAllAction, &QAction::trigger);
    QAction* printAction = file->addAction(tr("Export for &print…"), this, [this] {
        TrainingPlots::PrintSize size;
        if (!TrainingPlots::askPrintSize(this, size))
            return;
        const QString dir = QFileDialog::getExistingDirectory(
            this, tr("Export plots for print into"), QSettings().value("export/folder").toString());
        if (!dir.isEmpty())
            exportForPrint(dir, size);
    });
    printAction->setObjectName("exportForPrint");
    connect(docks_.plots, &TrainingPlots::exportForPrintRequested, printAction, &QAction::trigger);
    file->addAction(tr("Export event &log…"), this, [this] {
        const QString path = QFileDialog::getSaveFileName(this, tr("Export event log"), "events.txt", "*.txt");
        QString error;
        if (!path.isEmpty() && !exportEvents(path, &error))
            showStatus(tr("Event log not written: %1").arg(error), 10000);
    })->setObjectName("exportEventLog");
    file->addAction(tr("Export cart-pole &frame…"), this, [this] {
        const QString path = QFileDialog::getSaveFileName(this, tr("Export frame"), "cart-pole.png",
                                                          "*.png");
        if (path.isEmpty())
            return;
        if (const QString why = overwritesInput(path, false); !why.isEmpty())
            showStatus(tr("Frame not written: %1").arg(why), 10000);
        else
            docks_.view->grab().save(path, "PNG");
    });
    file->addSeparator();
    QAction* quit = file->addAction(tr("&Quit"), this, &QWidget::close);
    quit->setShortcut(QKeySequence::Quit);

    QMenu* edit = menuBar()->addMenu(tr("&Edit"));
    QAction* undo = docks_.params->undoStack()->createUndoAction(this, tr("&Undo parameter edit"));
    undo->setObjectName("undoParameter");
    undo->setShortcut(QKeySequence::Undo);
    edit->addAction(undo);
    QAction* redo = docks_.params->undoStack()->createRedoAction(this, tr("&Redo parameter edit"));
    redo->setObjectName("redoParameter");
    redo->setShortcuts({QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_Z), QKeySequence::Redo});
    edit->addAction(redo);
    edit->addSeparator();
    QAction* revertAll = edit->addAction(tr("Revert all parameters to the preset"), docks_.params, &ParameterPanel::revertAll);
    revertAll->setObjectName("revertParameters");

    QMenu* run = menuBar()->addMenu(tr("&Run"));
    QToolBar* bar = addToolBar(tr("Run"));
    bar->setObjectName("runToolBar");
    bar->setToolButtonStyle(Qt::ToolButtonTextBesideIcon);
    auto add = [&](const QString& text, const QKeySequence& key, const QString& tip, auto slot) {
        QAction* a = new QAction(text, this);
        a->setShortcut(key);
        a->setToolTip(QString("%1 (%2)").arg(tip, key.toString(QKeySequence::NativeText)));
        connect(a, &QAction::triggered, this, [this, slot] { client_.call(slot); });
        run->addAction(a);
        bar->addAction(a);
        return a;
    };
    controls_.start = add(tr("Start"), QKeySequence(Qt::Key_F5), tr("Start or resume training"),
                 &TrainingWorker::start);
    controls_.start->setObjectName("start");
    controls_.pause = add(tr("Pause"), QKeySequence(Qt::Key_F6), tr("Pause training"), &TrainingWorker::pause);
    controls_.pause->setObjectName("pause");
    controls_.pause->setEnabled(false);
    controls_.step = add(tr("Step"), QKeySequence(Qt::Key_F7), tr("Advance one control step"),
                &TrainingWorker::stepOnce);
    controls_.step->setObjectName("step");
    controls_.stepTrial = add(tr("Step trial"), QKeySequence(Qt::Key_F8), tr("Run to the end of the trial"),
                     &TrainingWorker::stepTrial);
    controls_.stepTrial->setObjectName("stepTrial");
    controls_.reset = new QAction(tr("Reset"), this);
    controls_.reset->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_R));
    controls_.reset->setToolTip(tr("Start the run again with the current parameters (Ctrl+R)"));
    controls_.reset->setObjectName("reset");
    connect(controls_.reset, &QAction::triggered, this, [this] {
        if (hasUnsavedTraining() && !confirmDiscard(tr("Reset")))
            return;
        client_.call(&TrainingWorker::reset);
    });
    run->addAction(controls_.reset);
    bar->addAction(controls_.reset);
    // On the toolbar too: in presenter mode the Phases panel is a tab behind the lesson, and a
    // lecturer moves a hierarchy on to its next phase from here.
    controls_.advance = new QAction(tr("Advance phase"), this);
    controls_.advance->setObjectName("advancePhaseAction");
    controls_.advance->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_N));
    controls_.advance->setToolTip(tr("End this phase and start the next (Ctrl+N); a hierarchy's phases only"));
    controls_.advance->setEnabled(false);
    connect(controls_.advance, &QAction::triggered, this, [this] { client_.call(&TrainingWorker::advancePhase); });
    run->addAction(controls_.advance);
    bar->addAction(controls_.advance);
    run->addSeparator();
    QAction* copyLine = run->addAction(tr("&Copy as command line"), this, [this] {
        const QString line = commandLine();
        QGuiApplication::clipboard()->setText(line);
        logEvent(tr("copied the command line: %1").arg(line));
        showStatus(tr("Copied: %1").arg(line), 10000);
    });
    copyLine->setObjectName("copyCommandLine");
    QAction* roles = run->addAction(tr("&Roles of the state variables…"), this, [this] {
        try {
            auto* d = new RolesDialog(session_.config, session_.seed, this);
            d->setAttribute(Qt::WA_DeleteOnClose);
            d->show();
        } catch (const std::exception& e) {
            if (questions_)
                questions_->showError(tr("Roles"), QString::fromUtf8(e.what()));
        }
    });
    roles->setObjectName("showRoles");
    roles->setToolTip(tr("Which state variables are fast and which slow for this plant, from random-action data (Sec. 6)"));
    copyLine->setToolTip(tr("The hbac-cli line that runs this experiment: the preset, the seed and every edit"));

    bar->addSeparator();
    bar->addWidget(new QLabel(tr(" Speed: "), this));
    controls_.speed = new QComboBox(this);
    controls_.speed->setObjectName("speed");
    controls_.speed->setToolTip(tr("Real-time playback (the animation runs at the plant's own clock) or "
                          "maximum speed (training as fast as it goes). Ctrl+] / Ctrl+[ change it."));
    for (const char* s : {"0.1×", "0.25×", "0.5×", "1×", "2×", "4×", "maximum"})
        controls_.speed->addItem(QString::fromUtf8(s));
    controls_.speed->setCurrentIndex(3);
    connect(controls_.speed, &QComboBox::currentIndexChanged, this, &MainWindow::applySpeed);
    bar->addWidget(controls_.speed);
    QAction* faster = new QAction(tr("Faster"), this);
    faster->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_BracketRight));
    connect(faster, &QAction::triggered, this, [this] {
        controls_.speed->setCurrentIndex(std::min(controls_.speed->currentIndex() + 1, controls_.speed->count() - 1));
    });
    QAction* slower = new QAction(tr("Slower"), this);
    slower->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_BracketLeft));
    connect(slower, &QAction::triggered, this, [this] {
        controls_.speed->setCurrentIndex(std::max(controls_.speed->currentIndex() - 1, 0));
    });
    run->addAction(faster);
    run->addAction(slower);
    addAction(faster);
    addAction(slower);

    controls_.lessonsMenu = menuBar()->addMenu(tr("&Lessons"));
    fillLessonsMenu();
    buildViewMenu();
    buildHelpMenu();
}

void MainWindow::applySpeed()
{
    const QString t = controls_.speed->currentText();
    const bool max = controls_.speed->currentIndex() == controls_.speed->count() - 1;
    double factor = 1.0;
    if (!max) {
        QString n = t;
        n.remove(QChar(0x00D7));
        factor = n.toDouble();
    }
    client_.call(&TrainingWorker::setSpeed, factor, max);
}

void MainWindow::setSpeedText(const QString& text)
{
    if (text == "max" || text == "maximum") {
        controls_.speed->setCurrentIndex(controls_.speed->count() - 1);
    } else {
        const double f = text.toDouble();
        int best = 3;
        double bestErr = 1e9;
        for (int i = 0; i + 1 < controls_.speed->count(); ++i) {
            QString n = controls_.speed->itemText(i);
            n.remove(QChar(0x00D7));
            const double err = std::abs(n.toDouble() - f);
            if (err < bestErr) {
                bestErr = err;
                best = i;
            }
        }
        controls_.speed->setCurrentIndex(best);
    }
    applySpeed();
}

QString MainWindow::commandLine() const
{
    return session_.commandLine();
}

void MainWindow::onParameterApplied(const QString& key, bool live, const QString& error)
{
    emit parameterApplied(key, live, error);
    if (!error.isEmpty()) {
        // Named as the form names it, the key beside it.
        const QString named = tr("%1 (%2) not applied: %3").arg(ParameterPanel::label(key), key, error);
        showStatus(named, 10000);
        docks_.params->setValues(hbac::configToJson(session_.config)); // show the values in force again
        docks_.params->setError(key, tr("Not applied: %1").arg(error));
        logEvent(tr("edit of %1 refused: %2").arg(ParameterPanel::label(key), error));
        return;
    }
    QString value;
    if (const hbac::ParamInfo* info = hbac::findParameter(key.toStdString()))
        value = ParameterPanel::formatValue(info->get(session_.config));
    // Sweeps start from what the window runs: the preset as opened and every edit since, the
    // latest value of each key.
    session_.recordEdit(key, value, docks_.params->isModified(key), last_.totalSteps);
    if (!session_.loadedAgent)
        docks_.experiments->setPreset(session_.presetPath, session_.settings());
    logEvent(tr("edited %1 (%2): %3 → %4%5")
                 .arg(ParameterPanel::label(key), key, session_.editBefore.value(key), value,
                      live ? QString() : tr(", applies on reset")));
    showStatus(live ? tr("%1 = %2 applied at the next step").arg(ParameterPanel::label(key), value)
                                  : tr("%1 = %2 will apply when the run is reset (Ctrl+R)")
                                        .arg(ParameterPanel::label(key), value),
                             6000);
}

void MainWindow::showInductionLevel()
{
    const bool induced = session_.config.hierarchy.levels > 1 && session_.config.ri.induction.mode != hbac::InductionMode::Off;
    docks_.plots->setInductionLevel(induced ? session_.config.ri.induction.k1 : std::numeric_limits<double>::quiet_NaN());
}

void MainWindow::showSnapshot(const Snapshot& s)
{
    emit snapshotArrived(s); // the docks that show the run take it first
    if (s.generation != shownGeneration_) {
        shownGeneration_ = s.generation;
        showInductionLevel(); // the plots start afresh with a new run
    }
    controls_.advance->setEnabled(s.hierarchical && !s.finished);
    // Start only where it can start.
    controls_.start->setEnabled(!s.running && !s.finished);
    controls_.start->setToolTip(s.finished ? tr("The run has finished; Reset (Ctrl+R) starts it again")
                                  : tr("Start or resume training"));
    if (s.generation == session_.savedGeneration && session_.savedAtStep < 0)
        session_.savedAtStep = s.totalSteps; // the first snapshot of a loaded run
    last_ = s;
    emit snapshotShown(s);
}
