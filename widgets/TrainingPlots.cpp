#include "TrainingPlots.h"

#include "hbac/Files.hpp"

#include "PlotLayout.h"
#include "PlotStyle.h"
#include "Snapshot.h"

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
constexpr int kBin = 50;

/// Steps per trial on a log axis: 1, 2, 5, 10, 20, 50, ... where the axis has room for them,
/// else powers of ten, every second or third where even those would crowd it (the tick count,
/// set from the axis's height, says how many fit). The stock log ticker starts a range of 1-11
/// with 2 4 6 8 10 and no 1. Labels are plain numbers, never "1e+04".
class StepsLogTicker : public QCPAxisTickerLog {
protected:
    QVector<double> createTickVector(double, const QCPRange& range) override
    {
        const double lower = std::max(range.lower, 1e-9), upper = std::max(range.upper, lower * 1.0001);
        const int room = std::max(2, tickCount());
        auto ticks = [lower, upper](const std::vector<double>& mantissas, int stride) {
            QVector<double> out;
            for (double decade = std::pow(10.0, std::floor(std::log10(lower))); decade <= upper;
                 decade *= std::pow(10.0, stride))
                for (double m : mantissas)
                    if (m * decade >= lower * 0.999 && m * decade <= upper * 1.001)
                        out.push_back(m * decade);
            return out;
        };
        QVector<double> fine = ticks({1.0, 2.0, 5.0}, 1);
        if (fine.size() <= room)
            return fine;
        for (int stride = 1;; ++stride) {
            QVector<double> coarse = ticks({1.0}, stride);
            if (coarse.size() <= room || stride >= 6)
                return coarse;
        }
    }
    QString getTickLabel(double tick, const QLocale& locale, QChar, int) override
    {
        return locale.toString(tick, 'f', tick < 1.0 ? 1 : 0);
    }
};

} // namespace

TrainingPlots::TrainingPlots(QWidget* parent)
    : QWidget(parent)
    , replotTimer_(new QTimer(this))
{
    replotTimer_->setSingleShot(true);
    replotTimer_->setInterval(40);
    connect(replotTimer_, &QTimer::timeout, this, &TrainingPlots::replotNow);
    steps_ = makePlot(tr("Steps per trial"));
    steps_->xAxis->setLabel(tr("trial"));
    steps_->yAxis->setLabel(tr("steps per trial"));
    delta_ = makePlot(tr("Response induction δᵢ (Fig. 5)"));
    delta_->xAxis->setLabel(tr("trial"));
    delta_->yAxis->setLabel(tr("mean |δᵢ|"));
    value_ = makePlot(tr("Critic and reinforcement, recent steps"));
    value_->xAxis->setLabel(tr("time [s]"));
    value_->yAxis->setLabel(tr("p [cost]"));
    value_->yAxis2->setVisible(true);
    value_->yAxis2->setLabel(tr("r [cost/step]"));
    angle_ = makePlot(tr("Pole angle and plan, recent steps"));
    angle_->xAxis->setLabel(tr("time [s]"));
    angle_->yAxis->setLabel(tr("angle [deg]"));

    auto* g = value_->addGraph(value_->xAxis, value_->yAxis);
    g->setName(tr("p (critic)"));
    g->setPen(QPen(seriesColor(0), 1.5));
    g = value_->addGraph(value_->xAxis, value_->yAxis2);
    g->setName(tr("r (reinforcement)"));
    g->setPen(QPen(seriesColor(1), 1.5));
    g = angle_->addGraph();
    g->setName(tr("θ"));
    g->setPen(QPen(seriesColor(4), 1.5));
    g = angle_->addGraph();
    g->setName(tr("θ planned"));
    g->setPen(QPen(seriesColor(2), 1.5, Qt::DashLine));
    g = angle_->addGraph(angle_->xAxis, angle_->yAxis2);
    g->setName(tr("plan Y₁"));
    g->setPen(QPen(seriesColor(3), 1.2));
    angle_->yAxis2->setLabel(tr("plan Y₁"));
    angle_->yAxis2->setRange(-1.05, 1.05);
    for (auto* p : {steps_, delta_, value_, angle_}) {
        p->legend->setVisible(true);
        placeLegend(p, p->width());
        p->setProperty("hbacFitsItsSize", true);
        connect(p, &QCustomPlot::beforeReplot, p, [p] { fitToSize(p, p->width(), p->height()); });
    }
    connect(steps_, &QCustomPlot::beforeReplot, this, &TrainingPlots::placePhaseLabels);

    log_ = new QCheckBox(tr("Log scale for steps per trial"), this);
    log_->setChecked(true);
    log_->setToolTip(tr("Show steps per trial on a logarithmic axis"));
    connect(log_, &QCheckBox::toggled, this, &TrainingPlots::setLogSteps);
    follow_button_ = new QPushButton(tr("Follow"), this);
    follow_button_->setObjectName("followPlots");
    follow_button_->setToolTip(tr("Show the whole run again and follow it as it grows"));
    follow_button_->setVisible(false);
    connect(follow_button_, &QPushButton::clicked, this, [this] { setFollowing(true); });

    auto* grid = new QGridLayout;
    grid_ = grid;
    grid->addWidget(steps_, 0, 0);
    grid->addWidget(delta_, 0, 1);
    grid->addWidget(value_, 1, 0);
    grid->addWidget(angle_, 1, 1);
    auto* v = new QVBoxLayout(this);
    v->setContentsMargins(2, 2, 2, 2);
    v->addLayout(grid, 1);
    auto* below = new QHBoxLayout;
    below->addWidget(log_);
    below->addStretch(1);
    below->addWidget(follow_button_);
    v->addLayout(below);
    reset(0);
    setLogSteps(true);
}

