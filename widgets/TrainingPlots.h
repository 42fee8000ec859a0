#pragma once
// The live plots of a run (QCustomPlot): steps per trial (each trial and 50-trial bin means),
// the response-induction delta_i per plan component against trials (Figure 5), the critic's
// prediction p and the reinforcement over the recent steps, and the plan and theta over the recent
// steps. Per-trial curves keep every trial; per-step traces show a bounded window. Holds no
// learning logic: it is fed by the main window.

#include <QVector>

#include <limits>
#include <QWidget>

#include <functional>

class QCheckBox;
class QTimer;
class QCustomPlot;
class QCPItemStraightLine;
class QCPItemText;
class QCPGraph;
struct Snapshot;

class TrainingPlots : public QWidget {
    Q_OBJECT
public:
    explicit TrainingPlots(QWidget* parent = nullptr);

    /// Forgets every point; `plans` delta curves follow.
    void reset(int plans);
    /// Shows a snapshot of the run: its trials since the last one, the recent steps and where
    /// each phase began; a new run (another generation) first resets the plots.
    void showSnapshot(const Snapshot& s);
    /// Marks k1, the maximal induction of eq. 70 that delta_i approaches (Figure 5), on the
    /// delta_i plot; NaN or 0 removes the mark, and the delta_i plot with it (it is shown only
    /// for a run with a plan and induction).
    void setInductionLevel(double k1);
    /// The k1 marked (NaN: none).
    double inductionLevel() const { return k1_; }
    /// Appends trials: their 1-based numbers, lengths and mean |delta_i| (NaN when unmeasured;
    /// deltas[k][i] is component k of trial i).
    /// With a plan of more than one component, `diversity` is each trial's response diversity,
    /// drawn on the δ_i plot against its right axis, [0, 1].
    void addTrials(const QVector<double>& trial, const QVector<double>& steps,
                   const QVector<QVector<double>>& deltas, const QVector<double>& diversity = {});
    QCPGraph* diversityGraph() const { return diversityGraph_; }
    /// Replaces the per-step traces (time [s], p, r, theta [deg], plan angle [deg] or NaN, and
    /// the plan Y_1 itself, empty without a level above).
    void setTraces(const QVector<double>& t, const QVector<double>& p, const QVector<double>& r,
                   const QVector<double>& theta, const QVector<double>& plan,
                   const QVector<double>& planY = {});
    void setLogSteps(bool on);
    /// Whether steps per trial and δ_i follow the whole run. A pan or zoom holds the view (both
    /// plots then say so, and a Follow button shows); a double-click or Follow resumes.
    bool following() const { return follow_; }
    void setFollowing(bool on);
    class QPushButton* followButton() const { return follow_button_; }
    /// The "view held" notes over steps per trial and δ_i (shown while the view is held).
    QVector<class QLabel*> heldNotes() const { return heldLabels_; }
    /// Compact (presenter mode): only the plots of the whole run, steps per trial and δ_i; the
    /// recent steps' plots hidden.
    void setCompact(bool on);
    bool compact() const { return compact_; }
    /// A phase boundary on steps per trial: a dashed line between two trials, labelled.
    struct PhaseMark {
        double trial = 0.0; ///< where the line is drawn (k + 0.5: after trial k)
        QString label;
        bool operator==(const PhaseMark&) const = default;
    };
    /// Draws these boundaries (and no others) on steps per trial.
    void setPhaseMarks(const QVector<PhaseMark>& marks);
    /// The labels drawn on steps per trial, left to right.
    QStringList phaseLabels() const;
    /// Schedules one coalesced replot of every plot whose data changed: at most one every 40 ms
    /// however often it is called.
    void replot();

    int trialPoints() const;

