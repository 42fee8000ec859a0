#include "ExperimentsPanel.h"

#include "StudyChart.h"
#include "hbac/Files.hpp"
#include "hbac/Study.hpp"
#include "ShellWord.h"
#include "SweepTableModel.h"

#include "SweepCharts.h"
#include "TrainingPlots.h"

#include "hbac/LearningCurve.hpp"
#include "hbac/PaperTables.hpp"

#include <qcustomplot.h>

#include <QCheckBox>
#include <QInputDialog>
#include <QGuiApplication>
#include <QClipboard>
#include <QScreen>
#include <QSplitter>
#include <QDialogButtonBox>
#include <QDialog>
#include <QComboBox>
#include <QDir>
#include <QFileDialog>
#include <QFrame>
#include <QMessageBox>
#include <QScrollArea>
#include <QFileInfo>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QMenu>
#include <QProgressBar>
#include <QPushButton>
#include <QTabWidget>
#include <QTableView>
#include <QThread>
#include <QTimer>
#include <QVBoxLayout>
#include <QtConcurrent/QtConcurrentRun>

#include <cmath>

namespace {
/// Points per learning curve at most; longer runs are drawn in bins of trials.
constexpr std::size_t kCurvePoints = 400;

/// The trial lengths of a cell's runs for its learning curve. The curve of a hierarchy is that of
/// its last phase (the one that must succeed, as in Table 2): its earlier phases end after
/// different numbers of trials in different runs, so trial n of one run and of another would not
/// be in the same phase.
std::vector<std::vector<double>> curveLengths(const nlohmann::json& cell, QString* lastPhase)
{
    std::vector<std::vector<double>> lengths;
    for (const auto& r : cell["runs"]) {
        if (!r.contains("trial_steps"))
            continue;
        std::vector<double> all = r["trial_steps"].get<std::vector<double>>();
        const auto& phases = r["phases"];
        if (phases.size() > 1) {
            const auto last = std::min(all.size(), phases.back()["trials"].get<std::size_t>());
            all.erase(all.begin(), all.end() - static_cast<std::ptrdiff_t>(last));
            if (lastPhase)
                *lastPhase = QString::fromStdString(phases.back()["name"].get<std::string>());
        }
        lengths.push_back(std::move(all));
    }
    return lengths;
}
} // namespace

