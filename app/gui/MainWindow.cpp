#include "MainWindow.h"
#include "ShellWord.h"

#include "CartPoleView.h"
#include "EventLog.h"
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
#include <QSizeGrip>
#include <QScreen>
#include <QScrollArea>
#include <QStatusBar>
#include <QTimer>
#include <QToolBar>
#include <QVBoxLayout>

#include <cmath>

namespace {
/// The parameters the Parameters dock shows: those the parameter table puts there for this
/// configuration (ParamInfo::inPanel; whether each applies live or on reset is ParamInfo::live).
QStringList panelKeys(const hbac::Config& c)
{
    QStringList keys;
    for (const hbac::ParamInfo& p : hbac::parameterTable())
        if (p.inPanel && p.inPanel(c))
            keys << QString::fromStdString(p.key);
    return keys;
}
} // namespace

/// The questions asked with dialogs, as a user at the window sees them.
class MainWindow::DialogQuestions final : public MainWindow::Questions {
public:
    explicit DialogQuestions(MainWindow* w) : w_(w) {}

    UnsavedAnswer askUnsaved(const QString& what) override
    {
        const auto answer = QMessageBox::question(
            w_, tr("Unsaved training"),
            tr("The agent has unsaved training (trial %1, %L2 steps). Save it before you %3?")
                .arg(w_->last_.trialShown())
                .arg(w_->last_.totalSteps)
                .arg(what.toLower()),
            QMessageBox::Save | QMessageBox::Discard | QMessageBox::Cancel, QMessageBox::Save);
        return answer == QMessageBox::Save ? UnsavedAnswer::Save
             : answer == QMessageBox::Discard ? UnsavedAnswer::Discard
                                              : UnsavedAnswer::Cancel;
    }
    QString askSavePath() override
    {
        return QFileDialog::getSaveFileName(w_, tr("Save agent — %1").arg(w_->successCriterionText()),
                                            w_->suggestedAgentPath(), tr("Agents (*.json)"));
    }
    bool confirmLoseSweeps(int sweeps) override
    {
        QMessageBox box(QMessageBox::Question, tr("Quit"),
                        tr("This session ran %n sweep(s). They are in the Experiments panel only and are not "
                           "kept after quitting; export the tables and figures you need first "
                           "(Experiments → Export).", nullptr, sweeps),
                        QMessageBox::NoButton, w_);
        QPushButton* quit = box.addButton(tr("Quit without them"), QMessageBox::DestructiveRole);
        box.addButton(tr("Keep working"), QMessageBox::RejectRole);
        box.exec();
        return box.clickedButton() == quit;
    }
    void showError(const QString& title, const QString& message) override
    {
        QMessageBox::warning(w_, title, message);
    }

private:
    static QString tr(const char* text, const char* disambiguation = nullptr, int n = -1)
    {
        return MainWindow::tr(text, disambiguation, n);
    }
    MainWindow* w_;
};

