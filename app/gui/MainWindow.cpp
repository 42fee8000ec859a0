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

/// The parameters the Parameters dock shows (whether each applies live or on reset is the
/// parameter table's ParamInfo::live).
QStringList panelKeys(const hbac::Config& c)
{
    QStringList keys{"bac.action.learning_rate", "bac.critic.learning_rate",
                     "bac.model.learning_rate",  "bac.action.momentum",
                     "bac.critic.momentum",      "bac.model.momentum", "bac.gamma",
                     "bac.noise"};
    if (c.hierarchy.levels > 1) {
        keys += {"ri.k1", "ri.k2", "hierarchy.period", "phases.plan_range",
                 "bac2.action.learning_rate", "bac2.critic.learning_rate",
                 "bac2.model.learning_rate", "bac2.action.momentum", "bac2.critic.momentum",
                 "bac2.model.momentum",
                 "bac2.gamma", "bac2.noise", "bac2.model.random_action"};
    }
    keys += {"plant.servo_rate_hz", "plant.force_max", "experiment.success_steps"};
    return keys;
}
} // namespace

MainWindow::MainWindow(QWidget* parent)
    : QMainWindow(parent)
    , worker_(new TrainingWorker)
{
    qRegisterMetaType<Snapshot>();
    qRegisterMetaType<hbac::Config>("hbac::Config");
    setWindowTitle(tr("HBAC Workbench"));
    baseFont_ = QApplication::font();
    systemPalette_ = QApplication::palette();
    systemStyle_ = QApplication::style()->name();
    view_ = new CartPoleView(this);
    setCentralWidget(view_);
    buildDocks();
    buildActions();

    worker_->moveToThread(&thread_);
    connect(&thread_, &QThread::finished, worker_, &QObject::deleteLater);
    // Window -> worker: typed signals, queued onto the worker's thread.
    connect(this, &MainWindow::loadRequested, worker_, &TrainingWorker::load);
    connect(this, &MainWindow::startRequested, worker_, &TrainingWorker::start);
    connect(this, &MainWindow::resetRequested, worker_, &TrainingWorker::reset);
    connect(this, &MainWindow::parameterRequested, worker_, &TrainingWorker::setParameter);
    connect(this, &MainWindow::speedRequested, worker_, &TrainingWorker::setSpeed);
    connect(this, &MainWindow::agentLoadRequested, worker_, &TrainingWorker::loadAgent);
    connect(this, &MainWindow::agentSaveRequested, worker_, &TrainingWorker::saveAgent);
    // Worker -> window.
    connect(worker_, &TrainingWorker::snapshotReady, this, &MainWindow::showSnapshot);
    connect(worker_, &TrainingWorker::loaded, this, &MainWindow::onLoaded);
    connect(worker_, &TrainingWorker::parameterApplied, this, &MainWindow::onParameterApplied);
    connect(worker_, &TrainingWorker::configChanged, this,
            [this](const hbac::Config& c) { config_ = c; });
    connect(worker_, &TrainingWorker::runningChanged, this, [this](bool on) {
        start_->setEnabled(!on && !last_.finished);
        pause_->setEnabled(on);
        emit runningChanged(on);
    });
    connect(worker_, &TrainingWorker::agentSaved, this, [this](const QString& path, const QString& err) {
        if (err.isEmpty()) {
            savedAtStep_ = last_.totalSteps;
            savedGeneration_ = last_.generation;
            addRecent(path);
            logEvent(tr("saved agent to %1 (%2)").arg(path, successCriterionText()));
            statusBar()->showMessage(tr("Agent saved to %1 at trial %2, step %L3 — %4")
                                         .arg(path)
                                         .arg(last_.trials)
                                         .arg(last_.totalSteps)
                                         .arg(successCriterionText()),
                                     15000);
        } else {
            statusBar()->showMessage(tr("Agent not saved: %1").arg(err), 10000);
            logEvent(tr("agent not saved: %1").arg(err));
        }
        emit agentSaved(path, err);
    });
    connect(worker_, &TrainingWorker::agentRejected, this, [this](const QString& path, const QString& err) {
        // The run that was there goes on; the window still shows it and says why.
        const bool interactive = pendingAgentInteractive_;
        pendingAgent_.clear();
        statusBar()->showMessage(tr("Agent not loaded: %1").arg(err), 10000);
        logEvent(tr("agent %1 not loaded: %2").arg(path, err));
        emit agentRejected(err);
        if (interactive && showError)
            showError(tr("Cannot open agent"),
                      tr("%1 was not loaded: %2\n\nThe current run goes on unchanged.")
                          .arg(QFileInfo(path).fileName(), err));
    });
    thread_.setObjectName("training");
    thread_.start();
    setAcceptDrops(true);
    showError = [this](const QString& title, const QString& message) {
        QMessageBox::warning(this, title, message);
    };
    confirmDiscard = [this](const QString& what) {
        const auto answer = QMessageBox::question(
            this, tr("Unsaved training"),
            tr("The agent has unsaved training (trial %1, %L2 steps). Save it before: %3?")
                .arg(last_.trials + 1)
                .arg(last_.totalSteps)
                .arg(what.toLower()),
            QMessageBox::Save | QMessageBox::Discard | QMessageBox::Cancel, QMessageBox::Save);
        if (answer == QMessageBox::Discard)
            return true;
        if (answer != QMessageBox::Save)
            return false;
        const QString path = QFileDialog::getSaveFileName(this, tr("Save agent — %1").arg(successCriterionText()),
                                                          QSettings().value("files/last").toString(),
                                                          tr("Agents (*.json)"));
        if (path.isEmpty())
            return false;
        // Saved before going on: the worker writes it now.
        QMetaObject::invokeMethod(worker_, [w = worker_, path] { w->saveAgent(path); }, Qt::BlockingQueuedConnection);
        return QFileInfo::exists(path);
    };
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
    if (!restoreState(settings.value("window/state").toByteArray()))
        if (auto* plots = findChild<QDockWidget*>("plotsDock"))
            plots->raise();
    // Settings are input like any other: a zoom that is not a number in range is the default.
    const double zoom = settings.value("view/zoom", 1.0).toDouble();
    zoom_ = std::isfinite(zoom) ? std::clamp(zoom, 0.5, 3.0) : 1.0;
    presenter_ = settings.value("view/presenter", false).toBool();
    presenterAction_->setChecked(presenter_);
    const QString theme = settings.value("view/theme", "system").toString();
    if (!setTheme(theme))
        setTheme("system");
    applyLook();
}