ExperimentsPanel::ExperimentsPanel(QWidget* parent)
    : QWidget(parent)
    , tick_(new QTimer(this))
{
    seeds_ = new QLineEdit("1-30", this);
    seeds_->setObjectName("seeds");
    seeds_->setToolTip(tr("Seeds to run, as A-B"));
    overridesEdit_ = new QLineEdit(this);
    overridesEdit_->setObjectName("overrides");
    overridesEdit_->setPlaceholderText(tr("none: the preset as it is"));
    overridesEdit_->setToolTip(tr("The keys a sweep changes from the preset, as key=value separated by "
                                  "spaces (hbac-cli sweep --set): the run's edits in the Parameters "
                                  "dock, kept up to date; edit them here for the next sweep"));
    grid_ = new QLineEdit(this);
    grid_->setObjectName("grid");
    grid_->setPlaceholderText(tr("optional grid, e.g. ri.k1=0.2,0.35 ri.k2=0.07,0.14"));
    run_ = new QPushButton(tr("Run sweep"), this);
    run_->setObjectName("runSweep");
    reproduce_ = new QPushButton(tr("Reproduce the paper"), this);
    reproduce_->setObjectName("reproduce");
    reproduce_->setToolTip(tr("Table 1 (30 seeds per case), Table 2 (10 seeds) and the RI experiment "
                              "(15 seeds), ours beside the paper's"));
    cancel_ = new QPushButton(tr("Cancel"), this);
    cancel_->setObjectName("cancelSweep");
    cancel_->setEnabled(false);
    tune_ = new QPushButton(tr("k1 × k2 grid"), this);
    tune_->setObjectName("riTuning");
    tune_->setToolTip(tr("Fill in a grid for Response Induction tuning: %1, 5 seeds per cell. "
                         "Run it on an RI preset (ri-indirect).").arg(riTuningGrid()));
    openStudy_ = new QPushButton(tr("Open study…"), this);
    openStudy_->setObjectName("openStudy");
    openStudy_->setToolTip(tr("Show the result of a study (hbac-cli study --out FILE, or merge of its "
                              "shards): success and steps to success of each learner against the "
                              "plant's time scales"));
    export_ = new QPushButton(tr("Export"), this);
    export_->setObjectName("exportSweep");
    export_->setToolTip(tr("The table as CSV or Markdown, the curves and heatmaps as PNG, PDF or SVG"));
    controls_ = new QCheckBox(tr("Controls"), this);
    controls_->setObjectName("controls");
    controls_->setToolTip(tr("Run every seed also beside every control that applies: the top level "
                             "held at zero (one level: its untrained network, frozen); Response "
                             "Induction off; the flat learner at the same step budget, and with its "
                             "exploration held for N steps. The table shows each control's successes "
                             "and the exact paired p (hbac-cli sweep --controls)"));
    overlay_ = new QCheckBox(tr("Overlay curves of earlier sweeps"), this);
    overlay_->setObjectName("overlay");
    overlay_->setToolTip(tr("Keep the learning curves already drawn when a new sweep starts, to "
                            "compare presets"));
    progress_ = new QProgressBar(this);
    eta_ = new QLabel(this);
    views_ = new QTabWidget(this);
    curves_ = new CurveBandPlot(this);
    heatmap_ = new SweepHeatmap(this);
    model_ = new SweepTableModel(this);
    table_ = newTable(this, model_);

    historyBox_ = new QComboBox(this);
    historyBox_->setObjectName("sweepHistory");
    historyBox_->setToolTip(tr("Every sweep of this session: choose one to show its table, curves "
                               "and heatmap again"));
    historyBox_->setPlaceholderText(tr("no sweep yet"));
    deleteHistory_ = new QPushButton(tr("Delete"), this);
    deleteHistory_->setObjectName("deleteSweep");
    deleteHistory_->setToolTip(tr("Remove the sweep shown from the history"));
    deleteHistory_->setEnabled(false);
    compare_ = new QPushButton(tr("Compare…"), this);
    compare_->setObjectName("compareSweep");
    compare_->setToolTip(tr("The table of the sweep shown beside that of another sweep of the history"));
    compare_->setEnabled(false);
    connect(compare_, &QPushButton::clicked, this, [this] {
        QMenu menu(this);
        for (int i = 0; i < historyCount(); ++i)
            if (i != historyBox_->currentIndex())
                menu.addAction(historyTitle(i), this, [this, i] { compareHistory(historyBox_->currentIndex(), i); });
        if (menu.isEmpty())
            menu.addAction(tr("(run another sweep to compare with)"))->setEnabled(false);
        menu.exec(compare_->mapToGlobal(QPoint(0, compare_->height())));
    });
    copyLine_ = new QPushButton(tr("Copy as command line"), this);
    copyLine_->setObjectName("copySweepCommandLine");
    copyLine_->setToolTip(tr("The hbac-cli sweep line that runs the sweep shown (or, before the first, the one "
                             "this form would start), to the clipboard"));
    connect(copyLine_, &QPushButton::clicked, this, &ExperimentsPanel::copyCommandLine);
    connect(historyBox_, &QComboBox::activated, this, &ExperimentsPanel::showHistory);
    connect(deleteHistory_, &QPushButton::clicked, this, [this] { deleteHistory(historyBox_->currentIndex()); });

    auto* form = new QFormLayout;
    auto* historyRow = new QHBoxLayout;
    historyRow->addWidget(historyBox_, 1);
    historyRow->addWidget(compare_);
    historyRow->addWidget(deleteHistory_);
    form->addRow(tr("Sweeps"), historyRow);
    form->addRow(tr("Seeds"), seeds_);
    form->addRow(tr("Overrides"), overridesEdit_);
    auto* gridRow = new QHBoxLayout;
    gridRow->addWidget(grid_, 1);
    gridRow->addWidget(tune_);
    form->addRow(tr("Grid"), gridRow);
    auto* buttons = new QHBoxLayout;
    buttons->addWidget(run_);
    buttons->addWidget(reproduce_);
    buttons->addWidget(cancel_);
    buttons->addStretch(1);
    buttons->addWidget(controls_);
    buttons->addWidget(overlay_);
    buttons->addWidget(copyLine_);
    buttons->addWidget(openStudy_);
    buttons->addWidget(export_);
    auto* status = new QHBoxLayout;
    status->addWidget(progress_, 1);
    status->addWidget(eta_);
    auto* v = new QVBoxLayout(this);
    v->addLayout(form);
    v->addLayout(buttons);
    v->addLayout(status);
    auto* tablePage = new QWidget(this);
    auto* tv = new QVBoxLayout(tablePage);
    tv->setContentsMargins(0, 0, 0, 0);
    tv->addWidget(table_, 1);
    auto* note = new QLabel(tr("SR: experiments that succeeded, with its 95 % Wilson score interval. N_ave: "
                               "trials before the successful one (of the last phase, for a hierarchy; 0 when "
                               "its first trial succeeded). M_ave: steps before the successful trial (all "
                               "phases). ± the sample standard deviation, and the medians, over the "
                               "successful experiments."),
                            tablePage);
    note->setWordWrap(true);
    note->setForegroundRole(QPalette::PlaceholderText);
    tv->addWidget(note);
    views_->addTab(tablePage, tr("Table"));
    views_->addTab(curves_, tr("Learning curves"));
    views_->addTab(heatmap_, tr("Heatmap"));
    // A study opens in a window of its own, sized for its panels (the dock is too small for them).
    studyWindow_ = new QDialog(this, Qt::Window);
    studyWindow_->setObjectName("studyWindow");
    auto* sv = new QVBoxLayout(studyWindow_);
    study_ = new StudyChart(studyWindow_);
    study_->plot()->setObjectName(QStringLiteral("study"));
    studyTable_ = new QLabel(studyWindow_);
    studyTable_->setObjectName("studyTable");
    studyTable_->setWordWrap(true);
    studyTable_->setTextInteractionFlags(Qt::TextSelectableByMouse);
    auto* tableScroll = new QScrollArea(studyWindow_);
    tableScroll->setWidget(studyTable_);
    tableScroll->setWidgetResizable(true);
    tableScroll->setFrameShape(QFrame::NoFrame);
    auto* studyButtons = new QDialogButtonBox(QDialogButtonBox::Close, studyWindow_);
    auto* studyExport = studyButtons->addButton(tr("Export figure…"), QDialogButtonBox::ActionRole);
    connect(studyButtons, &QDialogButtonBox::rejected, studyWindow_, &QDialog::close);
    connect(studyExport, &QPushButton::clicked, this, [this] {
        const QString path = QFileDialog::getSaveFileName(studyWindow_, tr("Export study figure"), "study.png",
                                                          tr("Figures (*.png *.pdf *.svg)"));
        QString error;
        if (!path.isEmpty() && !TrainingPlots::exportPlot(study_->plot(), path, 1500, 800, &error))
            QMessageBox::warning(studyWindow_, tr("Export study figure"), error);
    });
    sv->addWidget(study_, 3);
    sv->addWidget(tableScroll, 1);
    sv->addWidget(studyButtons);
    v->addWidget(views_, 1);
    connect(openStudy_, &QPushButton::clicked, this, [this] {
        const QString path = QFileDialog::getOpenFileName(this, tr("Open study result"), QString(),
                                                          tr("Study results (*.json)"));
        if (path.isEmpty())
            return;
        QString error;
        if (!openStudy(path, &error))
            QMessageBox::warning(this, tr("Open study"), error);
    });

    connect(tune_, &QPushButton::clicked, this, [this] {
        grid_->setText(riTuningGrid());
        seeds_->setText("1-5");
    });
    connect(export_, &QPushButton::clicked, this, &ExperimentsPanel::showExportMenu);
    connect(heatmap_, &SweepHeatmap::cellClicked, this, &ExperimentsPanel::onCellClicked);

    connect(run_, &QPushButton::clicked, this, [this] {
        const QString t = seeds_->text().trimmed();
        const auto dash = t.indexOf('-');
        bool ok1 = false, ok2 = false;
        const quint64 a = t.left(dash < 0 ? t.size() : dash).toULongLong(&ok1);
        const quint64 b = dash < 0 ? a : t.mid(dash + 1).toULongLong(&ok2);
        if (ok1 && (dash < 0 || ok2) && b >= a)
            runSweep(a, b, grid_->text());
        else
            eta_->setText(tr("seeds: expected A-B"));
    });
    connect(reproduce_, &QPushButton::clicked, this, &ExperimentsPanel::reproducePaper);
    connect(cancel_, &QPushButton::clicked, this, &ExperimentsPanel::cancel);
    connect(&watcher_, &QFutureWatcher<nlohmann::json>::finished, this, &ExperimentsPanel::onJobDone);
    connect(tick_, &QTimer::timeout, this, &ExperimentsPanel::updateProgress);
    tick_->setInterval(200);
}

