#pragma once
// The workbench window: the cart-pole view in the middle, docks for the live plots, the phase
// stepper and the parameters, a toolbar of run controls, and a status bar. Training runs in a
// TrainingWorker on its own thread; this window only sends it commands and shows its snapshots.

#include "Appearance.h"
#include "Session.h"
#include "Snapshot.h"
#include "TrainingPlots.h"
#include "WorkerClient.h"

#include "hbac/Config.hpp"

#include <nlohmann/json.hpp>

#include <QMainWindow>
#include <QMap>

#include <functional>
#include <memory>

class CartPoleView;
class EventLog;
class ExperimentsPanel;
class LessonPanel;
class NetworkInspector;
class PhaseStepper;
class ParameterPanel;
class QAction;
class QComboBox;
class QDockWidget;
class QLabel;
class QMenu;
class TrainingPlots;
class TrainingWorker;

class MainWindow : public QMainWindow {
    Q_OBJECT
public:
    explicit MainWindow(QWidget* parent = nullptr);
    ~MainWindow() override;

    /// Loads a preset file, with `overrides` ("key=value", as `hbac-cli --set`) applied; false
    /// (and a message in the status bar, and in a dialog when `interactive`) when it cannot be
    /// read or an override is invalid. The current run then goes on untouched. Interactive, it
    /// asks before discarding unsaved training. Seed 0: the preset's own (experiment.seed).
    bool openPreset(const QString& path, quint64 seed = 1, bool interactive = false,
                    const QStringList& overrides = {});
    /// Opens a preset (at `seed`; 0: its own experiment.seed) or a saved agent, whichever the
    /// file is.
    /// False when a preset does not load (agents load asynchronously: agentRejected follows).
    bool openFile(const QString& path, bool interactive = false, quint64 seed = 0);
    /// Loads a saved agent (asynchronously; agentLoaded or agentRejected follows).
    void openAgent(const QString& path, bool interactive = false);
    /// Saves the agent (asynchronously; agentSaved follows).
    void saveAgent(const QString& path);
    /// Pauses the run and shows the paused state at once (the worker's last snapshot); whether
    /// it was running.
    bool pauseAndShow();
    /// Writes every plot (PNG, PDF, SVG), its data (CSV), the per-trial metrics (metrics.csv)
    /// and a frame of the cart-pole view (cart-pole.png) into a folder.
    QStringList exportAll(const QString& folder, int width = 1200, int height = 700);
    /// The same for print: every plot at a size on paper, with text of a size in points
    /// (TrainingPlots::PrintSize), its data, the metrics and a frame of the view at that dpi.
    QStringList exportForPrint(const QString& folder, const TrainingPlots::PrintSize& size);
    /// What the window asks its user: whether to save unsaved training before it is discarded
    /// (and where), whether to quit a session whose sweeps are not kept, and why a file opened
    /// by hand (menu, drop, command line) did not load. The window asks with dialogs; without
    /// Questions (setQuestions(nullptr): scripted runs, measurements) it asks nothing and goes
    /// on as if told to. Tests answer through Questions of their own.
    enum class UnsavedAnswer { Save, Discard, Cancel };
    class Questions {
    public:
        virtual ~Questions() = default;
        virtual UnsavedAnswer askUnsaved(const QString& what) = 0;
        virtual QString askSavePath() = 0; ///< after Save: where (empty: cancelled)
        virtual bool confirmLoseSweeps(int sweeps) = 0;
        virtual void showError(const QString& title, const QString& message) = 0;
    };
    void setQuestions(std::unique_ptr<Questions> questions);
    Questions* questions() const { return questions_.get(); }
    /// Asked before unsaved training is discarded: pauses the run, asks (and after Save saves
    /// where it is told, a failed save keeping the training), and resumes it unless the answer
    /// is to go on. Whether to go on; always without Questions.
    bool confirmDiscard(const QString& what);
    bool hasUnsavedTraining() const;
    /// A message in the status bar for `ms` milliseconds (0: until the next): cut short with
    /// "…" where it would not fit beside the run's figures, whole in the bar's tooltip.
    void showStatus(const QString& message, int ms = 0);
    void setSpeedText(const QString& text); ///< "max" or a factor such as "1" or "0.5"

