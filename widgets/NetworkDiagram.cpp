// The network diagram of the inspector: units, weights and activity of one network, with tooltips.
#include "NetworkInspector.h"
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

const QColor kPositive(31, 119, 180); ///< weights and values > 0
const QColor kNegative(214, 39, 40);  ///< weights and values < 0
const QColor kActive(245, 160, 30);   ///< a hidden unit at h = 1

QColor mix(const QColor& a, const QColor& b, double t)
{
    t = std::clamp(t, 0.0, 1.0);
    auto m = [t](int x, int y) { return static_cast<int>(std::lround(x + (y - x) * t)); };
    return QColor(m(a.red(), b.red()), m(a.green(), b.green()), m(a.blue(), b.blue()));
}

double segmentDistance(const QPointF& p, const QPointF& a, const QPointF& b)
{
    const QPointF d = b - a;
    const double len2 = QPointF::dotProduct(d, d);
    const double t = len2 > 0 ? std::clamp(QPointF::dotProduct(p - a, d) / len2, 0.0, 1.0) : 0.0;
    const QPointF q = a + t * d - p;
    return std::sqrt(QPointF::dotProduct(q, q));
}

} // namespace

// ---------------------------------------------------------------------------------------------
// NetworkDiagram

NetworkDiagram::NetworkDiagram(QWidget* parent)
    : QWidget(parent)
{
    setMouseTracking(true);
    setAttribute(Qt::WA_OpaquePaintEvent);
    setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Expanding);
}

void NetworkDiagram::setView(const hbac::NetworkView& view)
{
    view_ = view;
    update();
}

int NetworkDiagram::inputNodes() const
{
    return view_.available ? view_.inputCount() : 0;
}

int NetworkDiagram::hiddenNodes() const
{
    return view_.available ? view_.hiddenCount() : 0;
}

int NetworkDiagram::outputNodes() const
{
    return view_.available ? view_.outputCount() : 0;
}

QPointF NetworkDiagram::inputCentre(int i) const
{
    return geometry().in.value(i);
}

QPointF NetworkDiagram::hiddenCentre(int j) const
{
    return geometry().hid.value(j);
}

QPointF NetworkDiagram::outputCentre(int k) const
{
    return geometry().out.value(k);
}

QSize NetworkDiagram::sizeHint() const
{
    const int em = fontMetrics().height();
    return {30 * em, 17 * em};
}

QSize NetworkDiagram::minimumSizeHint() const
{
    const int em = fontMetrics().height();
    return {16 * em, 7 * em};
}

namespace {
/// The legend's entries, laid out left to right and wrapped to a width.
struct LegendEntry {
    enum Swatch { Positive, Negative, Size, Activation, Bias } swatch;
    QString text;
};

double layoutLegend(const QFontMetricsF& fm, const QVector<LegendEntry>& entries, double width,
                    QVector<QRectF>* rects)
{
    const double em = fm.height();
    const double line = em * 1.35;
    double x = 0, y = 0;
    for (const auto& e : entries) {
        const double w = em * 2.0 + em * 0.4 + fm.horizontalAdvance(e.text);
        if (x > 0 && x + w > width) {
            x = 0;
            y += line;
        }
        if (rects)
            rects->push_back(QRectF(x, y, w, line));
        x += w + em * 1.1;
    }
    return entries.isEmpty() ? 0.0 : y + line;
}

QVector<LegendEntry> legendEntries(const hbac::NetworkView& v)
{
    double w1 = 0, w2 = 0;
    if (v.available) {
        w1 = std::max(v.weights.W.cwiseAbs().maxCoeff(), v.weights.b.cwiseAbs().maxCoeff());
        w2 = std::max(v.weights.V.cwiseAbs().maxCoeff(), v.weights.c.cwiseAbs().maxCoeff());
    }
    return {
        {LegendEntry::Positive, QObject::tr("positive weight")},
        {LegendEntry::Negative, QObject::tr("negative weight")},
        {LegendEntry::Size, QObject::tr("width ∝ |weight|, per layer (largest |W|, |b|: %1; |V|, |c|: %2)")
                                .arg(fourDigits(w1), fourDigits(w2))},
        {LegendEntry::Activation, QObject::tr("hidden unit filled by h = exp(−net²), 0 to 1")},
        {LegendEntry::Bias, QObject::tr("bias input 1 (b, c)")},
    };
}
} // namespace