ExperimentsPanel::~ExperimentsPanel()
{
    cancel();
    watcher_.waitForFinished();
}

void ExperimentsPanel::setPreset(const QString& path, const QStringList& overrides)
{
    preset_ = path;
    overrides_ = overrides;
    overridesEdit_->setText(overrides.join(' '));
}

bool ExperimentsPanel::running() const
{
    return watcher_.isRunning();
}

bool ExperimentsPanel::runSweep(quint64 first, quint64 last, const QString& grid)
{
    lastError_.clear();
    if (running() || preset_.isEmpty()) {
        lastError_ = running() ? tr("a sweep is running") : tr("no preset is open");
        return false;
    }
    Job job;
    job.label = QFileInfo(preset_).completeBaseName();
    overrides_ = overridesEdit_->text().split(' ', Qt::SkipEmptyParts);
    try {
        job.spec.preset = preset_.toStdString();
        job.spec.base = hbac::loadPreset(job.spec.preset);
        for (const QString& o : overrides_)
            hbac::applyAssignment(job.spec.base, o.toStdString());
        if (!overrides_.isEmpty())
            job.label += " " + overrides_.join(' ');
        job.overrides = overrides_;
        job.spec.firstSeed = first;
        job.spec.lastSeed = last;
        for (const QString& axis : grid.split(' ', Qt::SkipEmptyParts))
            job.spec.grid.push_back(hbac::parseGridAxis(axis.toStdString()));
        hbac::checkGrid(job.spec.grid);
    } catch (const std::exception& e) {
        lastError_ = QString::fromUtf8(e.what());
        eta_->setText(lastError_);
        return false;
    }
    job.spec.curves = true;
    if (controls_->isChecked())
        job.spec.controls = hbac::applicableControls(job.spec.base);
    seeds_->setText(first == last ? QString::number(first) : QString("%1-%2").arg(first).arg(last));
    grid_->setText(grid);
    queue_ = {job};
    totalAll_ = static_cast<int>(hbac::expandGrid(job.spec.grid).size() * (last - first + 1));
    startBatch();
    return true;
}

