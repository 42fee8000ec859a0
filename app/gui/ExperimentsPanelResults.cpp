// The Experiments panel's results: the RI tuning heatmap and its cells, studies, and exporting
// the table and the charts.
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

void ExperimentsPanel::showHeatmap(const Job& job, const nlohmann::json& result, bool soFar)
{
    const auto& grid = job.spec.grid;
    if (grid.empty() || !result.contains("cells"))
        return;
    if (grid.size() > 2) {
        heatmap_->clear(tr("A heatmap needs a grid\nover one or two keys;\nthis one has %1").arg(grid.size()));
        return;
    }
    const auto nx = grid[0].values.size();
    const auto ny = grid.size() == 2 ? grid[1].values.size() : std::size_t(1);
    QStringList xs, ys;
    for (const auto& v : grid[0].values)
        xs << QString::fromStdString(v);
    if (grid.size() == 2)
        for (const auto& v : grid[1].values)
            ys << QString::fromStdString(v);
    else
        ys << QString();
    // Cells come with the last axis varying fastest: cell (ix, iy) is ix * ny + iy.
    QVector<double> ratio(static_cast<qsizetype>(nx * ny), std::nan("")), trials(ratio);
    QStringList text;
    for (std::size_t k = 0; k < nx * ny; ++k)
        text << QStringLiteral("—");
    const auto& cells = result["cells"];
    for (std::size_t ix = 0; ix < nx; ++ix)
        for (std::size_t iy = 0; iy < ny; ++iy) {
            const std::size_t c = ix * ny + iy;
            if (c >= cells.size())
                continue;
            const auto& cell = cells[c];
            const auto at = static_cast<qsizetype>(iy * nx + ix);
            const int n = cell["experiments"].get<int>();
            const int ok = cell["successes"].get<int>();
            const int of = static_cast<int>(job.spec.lastSeed - job.spec.firstSeed + 1);
            if (soFar && n < of) { // still running: what is in so far, no colour yet
                text[at] = n == 0 ? QStringLiteral("…") : tr("%1/%2 of %3…").arg(ok).arg(n).arg(of);
                continue;
            }
            if (n > 0)
                ratio[at] = static_cast<double>(ok) / n;
            if (!cell["mean_trials_to_success"].is_null())
                trials[at] = cell["mean_trials_to_success"].get<double>();
            // A cell a cancel never reached: no experiment ran, so no ratio to show.
            text[at] = n == 0 ? tr("not run") : n < of ? tr("%1/%2 (cancelled)").arg(ok).arg(n) : QString("%1/%2").arg(ok).arg(n);
        }
    heatmapJob_ = job;
    heatmapCells_ = cells.size();
    heatmapResult_ = soFar ? nlohmann::json() : result;
    heatmap_->setGrid(QString::fromStdString(grid[0].key), xs,
                      grid.size() == 2 ? QString::fromStdString(grid[1].key) : QString(), ys, ratio,
                      trials, text);
}

void ExperimentsPanel::showHeatmapSoFar()
{
    if (!control_ || current_.spec.grid.empty() || current_.spec.grid.size() > 2)
        return;
    const auto done = control_->takeFinished();
    if (done.empty() && !cellsSoFar_.empty())
        return;
    const std::size_t cells = hbac::expandGrid(current_.spec.grid).size();
    if (cellsSoFar_.size() != cells)
        cellsSoFar_.assign(cells, {});
    for (const auto& f : done) {
        if (f.cell >= cells)
            continue;
        CellSoFar& c = cellsSoFar_[f.cell];
        ++c.done;
        c.successes += f.success;
        if (f.success)
            c.trials += f.trialsToSuccess;
        // In seed order, whatever order they finished in.
        const auto at = std::lower_bound(c.seedNumbers.begin(), c.seedNumbers.end(), f.seed) - c.seedNumbers.begin();
        c.seedNumbers.insert(c.seedNumbers.begin() + at, f.seed);
        c.seeds.insert(static_cast<qsizetype>(at), f.success ? tr("seed %1: success, %2 trials before it").arg(f.seed).arg(f.trialsToSuccess)
                                                              : tr("seed %1: no success").arg(f.seed));
    }
    nlohmann::json partial;
    partial["cells"] = nlohmann::json::array();
    for (const CellSoFar& c : cellsSoFar_)
        partial["cells"].push_back({{"experiments", c.done},
                                    {"successes", c.successes},
                                    {"mean_trials_to_success",
                                     c.successes ? nlohmann::json(c.trials / c.successes) : nlohmann::json(nullptr)}});
    showHeatmap(current_, partial, true);
}