int NetworkDiagram::legendHeight(double width) const
{
    return static_cast<int>(std::ceil(layoutLegend(QFontMetricsF(font()), legendEntries(view_), width, nullptr)));
}

NetworkDiagram::Geometry NetworkDiagram::geometry() const
{
    Geometry g;
    const QFontMetricsF fm(font());
    const double em = fm.height();
    const double pad = em * 0.5;
    const QRectF all = QRectF(rect()).adjusted(pad, pad, -pad, -pad);
    const double legendH = legendHeight(all.width());
    g.legend = QRectF(all.left(), all.bottom() - legendH, all.width(), legendH);
    g.headerY = all.top() + em * 0.5;
    const double top = all.top() + em * 1.5;
    const double bottom = g.legend.top() - em * 0.6;
    const double height = std::max(bottom - top, 8.0);
    const int nIn = inputNodes(), nHid = hiddenNodes(), nOut = outputNodes();
    const int rows = std::max({nIn + 1, nHid + 1, nOut, 1});
    g.r = std::clamp(height / (rows * 2.5), 3.0, em * 1.05);
    g.rBias = g.r * 0.62;
    g.maxWidth = std::max(2.5, g.r * 0.5);

    // Room for the value labels beside the inputs and outputs.
    double inW = fm.horizontalAdvance(QStringLiteral("−0.000")), outW = inW;
    for (int i = 0; i < nIn; ++i) {
        const auto& port = view_.inputs[static_cast<std::size_t>(i)];
        inW = std::max(inW, fm.horizontalAdvance(fourDigits(view_.input(i))));
        if (port.toPhysical != 0.0)
            inW = std::max(inW, fm.horizontalAdvance(fourDigits(view_.input(i) * port.toPhysical) + " " + screenText(port.unit)));
    }
    for (int k = 0; k < nOut; ++k) {
        const auto& port = view_.outputs[static_cast<std::size_t>(k)];
        outW = std::max(outW, fm.horizontalAdvance(fourDigits(view_.output(k))));
        if (port.toPhysical != 0.0)
            outW = std::max(outW, fm.horizontalAdvance(fourDigits(view_.output(k) * port.toPhysical) + " " + screenText(port.unit)));
    }
    const double gap = em * 0.4;
    const double xIn = all.left() + inW + gap + g.r;
    const double xOut = all.right() - outW - gap - g.r;
    const double xHid = (xIn + xOut) / 2;

    auto column = [&](int n, double x) {
        QVector<QPointF> c;
        const double spacing = n > 1 ? std::min(height / n, g.r * 3.6) : 0.0;
        const double y0 = (top + bottom) / 2 - spacing * (n - 1) / 2;
        for (int k = 0; k < n; ++k)
            c.push_back(QPointF(x, y0 + spacing * k));
        return c;
    };
    // The bias node heads the input and hidden columns.
    QVector<QPointF> in = column(nIn + 1, xIn);
    QVector<QPointF> hid = column(nHid + 1, xHid);
    g.biasIn = in.takeFirst();
    g.biasHid = hid.takeFirst();
    g.in = in;
    g.hid = hid;
    g.out = column(nOut, xOut);
    return g;
}

