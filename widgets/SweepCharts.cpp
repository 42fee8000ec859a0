#include "SweepCharts.h"

#include "PlotStyle.h"

#include <qcustomplot.h>

#include <QCheckBox>
#include <QHBoxLayout>
#include <QVBoxLayout>

#include <cmath>

namespace {
/// Red (bad) through yellow to green (good); `reversed` puts green at the low end.
QCPColorGradient verdictGradient(bool reversed)
{
    QCPColorGradient g;
    g.clearColorStops();
    const QColor bad(215, 48, 39), mid(254, 224, 139), good(26, 152, 80);
    g.setColorStopAt(0.0, reversed ? good : bad);
    g.setColorStopAt(0.5, mid);
    g.setColorStopAt(1.0, reversed ? bad : good);
    g.setNanHandling(QCPColorGradient::nhNanColor);
    g.setNanColor(QColor(200, 200, 200));
    return g;
}
} // namespace

CurveBandPlot::CurveBandPlot(QWidget* parent)
    : QWidget(parent)
    , plot_(new QCustomPlot(this))
    , log_(new QCheckBox(tr("Log scale"), this))
{
    plot_->setObjectName("learning-curves");
    plot_->setMinimumSize(300, 140);
    addPlotTitle(plot_, tr("Learning curves across seeds: median, shaded between the quartiles"), font());
    plot_->xAxis->setLabel(tr("trial"));
    plot_->yAxis->setLabel(tr("control steps per trial"));
    plot_->legend->setVisible(true);
    plot_->legend->setBrush(QColor(255, 255, 255, 210));
    plot_->axisRect()->insetLayout()->setInsetAlignment(0, Qt::AlignBottom | Qt::AlignRight);
    plot_->setInteractions(QCP::iRangeDrag | QCP::iRangeZoom);
    plot_->setToolTip(tr("Each curve: the median over the sweep's seeds of the length of trial n; "
                         "the band spans the first to the third quartile. A run that has ended "
                         "counts with the length of its last trial. Drag to pan, wheel to zoom."));
    log_->setChecked(true);
    connect(log_, &QCheckBox::toggled, this, &CurveBandPlot::setLogSteps);
    auto* v = new QVBoxLayout(this);
    v->setContentsMargins(0, 0, 0, 0);
    v->addWidget(plot_, 1);
    v->addWidget(log_);
    setLogSteps(true);
}

void CurveBandPlot::setLogSteps(bool on)
{
    if (log_->isChecked() != on)
        log_->setChecked(on);
    plot_->yAxis->setScaleType(on ? QCPAxis::stLogarithmic : QCPAxis::stLinear);
    if (on)
        plot_->yAxis->setTicker(QSharedPointer<QCPAxisTickerLog>(new QCPAxisTickerLog));
    else
        plot_->yAxis->setTicker(QSharedPointer<QCPAxisTicker>(new QCPAxisTicker));
    plot_->rescaleAxes();
    plot_->replot();
}

void CurveBandPlot::clear()
{
    plot_->clearGraphs();
    bands_ = 0;
    plot_->replot();
}

void CurveBandPlot::addBand(const QString& name, const hbac::CurveBand& band)
{
    const QColor c = seriesColor(bands_);
    ++bands_;
    auto toVector = [](const std::vector<double>& v) { return QVector<double>(v.begin(), v.end()); };
    const QVector<double> x = toVector(band.trial);
    QCPGraph* upper = plot_->addGraph();
    upper->setName(name + tr(" (third quartile)"));
    upper->setPen(QPen(QColor(c.red(), c.green(), c.blue(), 90), 0.8));
    upper->setData(x, toVector(band.upper), true);
    upper->removeFromLegend();
    QCPGraph* lower = plot_->addGraph();
    lower->setName(name + tr(" (first quartile)"));
    lower->setPen(QPen(QColor(c.red(), c.green(), c.blue(), 90), 0.8));
    lower->setBrush(QColor(c.red(), c.green(), c.blue(), 38));
    lower->setChannelFillGraph(upper);
    lower->setData(x, toVector(band.lower), true);
    lower->removeFromLegend();
    QCPGraph* median = plot_->addGraph();
    median->setName(band.bin > 1 ? tr("%1 (median of %2, bins of %3 trials)").arg(name).arg(band.runs).arg(band.bin)
                                 : tr("%1 (median of %2)").arg(name).arg(band.runs));
    median->setPen(QPen(c, 2.0));
    median->setData(x, toVector(band.median), true);
    plot_->rescaleAxes();
    // Room above the top (curves at the success length would lie on the frame).
    const QCPRange y = plot_->yAxis->range();
    if (plot_->yAxis->scaleType() == QCPAxis::stLogarithmic)
        plot_->yAxis->setRange(std::max(0.5, y.lower / 1.3), y.upper * 1.6);
    else
        plot_->yAxis->setRange(y.lower, y.upper + 0.08 * y.size());
    plot_->replot();
}