void ExperimentsPanel::reproducePaper()
{
    lastError_.clear();
    if (running()) {
        lastError_ = tr("a sweep is running");
        return;
    }
    const QString dir = presetsDir_.isEmpty() ? QFileInfo(preset_).absolutePath() : presetsDir_;
    queue_.clear();
    totalAll_ = 0;
    for (const hbac::PaperRow& r : hbac::paperRows()) {
        Job job;
        job.label = QString::fromUtf8(r.label);
        job.paperSr = QString::fromUtf8(r.successRatio);
        job.paperN = QString::fromUtf8(r.meanTrials);
        job.paperM = QString::fromUtf8(r.meanSteps);
        try {
            job.spec.preset = (dir + "/" + r.preset).toStdString();
            job.spec.base = hbac::loadPreset(job.spec.preset);
        } catch (const std::exception& e) {
            lastError_ = QString::fromUtf8(e.what());
            eta_->setText(lastError_);
            return;
        }
        job.spec.firstSeed = 1;
        job.spec.lastSeed = static_cast<std::uint64_t>(r.seeds);
        job.spec.curves = true;
        // The hierarchies beside their control, as `hbac-cli reproduce` shows them.
        job.spec.controls = hbac::reproductionControls(job.spec.base);
        totalAll_ += r.seeds;
        queue_.push_back(job);
        // The same seeds with only what the paper specifies, in the row below.
        if (r.paperSetting) {
            Job paper = job;
            paper.label = tr("%1, paper's setting").arg(job.label);
            try {
                paper.spec.preset = (dir + "/" + r.paperSetting).toStdString();
                paper.spec.base = hbac::loadPreset(paper.spec.preset);
            } catch (const std::exception& e) {
                lastError_ = QString::fromUtf8(e.what());
                eta_->setText(lastError_);
                queue_.clear();
                return;
            }
            totalAll_ += r.seeds;
            queue_.push_back(paper);
        }
    }
    startBatch();
}