    TrainingWorker* worker() const { return client_.worker(); }
    /// The worker, through typed calls queued onto its thread.
    WorkerClient& client() { return client_; }
    /// An edit of a parameter, from any panel or a script: logged with the value it replaces and
    /// sent to the worker (parameterApplied answers).
    void requestParameter(const QString& key, const QString& value);
    CartPoleView* view() const { return docks_.view; }
    TrainingPlots* plots() const { return docks_.plots; }
    PhaseStepper* phaseStepper() const { return docks_.phases; }
    ParameterPanel* parameters() const { return docks_.params; }
    ExperimentsPanel* experiments() const { return docks_.experiments; }
    const Snapshot& lastSnapshot() const { return last_; }
    QString presetPath() const { return session_.presetPath; }
    /// Why writing `path` would destroy the file this run was opened from (the preset, or the
    /// agent file unless `agent`: an agent saved over its own file is the resume in place);
    /// empty when it would not.
    QString overwritesInput(const QString& path, bool agent) const;
    /// The recent files the settings hold, validated: at most kMaxRecent existing files, by
    /// absolute path.
    static QStringList recentFiles();
    static constexpr int kMaxRecent = 10;

    /// Brings a panel to the front: a dock ("plots", "experiments", "inspector", "phases",
    /// "parameters", "lesson") or a
    /// view of the Experiments dock ("table", "curves", "heatmap"). False for an unknown name.
    bool showPanel(const QString& name);
    static QStringList panelNames();

    /// Presenter mode: fonts, lines and the cart-pole view scaled up for a projector.
    void setPresenterMode(bool on);
    /// The least height of each live plot in presenter mode [px].
    static constexpr int kPresenterPlotHeight = 220;
    bool presenterMode() const { return look_.presenter(); }
    /// Zoom of the whole window's text and lines (Ctrl +/-), 1 = the system's size.
    void setZoom(double zoom);
    double zoom() const { return look_.zoom(); }
    /// The effective scale: zoom times the presenter factor.
    double scale() const;
    /// "system" (follow the desktop's palette), "light" or "dark".
    bool setTheme(const QString& theme);
    QString theme() const { return look_.theme(); }
    /// Whether zoom, presenter mode and theme are remembered for the next session (scripted
    /// runs switch it off).
    void setPersistView(bool on) { look_.setPersist(on); }
    /// Every action that has a keyboard shortcut, as (menu path, shortcut) rows.
    QList<QPair<QString, QString>> shortcuts() const;
    /// Which success criterion the run uses (experiment.success), in words, and whether it has
    /// been met: shown when an agent is saved.
    QString successCriterionText() const;
    /// The hbac-cli line that runs this experiment (Run → Copy as command line): the preset, the
    /// seed and every edit in order, or --resume for an agent; edits made while the run went on
    /// are named, with their step, after a #.
    QString commandLine() const;
    /// The name Save agent suggests: <preset>-seed<N>-trial<T>.json, in the folder last used.
    QString suggestedAgentPath() const;
    /// The event log (its dock): opens, resets, phase changes, edits (old → new), saves, sweeps,
    /// errors, each with the trial and step.
    QStringList events() const;
    void logEvent(const QString& what);
    bool exportEvents(const QString& path, QString* error = nullptr) const;
    LessonPanel* lesson() const { return docks_.lesson; }
    NetworkInspector* inspector() const { return docks_.inspector; }
    static QString paperReference();
    static QString aboutText();

