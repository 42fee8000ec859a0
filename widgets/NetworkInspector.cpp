#include "NetworkInspector.h"

#include "hbac/Config.hpp"
#include "PlotStyle.h"

#include <qcustomplot.h>

#include <QComboBox>
#include <QDateTime>
#include <QHBoxLayout>
#include <QHelpEvent>
#include <QLabel>
#include <QMouseEvent>
#include <QPainter>
#include <QRegularExpression>
#include <QSplitter>
#include <QStackedWidget>
#include <QTimer>
#include <QToolTip>
#include <QVBoxLayout>

#include <algorithm>
#include <cmath>

namespace {

/// A perceptually ordered gradient (dark blue: cheap, yellow: costly).
QCPColorGradient costGradient()
{
    QCPColorGradient g;
    g.clearColorStops();
    g.setColorStopAt(0.0, QColor(68, 1, 84));
    g.setColorStopAt(0.25, QColor(59, 82, 139));
    g.setColorStopAt(0.5, QColor(33, 145, 140));
    g.setColorStopAt(0.75, QColor(94, 201, 98));
    g.setColorStopAt(1.0, QColor(253, 231, 37));
    g.setColorInterpolation(QCPColorGradient::ciRGB);
    return g;
}

QString axisLabel(const std::string& name, const std::string& unit)
{
    const QString n = screenText(name);
    QString what;
    if (n == QStringLiteral("θ"))
        what = QObject::tr("pole angle");
    else if (n == QStringLiteral("x"))
        what = QObject::tr("cart position");
    else
        what = QObject::tr("pole angular rate");
    return QStringLiteral("%1 %2 [%3]").arg(what, n, screenText(unit));
}

} // namespace