bool ExperimentsPanel::job0HasGrid() const
{
    return queue_.size() == 1 && !queue_.front().spec.grid.empty();
}

void ExperimentsPanel::showHistory(int index)
{
    if (running() || index < 0 || index >= static_cast<int>(history_.size()))
        return;
    const Entry& e = history_[static_cast<std::size_t>(index)];
    model_->clear();
    if (!overlay_->isChecked())
        curves_->clear();
    heatmap_->clear(tr("Run a sweep with a grid\nover one or two keys\n(for RI tuning: ri.k1 × ri.k2)"));
    heatmapCells_ = 0;
    results_ = e.results;
    doneJobs_ = e.jobs;
    for (std::size_t k = 0; k < e.jobs.size(); ++k) {
        addRows(e.jobs[k], e.results[k]);
        showHeatmap(e.jobs[k], e.results[k]);
    }
    if (historyBox_->currentIndex() != index)
        historyBox_->setCurrentIndex(index);
}

void ExperimentsPanel::deleteHistory(int index)
{
    if (running() || index < 0 || index >= static_cast<int>(history_.size()))
        return;
    history_.erase(history_.begin() + index);
    historyBox_->removeItem(index);
    deleteHistory_->setEnabled(!history_.empty());
    compare_->setEnabled(history_.size() >= 2);
    if (history_.empty()) {
        model_->clear();
        results_.clear();
        doneJobs_.clear();
        curves_->clear();
        return;
    }
    showHistory(std::min(index, static_cast<int>(history_.size()) - 1));
}

int ExperimentsPanel::historyCount() const
{
    return static_cast<int>(history_.size());
}

QString ExperimentsPanel::historyTitle(int index) const
{
    return index >= 0 && index < historyCount() ? history_[static_cast<std::size_t>(index)].title : QString();
}

void ExperimentsPanel::startBatch()
{
    model_->clear();
    results_.clear();
    doneJobs_.clear();
    if (!overlay_->isChecked())
        curves_->clear();
    heatmap_->clear(job0HasGrid() ? tr("The heatmap fills in\nas its cells finish")
                                  : tr("Run a sweep with a grid\nover one or two keys\n(for RI tuning: ri.k1 × ri.k2)"));
    heatmapCells_ = 0;
    doneBefore_ = 0;
    cancelled_ = false;
    clock_.start();
    startNext();
}

QString ExperimentsPanel::riTuningGrid()
{
    return QStringLiteral("ri.k1=0.2,0.35,0.5 ri.k2=0.07,0.14,0.28");
}

void ExperimentsPanel::startNext()
{
    if (queue_.empty()) {
        run_->setEnabled(true);
        reproduce_->setEnabled(true);
        cancel_->setEnabled(false);
        tick_->stop();
        updateProgress();
        const double secs = static_cast<double>(clock_.elapsed()) / 1000.0;
        eta_->setText(cancelled_ ? tr("cancelled after %1 s").arg(secs, 0, 'f', 1)
                                 : tr("done in %1 s").arg(secs, 0, 'f', 1));
        // Kept in the history, beside the earlier ones.
        if (!results_.empty()) {
            Entry e;
            e.jobs = doneJobs_;
            e.results = results_;
            const auto& first = doneJobs_.front().spec;
            const bool sameSeeds = std::all_of(doneJobs_.begin(), doneJobs_.end(), [&first](const Job& j) {
                return j.spec.firstSeed == first.firstSeed && j.spec.lastSeed == first.lastSeed;
            });
            const QString seeds = !sameSeeds ? tr("of their own")
                : first.firstSeed == first.lastSeed ? QString::number(first.firstSeed)
                                                     : QString("%1-%2").arg(first.firstSeed).arg(first.lastSeed);
            e.title = tr("#%1 %2, seeds %3%4%5")
                          .arg(++historySerial_)
                          .arg(doneJobs_.size() > 1 ? tr("%1 experiments").arg(doneJobs_.size()) : doneJobs_.front().label)
                          .arg(seeds)
                          .arg(doneJobs_.front().spec.grid.empty() ? QString() : tr(", a grid"))
                          .arg(cancelled_ ? tr(" (cancelled)") : QString());
            history_.push_back(e);
            historyBox_->addItem(e.title);
            historyBox_->setCurrentIndex(historyBox_->count() - 1);
            deleteHistory_->setEnabled(true);
            compare_->setEnabled(history_.size() >= 2);
        }
        emit finished(cancelled_);
        return;
    }
    current_ = queue_.front();
    queue_.erase(queue_.begin());
    control_ = std::make_unique<hbac::SweepControl>();
    hbac::SweepControl* control = control_.get();
    cellsSoFar_.clear();
    heatmapResult_ = nlohmann::json();
    const hbac::GridSweepSpec spec = current_.spec;
    const int jobs = std::max(1, QThread::idealThreadCount());
    run_->setEnabled(false);
    reproduce_->setEnabled(false);
    cancel_->setEnabled(true);
    tick_->start();
    watcher_.setFuture(QtConcurrent::run([spec, jobs, control] { return hbac::runGridSweep(spec, jobs, control); }));
}