double MainWindow::scale() const
{
    return zoom_ * (presenter_ ? 1.6 : 1.0);
}

void MainWindow::setPresenterMode(bool on)
{
    presenter_ = on;
    if (presenterAction_ && presenterAction_->isChecked() != on)
        presenterAction_->setChecked(on);
    if (persistView_)
        QSettings().setValue("view/presenter", on);
    if (on && !presenterLayout_) {
        layoutBeforePresenter_ = saveState();
        geometryBeforePresenter_ = geometry();
        presenterLayout_ = true;
        applyLook();
        QCoreApplication::sendPostedEvents(nullptr, QEvent::LayoutRequest);
        fitToScreen();
        QTimer::singleShot(0, this, &MainWindow::arrangeForPresenter); // once laid out and shown
    } else if (!on && presenterLayout_) {
        presenterLayout_ = false;
        applyLook();
        // The window and the docks as they were, once the smaller text is laid out (its minimum
        // sizes would otherwise clamp the docks). On a slow machine some of the text's layout
        // requests arrive late and move a dock by a pixel, so the layout is checked again until it
        // has stayed as it was for a few checks in a row.
        restoreChecks_ = 0;
        restoreSettled_ = 0;
        restoreLayoutBeforePresenter();
    } else {
        applyLook();
    }
}

void MainWindow::restoreLayoutBeforePresenter()
{
    if (presenterLayout_)
        return; // presenter mode again meanwhile
    QCoreApplication::sendPostedEvents(nullptr, QEvent::LayoutRequest);
    const bool same = geometry() == geometryBeforePresenter_ && saveState() == layoutBeforePresenter_;
    if (same) {
        ++restoreSettled_;
    } else {
        restoreSettled_ = 0;
        setGeometry(geometryBeforePresenter_);
        restoreState(layoutBeforePresenter_);
    }
    constexpr int settledChecks = 4, maxChecks = 60; // 50 ms apart: at most three seconds
    if (restoreSettled_ < settledChecks && ++restoreChecks_ < maxChecks)
        QTimer::singleShot(restoreChecks_ == 1 ? 0 : 50, this, &MainWindow::restoreLayoutBeforePresenter);
}

void MainWindow::showEvent(QShowEvent* e)
{
    QMainWindow::showEvent(e);
    if (!shownOnce_) {
        shownOnce_ = true;
        fitToScreen(); // now with the window manager's frame
    }
}

void MainWindow::resizeEvent(QResizeEvent* e)
{
    QMainWindow::resizeEvent(e);
    // Whatever made it grow (larger text, a dock's new minimum), the window stays on its screen.
    const QScreen* sc = screen();
    if (sc && !sc->availableGeometry().contains(frameGeometry()))
        QTimer::singleShot(0, this, &MainWindow::fitToScreen);
}

void MainWindow::fitToScreen()
{
    const QScreen* s = screen();
    if (!s)
        return;
    const QRect avail = s->availableGeometry();
    const QRect frame = frameGeometry();
    const QSize decoration = frame.size() - size(); // the window manager's frame, if any
    const QSize fits(std::min(width(), avail.width() - decoration.width()),
                     std::min(height(), avail.height() - decoration.height()));
    if (fits != size())
        resize(fits);
    QRect moved = frameGeometry();
    moved.moveLeft(std::clamp(moved.left(), avail.left(), std::max(avail.left(), avail.right() - moved.width() + 1)));
    moved.moveTop(std::clamp(moved.top(), avail.top(), std::max(avail.top(), avail.bottom() - moved.height() + 1)));
    if (moved.topLeft() != frameGeometry().topLeft())
        move(moved.topLeft());
}

void MainWindow::arrangeForPresenter()
{
    {
        // For a projector: most of the height to the cart-pole, and room to read the lesson.
        auto* plots = findChild<QDockWidget*>("plotsDock");
        auto* desc = findChild<QDockWidget*>("presetDock");
        auto* phases = findChild<QDockWidget*>("phasesDock");
        // The plots as small as they can be read, the lesson the most of the right column.
        if (plots && !plots->isFloating())
            resizeDocks({plots}, {static_cast<int>(height() * 0.28)}, Qt::Vertical);
        if (desc && !desc->isFloating())
            resizeDocks({desc}, {static_cast<int>(width() * 0.3)}, Qt::Horizontal);
        if (desc && phases && !desc->isFloating() && !lessonDock_->isFloating() && !phases->isFloating())
            resizeDocks({desc, lessonDock_, phases},
                        {height() / 12, height() / 2, height() / 6}, Qt::Vertical);
        fitToScreen();
    }
}

void MainWindow::setZoom(double zoom)
{
    zoom_ = std::clamp(zoom, 0.5, 3.0);
    if (persistView_)
        QSettings().setValue("view/zoom", zoom_);
    applyLook();
}

bool MainWindow::setTheme(const QString& theme)
{
    QPalette pal;
    if (theme == "system") {
        if (QApplication::style()->name() != systemStyle_)
            if (QStyle* own = QStyleFactory::create(systemStyle_))
                QApplication::setStyle(own);
        pal = systemPalette_;
    } else if (theme == "light" || theme == "dark") {
        if (QStyle* fusion = QStyleFactory::create("Fusion"))
            QApplication::setStyle(fusion);
        pal = QApplication::style()->standardPalette();
        if (theme == "dark") {
            const QColor window(45, 45, 48), base(30, 30, 32), text(225, 225, 225);
            pal.setColor(QPalette::Window, window);
            pal.setColor(QPalette::WindowText, text);
            pal.setColor(QPalette::Base, base);
            pal.setColor(QPalette::AlternateBase, window);
            pal.setColor(QPalette::Text, text);
            pal.setColor(QPalette::Button, window);
            pal.setColor(QPalette::ButtonText, text);
            pal.setColor(QPalette::ToolTipBase, window);
            pal.setColor(QPalette::ToolTipText, text);
            pal.setColor(QPalette::PlaceholderText, QColor(140, 140, 140));
            pal.setColor(QPalette::Highlight, QColor(60, 120, 200));
            pal.setColor(QPalette::HighlightedText, Qt::white);
            pal.setColor(QPalette::Mid, QColor(90, 90, 95));
            pal.setColor(QPalette::Light, QColor(70, 70, 75));
            pal.setColor(QPalette::Dark, QColor(20, 20, 22));
            pal.setColor(QPalette::Link, QColor(110, 170, 255));
            pal.setColor(QPalette::Disabled, QPalette::Text, QColor(120, 120, 120));
            pal.setColor(QPalette::Disabled, QPalette::ButtonText, QColor(120, 120, 120));
            pal.setColor(QPalette::Disabled, QPalette::WindowText, QColor(120, 120, 120));
        }
    } else {
        return false;
    }
    theme_ = theme;
    if (persistView_)
        QSettings().setValue("view/theme", theme);
    for (QAction* a : findChildren<QAction*>())
        if (a->property("theme").isValid())
            a->setChecked(a->property("theme").toString() == theme);
    applyingLook_ = true;
    QApplication::setPalette(pal);
    applyingLook_ = false;
    applyLook();
    return true;
}

