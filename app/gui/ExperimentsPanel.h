#pragma once
// The Experiments dock: runs a preset over a range of seeds (and optionally a grid) on a pool of
// threads separate from the interactive run, with progress, an estimate of the time left and
// cancel, and shows the results as a table with the columns of the paper's Tables 1 and 2, as
// learning curves across seeds (median and interquartile band, overlaid), and, for a grid over
// one or two keys, as heatmaps of the success ratio and the mean trials to success whose cells
// open their configuration in the interactive run. "Reproduce the paper" runs Table 1, Table 2 and
// the RI experiment and shows ours beside the paper's. Everything exports (CSV, Markdown, PNG,
// PDF, SVG).

#include "hbac/GridSweep.hpp"

#include <nlohmann/json.hpp>

#include <QElapsedTimer>
#include <QFutureWatcher>
#include <QWidget>

#include <functional>
#include <memory>

class CurveBandPlot;
class QCustomPlot;
class QCheckBox;
class QDialog;
class QLabel;
class QLineEdit;
class QProgressBar;
class QPushButton;
class QSpinBox;
class QTabWidget;
class QTableView;
class SweepTableModel;
class QTimer;
class SweepHeatmap;
class StudyChart;

class ExperimentsPanel : public QWidget {
    Q_OBJECT
public:
    explicit ExperimentsPanel(QWidget* parent = nullptr);
    ~ExperimentsPanel() override;

    /// The preset the next sweep runs, with `overrides` ("key=value") applied.
    void setPreset(const QString& path, const QStringList& overrides = {});
    /// Starts a sweep of seeds first..last (and the grid, "key=v1,v2 key2=..." or empty).
    bool runSweep(quint64 first, quint64 last, const QString& grid = {});
    /// Where the paper's presets are read from (by default, the folder of the open preset).
    void setPresetsDirectory(const QString& dir) { presetsDir_ = dir; }
    /// Runs the paper's experiments (Table 1, Table 2, RI), one after the other.
    void reproducePaper();
    void cancel();
    bool running() const;
    /// Why the last runSweep() or reproducePaper() did not start (empty when it did).
    QString lastError() const { return lastError_; }

    /// The grid for RI parameter tuning (k1 x k2), filled into the grid field.
    static QString riTuningGrid();
    /// The table as CSV (a header of the columns, then one line per row) or as Markdown.
    QString tableCsv() const;
    QString tableMarkdown() const;
    /// Writes the table as CSV or Markdown (by the extension: .csv, .md); the old file is kept
    /// on failure. False and the error on failure.
    bool exportTable(const QString& path, QString* error = nullptr) const;
    /// Writes into `folder`: the table (table.csv, table.md), the results (results.json), the
    /// learning curves (PNG, PDF, SVG, CSV) and, after a grid sweep, both heatmaps (PNG, PDF,
    /// SVG). Returns the files written, or nothing and the error.
    QStringList exportAll(const QString& folder, QString* error = nullptr, int width = 1200,
                          int height = 700) const;

    QTableView* table() const { return table_; }
    /// The rows of the table (the sweeps shown), which its exports are written from.
    SweepTableModel* tableModel() const { return model_; }
    CurveBandPlot* curves() const { return curves_; }
    SweepHeatmap* heatmap() const { return heatmap_; }
    QTabWidget* views() const { return views_; }
    QCheckBox* overlayBox() const { return overlay_; }
    QCheckBox* controlsBox() const { return controls_; }
    QPushButton* runButton() const { return run_; }
    QPushButton* cancelButton() const { return cancel_; }
    /// Opens a study's output (hbac-cli study, or merge of its shards) and shows its figure and
    /// table in a window of its own (studyWindow()); false with the problem (named) in *error for a file that is not
    /// one, or whose summary is not what its runs give.
    bool openStudy(const QString& path, QString* error = nullptr);
    StudyChart* studyChart() const { return study_; }
    QDialog* studyWindow() const { return studyWindow_; }
    /// The study's table as shown under its figure (Markdown), empty before one is opened.
    QString studyTable() const;
    QPushButton* openStudyButton() const { return openStudy_; }

    /// The JSON results shown in the table, one per sweep (a reproduction makes several).
    const std::vector<nlohmann::json>& results() const { return results_; }