void ExperimentsPanel::onCellClicked(int ix, int iy)
{
    const auto& grid = heatmapJob_.spec.grid;
    if (grid.empty() || grid.size() > 2 || ix < 0 || iy < 0)
        return;
    const auto x = static_cast<std::size_t>(ix), y = static_cast<std::size_t>(iy);
    const std::size_t ny = grid.size() == 2 ? grid[1].values.size() : 1;
    if (x >= grid[0].values.size() || y >= ny || x * ny + y >= heatmapCells_)
        return;
    // What the sweep ran: the panel's overrides of the preset, then the cell's grid values.
    QStringList overrides;
    for (const QString& o : heatmapJob_.overrides) {
        const QString key = o.left(o.indexOf('='));
        bool onGrid = false;
        for (const auto& axis : heatmapJob_.spec.grid)
            onGrid = onGrid || axis.key == key.toStdString();
        if (!onGrid)
            overrides << o;
    }
    for (std::size_t a = 0; a < grid.size(); ++a) // in the grid's order: cell (x, y) has value x, y
        overrides << QString("%1=%2").arg(QString::fromStdString(grid[a].key),
                                          QString::fromStdString(grid[a].values[a == 0 ? x : y]));
    // Which of the cell's seeds: the ones finished, each with its outcome.
    const std::size_t cell = x * ny + y;
    QStringList items;
    std::vector<quint64> seeds;
    if (heatmapResult_.contains("cells") && cell < heatmapResult_["cells"].size()) {
        for (const auto& run : heatmapResult_["cells"][cell]["runs"]) {
            const auto seed = run["seed"].get<quint64>();
            seeds.push_back(seed);
            items << (run["success"].get<bool>()
                          ? tr("seed %1: success, %2 trials before it").arg(seed).arg(run["trials_to_success"].get<double>())
                          : tr("seed %1: no success").arg(seed));
        }
    } else if (cell < cellsSoFar_.size()) {
        seeds = cellsSoFar_[cell].seedNumbers;
        items = cellsSoFar_[cell].seeds;
    }
    if (seeds.empty()) { // nothing finished in it yet: its first seed
        seeds.push_back(heatmapJob_.spec.firstSeed);
        items << tr("seed %1").arg(heatmapJob_.spec.firstSeed);
    }
    int chosen = 0;
    if (items.size() > 1) {
        if (chooseSeed) {
            chosen = chooseSeed(items);
        } else {
            bool ok = false;
            const QString item = QInputDialog::getItem(this, tr("Open a seed"),
                                                       tr("Which run of this cell to open in the interactive run:"),
                                                       items, 0, false, &ok);
            chosen = ok ? static_cast<int>(items.indexOf(item)) : -1;
        }
    }
    if (chosen < 0 || chosen >= static_cast<int>(seeds.size()))
        return;
    emit configurationRequested(QString::fromStdString(heatmapJob_.spec.preset), overrides,
                                seeds[static_cast<std::size_t>(chosen)]);
}

QList<QCustomPlot*> ExperimentsPanel::chartPlots() const
{
    QList<QCustomPlot*> plots{curves_->plot()};
    if (heatmap_->hasGrid())
        plots << heatmap_->plots();
    if (studyShown_)
        plots << study_->plot();
    return plots;
}

bool ExperimentsPanel::openStudy(const QString& path, QString* error)
{
    const auto fail = [error](const QString& why) {
        if (error)
            *error = why;
        return false;
    };
    nlohmann::json j;
    try {
        j = hbac::readJsonFile(path.toStdString(), "study result");
    } catch (const hbac::FileError& e) {
        return fail(QString::fromStdString(e.what()));
    }
    const QString name = QFileInfo(path).fileName();
    if (!hbac::isStudyResult(j))
        return fail(tr("%1 is not a study's output (no fields 'study' and 'learners'): a sweep's "
                       "results open in the table, a preset with File → Open").arg(name));
    try {
        if (!j.contains("cells") || j["cells"] != hbac::studySummary(j))
            return fail(tr("%1: its summary ('cells') is not what its runs give").arg(name));
    } catch (const std::exception& e) {
        return fail(tr("%1: %2").arg(name, QString::fromStdString(e.what())));
    }
    QString why;
    if (!study_->setStudy(j, &why))
        return fail(tr("%1: %2").arg(name, why));
    const std::string description = j["study"].value("description", std::string());
    studyTable_->setTextFormat(Qt::MarkdownText);
    studyTable_->setText(QString::fromStdString("**" + name.toStdString() + "** — " + description + "\n\n"
                                                + hbac::studyMarkdown(j)));
    studyShown_ = true;
    studyWindow_->setWindowTitle(tr("Study — %1").arg(name));
    if (const QScreen* screen = studyWindow_->screen()) {
        const QRect area = screen->availableGeometry();
        studyWindow_->resize(area.width() * 9 / 10, area.height() * 9 / 10);
        studyWindow_->move(area.center() - QPoint(studyWindow_->width() / 2, studyWindow_->height() / 2));
    }
    studyWindow_->show();
    studyWindow_->raise();
    return true;
}