void MainWindow::applyLook()
{
    const double s = scale();
    QFont f = baseFont_;
    if (f.pointSizeF() > 0)
        f.setPointSizeF(baseFont_.pointSizeF() * s);
    else
        f.setPixelSize(std::max(6, static_cast<int>(std::lround(baseFont_.pixelSize() * s))));
    applyingLook_ = true;
    QApplication::setFont(f);
    applyingLook_ = false;
    const double lines = presenter_ ? 1.8 * zoom_ : zoom_; // presenter lines thicker than its text
    view_->setScale(lines); // lines; its text follows the font
    const QPalette pal = QApplication::palette();
    for (QCustomPlot* p : findChildren<QCustomPlot*>())
        stylePlot(p, f, lines, pal);
    // A live plot stays tall enough to read at any text size; on a small screen the Plots dock
    // scrolls instead of squeezing them.
    const int lineHeight = QFontMetrics(f).height();
    for (QCustomPlot* p : plots_->findChildren<QCustomPlot*>())
        p->setMinimumHeight(7 * lineHeight);
    if (lesson_)
        lesson_->refresh(); // its highlight follows the palette
}

void MainWindow::changeEvent(QEvent* e)
{
    QMainWindow::changeEvent(e);
    // A desktop switching between light and dark while "system" is chosen.
    if (e->type() == QEvent::ApplicationPaletteChange && !applyingLook_ && theme_ == "system") {
        systemPalette_ = QApplication::palette();
        applyLook();
    }
}

QList<QPair<QString, QString>> MainWindow::shortcuts() const
{
    QList<QPair<QString, QString>> rows;
    std::function<void(QMenu*, const QString&)> walk = [&](QMenu* m, const QString& path) {
        for (QAction* a : m->actions()) {
            QString text = a->text();
            text.remove('&');
            text.remove(QString::fromUtf8("…"));
            if (a->menu())
                walk(a->menu(), path + text + " → ");
            else if (!a->shortcut().isEmpty())
                rows.append({path + text, a->shortcut().toString(QKeySequence::NativeText)});
        }
    };
    for (QAction* top : menuBar()->actions())
        if (top->menu()) {
            QString t = top->text();
            t.remove('&');
            walk(top->menu(), t + " → ");
        }
    return rows;
}

bool MainWindow::hasUnsavedTraining() const
{
    return last_.generation != savedGeneration_ ? last_.totalSteps > 0 : last_.totalSteps != savedAtStep_;
}

void MainWindow::stopWorker()
{
    if (workerStopped_ || !thread_.isRunning())
        return;
    workerStopped_ = true;
    QMetaObject::invokeMethod(worker_, &TrainingWorker::shutdown, Qt::BlockingQueuedConnection);
    thread_.quit();
    thread_.wait();
}

MainWindow::~MainWindow()
{
    stopWorker();
}