    /// The sweeps of this session, oldest first; each a batch of experiments and their results.
    int historyCount() const;
    QString historyTitle(int index) const;
    /// Shows a sweep of the history again (its table, curves and heatmap).
    void showHistory(int index);
    void deleteHistory(int index);
    /// Opens the tables of two sweeps of the history side by side (with the command line of
    /// each); the dialog, or null for an index out of range.
    QWidget* compareHistory(int a, int b);
    /// The hbac-cli sweep lines that run the sweep shown (one per experiment of a batch), or
    /// before any sweep, the one the form would start.
    QStringList sweepCommandLines() const;
    /// Puts sweepCommandLines() on the clipboard.
    void copyCommandLine();
    /// Chooses which seed of a heatmap cell opens: given one line per seed, the index chosen or
    /// -1. By default a list to pick from (with one seed, that seed at once); tests replace it.
    std::function<int(const QStringList& seeds)> chooseSeed;

signals:
    void finished(bool cancelled);
    /// A heatmap cell was clicked: open `preset` with `overrides` ("key=value") at `seed`.
    void configurationRequested(const QString& preset, const QStringList& overrides, quint64 seed);
    /// The sweep's command lines were copied (one per line).
    void commandLineCopied(const QString& lines);

private:
    struct Job {
        QString label, paperSr, paperN, paperM;
        QStringList overrides; ///< applied to the preset before the grid ("key=value")
        hbac::GridSweepSpec spec;
    };
    struct Entry {
        QString title;
        std::vector<Job> jobs;
        std::vector<nlohmann::json> results;
    };
    std::vector<Entry> history_;
    std::vector<Job> doneJobs_; ///< the jobs of results_, in order
    int historySerial_ = 0;
    class QComboBox* historyBox_ = nullptr;
    QPushButton* deleteHistory_ = nullptr;
    QPushButton* compare_ = nullptr;
    QPushButton* copyLine_ = nullptr;
    void startNext();
    void onJobDone();
    void addRows(const Job& job, const nlohmann::json& result);
    static void addRowsTo(SweepTableModel* model, const Job& job, const nlohmann::json& result, CurveBandPlot* curves);
    static QTableView* newTable(QWidget* parent, SweepTableModel* model);
    static QString commandLineFor(const Job& job);
    /// The heatmap of the sweep running, cell by cell as their seeds finish.
    void showHeatmapSoFar();
    struct CellSoFar {
        int done = 0, successes = 0;
        double trials = 0.0; ///< summed over the successes
        QStringList seeds;   ///< one line per finished seed, in seed order
        std::vector<quint64> seedNumbers;
    };
    std::vector<CellSoFar> cellsSoFar_;
    void updateProgress();
    void showHeatmap(const Job& job, const nlohmann::json& result, bool soFar = false);
    nlohmann::json heatmapResult_; ///< the finished sweep the heatmap shows (null while running)
    void onCellClicked(int ix, int iy);
    void showExportMenu();
    void startBatch();
    bool job0HasGrid() const;
    /// The charts that exports write: the learning curves and, after a grid sweep, the heatmaps.
    QList<QCustomPlot*> chartPlots() const;

    QString preset_;
    QString presetsDir_;
    QString lastError_;
    QStringList overrides_;
    QLineEdit* seeds_;
    QLineEdit* overridesEdit_ = nullptr;
    QLineEdit* grid_;
    QPushButton* run_;
    QPushButton* reproduce_;
    QPushButton* cancel_;
    QProgressBar* progress_;
    QLabel* eta_;
    QPushButton* tune_;
    QPushButton* export_;
    QCheckBox* overlay_;
    QCheckBox* controls_; ///< run each seed also with the top level held at zero
    QTabWidget* views_;
    QTableView* table_;
    SweepTableModel* model_;
    CurveBandPlot* curves_;
    SweepHeatmap* heatmap_;
    QDialog* studyWindow_ = nullptr;
    StudyChart* study_ = nullptr;
    class QLabel* studyTable_ = nullptr;
    QPushButton* openStudy_ = nullptr;
    bool studyShown_ = false;
    Job heatmapJob_;                          ///< the sweep the heatmap shows
    std::size_t heatmapCells_ = 0;            ///< cells in the result the heatmap shows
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