void ExperimentsPanel::onJobDone()
{
    const nlohmann::json result = watcher_.result();
    results_.push_back(result);
    doneJobs_.push_back(current_);
    doneBefore_ += control_ ? control_->finished.load() : 0;
    control_.reset(); // its count is in doneBefore_ now
    addRows(current_, result);
    showHeatmap(current_, result);
    if (cancelled_)
        queue_.clear();
    startNext();
}

void ExperimentsPanel::addRows(const Job& job, const nlohmann::json& result)
{
    addRowsTo(model_, job, result, curves_);
}

void ExperimentsPanel::addRowsTo(SweepTableModel* model, const Job& job, const nlohmann::json& result,
                                 CurveBandPlot* curves)
{
    const hbac::SweepReport report = hbac::sweepReport(result);
    model->add({job.label, job.paperSr, job.paperN, job.paperM}, report);
    if (!curves)
        return;
    std::vector<const nlohmann::json*> cells;
    if (result.contains("cells"))
        for (const auto& c : result["cells"])
            cells.push_back(&c);
    else
        cells.push_back(&result);
    // One bin width for all the curves of a sweep, so that they compare.
    std::vector<std::vector<std::vector<double>>> lengths(cells.size());
    std::vector<QString> lastPhase(cells.size());
    std::size_t longest = 0;
    for (std::size_t k = 0; k < cells.size(); ++k) {
        lengths[k] = curveLengths(*cells[k], &lastPhase[k]);
        for (const auto& l : lengths[k])
            longest = std::max(longest, l.size());
    }
    const int bin = hbac::binFor(longest, kCurvePoints);
    for (std::size_t k = 0; k < cells.size() && k < report.rows.size(); ++k) {
        const QString cellText = QString::fromStdString(report.rows[k].cellText());
        const hbac::CurveBand band = hbac::learningCurve(lengths[k], bin);
        QString curveName = cellText.isEmpty() ? job.label : job.label + " " + cellText;
        if (!lastPhase[k].isEmpty())
            curveName += tr(", phase %1").arg(lastPhase[k]);
        if (band.runs > 0)
            curves->addBand(curveName, band);
    }
}

QTableView* ExperimentsPanel::newTable(QWidget* parent, SweepTableModel* model)
{
    auto* table = new QTableView(parent);
    table->setModel(model);
    table->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
    table->setEditTriggers(QAbstractItemView::NoEditTriggers);
    table->verticalHeader()->setDefaultSectionSize(table->fontMetrics().height() + 6);
    return table;
}