void MainWindow::closeEvent(QCloseEvent* e)
{
    if (!workerStopped_ && hasUnsavedTraining() && confirmDiscard && !confirmDiscard(tr("Quit"))) {
        e->ignore();
        return;
    }
    QSettings settings;
    settings.setValue("window/geometry", saveGeometry());
    settings.setValue("window/state", saveState());
    // Stop the worker cleanly before the window goes.
    stopWorker();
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

bool MainWindow::openFile(const QString& path, bool interactive, quint64 seed)
{
    bool agent = false;
    try {
        // The loaders read it again and say what is wrong; here only its kind matters.
        const nlohmann::json j = hbac::readJsonFile(QFile::encodeName(path).toStdString(), "file");
        agent = j.is_object() && j.contains("format") && j["format"] == "hbac-agent";
    } catch (const hbac::FileError&) {
    }
    if (agent) {
        openAgent(path, interactive);
        return true;
    }
    return openPreset(path, seed, interactive);
}

void MainWindow::openAgent(const QString& path, bool interactive)
{
    if (interactive && hasUnsavedTraining() && confirmDiscard && !confirmDiscard(tr("Open another agent")))
        return;
    // The window takes the agent's name only once it has loaded (onLoaded).
    pendingAgent_ = path;
    pendingAgentInteractive_ = interactive;
    emit agentLoadRequested(path);
}

QString MainWindow::suggestedAgentPath() const
{
    const QString base = QFileInfo(presetPath_).completeBaseName();
    const QString name = loadedAgent_ ? QString("%1-trial%2.json").arg(base).arg(last_.trials)
                                      : QString("%1-seed%2-trial%3.json").arg(base).arg(seed_).arg(last_.trials);
    const QString folder = QSettings().value("files/last").toString();
    return folder.isEmpty() || !QFileInfo(folder).isDir() ? name : QDir(folder).filePath(name);
}

QString MainWindow::successCriterionText() const
{
    const int steps = config_.experiment.success_steps;
    const QString criterion = config_.experiment.success == hbac::SuccessCriterion::Policy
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

void MainWindow::saveAgent(const QString& path)
{
    emit agentSaveRequested(path);
}

void MainWindow::exportMetricsInto(const QString& folder, QStringList& files)
{
    const QString metrics = QDir(folder).filePath("metrics.csv");
    QMetaObject::invokeMethod(worker_, [w = worker_, metrics] { w->exportMetrics(metrics); },
                              Qt::BlockingQueuedConnection);
    if (QFile::exists(metrics))
        files << metrics;
    QSettings().setValue("export/folder", folder);
}

QStringList MainWindow::exportAll(const QString& folder, int width, int height)
{
    QString error;
    QStringList files = plots_->exportAll(folder, width, height, &error);
    if (files.isEmpty()) {
        statusBar()->showMessage(tr("Export failed: %1").arg(error), 10000);
        return {};
    }
    const QString frame = QDir(folder).filePath("cart-pole.png");
    if (view_->grab().save(frame, "PNG"))
        files << frame;
    exportMetricsInto(folder, files);
    statusBar()->showMessage(tr("Exported %1 files to %2").arg(files.size()).arg(folder), 6000);
    return files;
}

QString MainWindow::commandLine() const
{
    QStringList words{"hbac-cli", "train"};
    if (loadedAgent_) {
        words << "--resume" << presetPath_;
    } else {
        words << "--preset" << presetPath_ << "--seed" << QString::number(seed_);
        for (const QString& o : overrides_ + edits_)
            words << "--set" << o;
    }
    QString line = shellLine(words);
    // hbac-cli applies every --set from the start; edits made while the run went on are named.
    QStringList late;
    for (const QString& e : edits_) {
        const qint64 step = editStep_.value(e.section('=', 0, 0), 0);
        if (step > 0)
            late << tr("%1 at plant step %2").arg(e).arg(step);
    }
    if (!late.isEmpty())
        line += tr("  # edited during the run (the line applies them from the start): %1").arg(late.join(", "));
    return line;
}

QStringList MainWindow::exportForPrint(const QString& folder, const TrainingPlots::PrintSize& size)
{
    QString error;
    QStringList files = plots_->exportAllForPrint(folder, size, &error);
    if (files.isEmpty()) {
        statusBar()->showMessage(tr("Export failed: %1").arg(error), 10000);
        return {};
    }
    exportMetricsInto(folder, files);
    statusBar()->showMessage(tr("Exported %1 files for print (%2 × %3 mm, %4 dpi, %5 pt text) to %6")
                                 .arg(files.size())
                                 .arg(size.widthMm, 0, 'f', 0)
                                 .arg(size.heightMm, 0, 'f', 0)
                                 .arg(size.dpi)
                                 .arg(size.fontPt)
                                 .arg(folder),
                             8000);
    return files;
}

QStringList MainWindow::recentFiles()
{
    // At most kMaxRecent existing files, by absolute path, whatever the settings hold.
    QStringList out;
    const QVariant stored = QSettings().value("recent/files");
    if (stored.typeId() != QMetaType::QStringList && stored.typeId() != QMetaType::QString)
        return out;
    const QStringList all = stored.toStringList();
    for (qsizetype i = 0; i < all.size() && i < 4 * kMaxRecent && out.size() < kMaxRecent; ++i) {
        const QString& f = all[i];
        if (!f.isEmpty() && f.size() < 4096 && QFileInfo(f).isAbsolute() && QFileInfo(f).isFile() && !out.contains(f))
            out << f;
    }
    return out;
}

void MainWindow::addRecent(const QString& path)
{
    if (path.isEmpty())
        return;
    const QString absolute = QFileInfo(path).absoluteFilePath();
    QStringList recent = recentFiles();
    recent.removeAll(absolute);
    recent.prepend(absolute);
    while (recent.size() > kMaxRecent)
        recent.removeLast();
    QSettings().setValue("recent/files", recent);
    fillRecentMenu();
}

void MainWindow::fillRecentMenu()
{
    recentMenu_->clear();
    const QStringList recent = recentFiles();
    for (const QString& f : recent)
        recentMenu_->addAction(QFileInfo(f).fileName(), this, [this, f] { openFile(f, true); })
            ->setToolTip(f);
    recentMenu_->setEnabled(!recent.isEmpty());
}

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
                    statusBar()->showMessage(tr("Opened %1 with %2 — press Start")
                                                 .arg(QFileInfo(preset).completeBaseName(), overrides.join(", ")),
                                             10000);
                }
            });

    phases_ = new PhaseStepper(this);
    auto* phaseDock = new QDockWidget(tr("Phases"), this);
    phaseDock->setObjectName("phasesDock");
    auto* phaseScroll = new QScrollArea;
    phaseScroll->setWidget(phases_);
    phaseScroll->setWidgetResizable(true);
    phaseDock->setWidget(phaseScroll);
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
    connect(params_, &ParameterPanel::edited, this, [this](const QString& k, const QString& v) {
        if (const hbac::ParamInfo* info = hbac::findParameter(k.toStdString()))
            editBefore_[k] = ParameterPanel::formatValue(info->get(config_));
        emit parameterRequested(k, v);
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
    splitDockWidget(descDock, lessonDock_, Qt::Vertical);
    splitDockWidget(lessonDock_, phaseDock, Qt::Vertical);
    tabifyDockWidget(phaseDock, paramDock);
    phaseDock->raise();
    resizeDocks({descDock, lessonDock_, phaseDock}, {120, 200, 420}, Qt::Vertical);
    resizeDocks({phaseDock}, {460}, Qt::Horizontal);
    resizeDocks({plotDock}, {420}, Qt::Vertical);

    statusState_ = new QLabel(this);
    statusState_->setObjectName("runState");
    statusBar()->addPermanentWidget(statusState_);
    statusPhase_ = new QLabel(this);
    statusTrial_ = new QLabel(this);
    statusStep_ = new QLabel(this);
    statusRate_ = new QLabel(this);
    for (auto* l : {statusPhase_, statusTrial_, statusStep_, statusRate_})
        statusBar()->addPermanentWidget(l);
}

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
    presetsMenu_ = file->addMenu(tr("&Presets"));
    fillPresetsMenu();
    recentMenu_ = file->addMenu(tr("&Recent files"));
    fillRecentMenu();
    file->addSeparator();
    QAction* save = file->addAction(tr("&Save agent as…"), this, [this] {
        // The agent saved is the one shown when the dialog opened: the run pauses meanwhile.
        const bool wasRunning = last_.running;
        if (wasRunning)
            QMetaObject::invokeMethod(worker_, &TrainingWorker::pause, Qt::BlockingQueuedConnection);
        const QString path = QFileDialog::getSaveFileName(this, tr("Save agent — %1").arg(successCriterionText()),
                                                          suggestedAgentPath(), tr("Agents (*.json)"));
        if (!path.isEmpty()) {
            QSettings().setValue("files/last", QFileInfo(path).absolutePath());
            saveAgent(path);
        }
        if (wasRunning)
            emit startRequested();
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
    connect(plots_, &TrainingPlots::exportAllRequested, exportAllAction, &QAction::trigger);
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
    connect(plots_, &TrainingPlots::exportForPrintRequested, printAction, &QAction::trigger);
    file->addAction(tr("Export event &log…"), this, [this] {
        const QString path = QFileDialog::getSaveFileName(this, tr("Export event log"), "events.txt", "*.txt");
        QString error;
        if (!path.isEmpty() && !exportEvents(path, &error))
            statusBar()->showMessage(tr("Event log not written: %1").arg(error), 10000);
    })->setObjectName("exportEventLog");
    file->addAction(tr("Export cart-pole &frame…"), this, [this] {
        const QString path = QFileDialog::getSaveFileName(this, tr("Export frame"), "cart-pole.png",
                                                          "*.png");
        if (!path.isEmpty())
            view_->grab().save(path, "PNG");
    });
    file->addSeparator();
    QAction* quit = file->addAction(tr("&Quit"), this, &QWidget::close);
    quit->setShortcut(QKeySequence::Quit);

    QMenu* edit = menuBar()->addMenu(tr("&Edit"));
    QAction* undo = params_->undoStack()->createUndoAction(this, tr("&Undo parameter edit"));
    undo->setObjectName("undoParameter");
    undo->setShortcut(QKeySequence::Undo);
    edit->addAction(undo);
    QAction* redo = params_->undoStack()->createRedoAction(this, tr("&Redo parameter edit"));
    redo->setObjectName("redoParameter");
    redo->setShortcuts({QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_Z), QKeySequence::Redo});
    edit->addAction(redo);
    edit->addSeparator();
    QAction* revertAll = edit->addAction(tr("Revert all parameters to the preset"), params_, &ParameterPanel::revertAll);
    revertAll->setObjectName("revertParameters");

    QMenu* run = menuBar()->addMenu(tr("&Run"));
    QToolBar* bar = addToolBar(tr("Run"));
    bar->setObjectName("runToolBar");
    bar->setToolButtonStyle(Qt::ToolButtonTextBesideIcon);
    auto add = [&](const QString& text, const QKeySequence& key, const QString& tip, auto slot) {
        QAction* a = new QAction(text, this);
        a->setShortcut(key);
        a->setToolTip(QString("%1 (%2)").arg(tip, key.toString(QKeySequence::NativeText)));
        connect(a, &QAction::triggered, worker_, slot);
        run->addAction(a);
        bar->addAction(a);
        return a;
    };
    start_ = add(tr("Start"), QKeySequence(Qt::Key_F5), tr("Start or resume training"),
                 &TrainingWorker::start);
    start_->setObjectName("start");
    pause_ = add(tr("Pause"), QKeySequence(Qt::Key_F6), tr("Pause training"), &TrainingWorker::pause);
    pause_->setObjectName("pause");
    pause_->setEnabled(false);
    step_ = add(tr("Step"), QKeySequence(Qt::Key_F7), tr("Advance one control step"),
                &TrainingWorker::stepOnce);
    step_->setObjectName("step");
    stepTrial_ = add(tr("Step trial"), QKeySequence(Qt::Key_F8), tr("Run to the end of the trial"),
                     &TrainingWorker::stepTrial);
    stepTrial_->setObjectName("stepTrial");
    reset_ = new QAction(tr("Reset"), this);
    reset_->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_R));
    reset_->setToolTip(tr("Start the run again with the current parameters (Ctrl+R)"));
    reset_->setObjectName("reset");
    connect(reset_, &QAction::triggered, this, [this] {
        if (hasUnsavedTraining() && confirmDiscard && !confirmDiscard(tr("Reset")))
            return;
        emit resetRequested();
    });
    run->addAction(reset_);
    bar->addAction(reset_);
    QAction* advance = new QAction(tr("Advance phase"), this);
    advance->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_N));
    connect(advance, &QAction::triggered, worker_, &TrainingWorker::advancePhase);
    run->addAction(advance);
    run->addSeparator();
    QAction* copyLine = run->addAction(tr("&Copy as command line"), this, [this] {
        const QString line = commandLine();
        QGuiApplication::clipboard()->setText(line);
        logEvent(tr("copied the command line: %1").arg(line));
        statusBar()->showMessage(tr("Copied: %1").arg(line), 10000);
    });
    copyLine->setObjectName("copyCommandLine");
    copyLine->setToolTip(tr("The hbac-cli line that runs this experiment: the preset, the seed and every edit"));

    bar->addSeparator();
    bar->addWidget(new QLabel(tr(" Speed: "), this));
    speed_ = new QComboBox(this);
    speed_->setObjectName("speed");
    speed_->setToolTip(tr("Real-time playback (the animation runs at the plant's own clock) or "
                          "maximum speed (training as fast as it goes). Ctrl+] / Ctrl+[ change it."));
    for (const char* s : {"0.1×", "0.25×", "0.5×", "1×", "2×", "4×", "maximum"})
        speed_->addItem(QString::fromUtf8(s));
    speed_->setCurrentIndex(3);
    connect(speed_, &QComboBox::currentIndexChanged, this, &MainWindow::applySpeed);
    bar->addWidget(speed_);
    QAction* faster = new QAction(tr("Faster"), this);
    faster->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_BracketRight));
    connect(faster, &QAction::triggered, this, [this] {
        speed_->setCurrentIndex(std::min(speed_->currentIndex() + 1, speed_->count() - 1));
    });
    QAction* slower = new QAction(tr("Slower"), this);
    slower->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_BracketLeft));
    connect(slower, &QAction::triggered, this, [this] {
        speed_->setCurrentIndex(std::max(speed_->currentIndex() - 1, 0));
    });
    run->addAction(faster);
    run->addAction(slower);
    addAction(faster);
    addAction(slower);

    lessonsMenu_ = menuBar()->addMenu(tr("&Lessons"));
    fillLessonsMenu();
    buildViewMenu();
    buildHelpMenu();
}