NetworkInspector::NetworkInspector(QWidget* parent)
    : QWidget(parent)
    , timer_(new QTimer(this))
{
    level_ = new QComboBox(this);
    level_->setObjectName("inspectorLevel");
    for (int L = 1; L <= hbac::kMaxLevels; ++L)
        level_->addItem(tr("Level %1").arg(L), L);
    level_->setToolTip(tr("Level of the hierarchy: 1 drives the plant; a single-level run has "
                          "only level 1"));
    network_ = new QComboBox(this);
    network_->setObjectName("inspectorNetwork");
    network_->addItem(tr("Action"), QStringLiteral("action"));
    network_->addItem(tr("Model"), QStringLiteral("model"));
    network_->addItem(tr("Critic"), QStringLiteral("critic"));
    network_->setCurrentIndex(2);
    network_->setToolTip(tr("Action network (the controller), model network (Indirect BAC only, "
                            "eq. 19) or critic network (p, eq. 10)"));
    auto* header = new QHBoxLayout;
    header->addWidget(new QLabel(tr("Level"), this));
    header->addWidget(level_);
    header->addSpacing(fontMetrics().height());
    header->addWidget(new QLabel(tr("Network"), this));
    header->addWidget(network_);
    header->addStretch(1);

    title_ = new QLabel(this);
    title_->setTextFormat(Qt::RichText);
    context_ = new QLabel(this);
    context_->setWordWrap(true);
    context_->setForegroundRole(QPalette::PlaceholderText);

    diagram_ = new NetworkDiagram(this);
    diagram_->setObjectName("networkDiagram");

    // The critic's slice.
    slicePanel_ = new QWidget(this);
    axes_ = new QComboBox(slicePanel_);
    axes_->setObjectName("inspectorSlice");
    axes_->addItem(tr("(θ, x)"), QStringLiteral("theta-x"));
    axes_->addItem(tr("(θ, dθ/dt)"), QStringLiteral("theta-theta_dot"));
    axes_->setToolTip(tr("State variables of the slice; the others and the plan stay at their "
                         "current values"));
    auto* sliceHeader = new QHBoxLayout;
    sliceHeader->addWidget(new QLabel(tr("Critic p over"), slicePanel_));
    sliceHeader->addWidget(axes_);
    sliceHeader->addStretch(1);
    sliceNote_ = new QLabel(slicePanel_);
    sliceNote_->setWordWrap(true);
    sliceNote_->setForegroundRole(QPalette::PlaceholderText);
    plot_ = new QCustomPlot(slicePanel_);
    plot_->setObjectName("criticSlice");
    plot_->setMouseTracking(true);
    map_ = new QCPColorMap(plot_->xAxis, plot_->yAxis);
    map_->setInterpolate(true);
    scale_ = new QCPColorScale(plot_);
    plot_->plotLayout()->addElement(0, 1, scale_);
    scale_->setType(QCPAxis::atRight);
    map_->setColorScale(scale_); // the map takes the scale's gradient: set it afterwards
    map_->setGradient(costGradient());
    // Short enough to stand beside a small slice; the note and the tooltips say what p is.
    scale_->axis()->setLabel(tr("critic p (eq. 10)"));
    auto* group = new QCPMarginGroup(plot_);
    plot_->axisRect()->setMarginGroup(QCP::msBottom | QCP::msTop, group);
    scale_->setMarginGroup(QCP::msBottom | QCP::msTop, group);
    markerOuter_ = plot_->addGraph();
    markerInner_ = plot_->addGraph();
    for (QCPGraph* m : {markerOuter_, markerInner_})
        m->setLineStyle(QCPGraph::lsNone);
    connect(plot_, &QCustomPlot::mouseMove, this, [this](QMouseEvent* e) {
        const QString t = sliceToolTipAt(e->position());
        if (t.isEmpty())
            QToolTip::hideText();
        else
            QToolTip::showText(e->globalPosition().toPoint(), t, plot_);
    });
    auto* sv = new QVBoxLayout(slicePanel_);
    sv->setContentsMargins(0, 4, 0, 0);
    sv->addLayout(sliceHeader);
    sv->addWidget(sliceNote_);
    sv->addWidget(plot_, 1);

    split_ = new QSplitter(Qt::Vertical, this);
    split_->addWidget(diagram_);
    split_->addWidget(slicePanel_);
    split_->setStretchFactor(0, 3);
    split_->setStretchFactor(1, 2);
    split_->setChildrenCollapsible(false);

    unavailable_ = new QLabel(this);
    unavailable_->setObjectName("inspectorUnavailable");
    unavailable_->setAlignment(Qt::AlignCenter);
    unavailable_->setWordWrap(true);
    unavailable_->setForegroundRole(QPalette::PlaceholderText);
    unavailable_->setMargin(fontMetrics().height());
    unavailable_->setText(tr("Waiting for the run…"));
    stack_ = new QStackedWidget(this);
    stack_->addWidget(split_);
    stack_->addWidget(unavailable_);
    stack_->setCurrentWidget(unavailable_);

    auto* v = new QVBoxLayout(this);
    v->setContentsMargins(4, 4, 4, 4);
    v->addLayout(header);
    v->addWidget(title_);
    v->addWidget(context_);
    v->addWidget(stack_, 1);

    timer_->setObjectName("refreshTimer");
    timer_->setInterval(250);
    connect(timer_, &QTimer::timeout, this, &NetworkInspector::onTimer);
    connect(level_, &QComboBox::currentIndexChanged, this, &NetworkInspector::selectionChanged);
    connect(network_, &QComboBox::currentIndexChanged, this, &NetworkInspector::selectionChanged);
    connect(axes_, &QComboBox::currentIndexChanged, this, &NetworkInspector::selectionChanged);
    applyFonts();
}

int NetworkInspector::level() const
{
    return level_->currentData().toInt();
}

QString NetworkInspector::kind() const
{
    return network_->currentData().toString();
}

QString NetworkInspector::sliceAxes() const
{
    return axes_->currentData().toString();
}

void NetworkInspector::setSelection(int level, const QString& kind)
{
    const QSignalBlocker b1(level_), b2(network_);
    const int li = level_->findData(level);
    const int ki = network_->findData(kind.toLower());
    if (li >= 0)
        level_->setCurrentIndex(li);
    if (ki >= 0)
        network_->setCurrentIndex(ki);
    selectionChanged();
}

void NetworkInspector::setSliceAxes(const QString& axes)
{
    const int i = axes_->findData(axes);
    if (i >= 0)
        axes_->setCurrentIndex(i);
}

void NetworkInspector::setGridSize(int n)
{
    grid_ = std::clamp(n, 2, 200);
}

void NetworkInspector::setRefreshInterval(int ms)
{
    timer_->setInterval(std::max(ms, 20));
}

QString NetworkInspector::unavailableText() const
{
    return stack_->currentWidget() == unavailable_ ? unavailable_->text() : QString();
}