QVector<NetworkDiagram::Edge> NetworkDiagram::edges(const Geometry& g) const
{
    QVector<Edge> e;
    if (!view_.available)
        return e;
    const auto& w = view_.weights;
    const double m1 = std::max({w.W.cwiseAbs().maxCoeff(), w.b.cwiseAbs().maxCoeff(), 1e-12});
    const double m2 = std::max({w.V.cwiseAbs().maxCoeff(), w.c.cwiseAbs().maxCoeff(), 1e-12});
    const int nIn = inputNodes(), nHid = hiddenNodes(), nOut = outputNodes();
    for (int j = 0; j < nHid; ++j) {
        e.push_back({{Item::WeightB, j, -1}, g.biasIn, g.hid[j], w.b(j), std::abs(w.b(j)) / m1});
        for (int i = 0; i < nIn; ++i)
            e.push_back({{Item::WeightW, j, i}, g.in[i], g.hid[j], w.W(j, i), std::abs(w.W(j, i)) / m1});
    }
    for (int k = 0; k < nOut; ++k) {
        e.push_back({{Item::WeightC, k, -1}, g.biasHid, g.out[k], w.c(k), std::abs(w.c(k)) / m2});
        for (int j = 0; j < nHid; ++j)
            e.push_back({{Item::WeightV, k, j}, g.hid[j], g.out[k], w.V(k, j), std::abs(w.V(k, j)) / m2});
    }
    return e;
}

NetworkDiagram::Item NetworkDiagram::itemAt(const QPointF& at) const
{
    if (!view_.available)
        return {};
    const Geometry g = geometry();
    auto near = [&](const QPointF& c, double r) {
        const QPointF d = at - c;
        return QPointF::dotProduct(d, d) <= (r + 2) * (r + 2);
    };
    for (int i = 0; i < g.in.size(); ++i)
        if (near(g.in[i], g.r))
            return {Item::Input, i, -1};
    for (int j = 0; j < g.hid.size(); ++j)
        if (near(g.hid[j], g.r))
            return {Item::Hidden, j, -1};
    for (int k = 0; k < g.out.size(); ++k)
        if (near(g.out[k], g.r))
            return {Item::Output, k, -1};
    if (near(g.biasIn, g.rBias))
        return {Item::BiasIn, -1, -1};
    if (near(g.biasHid, g.rBias))
        return {Item::BiasHidden, -1, -1};
    Item best;
    double bestD = 1e300;
    for (const Edge& e : edges(g)) {
        const double width = 0.6 + e.size * (g.maxWidth - 0.6);
        const double d = segmentDistance(at, e.from, e.to);
        if (d <= std::max(3.5, width / 2 + 2) && d < bestD) {
            bestD = d;
            best = e.item;
        }
    }
    return best;
}

QString NetworkDiagram::toolTipAt(const QPointF& at) const
{
    return describe(itemAt(at));
}

QString NetworkDiagram::describe(const Item& it) const
{
    if (it.type == Item::None || !view_.available)
        return {};
    const auto& w = view_.weights;
    auto inName = [&](int i) { return screenText(view_.inputs[static_cast<std::size_t>(i)].name); };
    auto outName = [&](int k) { return screenText(view_.outputs[static_cast<std::size_t>(k)].name); };
    const int a1 = it.a + 1, b1 = it.b + 1;
    // A weight from unit b to unit a: its value and what it contributes at the activity shown.
    auto weightText = [&](const QString& text, const QString& other, double value, double activity) {
        return text.arg(a1).arg(b1).arg(other, fourDigits(value), fourDigits(value * activity));
    };
    switch (it.type) {
    case Item::Input: {
        const auto& port = view_.inputs[static_cast<std::size_t>(it.a)];
        QString s = tr("Input %1: %2 = %3").arg(a1).arg(screenText(port.name), fourDigits(view_.input(it.a)));
        if (port.toPhysical != 0.0)
            s += tr("\n  = %1 %2").arg(fourDigits(view_.input(it.a) * port.toPhysical), screenText(port.unit));
        return s + "\n" + screenText(port.description);
    }
    case Item::Hidden: {
        // Built by concatenation: "%1²" would read as a placeholder with the digit ².
        const QString j = QString::number(a1);
        return tr("Gaussian hidden unit %1").arg(j) + "\n"
            + tr("activation h_%1 = exp(−net_%1", "followed by ²").arg(j) + QStringLiteral("²) = ")
            + QString::number(view_.hidden(it.a), 'f', 4) + "\n"
            + tr("net_%1 = b_%1 + Σ_i W_%1,i x_i = %2").arg(j, fourDigits(view_.net(it.a))) + "\n"
            + tr("bias b_%1 = %2").arg(j, fourDigits(w.b(it.a)));
    }
    case Item::Output: {
        const auto& port = view_.outputs[static_cast<std::size_t>(it.a)];
        QString s = tr("Output %1: %2 = %3").arg(a1).arg(screenText(port.name), fourDigits(view_.output(it.a)));
        if (port.toPhysical != 0.0)
            s += tr("\n  = %1 %2").arg(fourDigits(view_.output(it.a) * port.toPhysical), screenText(port.unit));
        return s + tr("\n= c_%1 + Σ_j V_%1,j h_j, bias c_%1 = %2\n").arg(a1).arg(fourDigits(w.c(it.a)))
            + screenText(port.description);
    }
    case Item::BiasIn:
        return tr("Bias input 1: feeds the biases b_j of the hidden units");
    case Item::BiasHidden:
        return tr("Bias input 1: feeds the biases c_k of the outputs");
    case Item::WeightW:
        return weightText(tr("Weight W_%1,%2 (%3 → hidden unit %1) = %4\ncontributes W·x = %5 to net_%1"),
                          inName(it.b), w.W(it.a, it.b), view_.input(it.b));
    case Item::WeightB:
        return tr("Bias b_%1 (into hidden unit %1) = %2").arg(a1).arg(fourDigits(w.b(it.a)));
    case Item::WeightV:
        return weightText(tr("Weight V_%1,%2 (hidden unit %2 → %3) = %4\ncontributes V·h = %5 to %3"),
                          outName(it.a), w.V(it.a, it.b), view_.hidden(it.b));
    case Item::WeightC:
        return tr("Bias c_%1 (into %2) = %3").arg(a1).arg(outName(it.a), fourDigits(w.c(it.a)));
    case Item::None:
        break;
    }
    return {};
}