void MainWindow::fillLessonsMenu()
{
    lessonsMenu_->clear();
    const QDir dir(presetsDirectory() + "/lessons");
    for (const QFileInfo& f : dir.entryInfoList({"*.json"}, QDir::Files, QDir::Name)) {
        const QString path = f.absoluteFilePath();
        QString title = f.completeBaseName();
        try {
            const hbac::Config c = hbac::loadPreset(path.toStdString());
            if (!c.lesson.title.empty())
                title = QString::fromStdString(c.lesson.title);
        } catch (const std::exception&) {
            title += tr(" (does not load)");
        }
        const QString number = f.completeBaseName().section('-', 0, 0);
        if (!number.isEmpty() && number.at(0).isDigit())
            title = tr("Lesson %1: %2").arg(number, title);
        QAction* a = lessonsMenu_->addAction(title, this, [this, path] { openPreset(path, 0, true); });
        a->setToolTip(path);
    }
    if (lessonsMenu_->isEmpty())
        lessonsMenu_->addAction(tr("No lessons found in %1").arg(dir.path()))->setEnabled(false);
}

void MainWindow::buildViewMenu()
{
    QMenu* view = menuBar()->addMenu(tr("&View"));
    presenterAction_ = view->addAction(tr("&Presenter mode"));
    presenterAction_->setObjectName("presenterMode");
    presenterAction_->setCheckable(true);
    presenterAction_->setShortcut(QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_P));
    presenterAction_->setToolTip(tr("Large text, thick lines and a large cart-pole, for a projector"));
    connect(presenterAction_, &QAction::toggled, this, &MainWindow::setPresenterMode);
    QAction* in = view->addAction(tr("Zoom &in"), this, [this] { setZoom(zoom_ * 1.15); });
    in->setObjectName("zoomIn");
    in->setShortcuts({QKeySequence::ZoomIn, QKeySequence(Qt::CTRL | Qt::Key_Equal)});
    QAction* out = view->addAction(tr("Zoom &out"), this, [this] { setZoom(zoom_ / 1.15); });
    out->setObjectName("zoomOut");
    out->setShortcut(QKeySequence::ZoomOut);
    QAction* actual = view->addAction(tr("&Actual size"), this, [this] { setZoom(1.0); });
    actual->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_0));
    QMenu* theme = view->addMenu(tr("&Theme"));
    auto* group = new QActionGroup(this);
    for (const auto& [key, label] : {std::pair{"system", tr("Follow the &system")},
                                     std::pair{"light", tr("&Light")}, std::pair{"dark", tr("&Dark")}}) {
        QAction* a = theme->addAction(label);
        a->setCheckable(true);
        a->setProperty("theme", QString(key));
        a->setObjectName(QString("theme-%1").arg(key));
        a->setChecked(theme_ == key);
        group->addAction(a);
        const QString k = key;
        connect(a, &QAction::triggered, this, [this, k] { setTheme(k); });
    }
    view->addSeparator();
    QMenu* panels = view->addMenu(tr("&Panels"));
    for (QDockWidget* d : findChildren<QDockWidget*>())
        panels->addAction(d->toggleViewAction());
}

