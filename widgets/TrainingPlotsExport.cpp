// Exporting the training plots: PNG, PDF and SVG on screen or at a print size, their data as CSV,
// and the export menu and dialogs.
#include "TrainingPlots.h"

#include "hbac/Files.hpp"

#include "PlotLayout.h"
#include "PlotStyle.h"

#include <qcustomplot.h>

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QPushButton>
#include <QSettings>
#include <QCoreApplication>
#include <QDialog>
#include <QDialogButtonBox>
#include <QDir>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QMenu>
#include <QTemporaryDir>
#include <QSpinBox>
#include <QSvgGenerator>
#include <QTextStream>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QTimer>
#include <QRegularExpression>
#include <QVBoxLayout>

#include <cmath>
#include <cstdio>

namespace {
/// Draws `plot` into `path` by its extension at width x height logical units; a PNG has
/// `scale` pixels per unit and `dpi` in its header, an SVG `svgResolution` units per inch.
/// `legendInside`: the legend inside the axes while drawn (print: placeLegend).
bool drawPlot(QCustomPlot* plot, const QString& path, int width, int height, double scale, int dpi,
              int svgResolution, QString* error, bool legendInside = false)
{
    const QString ext = QFileInfo(path).suffix().toLower();
    // Drawn into a temporary file of its own, then written to the target by hbac::writeFile (an
    // existing file is replaced only once the new one is complete, a symlink written through, a
    // device in place, a read-only file never).
    QTemporaryDir scratch;
    const QString part = scratch.filePath("plot." + ext);
    bool ok = false;
    // The live plots' legend and ticks for the exported size, and back for the screen afterwards
    // (other plots, the sweep charts, are drawn as they are).
    // An export has its legend even where the screen leaves it out (presenter mode).
    const bool refits = plot->property("hbacFitsItsSize").toBool();
    const bool legendShown = plot->legend->visible();
    if (refits) {
        plot->setProperty("hbacLegendInside", legendInside);
        plot->legend->setVisible(plot->legend->itemCount() > 0);
        fitToSize(plot, width, height);
        plot->replot(QCustomPlot::rpImmediateRefresh); // its items placed (phase labels, their band)
    }
    struct Refit {
        QCustomPlot* p;
        bool on, legend;
        ~Refit()
        {
            if (on) {
                p->setProperty("hbacLegendInside", false);
                p->legend->setVisible(legend);
                fitToSize(p, p->width(), p->height());
            }
        }
    } refit{plot, refits, legendShown};
    if (ext == "png") {
        ok = plot->savePng(part, width, height, scale, -1, dpi, QCP::ruDotsPerInch);
    } else if (ext == "pdf") {
        ok = plot->savePdf(part, width, height);
    } else if (ext == "svg") {
        QSvgGenerator svg;
        svg.setFileName(part);
        svg.setResolution(svgResolution);
        svg.setSize(QSize(width, height));
        svg.setViewBox(QRect(0, 0, width, height));
        svg.setTitle(plot->objectName());
        QCPPainter painter;
        ok = painter.begin(&svg);
        if (ok) {
            plot->toPainter(&painter, width, height);
            ok = painter.end();
        }
    } else {
        if (error)
            *error = TrainingPlots::tr("unknown image type '%1' (png, pdf or svg)").arg(ext);
        return false;
    }
    QFile drawn(part);
    if (!ok || !scratch.isValid() || !drawn.open(QIODevice::ReadOnly) || drawn.size() == 0) {
        if (error)
            *error = TrainingPlots::tr("cannot write '%1': the plot could not be drawn").arg(path);
        return false;
    }
    return TrainingPlots::writeBytes(path, drawn.readAll(), error);
}
} // namespace

bool TrainingPlots::exportPlot(QCustomPlot* plot, const QString& path, int width, int height,
                               QString* error)
{
    return drawPlot(plot, path, width, height, 1.0, 96, 96, error);
}

QSize TrainingPlots::PrintSize::points() const
{
    return QSize(static_cast<int>(std::lround(widthMm / 25.4 * 72.0)), static_cast<int>(std::lround(heightMm / 25.4 * 72.0)));
}