QString ExperimentsPanel::studyTable() const
{
    return studyShown_ ? studyTable_->text() : QString();
}

QString ExperimentsPanel::tableCsv() const
{
    return model_->csv();
}

QString ExperimentsPanel::tableMarkdown() const
{
    return model_->markdown();
}

bool ExperimentsPanel::exportTable(const QString& path, QString* error) const
{
    const QString ext = QFileInfo(path).suffix().toLower();
    if (ext == "csv")
        return TrainingPlots::writeBytes(path, tableCsv().toUtf8(), error);
    if (ext == "md" || ext == "markdown")
        return TrainingPlots::writeBytes(path, tableMarkdown().toUtf8(), error);
    if (error)
        *error = tr("unknown table type '%1' (csv or md)").arg(ext);
    return false;
}

QStringList ExperimentsPanel::exportAll(const QString& folder, QString* error, int width, int height) const
{
    if (!QDir().mkpath(folder)) {
        if (error)
            *error = tr("cannot create '%1'").arg(folder);
        return {};
    }
    const QDir dir(folder);
    QStringList written;
    for (const char* name : {"table.csv", "table.md"}) {
        if (!exportTable(dir.filePath(name), error))
            return {};
        written << dir.filePath(name);
    }
    nlohmann::json all = nlohmann::json::array();
    for (const auto& r : results_)
        all.push_back(r);
    if (!TrainingPlots::writeBytes(dir.filePath("results.json"), QByteArray::fromStdString(all.dump(1)), error))
        return {};
    written << dir.filePath("results.json");
    for (QCustomPlot* p : chartPlots()) {
        const QString stem = dir.filePath(p->objectName());
        for (const char* ext : {"png", "pdf", "svg"}) {
            const QString f = stem + "." + ext;
            if (!TrainingPlots::exportPlot(p, f, width, height, error))
                return {};
            written << f;
        }
    }
    if (!TrainingPlots::exportCsv(curves_->plot(), dir.filePath("learning-curves.csv"), error))
        return {};
    written << dir.filePath("learning-curves.csv");
    return written;
}

void ExperimentsPanel::showExportMenu()
{
    QMenu menu(this);
    auto report = [this](bool ok, const QString& error) {
        eta_->setText(ok ? tr("exported") : tr("export failed: %1").arg(error));
    };
    menu.addAction(tr("Table as CSV…"), this, [=, this] {
        const QString path = QFileDialog::getSaveFileName(this, tr("Export table"), "table.csv", "*.csv");
        QString error;
        if (!path.isEmpty())
            report(exportTable(path, &error), error);
    });
    menu.addAction(tr("Table as Markdown…"), this, [=, this] {
        const QString path = QFileDialog::getSaveFileName(this, tr("Export table"), "table.md", "*.md");
        QString error;
        if (!path.isEmpty())
            report(exportTable(path, &error), error);
    });
    menu.addSeparator();
    for (QCustomPlot* p : chartPlots())
        for (const char* ext : {"png", "pdf", "svg"})
            menu.addAction(tr("%1 as %2…").arg(p->objectName(), QString(ext).toUpper()), this, [=, this] {
                const QString path = QFileDialog::getSaveFileName(
                    this, tr("Export plot"), p->objectName() + "." + ext, QString("*.%1").arg(ext));
                QString error;
                if (!path.isEmpty())
                    report(TrainingPlots::exportPlot(p, path, 1200, 700, &error), error);
            });
    menu.addSeparator();
    menu.addAction(tr("Everything into a folder…"), this, [=, this] {
        const QString folder = QFileDialog::getExistingDirectory(this, tr("Export into folder"));
        QString error;
        if (!folder.isEmpty())
            report(!exportAll(folder, &error).isEmpty(), error);
    });
    menu.exec(export_->mapToGlobal(QPoint(0, export_->height())));
}