void MainWindow::buildHelpMenu()
{
    QMenu* help = menuBar()->addMenu(tr("&Help"));
    QAction* keys = help->addAction(tr("&Keyboard shortcuts"), this, [this] {
        QDialog d(this);
        d.setWindowTitle(tr("Keyboard shortcuts"));
        auto* table = new QTableWidget(0, 2, &d);
        table->setObjectName("shortcutTable");
        table->setHorizontalHeaderLabels({tr("Command"), tr("Shortcut")});
        table->horizontalHeader()->setSectionResizeMode(0, QHeaderView::Stretch);
        table->horizontalHeader()->setSectionResizeMode(1, QHeaderView::ResizeToContents);
        table->verticalHeader()->hide();
        table->setEditTriggers(QAbstractItemView::NoEditTriggers);
        for (const auto& [what, key] : shortcuts()) {
            const int r = table->rowCount();
            table->insertRow(r);
            table->setItem(r, 0, new QTableWidgetItem(what));
            table->setItem(r, 1, new QTableWidgetItem(key));
        }
        auto* box = new QDialogButtonBox(QDialogButtonBox::Close, &d);
        connect(box, &QDialogButtonBox::rejected, &d, &QDialog::reject);
        auto* v = new QVBoxLayout(&d);
        v->addWidget(table);
        v->addWidget(box);
        d.resize(560, 520);
        d.exec();
    });
    keys->setObjectName("helpShortcuts");
    keys->setShortcut(QKeySequence::HelpContents);
    QAction* paper = help->addAction(tr("The &paper"), this, [this] {
        QMessageBox box(this);
        box.setWindowTitle(tr("The paper"));
        box.setTextFormat(Qt::RichText);
        box.setText(paperReference());
        box.exec();
    });
    paper->setObjectName("helpPaper");
    help->addSeparator();
    QAction* about = help->addAction(tr("&About HBAC Workbench"), this, [this] {
        QMessageBox::about(this, tr("About HBAC Workbench"), aboutText());
    });
    about->setObjectName("helpAbout");
    help->addAction(tr("About &Qt"), qApp, &QApplication::aboutQt);
}

QString MainWindow::paperReference()
{
    return tr("<p>J. W. Jameson, <i>Reinforcement Control with Hierarchical Backpropagated Adaptive "
              "Critics</i>, 1990.</p>"
              "<p><b>Where to find what</b><br>"
              "Sec. 2: the BAC — action, model and critic networks (Indirect BAC), and the Direct BAC; "
              "eq. 10 (what the critic predicts), eqs. 19, 20, 30 (how the networks learn).<br>"
              "Sec. 3: the cart-pole (eqs. cp1–cp2), the reinforcement (eq. 22), Table 1.<br>"
              "Sec. 4: the two-level BAC with an explicit low-level role (eq. 40, N = 40), "
              "phases I–IV, Table 2.<br>"
              "Sec. 5: Response Induction (eqs. 53, 60, 64 and 70, k1 = .35, k2 = .14), Figure 5.<br>"
              "Sec. 6–7: role identification, automatic phase switching, more levels.</p>"
              "<p>Every parameter's tooltip names the equation or section it comes from; "
              "<b>Lessons</b> walks through the paper.</p>");
}

QString MainWindow::aboutText()
{
    return tr("<h3>HBAC Workbench %1</h3>"
              "<p>Learn and explore hierarchical backpropagated adaptive critics: the single-level "
              "BAC, the two-level BAC with its phases I–IV, and Response Induction, on the "
              "cart-pole of J. W. Jameson's 1990 paper.</p>"
              "<p>Built with Qt %2.</p>")
        .arg(QString::fromLatin1(hbac::kVersion), QString::fromLatin1(qVersion()));
}