MainWindow::MainWindow(QWidget* parent)
    : QMainWindow(parent)
{
    qRegisterMetaType<Snapshot>();
    qRegisterMetaType<hbac::Config>("hbac::Config");
    setWindowTitle(tr("HBAC Workbench"));
    docks_.view = new CartPoleView(this);
    setCentralWidget(docks_.view);
    buildDocks();
    buildActions();

    TrainingWorker* training = client_.worker();
    // Worker -> window: its signals, queued to this thread. (Window -> worker: client_'s calls.)
    // One queued snapshot to the window; each dock that shows the run takes it from there.
    connect(training, &TrainingWorker::snapshotReady, this, &MainWindow::showSnapshot);
    connect(this, &MainWindow::snapshotArrived, docks_.plots, &TrainingPlots::showSnapshot);
    connect(this, &MainWindow::snapshotArrived, docks_.view, &CartPoleView::showSnapshot);
    connect(this, &MainWindow::snapshotArrived, docks_.phases, &PhaseStepper::showSnapshot);
    connect(this, &MainWindow::snapshotArrived, docks_.lesson, &LessonPanel::showSnapshot);
    connect(training, &TrainingWorker::loaded, this, &MainWindow::onLoaded);
    connect(training, &TrainingWorker::parameterApplied, this, &MainWindow::onParameterApplied);
    connect(training, &TrainingWorker::configChanged, this,
            [this](const hbac::Config& c) {
                session_.config = c;
                showInductionLevel();
            });
    connect(training, &TrainingWorker::runningChanged, this, [this](bool on) {
        controls_.start->setEnabled(!on && !last_.finished);
        controls_.pause->setEnabled(on);
        emit runningChanged(on);
    });
    connect(training, &TrainingWorker::agentSaved, this, [this](const QString& path, const QString& err) {
        if (err.isEmpty()) {
            session_.savedAtStep = last_.totalSteps;
            session_.savedGeneration = last_.generation;
            addRecent(path);
            logEvent(tr("saved agent to %1 (%2)").arg(path, successCriterionText()));
            showStatus(tr("Agent saved to %1 at trial %2, step %L3 — %4")
                                         .arg(path)
                                         .arg(last_.trialShown())
                                         .arg(last_.totalSteps)
                                         .arg(successCriterionText()),
                                     15000);
        } else {
            showStatus(tr("Agent not saved: %1").arg(err), 10000);
            logEvent(tr("agent not saved: %1").arg(err));
        }
        emit agentSaved(path, err);
    });
    connect(training, &TrainingWorker::agentRejected, this, [this](const QString& path, const QString& err) {
        // The run that was there goes on; the window still shows it and says why.
        const bool interactive = session_.pendingAgentInteractive;
        session_.pendingAgent.clear();
        showStatus(tr("Agent not loaded: %1").arg(err), 10000);
        logEvent(tr("agent %1 not loaded: %2").arg(path, err));
        emit agentRejected(err);
        if (interactive && questions_)
            questions_->showError(tr("Cannot open agent"),
                      tr("%1 was not loaded: %2\n\nThe current run goes on unchanged.")
                          .arg(QFileInfo(path).fileName(), err));
    });
    setAcceptDrops(true);
    questions_ = std::make_unique<DialogQuestions>(this);
    // The first launch fits the screen it opens on; a saved geometry is fitted too (the
    // projector may be smaller than the screen it was saved on).
    resize(1500, 950);
    fitToScreen();
    QSettings settings;
    // Recent files beyond what is kept are dropped at once: every later write of the settings
    // would otherwise carry them all again.
    const QStringList recent = recentFiles();
    if (settings.value("recent/files").toStringList() != recent)
        settings.setValue("recent/files", recent);
    restoreGeometry(settings.value("window/geometry").toByteArray());
    fitToScreen();
    if (!restoreState(settings.value("window/state").toByteArray())) {
        if (auto* plots = findChild<QDockWidget*>("plotsDock"))
            plots->raise();
        layout_.defaultLayout = true; // sized to the window once it is shown (showEvent)
    }
    const QString theme = look_.restore();
    controls_.presenterAction->setChecked(look_.presenter());
    if (!setTheme(theme))
        setTheme("system");
    applyLook();
}

bool MainWindow::hasUnsavedTraining() const
{
    return last_.generation != session_.savedGeneration ? last_.totalSteps > 0 : last_.totalSteps != session_.savedAtStep;
}

MainWindow::~MainWindow()
{
    client_.stop();
    // The application's font as it was before this window scaled it (zoom, presenter mode): a
    // window made after this one starts from the desktop's size, not from this one's.
    look_.restoreFont();
}