QCustomPlot* TrainingPlots::makePlot(const QString& title)
{
    auto* p = new QCustomPlot(this);
    p->setMinimumSize(220, 110);
    addPlotTitle(p, title, font());
    p->setInteractions(QCP::iRangeDrag | QCP::iRangeZoom);
    p->setNoAntialiasingOnDrag(true);
    p->setToolTip(tr("Drag to pan, wheel to zoom, double-click to follow the data again, "
                     "right-click to export"));
    p->setObjectName(title);
    p->setContextMenuPolicy(Qt::CustomContextMenu);
    connect(p, &QWidget::customContextMenuRequested, this,
            [this, p](const QPoint& at) { showExportMenu(p, at); });
    if (title.startsWith(tr("Steps")) || title.startsWith(tr("Response"))) {
        // Only a pan (a drag with the left button) or a zoom (the wheel) holds the view; a click,
        // a right-click or its context menu leave following alone.
        connect(p, &QCustomPlot::mouseMove, this, [this](QMouseEvent* e) {
            if (e->buttons() & Qt::LeftButton)
                setFollowing(false);
        });
        connect(p, &QCustomPlot::mouseWheel, this, [this] { setFollowing(false); });
        connect(p, &QCustomPlot::mouseDoubleClick, this, [this] { setFollowing(true); });
        // A label over the plot (a widget: never drawn into an export).
        auto* held = new QLabel(tr("view held — double-click or Follow to resume"), p);
        held->setObjectName(QStringLiteral("heldView"));
        held->setStyleSheet(QStringLiteral("QLabel { background: rgba(255, 243, 205, 235); color: #5a3c00; "
                                           "border: 1px solid #c9a227; padding: 1px 4px; }"));
        held->setAttribute(Qt::WA_TransparentForMouseEvents);
        held->setVisible(false);
        connect(p, &QCustomPlot::afterLayout, held, [p, held] {
            held->adjustSize();
            const QRect r = p->axisRect()->rect();
            held->move(r.center().x() - held->width() / 2, r.top() + 2);
        });
        heldLabels_.push_back(held);
    }
    return p;
}