QWidget* ExperimentsPanel::compareHistory(int a, int b)
{
    if (a < 0 || b < 0 || a >= historyCount() || b >= historyCount())
        return nullptr;
    auto* dialog = new QDialog(this);
    dialog->setAttribute(Qt::WA_DeleteOnClose);
    dialog->setObjectName("compareSweeps");
    dialog->setWindowTitle(tr("Compare sweeps"));
    auto* split = new QSplitter(Qt::Horizontal, dialog);
    for (int index : {a, b}) {
        const Entry& e = history_[static_cast<std::size_t>(index)];
        auto* side = new QWidget(split);
        auto* v = new QVBoxLayout(side);
        v->setContentsMargins(0, 0, 0, 0);
        auto* title = new QLabel("<b>" + e.title.toHtmlEscaped() + "</b>", side);
        title->setWordWrap(true);
        v->addWidget(title);
        auto* model = new SweepTableModel(side);
        model->setObjectName(index == a ? "compareLeft" : "compareRight");
        QTableView* table = newTable(side, model);
        for (std::size_t k = 0; k < e.jobs.size(); ++k)
            addRowsTo(model, e.jobs[k], e.results[k], nullptr);
        v->addWidget(table, 1);
        QStringList lines;
        for (const Job& j : e.jobs)
            lines << commandLineFor(j);
        auto* command = new QLabel(lines.join('\n').toHtmlEscaped().replace('\n', "<br>"), side);
        command->setTextInteractionFlags(Qt::TextSelectableByMouse);
        command->setWordWrap(true);
        command->setObjectName("compareCommand");
        v->addWidget(command);
    }
    auto* layout = new QVBoxLayout(dialog);
    layout->addWidget(split, 1);
    auto* close = new QDialogButtonBox(QDialogButtonBox::Close, dialog);
    connect(close, &QDialogButtonBox::rejected, dialog, &QDialog::close);
    layout->addWidget(close);
    // As large as the screen allows: two tables side by side.
    const QRect screen = this->screen() ? this->screen()->availableGeometry() : QRect(0, 0, 1280, 720);
    dialog->resize(std::min(1400, screen.width() - 40), std::min(600, screen.height() - 80));
    dialog->show();
    return dialog;
}

QString ExperimentsPanel::commandLineFor(const Job& job)
{
    QStringList words{"hbac-cli", "sweep", "--preset", QString::fromStdString(job.spec.preset), "--seeds",
                      job.spec.firstSeed == job.spec.lastSeed
                          ? QString::number(job.spec.firstSeed)
                          : QString("%1-%2").arg(job.spec.firstSeed).arg(job.spec.lastSeed)};
    for (const QString& o : job.overrides)
        words << "--set" << o;
    for (const auto& axis : job.spec.grid) {
        QStringList values;
        for (const auto& v : axis.values)
            values << QString::fromStdString(v);
        words << "--grid" << QString::fromStdString(axis.key) + "=" + values.join(',');
    }
    for (const std::string& name : job.spec.controls)
        words << "--control" << QString::fromStdString(name);
    words << "--curves";
    return shellLine(words);
}

QStringList ExperimentsPanel::sweepCommandLines() const
{
    QStringList lines;
    if (!doneJobs_.empty()) {
        for (const Job& j : doneJobs_)
            lines << commandLineFor(j);
        return lines;
    }
    // Nothing run yet: the sweep the form would start.
    Job job;
    job.spec.preset = preset_.toStdString();
    job.overrides = overridesEdit_->text().split(' ', Qt::SkipEmptyParts);
    const QString t = seeds_->text().trimmed();
    const auto dash = t.indexOf('-');
    job.spec.firstSeed = t.left(dash < 0 ? t.size() : dash).toULongLong();
    job.spec.lastSeed = dash < 0 ? job.spec.firstSeed : t.mid(dash + 1).toULongLong();
    try {
        for (const QString& axis : grid_->text().split(' ', Qt::SkipEmptyParts))
            job.spec.grid.push_back(hbac::parseGridAxis(axis.toStdString()));
    } catch (const std::exception&) {
        job.spec.grid.clear(); // a grid that does not parse is not copied
    }
    if (controls_->isChecked()) {
        try {
            job.spec.controls = hbac::applicableControls(hbac::loadPreset(job.spec.preset));
        } catch (const std::exception&) {
            job.spec.controls = {"top"}; // a preset that does not load is refused when run
        }
    }
    return {commandLineFor(job)};
}

void ExperimentsPanel::copyCommandLine()
{
    const QString text = sweepCommandLines().join('\n');
    QGuiApplication::clipboard()->setText(text);
    eta_->setText(tr("copied the command line"));
    emit commandLineCopied(text);
}

void ExperimentsPanel::updateProgress()
{
    showHeatmapSoFar();
    const int done = doneBefore_ + (control_ ? control_->finished.load() : 0);
    progress_->setRange(0, std::max(1, totalAll_));
    progress_->setValue(done);
    if (running() && done > 0) {
        const double per = static_cast<double>(clock_.elapsed()) / done;
        eta_->setText(tr("about %1 s left").arg((totalAll_ - done) * per / 1000.0, 0, 'f', 0));
        return;
    }
}

void ExperimentsPanel::cancel()
{
    if (!running() || !control_)
        return;
    cancelled_ = true;
    if (control_)
        control_->cancel = true;
}