    /// Writes a plot as PNG, PDF or SVG (by the file's extension) at width x height pixels.
    static bool exportPlot(QCustomPlot* plot, const QString& path, int width, int height,
                           QString* error = nullptr);
    /// The size of a figure in print: its width and height on paper, the resolution of its
    /// bitmap and the size of its text ("journal column": 85 x 60 mm, 300 dpi, 8 pt).
    struct PrintSize {
        double widthMm = 85.0;
        double heightMm = 60.0;
        int dpi = 300;
        int fontPt = 8;
        /// The size in points (1/72 inch), the unit the figure is drawn in.
        QSize points() const;
    };
    /// Writes a plot for print: PDF and SVG of exactly that size in points with text of fontPt
    /// points on a white page, PNG of widthMm x heightMm at dpi (text of fontPt at that dpi).
    /// The plot looks as before afterwards.
    static bool exportPlotForPrint(QCustomPlot* plot, const QString& path, const PrintSize& size,
                                   QString* error = nullptr);
    /// Asks for a print size (width and height in mm or inches, dpi, text size, and a "journal
    /// column" preset); false when cancelled.
    static bool askPrintSize(QWidget* parent, PrintSize& size);
    /// Where an export dialog starts: `name` in the folder of the last export (the window's
    /// Export all… and each plot's own exports share it, "export/folder" in the settings).
    static QString suggestedExportPath(const QString& name);
    static void rememberExportFolder(const QString& file);
    /// exportAll for print: every plot as PNG, PDF and SVG of that size, and its data as CSV.
    QStringList exportAllForPrint(const QString& folder, const PrintSize& size, QString* error = nullptr);
    /// Writes a plot's data as CSV: series, x and y, the header naming the axes with units.
    /// Writes bytes by hbac::writeFile; false with the reason in *error when it cannot.
    static bool writeBytes(const QString& path, const QByteArray& bytes, QString* error);
    static bool exportCsv(QCustomPlot* plot, const QString& path, QString* error = nullptr);
    /// Writes every plot as PNG, PDF and SVG and its data as CSV into `folder`; returns the
    /// files written, or an empty list (and the error) on failure.
    QStringList exportAll(const QString& folder, int width, int height, QString* error = nullptr);
    /// File-name stem of each plot ("steps-per-trial", ...).
    static QString plotName(QCustomPlot* plot);
    QCustomPlot* stepsPlot() const { return steps_; }
    QCustomPlot* deltaPlot() const { return delta_; }
    QCustomPlot* valuePlot() const { return value_; }
    QCustomPlot* anglePlot() const { return angle_; }
    QList<QCustomPlot*> plots() const { return {steps_, delta_, value_, angle_}; }

signals:
    /// A plot's context menu asks for "Export all".
    void exportAllRequested();
    /// ... or for "Export for print".
    void exportForPrintRequested();

private:
    quint64 shownGeneration_ = ~0ULL;
    /// Every plot as PNG, PDF and SVG through `image`, and its data as CSV, into `folder`.
    QStringList exportEvery(const QString& folder, QString* error,
                            const std::function<bool(QCustomPlot*, const QString&, QString*)>& image);
    QCustomPlot* makePlot(const QString& title);
    void fitWholeRun();
    /// Runs `write` (an export of `plot`) with steps per trial and δ_i showing the whole run.
    bool withWholeRun(QCustomPlot* plot, const std::function<bool()>& write);
    QVector<class QLabel*> heldLabels_;
    class QPushButton* follow_button_ = nullptr;
    void showExportMenu(QCustomPlot* plot, const QPoint& at);
    void flushBin(bool partial);
    double stepsUpper() const;
    void placePhaseLabels();
    QVector<PhaseMark> phaseMarks_;
    bool compact_ = false;
    int plans_ = 0;
    void arrange();

    QCustomPlot* steps_;
    QCustomPlot* delta_;
    QCustomPlot* value_;
    QCustomPlot* angle_;
    QCheckBox* log_;
    class QGridLayout* grid_ = nullptr;
    QTimer* replotTimer_;
    bool trialsChanged_ = true;
    bool tracesChanged_ = true;
    void replotNow();
    QCPGraph* stepsEach_ = nullptr;
    QCPGraph* stepsBins_ = nullptr;
    QVector<QCPGraph*> deltaGraphs_;
    QCPGraph* diversityGraph_ = nullptr;
    bool follow_ = true; ///< axes follow the data until the user pans or zooms
    double maxSteps_ = 1.0;
    double maxTrial_ = 1.0;
    QCPItemStraightLine* k1Line_ = nullptr;
    QCPItemText* k1Label_ = nullptr;
    double k1_ = std::numeric_limits<double>::quiet_NaN();
    double maxDelta_ = 1e-3;
    double maxDiversity_ = 0.01;
    // Current 50-trial bin.
    int binCount_ = 0;
    double binSum_ = 0.0;
    double binLast_ = 0.0;
};