void TrainingPlots::setFollowing(bool on)
{
    if (follow_ == on)
        return;
    follow_ = on;
    for (QLabel* t : heldLabels_)
        t->setVisible(!on);
    follow_button_->setVisible(!on);
    if (on)
        fitWholeRun();
    trialsChanged_ = true;
    replot();
}

void TrainingPlots::fitWholeRun()
{
    steps_->xAxis->setRange(0, maxTrial_ * 1.02 + 1);
    steps_->yAxis->setRange(log_->isChecked() ? 1 : 0, stepsUpper());
    delta_->xAxis->setRange(0, maxTrial_ * 1.02 + 1);
    delta_->yAxis->setRange(0, maxDelta_ * 1.1);
    // The diversity's axis fits its values (often a few hundredths), up to its bound of 1.
    if (diversityGraph_)
        delta_->yAxis2->setRange(0, std::min(1.05, maxDiversity_ * 1.1));
}

bool TrainingPlots::withWholeRun(QCustomPlot* plot, const std::function<bool()>& write)
{
    // An export is of the whole run: a held view is put back afterwards.
    if (follow_ || (plot != steps_ && plot != delta_))
        return write();
    QList<QCPRange> kept;
    for (QCustomPlot* p : {steps_, delta_})
        for (QCPAxis* a : {p->xAxis, p->yAxis, p->yAxis2})
            kept << a->range();
    fitWholeRun();
    const bool ok = write();
    int k = 0;
    for (QCustomPlot* p : {steps_, delta_})
        for (QCPAxis* a : {p->xAxis, p->yAxis, p->yAxis2})
            a->setRange(kept[k++]);
    for (QCustomPlot* p : {steps_, delta_})
        p->replot();
    return ok;
}

void TrainingPlots::setInductionLevel(double k1)
{
    k1_ = std::isfinite(k1) && k1 > 0.0 ? k1 : std::numeric_limits<double>::quiet_NaN();
    if (!k1Line_) {
        k1Line_ = new QCPItemStraightLine(delta_);
        k1Line_->setPen(QPen(palette().color(QPalette::Text), 1, Qt::DashLine));
        k1Label_ = new QCPItemText(delta_);
        k1Label_->position->setTypeX(QCPItemPosition::ptAxisRectRatio);
        k1Label_->setPositionAlignment(Qt::AlignLeft | Qt::AlignTop); // under its line: never cut off above
        k1Label_->setColor(palette().color(QPalette::Text));
    }
    const bool shown = !std::isnan(k1_);
    k1Line_->setVisible(shown);
    k1Label_->setVisible(shown);
    if (shown) {
        k1Line_->point1->setCoords(0.0, k1_);
        k1Line_->point2->setCoords(1.0, k1_);
        k1Label_->position->setCoords(0.01, k1_);
        k1Label_->setText(compact_ ? QString::fromUtf8("k\u2081 = %1").arg(k1_)
                                   : QString::fromUtf8("k\u2081 = %1 (maximal induction)").arg(k1_));
        maxDelta_ = std::max(maxDelta_, k1_);
        delta_->yAxis->setRange(0, maxDelta_ * 1.1);
    }
    arrange();
    trialsChanged_ = true;
    replot();
}

