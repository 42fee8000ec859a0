#include "CartPoleView.h"
#include "Snapshot.h"

#include <QFontMetricsF>
#include <QPainter>
#include <QPainterPath>

CartPoleView::CartPoleView(QWidget* parent)
    : QWidget(parent)
{
    setAttribute(Qt::WA_OpaquePaintEvent);
    setToolTip(tr("The cart-pole plant (Sec. 3.1): track limits at ±x_limit, failure bounds at "
                  "±theta_limit (dashed), the force as an arrow, and the plan's angle as a ghost "
                  "pole (eq. 40)."));
}

void CartPoleView::setFrame(const Frame& f)
{
    frame_ = f;
    update();
}

void CartPoleView::setLimits(double xLimit, double thetaLimitRad, double forceMax, double poleLength)
{
    xLimit_ = xLimit;
    thetaLimit_ = thetaLimitRad;
    forceMax_ = forceMax;
    poleLength_ = poleLength;
    update();
}

void CartPoleView::setScale(double s)
{
    scale_ = s;
    update();
}

double CartPoleView::pixelsPerMetre() const
{
    // The whole track and a little margin across; the pole must fit above the track.
    const double byWidth = width() / (2.0 * xLimit_ + 1.2);
    // The pole, upright on its cart, below the counters' two lines of text (at their largest).
    const double byHeight = std::min(height() * 0.62, trackY() - textBottom()) / (poleLength_ + 0.22 + 0.1);
    return std::max(1.0, std::min(byWidth, byHeight));
}

QFont CartPoleView::headingFont(double factor) const
{
    QFont f = font();
    f.setPointSizeF(f.pointSizeF() * factor);
    f.setBold(true);
    return f;
}

QFont CartPoleView::stateFont() const
{
    QFont f = font();
    f.setPointSizeF(f.pointSizeF() * 1.1);
    return f;
}

double CartPoleView::textBottom() const
{
    return 12.0 + QFontMetricsF(headingFont(kHeadingScale)).height() + QFontMetricsF(stateFont()).height();
}

double CartPoleView::poleLengthPixels() const
{
    return poleLength_ * pixelsPerMetre();
}

double CartPoleView::trackY() const
{
    return height() * 0.78;
}

QPointF CartPoleView::pivot() const
{
    const double k = pixelsPerMetre();
    const double cartH = 0.22 * k;
    return {width() / 2.0 + frame_.x * k, trackY() - cartH};
}

QPointF CartPoleView::poleTip() const
{
    const double k = pixelsPerMetre();
    const QPointF p = pivot();
    return {p.x() + std::sin(frame_.theta) * poleLength_ * k,
            p.y() - std::cos(frame_.theta) * poleLength_ * k};
}