void MainWindow::applySpeed()
{
    const QString t = speed_->currentText();
    const bool max = speed_->currentIndex() == speed_->count() - 1;
    double factor = 1.0;
    if (!max) {
        QString n = t;
        n.remove(QChar(0x00D7));
        factor = n.toDouble();
    }
    emit speedRequested(factor, max);
}

void MainWindow::setSpeedText(const QString& text)
{
    if (text == "max" || text == "maximum") {
        speed_->setCurrentIndex(speed_->count() - 1);
    } else {
        const double f = text.toDouble();
        int best = 3;
        double bestErr = 1e9;
        for (int i = 0; i + 1 < speed_->count(); ++i) {
            QString n = speed_->itemText(i);
            n.remove(QChar(0x00D7));
            const double err = std::abs(n.toDouble() - f);
            if (err < bestErr) {
                bestErr = err;
                best = i;
            }
        }
        speed_->setCurrentIndex(best);
    }
    applySpeed();
}

QString MainWindow::presetsDirectory()
{
    return QString::fromStdString(hbac::findPresetsDirectory(
        QCoreApplication::applicationDirPath().toStdString(), HBAC_SOURCE_PRESETS));
}

void MainWindow::fillPresetsMenu()
{
    presetsMenu_->clear();
    const QDir dir(presetsDirectory());
    for (const QFileInfo& f : dir.entryInfoList({"*.json"}, QDir::Files, QDir::Name)) {
        const QString path = f.absoluteFilePath();
        presetsMenu_->addAction(f.completeBaseName(), this, [this, path] { openPreset(path, 0, true); });
    }
}