void TrainingPlots::reset(int plans)
{
    steps_->clearGraphs();
    stepsEach_ = steps_->addGraph();
    stepsEach_->setName(tr("each trial"));
    stepsEach_->setLineStyle(QCPGraph::lsNone);
    stepsEach_->setScatterStyle(QCPScatterStyle(QCPScatterStyle::ssDisc, QColor(31, 119, 180, 110), 3));
    stepsEach_->setAdaptiveSampling(true);
    stepsBins_ = steps_->addGraph();
    stepsBins_->setName(tr("mean of 50 trials"));
    stepsBins_->setPen(QPen(QColor(214, 39, 40), 2));
    steps_->legend->setVisible(true);

    delta_->clearGraphs();
    deltaGraphs_.clear();
    for (int k = 0; k < plans; ++k) {
        auto* g = delta_->addGraph();
        g->setName(tr("δ%1 (plan component %2)").arg(subscriptDigits(QString::number(4 + k + 1))).arg(k + 1));
        g->setPen(QPen(seriesColor(k), 1.2));
        g->setLineStyle(QCPGraph::lsLine);
        g->setAdaptiveSampling(true);
        deltaGraphs_.push_back(g);
    }
    // Several components: how differently each one makes the plant respond, on the right axis.
    diversityGraph_ = nullptr;
    delta_->yAxis2->setVisible(plans > 1);
    if (plans > 1) {
        diversityGraph_ = delta_->addGraph(delta_->xAxis, delta_->yAxis2);
        diversityGraph_->setName(tr("response diversity (right)"));
        QPen pen(seriesColor(plans), 1.2, Qt::DashLine);
        diversityGraph_->setPen(pen);
        diversityGraph_->setAdaptiveSampling(true);
        delta_->yAxis2->setLabel(tr("diversity"));
        delta_->yAxis2->setRange(0, 1.05);
    }
    delta_->legend->setVisible(plans > 0);
    // A run without plans (one level) has no δ_i to show and no plan to follow: the δ_i plot
    // is hidden (steps per trial takes the row) and the plan's series leave the legend.
    plans_ = plans;
    arrange();
    // The plan's series join the legend when they have data (an RI plan asks for no angle).
    for (int i = 1; i < angle_->graphCount(); ++i)
        angle_->graph(i)->removeFromLegend();
    for (int i = 0; i < value_->graphCount(); ++i)
        value_->graph(i)->data()->clear();
    for (int i = 0; i < angle_->graphCount(); ++i)
        angle_->graph(i)->data()->clear();
    angle_->yAxis2->setVisible(false);
    // The time axes of the new run start at zero, not where the last one stopped.
    value_->xAxis->setRange(0, 1);
    value_->yAxis->setRange(0, 1);
    value_->yAxis2->setRange(0, 1);
    angle_->xAxis->setRange(0, 1);
    angle_->yAxis->setRange(-13, 13);
    steps_->clearItems();
    phaseMarks_.clear();
    follow_ = true;
    for (QLabel* t : heldLabels_)
        t->setVisible(false);
    follow_button_->setVisible(false);
    maxSteps_ = 10.0;
    maxTrial_ = 10.0;
    maxDelta_ = std::isnan(k1_) ? 1e-3 : k1_;
    maxDiversity_ = 0.01;
    binCount_ = 0;
    binSum_ = 0.0;
    trialsChanged_ = tracesChanged_ = true;
    steps_->xAxis->setRange(0, maxTrial_);
    steps_->yAxis->setRange(log_->isChecked() ? 1 : 0, stepsUpper());
    delta_->xAxis->setRange(0, maxTrial_);
    delta_->yAxis->setRange(0, std::max(0.1, maxDelta_ * 1.1));
    replot();
}

void TrainingPlots::setCompact(bool on)
{
    if (compact_ == on)
        return;
    compact_ = on;
    // The phase labels take their compact or full form when next placed (placePhaseLabels);
    // the k1 mark's label now (setInductionLevel arranges and replots).
    if (k1Label_) {
        setInductionLevel(k1_);
    } else {
        arrange();
        replot();
    }
}