bool NetworkInspector::sliceShown() const
{
    return stack_->currentWidget() == split_ && !slicePanel_->isHidden();
}

void NetworkInspector::requestNow()
{
    awaiting_ = true;
    requestedAt_ = QDateTime::currentMSecsSinceEpoch();
    emit inspectionRequested(level(), kind(), sliceAxes(), kind() == QStringLiteral("critic") ? grid_ : 0);
}

void NetworkInspector::onTimer()
{
    if (!isVisible() || (window() && window()->isMinimized()))
        return;
    // One request in flight at a time; ask again if an answer has not come within a second.
    if (awaiting_ && QDateTime::currentMSecsSinceEpoch() - requestedAt_ < 1000)
        return;
    requestNow();
}

void NetworkInspector::selectionChanged()
{
    awaiting_ = false;
    if (isVisible())
        requestNow();
}

void NetworkInspector::showEvent(QShowEvent* e)
{
    QWidget::showEvent(e);
    timer_->start();
    requestNow();
}

void NetworkInspector::hideEvent(QHideEvent* e)
{
    timer_->stop();
    QWidget::hideEvent(e);
}

void NetworkInspector::resizeEvent(QResizeEvent* e)
{
    QWidget::resizeEvent(e);
    const Qt::Orientation o = width() > 2 * height() ? Qt::Horizontal : Qt::Vertical;
    if (split_->orientation() != o)
        split_->setOrientation(o);
}

void NetworkInspector::changeEvent(QEvent* e)
{
    if (e->type() == QEvent::FontChange)
        applyFonts();
    QWidget::changeEvent(e);
}

void NetworkInspector::applyFonts()
{
    const QFont f = font();
    QFont ticks = f;
    ticks.setPointSizeF(f.pointSizeF() * 0.9);
    for (QCPAxis* a : {plot_->xAxis, plot_->yAxis, scale_->axis()}) {
        a->setLabelFont(f);
        a->setSelectedLabelFont(f);
        a->setTickLabelFont(ticks);
        a->setSelectedTickLabelFont(ticks);
    }
    const int em = QFontMetrics(f).height();
    scale_->setBarWidth(std::max(8, em * 3 / 4));
    plot_->setMinimumSize(12 * em, 7 * em);
    QFont big = f;
    big.setPointSizeF(f.pointSizeF() * 1.15);
    unavailable_->setFont(big);
    unavailable_->setMargin(em);
    for (QCPGraph* m : {markerOuter_, markerInner_}) {
        const bool outer = m == markerOuter_;
        m->setScatterStyle(QCPScatterStyle(QCPScatterStyle::ssCircle,
                                           QPen(outer ? Qt::black : Qt::white, outer ? em * 0.3 : em * 0.13),
                                           Qt::NoBrush, em * 0.9));
    }
    plot_->replot(QCustomPlot::rpQueuedReplot);
}

void NetworkInspector::setView(const hbac::NetworkView& view)
{
    if (view.level != level() || screenText(hbac::nameOf(view.kind)) != kind()
        || (view.slice && screenText(hbac::nameOf(view.slice->axes)) != sliceAxes()))
        return; // an answer to an earlier selection
    awaiting_ = false;
    view_ = view;
    for (int L = 1; L <= level_->count(); ++L)
        level_->setItemText(L - 1, view.levels == 0 || L <= view.levels
                                       ? tr("Level %1").arg(L)
                                       : tr("Level %1 (not in this run)").arg(L));
    network_->setItemText(1, view.architecture == "direct" ? tr("Model (none: Direct BAC)") : tr("Model"));
    if (!view.available) {
        title_->setText(QStringLiteral("<b>%1</b>").arg(screenText(view.title).toHtmlEscaped()));
        title_->setVisible(!view.title.empty());
        context_->hide();
        unavailable_->setText(tr("Not available.\n%1\nChoose another level or network.")
                                  .arg(screenText(view.unavailable)));
        stack_->setCurrentWidget(unavailable_);
        diagram_->setView(view);
        return;
    }
    title_->setText(QStringLiteral("<b>%1</b> — %2")
                        .arg(screenText(view.title).toHtmlEscaped(),
                             view.learning ? tr("learning") : tr("frozen")));
    title_->show();
    context_->setText(tr("%1; plant step %2.").arg(screenText(view.context)).arg(view.totalSteps));
    context_->show();
    diagram_->setView(view);
    const bool slice = view.kind == hbac::NetworkKind::Critic && view.slice.has_value();
    slicePanel_->setVisible(slice);
    if (slice)
        showSlice(*view.slice);
    stack_->setCurrentWidget(split_);
}