bool NetworkDiagram::event(QEvent* e)
{
    if (e->type() == QEvent::ToolTip) {
        auto* he = static_cast<QHelpEvent*>(e);
        const QString text = toolTipAt(he->pos());
        if (text.isEmpty()) {
            QToolTip::hideText();
            e->ignore();
        } else {
            QToolTip::showText(he->globalPos(), text, this);
        }
        return true;
    }
    return QWidget::event(e);
}

void NetworkDiagram::mouseMoveEvent(QMouseEvent* e)
{
    const Item it = itemAt(e->position());
    if (!(it == hovered_)) {
        hovered_ = it;
        update();
    }
    QWidget::mouseMoveEvent(e);
}

void NetworkDiagram::leaveEvent(QEvent* e)
{
    hovered_ = {};
    update();
    QWidget::leaveEvent(e);
}

void NetworkDiagram::paintLegend(QPainter& p, const QRectF& area) const
{
    const QFontMetricsF fm(font());
    const double em = fm.height();
    const auto entries = legendEntries(view_);
    QVector<QRectF> rects;
    layoutLegend(fm, entries, area.width(), &rects);
    const QColor text = palette().color(QPalette::Text);
    const QColor base = palette().color(QPalette::Base);
    for (int i = 0; i < entries.size(); ++i) {
        const QRectF r = rects[i].translated(area.topLeft());
        const QRectF sw(r.left(), r.center().y() - em * 0.4, em * 2.0, em * 0.8);
        p.setBrush(Qt::NoBrush);
        switch (entries[i].swatch) {
        case LegendEntry::Positive:
        case LegendEntry::Negative:
            p.setPen(QPen(entries[i].swatch == LegendEntry::Positive ? kPositive : kNegative, 3.0,
                          Qt::SolidLine, Qt::RoundCap));
            p.drawLine(QPointF(sw.left() + 2, sw.center().y()), QPointF(sw.right() - 2, sw.center().y()));
            break;
        case LegendEntry::Size: {
            QPolygonF wedge;
            wedge << QPointF(sw.left() + 1, sw.center().y() - 0.5) << QPointF(sw.right() - 1, sw.top())
                  << QPointF(sw.right() - 1, sw.bottom()) << QPointF(sw.left() + 1, sw.center().y() + 0.5);
            p.setPen(Qt::NoPen);
            p.setBrush(mix(base, text, 0.55));
            p.drawPolygon(wedge);
            break;
        }
        case LegendEntry::Activation: {
            QLinearGradient lg(sw.topLeft(), sw.topRight());
            lg.setColorAt(0, base);
            lg.setColorAt(1, kActive);
            p.setPen(QPen(text, 1.0));
            p.setBrush(lg);
            p.drawRoundedRect(sw, sw.height() / 2, sw.height() / 2);
            break;
        }
        case LegendEntry::Bias:
            p.setPen(QPen(text, 1.0, Qt::DashLine));
            p.drawEllipse(QPointF(sw.center().x(), sw.center().y()), em * 0.38, em * 0.38);
            break;
        }
        p.setPen(text);
        p.drawText(QRectF(sw.right() + em * 0.4, r.top(), r.width(), r.height()),
                   Qt::AlignLeft | Qt::AlignVCenter, entries[i].text);
    }
}