void TrainingPlots::arrange()
{
    // δ_i is Response Induction's: shown with a plan and a k1 to approach, not for a hierarchy
    // without induction (Table 2), where it measures nothing the lesson speaks of.
    const bool delta = plans_ > 0 && !std::isnan(k1_);
    delta_->setVisible(delta);
    grid_->removeWidget(steps_);
    grid_->addWidget(steps_, 0, 0, 1, delta ? 1 : 2);
    // For a projector the titles say what is drawn; a legend under a plot of that text size
    // would be cut.
    steps_->legend->setVisible(!compact_);
    delta_->legend->setVisible(!compact_ && plans_ > 0);
    if (QCPTextElement* t = titleOf(delta_))
        t->setText(compact_ ? tr("δᵢ (Fig. 5)") : delta_->objectName());
    value_->setVisible(!compact_);
    angle_->setVisible(!compact_);
}

double TrainingPlots::stepsUpper() const
{
    // Room above the longest trial for its whole marker: 0.3 of a decade on the log axis.
    return log_->isChecked() ? maxSteps_ * 2.0 : maxSteps_ * 1.1;
}

void TrainingPlots::setPhaseMarks(const QVector<PhaseMark>& marks)
{
    if (marks == phaseMarks_)
        return;
    phaseMarks_ = marks;
    steps_->clearItems();
    const PlotLook look = plotLook(steps_);
    const QColor ink = look.palette.color(QPalette::Text);
    for (const PhaseMark& m : marks) {
        auto* line = new QCPItemStraightLine(steps_);
        line->point1->setTypeY(QCPItemPosition::ptAxisRectRatio);
        line->point2->setTypeY(QCPItemPosition::ptAxisRectRatio);
        line->point1->setCoords(m.trial, 0.0);
        line->point2->setCoords(m.trial, 1.0);
        line->setPen(QPen(QColor(120, 120, 120), 1.0, Qt::DashLine));
        line->setClipToAxisRect(true);
        auto* text = new QCPItemText(steps_);
        text->position->setTypeY(QCPItemPosition::ptAxisRectRatio);
        text->position->setCoords(m.trial, 0.0);
        text->setPositionAlignment(Qt::AlignLeft | Qt::AlignBottom); // above the axes, before any placing
        // In full or as the numeral alone, as placePhaseLabels decides before each replot.
        text->setProperty("hbacPhaseLabel", m.label);
        text->setText(m.label);
        text->setFont(look.font);
        text->setColor(ink);
        text->setPadding(QMargins(3, 1, 3, 1));
        QColor paper = look.palette.color(QPalette::Base);
        paper.setAlpha(210); // readable over the trials it is drawn on
        text->setBrush(paper);
        text->setProperty("hbacPaletteText", true); // stylePlot recolours it (theme, print)
        text->setClipToAxisRect(false); // drawn above the axes (placePhaseLabels)
    }
    trialsChanged_ = true;
    replot();
}

void TrainingPlots::placePhaseLabels()
{
    // Above the axes, never over a point: each label right of its line, or left of it where it
    // would leave the axes. Where two would overlap, every label is the phase's numeral alone
    // ("IV"), and where they still do, one line higher than the label before it. The axes' top
    // margin is the band the labels need.
    const QRect area = steps_->axisRect()->rect();
    QList<QCPItemText*> labels;
    for (int i = 0; i < steps_->itemCount(); ++i)
        if (auto* t = qobject_cast<QCPItemText*>(steps_->item(i))) {
            // Unclipped above the axes: a phase whose line is out of view (a zoom) has no label.
            const double x = steps_->xAxis->coordToPixel(t->position->coords().x());
            t->setVisible(x >= area.left() && x <= area.right());
            if (t->visible())
                labels << t;
        }
    int rows = 0, lineHeight = 0;
    for (const bool numerals : {false, true}) {
        double previousRight = -1e9;
        int row = 0;
        rows = 0;
        for (QCPItemText* t : labels) {
            const QString full = t->property("hbacPhaseLabel").toString();
            t->setText(numerals || compact_ ? full.section(QLatin1Char(' '), -1) : full);
            const double x = steps_->xAxis->coordToPixel(t->position->coords().x());
            const int width = QFontMetrics(t->font()).horizontalAdvance(t->text()) + 6;
            lineHeight = QFontMetrics(t->font()).height() + 2;
            const bool left = x + width > area.right();
            const double from = left ? x - width : x;
            row = from < previousRight ? row + 1 : 0;
            rows = std::max(rows, row + 1);
            previousRight = from + width;
            t->setPositionAlignment((left ? Qt::AlignRight : Qt::AlignLeft) | Qt::AlignBottom);
            t->position->setCoords(t->position->coords().x(),
                                   -row * lineHeight / std::max(1.0, static_cast<double>(area.height())));
        }
        if (rows <= 1)
            break;
    }
    QMargins m = steps_->axisRect()->minimumMargins();
    m.setTop(rows * lineHeight);
    if (m != steps_->axisRect()->minimumMargins())
        steps_->axisRect()->setMinimumMargins(m);
}

