#pragma once
// The workbench window: the cart-pole view in the middle, docks for the live plots, the phase
// stepper and the parameters, a toolbar of run controls, and a status bar. Training runs in a
// TrainingWorker on its own thread; this window only sends it commands and shows its snapshots.

#include "Snapshot.h"

#include "hbac/Config.hpp"

#include <QMainWindow>
#include <QThread>

class CartPoleView;
class PhaseStepper;
class ParameterPanel;
class QAction;
class QComboBox;
class QLabel;
class QMenu;
class TrainingPlots;
class TrainingWorker;

class MainWindow : public QMainWindow {
    Q_OBJECT
public:
    explicit MainWindow(QWidget* parent = nullptr);
    ~MainWindow() override;

    /// Loads a preset file; false (and a message in the status bar, and in a dialog when
    /// `interactive`) when it cannot be read. The current run then goes on untouched.
    bool openPreset(const QString& path, quint64 seed = 1, bool interactive = false);
    void setSpeedText(const QString& text); ///< "max" or a factor such as "1" or "0.5"

    TrainingWorker* worker() const { return worker_; }
    CartPoleView* view() const { return view_; }
    TrainingPlots* plots() const { return plots_; }
    PhaseStepper* phaseStepper() const { return phases_; }
    ParameterPanel* parameters() const { return params_; }
    const Snapshot& lastSnapshot() const { return last_; }
    QString presetPath() const { return presetPath_; }

    /// The folder the bundled presets are read from.
    static QString presetsDirectory();

signals:
    void snapshotShown(const Snapshot& s);
    void presetRejected(const QString& message);

protected:
    void closeEvent(QCloseEvent* e) override;

private:
    void buildActions();
    void buildDocks();
    void fillPresetsMenu();
    void showSnapshot(const Snapshot& s);
    void onLoaded(const hbac::Config& c, quint64 seed);
    void onParameterApplied(const QString& key, bool live, const QString& error);
    void applySpeed();

    QThread thread_;
    TrainingWorker* worker_;
    CartPoleView* view_;
    TrainingPlots* plots_;
    PhaseStepper* phases_;
    ParameterPanel* params_;
    QLabel* description_;
    QLabel* statusPhase_;
    QLabel* statusTrial_;
    QLabel* statusStep_;
    QLabel* statusRate_;
    QComboBox* speed_;
    QMenu* presetsMenu_;
    QAction* start_;
    QAction* pause_;
    QAction* step_;
    QAction* stepTrial_;
    QAction* reset_;
    Snapshot last_;
    quint64 shownGeneration_ = ~0ULL;
    hbac::Config config_;
    QString presetPath_;
};