void NetworkInspector::showSlice(const hbac::CriticSlice& s)
{
    const int n = s.n;
    map_->data()->setSize(n, n);
    map_->data()->setRange(QCPRange(s.hMin, s.hMax), QCPRange(s.vMin, s.vMax));
    for (int iv = 0; iv < n; ++iv)
        for (int ih = 0; ih < n; ++ih)
            map_->data()->setCell(ih, iv, s.at(ih, iv));
    map_->setDataRange(QCPRange(s.pMin, s.pMax > s.pMin ? s.pMax : s.pMin + 1e-9));
    const double dh = n > 1 ? (s.hMax - s.hMin) / (n - 1) / 2 : 0.5;
    const double dv = n > 1 ? (s.vMax - s.vMin) / (n - 1) / 2 : 0.5;
    plot_->xAxis->setRange(s.hMin - dh, s.hMax + dh);
    plot_->yAxis->setRange(s.vMin - dv, s.vMax + dv);
    plot_->xAxis->setLabel(axisLabel(s.hName, s.hUnit));
    plot_->yAxis->setLabel(axisLabel(s.vName, s.vUnit));
    // The current state; on the edge when it lies outside the slice's range.
    const double h = std::clamp(s.hState, s.hMin, s.hMax);
    const double v = std::clamp(s.vState, s.vMin, s.vMax);
    for (QCPGraph* m : {markerOuter_, markerInner_})
        m->setData(QVector<double>{h}, QVector<double>{v}, true);

    const auto& st = view_.state;
    const bool rate = s.axes == hbac::SliceAxes::ThetaThetaDot;
    QStringList held;
    held << tr("ẋ = %1 m/s").arg(fourDigits(st.x_dot));
    held << (rate ? tr("x = %1 m").arg(fourDigits(st.x)) : tr("dθ/dt = %1 rad/s").arg(fourDigits(st.theta_dot)));
    for (std::size_t i = 4; i < view_.inputs.size(); ++i)
        held << QStringLiteral("%1 = %2").arg(screenText(view_.inputs[i].name), fourDigits(view_.input(static_cast<Eigen::Index>(i))));
    sliceNote_->setText(tr("Held at the current state: %1. Circle: the current state (θ = %2 deg, "
                           "%3 = %4 %5), predicted discounted cost p = %6. Hover for values.")
                            .arg(held.join(QStringLiteral(", ")), fourDigits(s.hState), screenText(s.vName),
                                 fourDigits(s.vState), screenText(s.vUnit), fourDigits(s.pState)));
    plot_->replot(QCustomPlot::rpQueuedReplot);
}

QPointF NetworkInspector::slicePixel(double h, double v) const
{
    return {plot_->xAxis->coordToPixel(h), plot_->yAxis->coordToPixel(v)};
}

QString NetworkInspector::sliceToolTipAt(const QPointF& pixel) const
{
    if (!view_.available || !view_.slice || !sliceShown())
        return {};
    const hbac::CriticSlice& s = *view_.slice;
    if (!plot_->axisRect()->rect().contains(pixel.toPoint()) || s.n < 2 || !(s.hMax > s.hMin)
        || !(s.vMax > s.vMin))
        return {};
    const double h = plot_->xAxis->pixelToCoord(pixel.x());
    const double v = plot_->yAxis->pixelToCoord(pixel.y());
    const auto ih = static_cast<int>(std::lround((h - s.hMin) / (s.hMax - s.hMin) * (s.n - 1)));
    const auto iv = static_cast<int>(std::lround((v - s.vMin) / (s.vMax - s.vMin) * (s.n - 1)));
    if (ih < 0 || ih >= s.n || iv < 0 || iv >= s.n)
        return {};
    return tr("θ = %1 deg, %2 = %3 %4\np = %5")
        .arg(fourDigits(s.h(ih)), screenText(s.vName), fourDigits(s.v(iv)), screenText(s.vUnit), fourDigits(s.at(ih, iv)));
}