void NetworkDiagram::paintEvent(QPaintEvent*)
{
    QPainter p(this);
    p.setRenderHint(QPainter::Antialiasing);
    const QColor base = palette().color(QPalette::Base);
    const QColor text = palette().color(QPalette::Text);
    const QColor muted = mix(base, text, 0.6);
    p.fillRect(rect(), base);
    if (!view_.available)
        return;
    const Geometry g = geometry();
    const QFontMetricsF fm(font());
    const double em = fm.height();

    // Column headers.
    p.setPen(muted);
    const QRectF head(g.legend.left(), g.headerY - em / 2, g.legend.width(), em);
    p.drawText(head, Qt::AlignLeft | Qt::AlignVCenter, tr("inputs x"));
    p.drawText(head, Qt::AlignHCenter | Qt::AlignVCenter, tr("Gaussian hidden units h"));
    p.drawText(head, Qt::AlignRight | Qt::AlignVCenter, tr("outputs o"));

    // Weights, weakest first so that the strong ones lie on top; when a node is hovered, its own
    // weights stand out and the others fade.
    QVector<Edge> es = edges(g);
    std::stable_sort(es.begin(), es.end(), [](const Edge& a, const Edge& b) { return a.size < b.size; });
    auto touches = [this](const Item& e) {
        const Item& h = hovered_;
        switch (h.type) {
        case Item::Input:
            return e.type == Item::WeightW && e.b == h.a;
        case Item::Hidden:
            return ((e.type == Item::WeightW || e.type == Item::WeightB) && e.a == h.a)
                || (e.type == Item::WeightV && e.b == h.a);
        case Item::Output:
            return (e.type == Item::WeightV || e.type == Item::WeightC) && e.a == h.a;
        case Item::BiasIn:
            return e.type == Item::WeightB;
        case Item::BiasHidden:
            return e.type == Item::WeightC;
        default:
            return false;
        }
    };
    const bool nodeHovered = hovered_.type >= Item::Input && hovered_.type <= Item::BiasHidden;
    for (const Edge& e : es) {
        QColor c = e.value >= 0 ? kPositive : kNegative;
        double alpha = 0.18 + 0.82 * std::pow(e.size, 0.7);
        double width = 0.6 + e.size * (g.maxWidth - 0.6);
        if (nodeHovered && !touches(e.item))
            alpha *= 0.2;
        if (e.item == hovered_ || (nodeHovered && touches(e.item))) {
            alpha = std::max(alpha, 0.9);
            width += 1.0;
        }
        c.setAlphaF(static_cast<float>(alpha));
        p.setPen(QPen(c, width, Qt::SolidLine, Qt::RoundCap));
        p.drawLine(e.from, e.to);
    }

    // Nodes.
    auto outline = [&](const Item& it) { return QPen(text, it == hovered_ ? 2.6 : 1.2); };
    auto nameInside = [&](const QPointF& c, double r, const QString& name) {
        QFont f = font();
        const double w = QFontMetricsF(f).horizontalAdvance(name);
        if (w > 1.7 * r)
            f.setPointSizeF(std::max(4.0, f.pointSizeF() * 1.7 * r / w));
        if (QFontMetricsF(f).height() > 2.0 * r)
            return;
        p.setFont(f);
        p.setPen(text);
        p.drawText(QRectF(c.x() - r, c.y() - r, 2 * r, 2 * r), Qt::AlignCenter, name);
        p.setFont(font());
    };
    // A value beside its node: the network's value and the physical one on two lines where the
    // column leaves room for two, the physical one alone where it leaves one, none where it
    // leaves less (large text: hovering still shows it).
    auto pitchOf = [](const QVector<QPointF>& nodes) {
        return nodes.size() > 1 ? nodes[1].y() - nodes[0].y() : 1e9;
    };
    const double inPitch = pitchOf(g.in), outPitch = pitchOf(g.out);
    auto valueLabel = [&](const QPointF& c, bool left, double value, const hbac::NetworkPort& port) {
        const double pitch = left ? inPitch : outPitch;
        if (pitch < fm.height() * 1.05)
            return;
        QString s = fourDigits(value);
        if (port.toPhysical != 0.0)
            s = pitch >= fm.height() * 2.1 ? s + "\n" + fourDigits(value * port.toPhysical) + " " + screenText(port.unit)
                                           : fourDigits(value * port.toPhysical) + " " + screenText(port.unit);
        const double w = std::max(fm.horizontalAdvance(s.section('\n', 0, 0)),
                                  fm.horizontalAdvance(s.section('\n', -1)));
        const double x = left ? c.x() - g.r - em * 0.3 - w : c.x() + g.r + em * 0.3;
        p.setPen(text);
        p.drawText(QRectF(x, c.y() - em * 1.5, w, em * 3.0),
                   (left ? Qt::AlignRight : Qt::AlignLeft) | Qt::AlignVCenter, s);
    };
    auto signedFill = [&](double v) {
        return mix(base, v >= 0 ? kPositive : kNegative, 0.7 * std::min(std::abs(v), 1.0));
    };
    for (int i = 0; i < g.in.size(); ++i) {
        const double v = view_.input(i);
        p.setPen(outline({Item::Input, i, -1}));
        p.setBrush(signedFill(v));
        p.drawEllipse(g.in[i], g.r, g.r);
        nameInside(g.in[i], g.r, screenText(view_.inputs[static_cast<std::size_t>(i)].name));
        valueLabel(g.in[i], true, v, view_.inputs[static_cast<std::size_t>(i)]);
    }
    for (int j = 0; j < g.hid.size(); ++j) {
        const double h = view_.hidden(j);
        p.setPen(outline({Item::Hidden, j, -1}));
        p.setBrush(mix(base, kActive, h));
        p.drawEllipse(g.hid[j], g.r, g.r);
        const QString s = QString::number(h, 'f', 2);
        if (fm.horizontalAdvance(s) <= 1.85 * g.r && em <= 2 * g.r) {
            p.setPen(text);
            p.drawText(QRectF(g.hid[j].x() - g.r, g.hid[j].y() - g.r, 2 * g.r, 2 * g.r), Qt::AlignCenter, s);
        }
    }
    const bool critic = view_.kind == hbac::NetworkKind::Critic;
    for (int k = 0; k < g.out.size(); ++k) {
        const double v = view_.output(k);
        p.setPen(outline({Item::Output, k, -1}));
        p.setBrush(critic ? mix(base, text, 0.12) : signedFill(v));
        p.drawEllipse(g.out[k], g.r, g.r);
        nameInside(g.out[k], g.r, screenText(view_.outputs[static_cast<std::size_t>(k)].name));
        valueLabel(g.out[k], false, v, view_.outputs[static_cast<std::size_t>(k)]);
    }
    for (const auto& [c, it] : {std::pair{g.biasIn, Item{Item::BiasIn, -1, -1}},
                                std::pair{g.biasHid, Item{Item::BiasHidden, -1, -1}}}) {
        QPen pen = outline(it);
        pen.setStyle(Qt::DashLine);
        p.setPen(pen);
        p.setBrush(base);
        p.drawEllipse(c, g.rBias, g.rBias);
        nameInside(c, g.rBias, QStringLiteral("1"));
    }
    paintLegend(p, g.legend);
}

// ---------------------------------------------------------------------------------------------
// NetworkInspector