QStringList TrainingPlots::phaseLabels() const
{
    // As the phases name them ("phase IV"), whether drawn in full or as the numeral alone.
    QStringList out;
    for (int i = 0; i < steps_->itemCount(); ++i)
        if (auto* t = qobject_cast<QCPItemText*>(steps_->item(i)))
            out << t->property("hbacPhaseLabel").toString();
    return out;
}

void TrainingPlots::flushBin(bool partial)
{
    if (binCount_ == 0 || (!partial && binCount_ < kBin))
        return;
    stepsBins_->addData(binLast_ - (binCount_ - 1) / 2.0, binSum_ / binCount_);
    binCount_ = 0;
    binSum_ = 0.0;
}

void TrainingPlots::addTrials(const QVector<double>& trial, const QVector<double>& steps,
                              const QVector<QVector<double>>& deltas, const QVector<double>& diversity)
{
    if (trial.isEmpty())
        return;
    trialsChanged_ = true;
    stepsEach_->addData(trial, steps, true);
    for (int i = 0; i < trial.size(); ++i) {
        maxSteps_ = std::max(maxSteps_, steps[i]);
        binSum_ += steps[i];
        binLast_ = trial[i];
        if (++binCount_ == kBin)
            flushBin(false);
    }
    maxTrial_ = std::max(maxTrial_, trial.last());
    for (int k = 0; k < deltas.size() && k < deltaGraphs_.size(); ++k) {
        QVector<double> x, y;
        for (int i = 0; i < trial.size() && i < deltas[k].size(); ++i)
            if (!std::isnan(deltas[k][i])) {
                x.push_back(trial[i]);
                y.push_back(deltas[k][i]);
                maxDelta_ = std::max(maxDelta_, deltas[k][i]);
            }
        deltaGraphs_[k]->addData(x, y, true);
    }
    if (diversityGraph_) {
        QVector<double> x, y;
        for (int i = 0; i < trial.size() && i < diversity.size(); ++i)
            if (!std::isnan(diversity[i])) {
                x.push_back(trial[i]);
                y.push_back(diversity[i]);
                maxDiversity_ = std::max(maxDiversity_, diversity[i]);
            }
        diversityGraph_->addData(x, y, true);
    }
    // Follow the data unless the user has panned or zoomed (the plots then say so).
    if (follow_)
        fitWholeRun();
}