bool TrainingPlots::exportPlotForPrint(QCustomPlot* plot, const QString& path, const PrintSize& size,
                                       QString* error)
{
    if (!(size.widthMm >= 10 && size.widthMm <= 1000 && size.heightMm >= 10 && size.heightMm <= 1000
          && size.dpi >= 72 && size.dpi <= 2400 && size.fontPt >= 4 && size.fontPt <= 72)) {
        if (error)
            *error = tr("a print size takes 10-1000 mm by 10-1000 mm, 72-2400 dpi and text of 4-72 pt");
        return false;
    }
    // Drawn in points: text of fontPt units is fontPt points on the page; a white page.
    const PlotLook before = plotLook(plot);
    QFont font = before.font;
    font.setPixelSize(size.fontPt);
    QPalette paper;
    paper.setColor(QPalette::Base, Qt::white);
    paper.setColor(QPalette::Text, Qt::black);
    paper.setColor(QPalette::Mid, QColor(170, 170, 170));
    stylePlot(plot, font, 1.0, paper);
    const QSize pt = size.points();
    const bool ok = drawPlot(plot, path, pt.width(), pt.height(), size.dpi / 72.0, size.dpi, 72, error, true);
    stylePlot(plot, before.font, before.lineScale, before.palette);
    plot->replot(QCustomPlot::rpQueuedReplot);
    return ok;
}

QStringList TrainingPlots::exportAllForPrint(const QString& folder, const PrintSize& size, QString* error)
{
    return exportEvery(folder, error, [&size](QCustomPlot* p, const QString& f, QString* e) {
        return exportPlotForPrint(p, f, size, e);
    });
}

bool TrainingPlots::writeBytes(const QString& path, const QByteArray& bytes, QString* error)
{
    try {
        hbac::writeFile(QFile::encodeName(path).toStdString(), bytes.toStdString());
        return true;
    } catch (const std::exception& e) {
        if (error)
            *error = QString::fromUtf8(e.what());
        return false;
    }
}

bool TrainingPlots::exportCsv(QCustomPlot* plot, const QString& path, QString* error)
{
    QString text;
    QTextStream out(&text);
    auto quote = [](QString s) { return "\"" + s.replace('"', "\"\"") + "\""; };
    out << "series," << quote(plot->xAxis->label()) << "," << quote(plot->yAxis->label());
    if (plot->yAxis2->visible())
        out << "," << quote(plot->yAxis2->label());
    out << "\n";
    for (int g = 0; g < plot->graphCount(); ++g) {
        QCPGraph* graph = plot->graph(g);
        const bool second = graph->valueAxis() == plot->yAxis2;
        for (auto it = graph->data()->constBegin(); it != graph->data()->constEnd(); ++it) {
            out << quote(graph->name()) << "," << QString::number(it->key, 'g', 12) << ",";
            if (second)
                out << "," << QString::number(it->value, 'g', 12);
            else
                out << QString::number(it->value, 'g', 12) << (plot->yAxis2->visible() ? "," : "");
            out << "\n";
        }
    }
    out.flush();
    return writeBytes(path, text.toUtf8(), error);
}

QStringList TrainingPlots::exportEvery(const QString& folder, QString* error,
                                       const std::function<bool(QCustomPlot*, const QString&, QString*)>& image)
{
    QStringList written;
    if (!QDir().mkpath(folder)) {
        if (error)
            *error = tr("cannot create '%1'").arg(folder);
        return {};
    }
    const QDir dir(folder);
    for (QCustomPlot* p : plots()) {
        const QString stem = dir.filePath(plotName(p));
        for (const char* ext : {"png", "pdf", "svg"}) {
            const QString f = stem + "." + ext;
            if (!withWholeRun(p, [&] { return image(p, f, error); }))
                return {};
            written << f;
        }
        if (!exportCsv(p, stem + ".csv", error))
            return {};
        written << stem + ".csv";
    }
    return written;
}

QStringList TrainingPlots::exportAll(const QString& folder, int width, int height, QString* error)
{
    return exportEvery(folder, error, [width, height](QCustomPlot* p, const QString& f, QString* e) {
        return exportPlot(p, f, width, height, e);
    });
}