    /// The folder the bundled presets are read from.
    static QString presetsDirectory();

signals:
    /// A snapshot of the run has reached the window: each dock that shows the run takes it from
    /// here (the plots, the cart-pole view, the Phases and the Lesson docks), before the window
    /// shows the rest.
    void snapshotArrived(const Snapshot& s);
    /// ... and the window has shown it too.
    void snapshotShown(const Snapshot& s);
    void presetRejected(const QString& message);
    void agentLoaded(const QString& path);
    void agentRejected(const QString& message);
    void agentSaved(const QString& path, const QString& error);
    /// The worker's answers, re-emitted on the GUI thread.
    void runningChanged(bool running);
    void parameterApplied(const QString& key, bool live, const QString& error);

protected:
    void closeEvent(QCloseEvent* e) override;
    void changeEvent(QEvent* e) override;
    void showEvent(QShowEvent* e) override;
    void resizeEvent(QResizeEvent* e) override;
    void dragEnterEvent(QDragEnterEvent* e) override;
    void dropEvent(QDropEvent* e) override;

private:
    class DialogQuestions;
    std::unique_ptr<Questions> questions_;
    void buildActions();
    void buildDocks();
    void fillPresetsMenu();
    void fillLessonsMenu();
    void buildViewMenu();
    void buildHelpMenu();
    void applyLook();
    void arrangeForPresenter();
    void restoreLayoutBeforePresenter();
    void shortDockTitles(bool on);
    /// Shrinks the window to the available geometry of its screen and moves it inside.
    void fitToScreen();
    /// The per-trial metrics (metrics.csv) of an export into `folder`, added to `files`; the
    /// folder remembered for the next export.
    void exportMetricsInto(const QString& folder, QStringList& files);
    void showSnapshot(const Snapshot& s);
    void onLoaded(const hbac::Config& c, quint64 seed);
    void onParameterApplied(const QString& key, bool live, const QString& error);
    void applySpeed();
    void addRecent(const QString& path);

    void fillRecentMenu();

    WorkerClient client_;
    Snapshot last_;
    quint64 shownGeneration_ = ~0ULL;
    /// k1 on the delta_i plot under Response Induction (Figure 5), nothing otherwise.
    void showInductionLevel();
    /// How the window looks: zoom, presenter mode and theme (application-wide).
    Appearance look_;
    /// The window's layout: presenter mode's, what it puts back after it, and the first show's.
    struct Layout {
        bool presenter = false; ///< arranged for presenter mode
        QByteArray beforePresenter;
        QRect geometryBeforePresenter;
        int restoreChecks = 0;
        int restoreSettled = 0;
        bool shownOnce = false;
        bool defaultLayout = false; ///< no saved layout was restored: the docks have the default sizes
    } layout_;
    /// The run the window shows: what was opened (preset or agent), its seed, the edits since, and when it was last saved.
    Session session_;
    /// The run's actions, the menus filled as the window runs, and the speed box.
    struct Controls {
        QAction* start = nullptr;
        QAction* pause = nullptr;
        QAction* step = nullptr;
        QAction* stepTrial = nullptr;
        QAction* reset = nullptr;
        QAction* advance = nullptr; ///< Run → Advance phase, on the toolbar too
        QAction* presenterAction = nullptr;
        QMenu* presetsMenu = nullptr;
        QMenu* lessonsMenu = nullptr;
        QMenu* recentMenu = nullptr;
        QComboBox* speed = nullptr;
    } controls_;
    /// The view and the docks' widgets, each of which shows its part of a snapshot.
    struct Docks {
        CartPoleView* view = nullptr;
        TrainingPlots* plots = nullptr;
        PhaseStepper* phases = nullptr;
        ParameterPanel* params = nullptr;
        ExperimentsPanel* experiments = nullptr;
        LessonPanel* lesson = nullptr;
        NetworkInspector* inspector = nullptr;
        QDockWidget* lessonDock = nullptr;
        EventLog* eventLog = nullptr;
        QLabel* description = nullptr;
    } docks_;
};
