#include "ExperimentsPanel.h"

#include "hbac/PaperTables.hpp"

#include <QFileInfo>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QProgressBar>
#include <QPushButton>
#include <QTableWidget>
#include <QThread>
#include <QTimer>
#include <QVBoxLayout>
#include <QtConcurrent/QtConcurrentRun>

#include <cmath>

namespace {
const QStringList kColumns{"experiment", "cell", "SR", "paper SR", "N_ave ± sd", "paper N_ave",
                           "M_ave ± sd", "paper M_ave", "phases: mean trials / steps"};

QString meanSd(const std::vector<double>& v)
{
    if (v.empty())
        return "—";
    double m = 0.0;
    for (double x : v)
        m += x;
    m /= static_cast<double>(v.size());
    double s = 0.0;
    for (double x : v)
        s += (x - m) * (x - m);
    s = v.size() > 1 ? std::sqrt(s / static_cast<double>(v.size() - 1)) : 0.0;
    return QString("%1 ± %2").arg(std::llround(m)).arg(std::llround(s));
}
} // namespace

ExperimentsPanel::ExperimentsPanel(QWidget* parent)
    : QWidget(parent)
    , tick_(new QTimer(this))
{
    seeds_ = new QLineEdit("1-30", this);
    seeds_->setObjectName("seeds");
    seeds_->setToolTip(tr("Seeds to run, as A-B"));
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
    progress_ = new QProgressBar(this);
    eta_ = new QLabel(this);
    table_ = new QTableWidget(0, static_cast<int>(kColumns.size()), this);
    table_->setHorizontalHeaderLabels(kColumns);
    table_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
    table_->setEditTriggers(QAbstractItemView::NoEditTriggers);

    auto* form = new QFormLayout;
    form->addRow(tr("Seeds"), seeds_);
    form->addRow(tr("Grid"), grid_);
    auto* buttons = new QHBoxLayout;
    buttons->addWidget(run_);
    buttons->addWidget(reproduce_);
    buttons->addWidget(cancel_);
    auto* status = new QHBoxLayout;
    status->addWidget(progress_, 1);
    status->addWidget(eta_);
    auto* v = new QVBoxLayout(this);
    v->addLayout(form);
    v->addLayout(buttons);
    v->addLayout(status);
    v->addWidget(table_, 1);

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

void ExperimentsPanel::setPreset(const QString& path)
{
    preset_ = path;
}

bool ExperimentsPanel::running() const
{
    return watcher_.isRunning();
}

bool ExperimentsPanel::runSweep(quint64 first, quint64 last, const QString& grid)
{
    if (running() || preset_.isEmpty())
        return false;
    Job job;
    job.label = QFileInfo(preset_).completeBaseName();
    try {
        job.spec.preset = preset_.toStdString();
        job.spec.base = hbac::loadPreset(job.spec.preset);
        job.spec.firstSeed = first;
        job.spec.lastSeed = last;
        for (const QString& axis : grid.split(' ', Qt::SkipEmptyParts))
            job.spec.grid.push_back(hbac::parseGridAxis(axis.toStdString()));
    } catch (const std::exception& e) {
        eta_->setText(QString::fromUtf8(e.what()));
        return false;
    }
    queue_ = {job};
    table_->setRowCount(0);
    results_.clear();
    doneBefore_ = 0;
    totalAll_ = static_cast<int>(hbac::expandGrid(job.spec.grid).size() * (last - first + 1));
    cancelled_ = false;
    clock_.start();
    startNext();
    return true;
}

void ExperimentsPanel::reproducePaper()
{
    if (running())
        return;
    const QString dir = QFileInfo(preset_).absolutePath();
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
            eta_->setText(QString::fromUtf8(e.what()));
            return;
        }
        job.spec.firstSeed = 1;
        job.spec.lastSeed = static_cast<std::uint64_t>(r.seeds);
        totalAll_ += r.seeds;
        queue_.push_back(job);
    }
    table_->setRowCount(0);
    results_.clear();
    doneBefore_ = 0;
    cancelled_ = false;
    clock_.start();
    startNext();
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
        emit finished(cancelled_);
        return;
    }
    current_ = queue_.front();
    queue_.erase(queue_.begin());
    control_ = std::make_unique<hbac::SweepControl>();
    hbac::SweepControl* control = control_.get();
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
    doneBefore_ += control_ ? control_->finished.load() : 0;
    control_.reset(); // its count is in doneBefore_ now
    addRows(current_, result);
    if (cancelled_)
        queue_.clear();
    startNext();
}

void ExperimentsPanel::addRows(const Job& job, const nlohmann::json& result)
{
    std::vector<nlohmann::json> cells;
    if (result.contains("cells"))
        for (const auto& c : result["cells"])
            cells.push_back(c);
    else
        cells.push_back(result);
    for (const auto& c : cells) {
        const int row = table_->rowCount();
        table_->insertRow(row);
        QString cellText;
        if (c.contains("params"))
            for (auto it = c["params"].begin(); it != c["params"].end(); ++it)
                cellText += QString("%1=%2 ").arg(QString::fromStdString(it.key()),
                                                  QString::fromStdString(it.value().get<std::string>()));
        std::vector<double> n, m;
        for (const auto& r : c["runs"])
            if (r["success"].get<bool>()) {
                n.push_back(r["trials_to_success"].get<double>());
                m.push_back(r["steps_to_success"].get<double>());
            }
        QString phases;
        for (const auto& p : c["phases"])
            phases += QString("%1: %2 / %3  ")
                          .arg(QString::fromStdString(p["name"].get<std::string>()))
                          .arg(std::llround(p["mean_trials"].get<double>()))
                          .arg(std::llround(p["mean_steps"].get<double>()));
        const QStringList values{job.label,
                                 cellText.trimmed(),
                                 QString("%1/%2").arg(c["successes"].get<int>()).arg(c["experiments"].get<int>()),
                                 job.paperSr,
                                 meanSd(n),
                                 job.paperN,
                                 meanSd(m),
                                 job.paperM,
                                 phases.trimmed()};
        for (int k = 0; k < values.size(); ++k)
            table_->setItem(row, k, new QTableWidgetItem(values[k]));
    }
}

void ExperimentsPanel::updateProgress()
{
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