void CartPoleView::paintEvent(QPaintEvent*)
{
    QPainter g(this);
    g.setRenderHint(QPainter::Antialiasing);
    const QPalette pal = palette();
    g.fillRect(rect(), pal.color(QPalette::Base));
    const double k = pixelsPerMetre();
    const double cx = width() / 2.0;
    const double ty = trackY();
    const QColor ink = pal.color(QPalette::Text);
    const double line = 2.0 * scale_;

    // Track and its limits.
    g.setPen(QPen(ink, line));
    g.drawLine(QPointF(cx - xLimit_ * k, ty), QPointF(cx + xLimit_ * k, ty));
    g.setPen(QPen(QColor(200, 40, 40), 2.5 * line));
    for (double side : {-1.0, 1.0})
        g.drawLine(QPointF(cx + side * xLimit_ * k, ty - 0.35 * k),
                   QPointF(cx + side * xLimit_ * k, ty + 0.08 * k));
    // Text takes the widget's font, which the window scales (zoom, presenter mode).
    const QFont f = font();
    const double lineH = QFontMetricsF(f).height();
    g.setFont(f);
    g.setPen(ink);
    for (double m = -std::floor(xLimit_); m <= std::floor(xLimit_) + 1e-9; m += 1.0) {
        g.drawLine(QPointF(cx + m * k, ty), QPointF(cx + m * k, ty + 0.05 * k));
        g.drawText(QRectF(cx + m * k - 4 * lineH, ty + 0.06 * k, 8 * lineH, lineH), Qt::AlignCenter,
                   QString("%1 m").arg(m, 0, 'f', 0).replace('-', QChar(0x2212)));
    }
    g.drawText(QRectF(cx - xLimit_ * k - 4 * lineH, ty - 0.6 * k, 8 * lineH, lineH), Qt::AlignCenter,
               QString("−%1 m").arg(xLimit_));
    g.drawText(QRectF(cx + xLimit_ * k - 4 * lineH, ty - 0.6 * k, 8 * lineH, lineH), Qt::AlignCenter,
               QString("+%1 m").arg(xLimit_));

    // Cart.
    const double cartW = 0.5 * k, cartH = 0.22 * k;
    const double x = cx + frame_.x * k;
    QRectF cart(x - cartW / 2, ty - cartH, cartW, cartH);
    g.setPen(QPen(ink, line));
    g.setBrush(QColor(70, 110, 170));
    g.drawRoundedRect(cart, 4 * scale_, 4 * scale_);
    const QPointF p = pivot();

    // Failure bounds of the pole.
    QPen bound(QColor(200, 40, 40, 170), line, Qt::DashLine);
    g.setPen(bound);
    for (double side : {-1.0, 1.0}) {
        const double a = side * thetaLimit_;
        g.drawLine(p, QPointF(p.x() + std::sin(a) * poleLength_ * k * 1.05,
                              p.y() - std::cos(a) * poleLength_ * k * 1.05));
    }

    // Ghost pole at the plan's angle.
    if (!std::isnan(frame_.planAngle)) {
        QColor ghost = QColor(40, 160, 90, 110);
        g.setPen(QPen(ghost, 7.0 * scale_, Qt::SolidLine, Qt::RoundCap));
        g.drawLine(p, QPointF(p.x() + std::sin(frame_.planAngle) * poleLength_ * k,
                              p.y() - std::cos(frame_.planAngle) * poleLength_ * k));
    }

    // Pole.
    g.setPen(QPen(QColor(220, 150, 40), 8.0 * scale_, Qt::SolidLine, Qt::RoundCap));
    g.drawLine(p, poleTip());
    g.setPen(Qt::NoPen);
    g.setBrush(ink);
    g.drawEllipse(p, 4.0 * scale_, 4.0 * scale_);

    // Force arrow, its length proportional to the force (full length at force_max); none for a
    // force shown as 0.0 N, and a head no longer than the arrow for a small one.
    if (std::abs(frame_.force) >= 0.05) {
        const double len = frame_.force / forceMax_ * 0.8 * k;
        const double ay = ty - cartH / 2;
        const double dir = frame_.force > 0 ? 1.0 : -1.0;
        const double from = frame_.force > 0 ? cart.left() : cart.right();
        const QPointF a(from - len - dir * 4, ay), b(from - dir * 4, ay);
        const double headLength = std::min(10.0 * scale_, std::max(3.0, std::abs(len)));
        QColor arrow(170, 60, 160);
        g.setPen(QPen(arrow, 3.0 * scale_, Qt::SolidLine, Qt::FlatCap));
        if (std::abs(len) > headLength)
            g.drawLine(a, QPointF(b.x() - dir * headLength, b.y()));
        QPainterPath head;
        head.moveTo(b);
        head.lineTo(b.x() - dir * headLength, b.y() - 0.6 * headLength);
        head.lineTo(b.x() - dir * headLength, b.y() + 0.6 * headLength);
        head.closeSubpath();
        g.setPen(Qt::NoPen);
        g.setBrush(arrow);
        g.drawPath(head);
    }

    // Counters.
    // Half as large again as the text, or as large as fits the view's width (down to the text's
    // own size), and only then cut short.
    const QString text = heading();
    const double room = width() - 24.0;
    QFont big;
    for (double factor = kHeadingScale; factor >= 0.99; factor -= 0.05) {
        big = headingFont(factor);
        if (QFontMetricsF(big).horizontalAdvance(text) <= room)
            break;
    }
    g.setFont(big);
    g.setPen(ink);
    const QFontMetricsF bigMetrics(big);
    shownHeading_ = bigMetrics.elidedText(text, Qt::ElideRight, room);
    g.drawText(QRectF(12, 8, room, bigMetrics.height()), Qt::AlignLeft | Qt::AlignTop, shownHeading_);
    const QFont small = stateFont();
    g.setFont(small);
    const QString state = tr("θ = %1°   x = %2 m   F = %3 N")
                              .arg(frame_.theta * 180.0 / M_PI, 0, 'f', 2)
                              .arg(frame_.x, 0, 'f', 2)
                              .arg(frame_.force, 0, 'f', 1)
                              .replace('-', QChar(0x2212));
    // Beside the counters when there is room, else on the line below them.
    const bool beside = bigMetrics.horizontalAdvance(shownHeading_) + QFontMetricsF(small).horizontalAdvance(state) + 60 < width();
    g.drawText(QRectF(12, beside ? 8 : 8 + bigMetrics.height(), width() - 24, bigMetrics.height()),
               Qt::AlignRight | Qt::AlignTop, state);
}

QString CartPoleView::heading() const
{
    if (!frame_.note.isEmpty())
        return frame_.note;
    const QString text = tr("trial %1   step %2").arg(frame_.trial).arg(frame_.step);
    return frame_.phase.isEmpty() ? text : tr("phase %1   ").arg(frame_.phase) + text;
}

void CartPoleView::showSnapshot(const Snapshot& s)
{
    Frame f;
    f.x = s.state.x;
    f.theta = s.state.theta;
    f.force = s.force;
    f.planAngle = s.planAngle;
    f.trial = s.trialShown();
    f.step = s.stepInTrial;
    f.phase = s.hierarchical ? s.phaseName() : QString();
    if (s.pretrainingLeft > 0)
        f.note = tr("training the model on random actions first: %L1 steps left").arg(s.pretrainingLeft);
    setFrame(f);
}