void TrainingPlots::setTraces(const QVector<double>& t, const QVector<double>& p,
                              const QVector<double>& r, const QVector<double>& theta,
                              const QVector<double>& plan, const QVector<double>& planY)
{
    tracesChanged_ = true;
    value_->graph(0)->setData(t, p, true);
    value_->graph(1)->setData(t, r, true);
    angle_->graph(0)->setData(t, theta, true);
    QVector<double> pt, pv;
    for (int i = 0; i < t.size() && i < plan.size(); ++i)
        if (!std::isnan(plan[i])) {
            pt.push_back(t[i]);
            pv.push_back(plan[i]);
        }
    angle_->graph(1)->setData(pt, pv, true);
    angle_->graph(2)->setData(planY.isEmpty() ? QVector<double>() : t, planY, true);
    angle_->yAxis2->setVisible(!planY.isEmpty());
    // A series is in the legend while it has a curve to show.
    for (int i = 1; i < angle_->graphCount(); ++i) {
        QCPGraph* g = angle_->graph(i);
        if (g->dataCount() > 0)
            g->addToLegend();
        else
            g->removeFromLegend();
    }
    if (!t.isEmpty()) {
        value_->xAxis->setRange(t.first(), std::max(t.last(), t.first() + 0.1));
        angle_->xAxis->setRange(t.first(), std::max(t.last(), t.first() + 0.1));
        value_->graph(0)->rescaleValueAxis(false, true);
        value_->graph(1)->rescaleValueAxis(false, true);
        angle_->yAxis->setRange(-13, 13);
    }
}

void TrainingPlots::setLogSteps(bool on)
{
    trialsChanged_ = true;
    if (log_->isChecked() != on)
        log_->setChecked(on);
    steps_->yAxis->setScaleType(on ? QCPAxis::stLogarithmic : QCPAxis::stLinear);
    if (on) {
        steps_->yAxis->setTicker(QSharedPointer<QCPAxisTickerLog>(new StepsLogTicker));
        steps_->yAxis->setRange(1, stepsUpper());
    } else {
        steps_->yAxis->setTicker(QSharedPointer<QCPAxisTicker>(new QCPAxisTicker));
        steps_->yAxis->setRange(0, stepsUpper());
    }
    replot();
}

void TrainingPlots::replot()
{
    if (!replotTimer_->isActive())
        replotTimer_->start();
}

void TrainingPlots::replotNow()
{
    if (trialsChanged_) {
        steps_->replot(QCustomPlot::rpQueuedReplot);
        delta_->replot(QCustomPlot::rpQueuedReplot);
    }
    if (tracesChanged_) {
        value_->replot(QCustomPlot::rpQueuedReplot);
        angle_->replot(QCustomPlot::rpQueuedReplot);
    }
    trialsChanged_ = tracesChanged_ = false;
}

int TrainingPlots::trialPoints() const
{
    return stepsEach_ ? stepsEach_->dataCount() : 0;
}

QString TrainingPlots::plotName(QCustomPlot* plot)
{
    QString n = plot->objectName().toLower();
    n.replace(QString::fromUtf8("δ"), "delta-"); // "response-induction-delta-i-fig-5"
    n.replace(QString::fromUtf8("ᵢ"), "i");
    n.replace(QRegularExpression("[^a-z0-9]+"), "-");
    n.remove(QRegularExpression("^-+|-+$"));
    return n.isEmpty() ? QStringLiteral("plot") : n;
}


void TrainingPlots::showSnapshot(const Snapshot& s)
{
    if (s.generation != shownGeneration_) {
        shownGeneration_ = s.generation;
        reset(s.plans);
    }
    if (!s.trialSteps.isEmpty()) {
        QVector<double> trial(s.trialSteps.size());
        for (int i = 0; i < trial.size(); ++i)
            trial[i] = s.firstTrial + i + 1;
        addTrials(trial, s.trialSteps, s.trialDeltas, s.trialDiversity);
    }
    setTraces(s.t, s.p, s.r, s.theta, s.plan, s.hierarchical ? s.planY : QVector<double>());
    // Where each phase after the first began, on steps per trial.
    QVector<PhaseMark> marks;
    double before = 0.0;
    for (int i = 0; i < s.phaseIndex && static_cast<std::size_t>(i) < s.phases.size(); ++i) {
        before += s.phases[static_cast<std::size_t>(i)].trials;
        marks.push_back({before + 0.5, tr("phase %1").arg(QString::fromStdString(s.phases[static_cast<std::size_t>(i) + 1].name))});
    }
    setPhaseMarks(marks);
    replot();
}