void MainWindow::showStatus(const QString& message, int ms)
{
    QStatusBar* bar = statusBar();
    int room = bar->width() - 24;
    for (QWidget* w : bar->findChildren<QWidget*>(Qt::FindDirectChildrenOnly))
        if (w->isVisible() && !qobject_cast<QSizeGrip*>(w))
            room -= w->width() + bar->layout()->spacing();
    // Laid out only once shown: a window not on screen (a scripted run) keeps the whole text.
    const QString shown = bar->isVisible() ? bar->fontMetrics().elidedText(message, Qt::ElideRight, std::max(room, 80))
                                           : message;
    bar->setToolTip(shown == message ? QString() : message);
    bar->showMessage(shown, ms);
}

void MainWindow::closeEvent(QCloseEvent* e)
{
    if (!client_.stopped() && hasUnsavedTraining() && !confirmDiscard(tr("Quit"))) {
        e->ignore();
        return;
    }
    // The session's sweeps live in the Experiments panel only: quitting says so first (an
    // interactive window; scripted runs and tests ask nothing).
    const int sweeps = docks_.experiments->historyCount();
    if (sweeps > 0 && questions_ && !questions_->confirmLoseSweeps(sweeps)) {
        e->ignore();
        return;
    }
    QSettings settings;
    settings.setValue("window/geometry", saveGeometry());
    settings.setValue("window/state", saveState());
    // Stop the worker cleanly before the window goes.
    client_.stop();
    e->accept();
}

void MainWindow::dragEnterEvent(QDragEnterEvent* e)
{
    if (e->mimeData()->hasUrls())
        for (const QUrl& u : e->mimeData()->urls())
            if (u.isLocalFile() && u.toLocalFile().endsWith(".json", Qt::CaseInsensitive)) {
                e->acceptProposedAction();
                return;
            }
}

void MainWindow::dropEvent(QDropEvent* e)
{
    for (const QUrl& u : e->mimeData()->urls())
        if (u.isLocalFile()) {
            openFile(u.toLocalFile(), true);
            break;
        }
}

void MainWindow::setQuestions(std::unique_ptr<Questions> questions)
{
    questions_ = std::move(questions);
}

bool MainWindow::confirmDiscard(const QString& what)
{
    if (!questions_)
        return true;
    // The prompt names the state it would save: the run pauses first (and goes on if the
    // answer is to keep it), so the prompt, the suggested name and the file agree.
    const bool wasRunning = pauseAndShow();
    const auto keep = [this, wasRunning] {
        if (wasRunning)
            client_.call(&TrainingWorker::start);
        return false;
    };
    const UnsavedAnswer answer = questions_->askUnsaved(what);
    if (answer == UnsavedAnswer::Discard)
        return true;
    if (answer != UnsavedAnswer::Save)
        return keep();
    const QString path = questions_->askSavePath();
    if (path.isEmpty())
        return keep();
    // Saved before going on: the worker writes it now. A save that fails (a read-only file, a
    // full disk) goes no further: the training is not discarded.
    const QString error = client_.callNow(&TrainingWorker::saveAgentNow, path).value_or(tr("the training thread has stopped"));
    if (!error.isEmpty()) {
        questions_->showError(tr("Agent not saved"), tr("%1 was not saved: %2\nThe run is kept.").arg(path, error));
        return keep();
    }
    return true;
}

