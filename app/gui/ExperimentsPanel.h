#pragma once
// The Experiments dock: runs a preset over a range of seeds (and optionally a grid) on a pool of
// threads separate from the interactive run, with progress, an estimate of the time left and
// cancel, and shows the results as a table with the columns of the paper's Tables 1 and 2.
// "Reproduce the paper" runs Table 1, Table 2 and the RI experiment and shows ours beside the
// paper's.

#include "hbac/GridSweep.hpp"

#include <nlohmann/json.hpp>

#include <QElapsedTimer>
#include <QFutureWatcher>
#include <QWidget>

#include <memory>

class QLabel;
class QLineEdit;
class QProgressBar;
class QPushButton;
class QSpinBox;
class QTableWidget;
class QTimer;

class ExperimentsPanel : public QWidget {
    Q_OBJECT
public:
    explicit ExperimentsPanel(QWidget* parent = nullptr);
    ~ExperimentsPanel() override;

    /// The preset the next sweep runs.
    void setPreset(const QString& path);
    /// Starts a sweep of seeds first..last (and the grid, "key=v1,v2 key2=..." or empty).
    bool runSweep(quint64 first, quint64 last, const QString& grid = {});
    /// Runs the paper's experiments (Table 1, Table 2, RI), one after the other.
    void reproducePaper();
    void cancel();
    bool running() const;

    QTableWidget* table() const { return table_; }
    QPushButton* runButton() const { return run_; }
    QPushButton* cancelButton() const { return cancel_; }
    /// The JSON results shown in the table, one per sweep (a reproduction makes several).
    const std::vector<nlohmann::json>& results() const { return results_; }

signals:
    void finished(bool cancelled);

private:
    struct Job {
        QString label, paperSr, paperN, paperM;
        hbac::GridSweepSpec spec;
    };
    void startNext();
    void onJobDone();
    void addRows(const Job& job, const nlohmann::json& result);
    void updateProgress();

    QString preset_;
    QLineEdit* seeds_;
    QLineEdit* grid_;
    QPushButton* run_;
    QPushButton* reproduce_;
    QPushButton* cancel_;
    QProgressBar* progress_;
    QLabel* eta_;
    QTableWidget* table_;
    QTimer* tick_;
    QElapsedTimer clock_;
    std::vector<Job> queue_;
    Job current_;
    std::unique_ptr<hbac::SweepControl> control_;
    QFutureWatcher<nlohmann::json> watcher_;
    std::vector<nlohmann::json> results_;
    int doneBefore_ = 0, totalAll_ = 0;
    bool cancelled_ = false;
};