void TrainingPlots::showExportMenu(QCustomPlot* plot, const QPoint& at)
{
    QMenu menu(this);
    auto askSize = [this](int& w, int& h) {
        QDialog d(this);
        d.setWindowTitle(tr("Image size"));
        auto* form = new QFormLayout(&d);
        auto* ws = new QSpinBox(&d);
        auto* hs = new QSpinBox(&d);
        ws->setRange(100, 8000);
        hs->setRange(100, 8000);
        ws->setValue(w);
        hs->setValue(h);
        ws->setSuffix(" px");
        hs->setSuffix(" px");
        form->addRow(tr("Width"), ws);
        form->addRow(tr("Height"), hs);
        auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, &d);
        form->addRow(buttons);
        connect(buttons, &QDialogButtonBox::accepted, &d, &QDialog::accept);
        connect(buttons, &QDialogButtonBox::rejected, &d, &QDialog::reject);
        if (d.exec() != QDialog::Accepted)
            return false;
        w = ws->value();
        h = hs->value();
        return true;
    };
    for (const char* ext : {"png", "pdf", "svg"}) {
        menu.addAction(tr("Export as %1…").arg(QString(ext).toUpper()), this, [=, this] {
            int w = 1200, h = 700;
            if (!askSize(w, h))
                return;
            const QString path = QFileDialog::getSaveFileName(
                this, tr("Export plot"), suggestedExportPath(plotName(plot) + "." + ext), QString("*.%1").arg(ext));
            if (!path.isEmpty() && withWholeRun(plot, [&] { return exportPlot(plot, path, w, h); }))
                rememberExportFolder(path);
        });
    }
    if (!follow_ && (plot == steps_ || plot == delta_))
        menu.addAction(tr("Export the held view as PNG…"), this, [=, this] {
            const QString path = QFileDialog::getSaveFileName(this, tr("Export plot"),
                                                              suggestedExportPath(plotName(plot) + "-view.png"), "*.png");
            if (!path.isEmpty() && exportPlot(plot, path, 1200, 700))
                rememberExportFolder(path);
        });
    menu.addAction(tr("Export data as CSV…"), this, [=, this] {
        const QString path = QFileDialog::getSaveFileName(this, tr("Export data"),
                                                          suggestedExportPath(plotName(plot) + ".csv"), "*.csv");
        if (!path.isEmpty() && exportCsv(plot, path))
            rememberExportFolder(path);
    });
    menu.addSeparator();
    menu.addAction(tr("Export all…"), this, &TrainingPlots::exportAllRequested);
    menu.addAction(tr("Export for print…"), this, &TrainingPlots::exportForPrintRequested);
    menu.exec(plot->mapToGlobal(at));
}

QString TrainingPlots::suggestedExportPath(const QString& name)
{
    const QString folder = QSettings().value(QStringLiteral("export/folder")).toString();
    return folder.isEmpty() || !QFileInfo(folder).isDir() ? name : QDir(folder).filePath(name);
}

void TrainingPlots::rememberExportFolder(const QString& file)
{
    QSettings().setValue(QStringLiteral("export/folder"), QFileInfo(file).absolutePath());
}

bool TrainingPlots::askPrintSize(QWidget* parent, PrintSize& size)
{
    QDialog d(parent);
    d.setWindowTitle(tr("Export for print"));
    auto* form = new QFormLayout(&d);
    auto* unit = new QComboBox(&d);
    unit->addItems({tr("mm"), tr("inches")});
    auto* w = new QDoubleSpinBox(&d);
    auto* h = new QDoubleSpinBox(&d);
    for (QDoubleSpinBox* b : {w, h}) {
        b->setDecimals(1);
        b->setRange(10.0, 1000.0);
    }
    w->setValue(size.widthMm);
    h->setValue(size.heightMm);
    auto* dpi = new QSpinBox(&d);
    dpi->setRange(72, 2400);
    dpi->setValue(size.dpi);
    dpi->setSuffix(tr(" dpi"));
    auto* font = new QSpinBox(&d);
    font->setRange(4, 72);
    font->setValue(size.fontPt);
    font->setSuffix(tr(" pt"));
    // The spin boxes hold millimetres or inches; the size is kept in millimetres.
    QObject::connect(unit, &QComboBox::currentIndexChanged, &d, [w, h](int index) {
        const double f = index == 1 ? 1.0 / 25.4 : 25.4;
        for (QDoubleSpinBox* b : {w, h}) {
            b->setRange(index == 1 ? 0.4 : 10.0, index == 1 ? 39.4 : 1000.0);
            b->setDecimals(index == 1 ? 2 : 1);
            b->setValue(b->value() * f);
        }
    });
    auto* column = new QPushButton(tr("Journal column (85 mm)"), &d);
    QObject::connect(column, &QPushButton::clicked, &d, [=] {
        unit->setCurrentIndex(0);
        w->setValue(85.0);
        h->setValue(60.0);
        dpi->setValue(300);
        font->setValue(8);
    });
    form->addRow(tr("Unit"), unit);
    form->addRow(tr("Width"), w);
    form->addRow(tr("Height"), h);
    form->addRow(tr("Resolution (PNG)"), dpi);
    form->addRow(tr("Text"), font);
    form->addRow(column);
    auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, &d);
    form->addRow(buttons);
    QObject::connect(buttons, &QDialogButtonBox::accepted, &d, &QDialog::accept);
    QObject::connect(buttons, &QDialogButtonBox::rejected, &d, &QDialog::reject);
    if (d.exec() != QDialog::Accepted)
        return false;
    const double toMm = unit->currentIndex() == 1 ? 25.4 : 1.0;
    size.widthMm = w->value() * toMm;
    size.heightMm = h->value() * toMm;
    size.dpi = dpi->value();
    size.fontPt = font->value();
    return true;
}