bool MainWindow::openFile(const QString& path, bool interactive, quint64 seed)
{
    bool agent = false;
    try {
        // The loaders read it again and say what is wrong; here only its kind matters, found
        // without building the document (a large agent is built once, on the worker's thread).
        const std::string file = QFile::encodeName(path).toStdString();
        agent = hbac::topLevelStringOfFile(file, "format", "file")
            == std::optional<std::string>("hbac-agent");
    } catch (const hbac::FileError& e) {
        // Not JSON at all (cut short, not text, missing): neither a preset nor an agent, and
        // said in words first, the reader's text after it.
        const QString detail = QString::fromUtf8(e.what());
        const QString name = QFileInfo(path).fileName();
        const QString why = !QFileInfo::exists(path) ? tr("there is no such file")
                          : detail.contains("parse error") ? tr("it is not complete JSON — a preset or an agent file cut "
                                                                "short (a copy or a save that stopped), or not one at all")
                                                           : tr("it cannot be read");
        showStatus(tr("%1 not opened: %2").arg(name, why), 10000);
        logEvent(tr("%1 not opened: %2 (%3)").arg(path, why, detail));
        emit presetRejected(detail);
        if (interactive && questions_)
            questions_->showError(tr("Cannot open %1").arg(name),
                      tr("%1 cannot be opened: %2.\n\nThe current run goes on unchanged.\n\nDetail: %3")
                          .arg(name, why, detail));
        return false;
    }
    if (agent) {
        openAgent(path, interactive);
        return true;
    }
    return openPreset(path, seed, interactive);
}

void MainWindow::openAgent(const QString& path, bool interactive)
{
    if (interactive && hasUnsavedTraining() && !confirmDiscard(tr("Open another agent")))
        return;
    // The window takes the agent's name only once it has loaded (onLoaded).
    session_.pendingAgent = path;
    session_.pendingAgentInteractive = interactive;
    client_.call(&TrainingWorker::loadAgent, path);
}

QString MainWindow::successCriterionText() const
{
    const int steps = session_.config.experiment.success_steps;
    const QString criterion = session_.config.experiment.success == hbac::SuccessCriterion::Policy
        ? tr("success = policy: a trial of %1 steps, then the frozen policy balancing from %2 of %3 random starts")
              .arg(steps)
              .arg(hbac::kPolicyBalanced)
              .arg(hbac::kPolicyStarts)
        : tr("success = trial: one trial of %1 steps while still learning; run frozen, the agent may fall "
             "(experiment.success = policy checks it)")
              .arg(steps);
    const QString state = last_.success ? tr("met") : last_.finished ? tr("not met, the run has ended") : tr("not met yet");
    return tr("%1 (%2)").arg(criterion, state);
}

bool MainWindow::pauseAndShow()
{
    const bool wasRunning = last_.running;
    client_.callNow(&TrainingWorker::pause);
    // The worker's snapshot of the paused state is queued to this thread: show it now.
    QCoreApplication::sendPostedEvents(this, QEvent::MetaCall);
    return wasRunning;
}

QString MainWindow::overwritesInput(const QString& path, bool agent) const
{
    // Saving an agent over the agent it was loaded from is the documented resume in place.
    if (session_.presetPath.isEmpty() || (agent && session_.loadedAgent))
        return {};
    if (!hbac::sameFile(QFile::encodeName(path).toStdString(), QFile::encodeName(session_.presetPath).toStdString()))
        return {};
    return tr("%1 is the %2 this run was opened from: writing it would destroy it; choose another file")
        .arg(QFileInfo(path).fileName(), session_.loadedAgent ? tr("agent file") : tr("preset"));
}

void MainWindow::saveAgent(const QString& path)
{
    if (const QString why = overwritesInput(path, true); !why.isEmpty()) {
        showStatus(tr("Agent not saved: %1").arg(why), 10000);
        emit agentSaved(path, why);
        return;
    }
    client_.call(&TrainingWorker::saveAgent, path);
}