SweepHeatmap::SweepHeatmap(QWidget* parent)
    : QWidget(parent)
{
    success_ = makeMap(tr("Success ratio"), &successMap_);
    success_->setObjectName("heatmap-success-ratio");
    trials_ = makeMap(tr("Mean trials to success"), &trialsMap_);
    trials_->setObjectName("heatmap-mean-trials");
    auto* h = new QHBoxLayout(this);
    h->setContentsMargins(0, 0, 0, 0);
    h->addWidget(success_, 1);
    h->addWidget(trials_, 1);
    clear(tr("Run a sweep with a grid\nover one or two keys\n(for RI tuning: ri.k1 × ri.k2)"));
}

QCustomPlot* SweepHeatmap::makeMap(const QString& title, QCPColorMap** map)
{
    auto* p = new QCustomPlot(this);
    p->setMinimumSize(220, 140);
    addPlotTitle(p, title, font());
    *map = new QCPColorMap(p->xAxis, p->yAxis);
    (*map)->setInterpolate(false);
    auto* scale = new QCPColorScale(p);
    p->plotLayout()->addElement(1, 1, scale);
    scale->setType(QCPAxis::atRight);
    (*map)->setColorScale(scale);
    auto* group = new QCPMarginGroup(p);
    p->axisRect()->setMarginGroup(QCP::msBottom | QCP::msTop, group);
    scale->setMarginGroup(QCP::msBottom | QCP::msTop, group);
    p->setCursor(Qt::PointingHandCursor);
    p->setToolTip(tr("Click a cell to open its configuration in the interactive run. "
                     "Grey: no experiment of the cell succeeded."));
    connect(p, &QCustomPlot::mousePress, this, [this, p](QMouseEvent* e) {
        if (nx_ == 0 || e->button() != Qt::LeftButton)
            return;
        const QPointF at = e->position();
        if (!p->axisRect()->rect().contains(at.toPoint()))
            return;
        const int ix = static_cast<int>(std::lround(p->xAxis->pixelToCoord(at.x())));
        const int iy = static_cast<int>(std::lround(p->yAxis->pixelToCoord(at.y())));
        if (ix >= 0 && ix < nx_ && iy >= 0 && iy < ny_)
            emit cellClicked(ix, iy);
    });
    return p;
}

void SweepHeatmap::clear(const QString& message)
{
    nx_ = ny_ = 0;
    for (auto [p, m] : {std::pair{success_, successMap_}, std::pair{trials_, trialsMap_}}) {
        m->data()->clear();
        m->setVisible(false);
        m->colorScale()->setVisible(false);
        p->clearItems();
        auto* t = new QCPItemText(p);
        t->position->setType(QCPItemPosition::ptAxisRectRatio);
        t->position->setCoords(0.5, 0.5);
        t->setText(message);
        t->setColor(QColor(90, 90, 90));
        t->setTextAlignment(Qt::AlignCenter);
        for (QCPAxis* a : {p->xAxis, p->yAxis}) {
            a->setVisible(false);
            a->grid()->setVisible(false);
            a->setLabel({});
        }
        p->replot();
    }
}