bool MainWindow::openPreset(const QString& path, quint64 seed, bool interactive,
                            const QStringList& overrides)
{
    try {
        hbac::Config c = hbac::loadPreset(path.toStdString());
        for (const QString& o : overrides)
            hbac::applyAssignment(c, o.toStdString());
        if (interactive && hasUnsavedTraining() && confirmDiscard && !confirmDiscard(tr("Open a preset")))
            return false;
        if (seed == 0)
            seed = static_cast<quint64>(c.experiment.seed);
        presetPath_ = path;
        loadedAgent_ = false;
        openPending_ = true;
        overrides_ = overrides;
        edits_.clear();
        editStep_.clear();
        experiments_->setPreset(path, overrides);
        emit loadRequested(c, seed);
        return true;
    } catch (const std::exception& e) {
        const QString msg = QString::fromUtf8(e.what());
        statusBar()->showMessage(tr("Preset not loaded: %1").arg(msg), 10000);
        logEvent(tr("preset %1 not loaded: %2").arg(path, msg));
        emit presetRejected(msg);
        if (interactive && showError)
            showError(tr("Cannot open preset"), tr("%1\n\nThe current run goes on unchanged.").arg(msg));
        return false;
    }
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

void MainWindow::onLoaded(const hbac::Config& c, quint64 seed)
{
    config_ = c;
    seed_ = seed;
    const bool agentLoadedNow = !pendingAgent_.isEmpty();
    const bool opened = openPending_ || agentLoadedNow;
    if (agentLoadedNow) {
        presetPath_ = pendingAgent_;
        loadedAgent_ = true;
        openPending_ = true;
        overrides_.clear();
        pendingAgent_.clear();
    }
    // A freshly loaded preset or agent has nothing unsaved.
    savedGeneration_ = last_.generation + 1;
    savedAtStep_ = -1;
    // The last preset is only ever a preset: an agent is remembered among the recent files.
    if (!loadedAgent_ && !presetPath_.isEmpty())
        QSettings().setValue("files/lastPreset", QFileInfo(presetPath_).absoluteFilePath());
    addRecent(presetPath_);
    const nlohmann::json j = hbac::configToJson(c);
    if (openPending_ || openedConfig_.is_null()) {
        openedConfig_ = j;
        openPending_ = false;
    }
    params_->setKeys(panelKeys(c), j, openedConfig_);
    lesson_->setLesson(c.lesson);
    shownPhase_.clear();
    // The Lesson dock is there for lessons; View → Panels shows it for any preset.
    lessonDock_->setVisible(!c.lesson.empty());
    if (!c.lesson.empty()) {
        lessonDock_->raise();
        if (auto* desc = findChild<QDockWidget*>("presetDock"); desc && !lessonDock_->isFloating())
            resizeDocks({desc, lessonDock_}, {110, 460}, Qt::Vertical);
    }
    view_->setLimits(c.plant.x_limit, c.plant.theta_limit_deg * M_PI / 180.0, c.plant.force_max,
                     c.plant.pole_length);
    description_->setText(QString("<b>%1</b> (seed %2)%3<br>%4")
                              .arg(QFileInfo(presetPath_).fileName().toHtmlEscaped())
                              .arg(seed)
                              .arg(overrides_.isEmpty()
                                       ? QString()
                                       : QString(" with <b>%1</b>").arg(overrides_.join(", ").toHtmlEscaped()))
                              .arg(QString::fromStdString(c.description).toHtmlEscaped()));
    setWindowTitle(tr("HBAC Workbench — %1").arg(QFileInfo(presetPath_).completeBaseName()));
    loggedPhase_ = -1;
    loggedFinish_ = false;
    if (agentLoadedNow)
        logEvent(tr("opened agent %1").arg(presetPath_));
    else if (opened)
        logEvent(tr("opened preset %1, seed %2%3")
                     .arg(presetPath_)
                     .arg(seed)
                     .arg(overrides_.isEmpty() ? QString() : tr(" with %1").arg(overrides_.join(' '))));
    else
        logEvent(tr("reset"));
    if (agentLoadedNow)
        emit agentLoaded(presetPath_);
}

void MainWindow::logEvent(const QString& what)
{
    const QString line = tr("[trial %1, step %2] %3").arg(last_.trials).arg(last_.totalSteps).arg(what);
    events_ << line;
    if (eventLog_)
        eventLog_->appendPlainText(line);
}

bool MainWindow::exportEvents(const QString& path, QString* error) const
{
    return TrainingPlots::writeBytes(path, (events_.join('\n') + '\n').toUtf8(), error);
}

void MainWindow::onParameterApplied(const QString& key, bool live, const QString& error)
{
    emit parameterApplied(key, live, error);
    if (!error.isEmpty()) {
        statusBar()->showMessage(tr("Not applied: %1").arg(error), 10000);
        params_->setValues(hbac::configToJson(config_)); // show the values in force again
        params_->setError(key, tr("Not applied: %1").arg(error));
        logEvent(tr("edit of %1 refused: %2").arg(key, error));
        return;
    }
    QString value;
    if (const hbac::ParamInfo* info = hbac::findParameter(key.toStdString()))
        value = ParameterPanel::formatValue(info->get(config_));
    // Sweeps start from what the window runs: the preset as opened and every edit since, the
    // latest value of each key.
    const QString prefix = key + "=";
    edits_.erase(std::remove_if(edits_.begin(), edits_.end(), [&prefix](const QString& e) { return e.startsWith(prefix); }),
                 edits_.end());
    if (!value.isEmpty() && params_->isModified(key)) {
        edits_ << prefix + value;
        editStep_[key] = last_.totalSteps;
    }
    if (!loadedAgent_)
        experiments_->setPreset(presetPath_, overrides_ + edits_);
    logEvent(tr("edited %1 (%2): %3 → %4%5")
                 .arg(ParameterPanel::label(key), key, editBefore_.value(key), value,
                      live ? QString() : tr(", applies on reset")));
    statusBar()->showMessage(live ? tr("%1 = %2 applied at the next step").arg(ParameterPanel::label(key), value)
                                  : tr("%1 = %2 will apply when the run is reset (Ctrl+R)")
                                        .arg(ParameterPanel::label(key), value),
                             6000);
}

void MainWindow::showSnapshot(const Snapshot& s)
{
    if (s.generation != shownGeneration_) {
        shownGeneration_ = s.generation;
        plots_->reset(s.plans);
    }
    if (!s.trialSteps.isEmpty()) {
        QVector<double> trial(s.trialSteps.size());
        for (int i = 0; i < trial.size(); ++i)
            trial[i] = s.firstTrial + i + 1;
        plots_->addTrials(trial, s.trialSteps, s.trialDeltas);
    }
    plots_->setTraces(s.t, s.p, s.r, s.theta, s.plan, s.hierarchical ? s.planY : QVector<double>());
    // Where each phase after the first began, on steps per trial.
    QVector<TrainingPlots::PhaseMark> marks;
    double before = 0.0;
    for (int i = 0; i < s.phaseIndex && static_cast<std::size_t>(i) < s.phases.size(); ++i) {
        before += s.phases[static_cast<std::size_t>(i)].trials;
        marks.push_back({before + 0.5, tr("phase %1").arg(QString::fromStdString(s.phases[static_cast<std::size_t>(i) + 1].name))});
    }
    plots_->setPhaseMarks(marks);
    plots_->replot();

    const QString phaseName = s.phases.empty() ? QString()
                                               : QString::fromStdString(s.phases[static_cast<std::size_t>(s.phaseIndex)].name);
    if (phaseName != shownPhase_) {
        shownPhase_ = phaseName;
        lesson_->setPhase(phaseName);
        QStringList names;
        for (const auto& p : s.phases)
            names << QString::fromStdString(p.name);
        lesson_->setRunPhases(names);
    }
    lesson_->setFinished(s.finished);
    CartPoleView::Frame f;
    f.x = s.state.x;
    f.theta = s.state.theta;
    f.force = s.force;
    f.planAngle = s.planAngle;
    f.trial = s.trials + (s.finished ? 0 : 1);
    f.step = s.stepInTrial;
    f.phase = s.hierarchical ? phaseName : QString();
    if (s.pretrainingLeft > 0)
        f.note = tr("training the model on random actions first: %L1 steps left").arg(s.pretrainingLeft);
    view_->setFrame(f);

    QVector<PhaseStepper::Row> rows;
    for (const auto& p : s.phases) {
        PhaseStepper::Row r;
        r.name = QString::fromStdString(p.name);
        r.description = QString::fromStdString(p.description);
        r.criterion = QString::fromStdString(p.criterion);
        r.trials = p.trials;
        r.steps = p.steps;
        r.finished = p.finished;
        r.success = p.success;
        r.endedBy = QString::fromStdString(p.endedBy);
        rows.push_back(r);
    }
    phases_->setPhases(rows, s.phaseIndex, s.automatic, s.hierarchical && !s.finished);

    statusPhase_->setText(tr("phase %1").arg(phaseName));
    statusTrial_->setText(tr("trial %1").arg(f.trial));
    if (s.pretrainingLeft > 0)
        statusStep_->setText(tr("model pretraining: %L1 steps left").arg(s.pretrainingLeft));
    else
        statusStep_->setText(tr("step %1 (total %2)").arg(s.stepInTrial).arg(s.totalSteps));
    statusRate_->setText(tr("%1 steps/s").arg(s.stepsPerSecond, 0, 'f', 0));
    // What the run is doing, always in words; Start only where it can start.
    QString state;
    if (s.running)
        state = tr("Running");
    else if (s.finished)
        state = s.success ? tr("Finished: success in trial %1").arg(s.trials)
                          : tr("Finished: no success, trial limit reached (%1 trials)").arg(s.trials);
    else
        state = s.totalSteps == 0 && s.trials == 0 ? tr("Paused (not started)") : tr("Paused");
    statusState_->setText("<b>" + state.toHtmlEscaped() + "</b>");
    start_->setEnabled(!s.running && !s.finished);
    start_->setToolTip(s.finished ? tr("The run has finished; Reset (Ctrl+R) starts it again")
                                  : tr("Start or resume training"));
    if (s.generation == savedGeneration_ && savedAtStep_ < 0)
        savedAtStep_ = s.totalSteps; // the first snapshot of a loaded run
    last_ = s;
    if (s.phaseIndex != loggedPhase_ && s.phaseIndex >= 0 && static_cast<std::size_t>(s.phaseIndex) < s.phases.size()) {
        if (loggedPhase_ >= 0 || s.phases.size() > 1)
            logEvent(tr("phase %1 started")
                         .arg(QString::fromStdString(s.phases[static_cast<std::size_t>(s.phaseIndex)].name)));
        loggedPhase_ = s.phaseIndex;
    }
    if (s.finished && !loggedFinish_) {
        loggedFinish_ = true;
        logEvent(s.success ? tr("finished: success") : tr("finished: no success (trial limit)"));
    }
    emit snapshotShown(s);
}