bool MainWindow::openPreset(const QString& path, quint64 seed, bool interactive,
                            const QStringList& overrides)
{
    try {
        hbac::Config c = hbac::loadPreset(path.toStdString());
        for (const QString& o : overrides)
            hbac::applyAssignment(c, o.toStdString());
        if (interactive && hasUnsavedTraining() && !confirmDiscard(tr("Open a preset")))
            return false;
        if (seed == 0)
            seed = static_cast<quint64>(c.experiment.seed);
        session_.openPreset(path, overrides);
        docks_.experiments->setPreset(path, overrides);
        // A lesson is watched in real time: it starts at 1×, whatever the last run's speed was.
        if (!c.lesson.empty())
            setSpeedText(QStringLiteral("1"));
        client_.call(&TrainingWorker::load, c, seed);
        return true;
    } catch (const std::exception& e) {
        const QString msg = QString::fromUtf8(e.what());
        showStatus(tr("Preset not loaded: %1").arg(msg), 10000);
        logEvent(tr("preset %1 not loaded: %2").arg(path, msg));
        emit presetRejected(msg);
        if (interactive && questions_)
            questions_->showError(tr("Cannot open preset"), tr("%1\n\nThe current run goes on unchanged.").arg(msg));
        return false;
    }
}

void MainWindow::onLoaded(const hbac::Config& c, quint64 seed)
{
    session_.config = c;
    session_.seed = seed;
    const bool agentLoadedNow = !session_.pendingAgent.isEmpty();
    const bool opened = session_.openPending || agentLoadedNow;
    if (agentLoadedNow)
        session_.agentLoaded();
    // A freshly loaded preset or agent has nothing unsaved.
    session_.savedGeneration = last_.generation + 1;
    session_.savedAtStep = -1;
    // The last preset is only ever a preset: an agent is remembered among the recent files.
    if (!session_.loadedAgent && !session_.presetPath.isEmpty())
        QSettings().setValue("files/lastPreset", QFileInfo(session_.presetPath).absoluteFilePath());
    addRecent(session_.presetPath);
    const nlohmann::json j = hbac::configToJson(c);
    if (session_.openPending || session_.openedConfig.is_null()) {
        session_.openedConfig = j;
        session_.openPending = false;
    }
    docks_.params->setKeys(panelKeys(c), j, session_.openedConfig);
    docks_.lesson->setLesson(c.lesson);
    // The Lesson dock is there for lessons; View → Panels shows it for any preset.
    docks_.lessonDock->setVisible(!c.lesson.empty());
    if (!c.lesson.empty()) {
        docks_.lessonDock->raise();
        if (auto* desc = findChild<QDockWidget*>("presetDock");
            desc && !docks_.lessonDock->isFloating() && !tabifiedDockWidgets(docks_.lessonDock).contains(desc))
            resizeDocks({desc, docks_.lessonDock}, {110, 460}, Qt::Vertical);
    }
    docks_.view->setLimits(c.plant.x_limit, c.plant.theta_limit_deg * M_PI / 180.0, c.plant.force_max,
                     c.plant.pole_length);
    docks_.description->setText(QString("<b>%1</b> (seed %2)%3<br>%4")
                              .arg(QFileInfo(session_.presetPath).fileName().toHtmlEscaped())
                              .arg(seed)
                              .arg(session_.overrides.isEmpty()
                                       ? QString()
                                       : QString(" with <b>%1</b>").arg(session_.overrides.join(", ").toHtmlEscaped()))
                              // Notation as the lessons write it: δᵢ, θ_r, not delta_i.
                              .arg(LessonPanel::mathHtml(QString::fromStdString(c.description))));
    setWindowTitle(tr("HBAC Workbench — %1").arg(QFileInfo(session_.presetPath).completeBaseName()));
    docks_.eventLog->startRun();
    if (agentLoadedNow)
        logEvent(tr("opened agent %1").arg(session_.presetPath));
    else if (opened)
        logEvent(tr("opened preset %1, seed %2%3")
                     .arg(session_.presetPath)
                     .arg(seed)
                     .arg(session_.overrides.isEmpty() ? QString() : tr(" with %1").arg(session_.overrides.join(' '))));
    else
        logEvent(tr("reset"));
    if (agentLoadedNow)
        emit agentLoaded(session_.presetPath);
}

void MainWindow::logEvent(const QString& what)
{
    docks_.eventLog->log(what);
}

QStringList MainWindow::events() const
{
    return docks_.eventLog->events();
}