void SweepHeatmap::setGrid(const QString& xKey, const QStringList& xValues, const QString& yKey,
                           const QStringList& yValues, const QVector<double>& successRatio,
                           const QVector<double>& meanTrials, const QStringList& cellText)
{
    nx_ = static_cast<int>(xValues.size());
    ny_ = static_cast<int>(yValues.size());
    for (QCustomPlot* p : plots()) {
        auto xt = QSharedPointer<QCPAxisTickerText>(new QCPAxisTickerText);
        for (int i = 0; i < nx_; ++i)
            xt->addTick(i, xValues[i]);
        auto yt = QSharedPointer<QCPAxisTickerText>(new QCPAxisTickerText);
        for (int i = 0; i < ny_; ++i)
            yt->addTick(i, yValues[i]);
        for (QCPAxis* a : {p->xAxis, p->yAxis}) {
            a->setVisible(true);
            a->grid()->setVisible(false);
        }
        p->xAxis->setTicker(xt);
        p->yAxis->setTicker(yt);
        p->xAxis->setLabel(xKey);
        p->yAxis->setLabel(yKey);
        p->xAxis->setRange(-0.5, nx_ - 0.5);
        p->yAxis->setRange(-0.5, ny_ - 0.5);
    }
    QStringList ratioLabels, trialLabels;
    for (int i = 0; i < successRatio.size(); ++i) {
        ratioLabels << (cellText.size() > i ? cellText[i] : QString::number(successRatio[i], 'f', 2));
        // A cell still running (no ratio yet) says so on both maps.
        trialLabels << (std::isnan(successRatio[i]) && cellText.size() > i ? cellText[i]
                        : std::isnan(meanTrials[i])                      ? QStringLiteral("—")
                                                                         : QString::number(std::llround(meanTrials[i])));
    }
    fill(success_, successMap_, successRatio, true, ratioLabels);
    fill(trials_, trialsMap_, meanTrials, false, trialLabels);
}

QStringList SweepHeatmap::cellTexts() const
{
    return itemTexts(success_);
}

void SweepHeatmap::fill(QCustomPlot* plot, QCPColorMap* map, const QVector<double>& values, bool ratio,
                        const QStringList& labels)
{
    plot->clearItems();
    map->setVisible(true);
    map->colorScale()->setVisible(true);
    map->data()->setSize(nx_, ny_);
    map->data()->setRange(QCPRange(0, std::max(nx_ - 1, 0)), QCPRange(0, std::max(ny_ - 1, 0)));
    // With one cell along an axis the map spans its data range edge to edge: give it a unit width.
    if (nx_ == 1)
        map->data()->setKeyRange(QCPRange(-0.5, 0.5));
    if (ny_ == 1)
        map->data()->setValueRange(QCPRange(-0.5, 0.5));
    double lo = INFINITY, hi = -INFINITY;
    for (int iy = 0; iy < ny_; ++iy)
        for (int ix = 0; ix < nx_; ++ix) {
            const double v = values[iy * nx_ + ix];
            map->data()->setCell(ix, iy, v);
            if (!std::isnan(v)) {
                lo = std::min(lo, v);
                hi = std::max(hi, v);
            }
            auto* t = new QCPItemText(plot);
            t->position->setCoords(ix, iy);
            t->setText(labels.value(iy * nx_ + ix));
            t->setColor(Qt::black);
            QFont f = font();
            f.setBold(true);
            t->setFont(f);
        }
    map->setGradient(verdictGradient(!ratio));
    if (ratio)
        map->setDataRange(QCPRange(0.0, 1.0));
    else if (lo <= hi)
        map->setDataRange(QCPRange(lo, hi > lo ? hi : lo + 1.0));
    map->colorScale()->axis()->setLabel(ratio ? tr("successes / experiments") : tr("trials"));
    plot->xAxis->setRange(-0.5, nx_ - 0.5);
    plot->yAxis->setRange(-0.5, ny_ - 0.5);
    plot->replot();
}

QPoint SweepHeatmap::cellCentre(int ix, int iy) const
{
    return QPoint(static_cast<int>(std::lround(success_->xAxis->coordToPixel(ix))),
                  static_cast<int>(std::lround(success_->yAxis->coordToPixel(iy))));
}
