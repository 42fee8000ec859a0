#include "PlotStyle.h"

#include <qcustomplot.h>

#include <QRegularExpression>

#include <iterator>

namespace {
constexpr const char* kBaseWidth = "hbacBaseWidth";
constexpr const char* kLineScale = "hbacLineScale";
constexpr const char* kStyled = "hbacStyled";

/// Scales a pen from its original width, which it remembers in `owner`'s property `name`.
QPen scaledPen(QObject* owner, const char* name, QPen pen, double scale)
{
    QVariant base = owner->property(name);
    if (!base.isValid()) {
        base = pen.widthF();
        owner->setProperty(name, base);
    }
    pen.setWidthF(std::max(0.0, base.toDouble()) * scale);
    return pen;
}

void scalePlottables(QCustomPlot* plot)
{
    const double s = plot->property(kLineScale).toDouble();
    for (int i = 0; i < plot->plottableCount(); ++i) {
        QCPAbstractPlottable* p = plot->plottable(i);
        if (p->pen().style() != Qt::NoPen)
            p->setPen(scaledPen(p, kBaseWidth, p->pen(), s));
    }
}

void styleAxis(QCPAxis* a, const QFont& font, const QColor& ink, const QColor& grid, double s)
{
    a->setLabelFont(font);
    a->setTickLabelFont(font);
    a->setLabelColor(ink);
    a->setTickLabelColor(ink);
    a->setBasePen(scaledPen(a, "hbacBaseAxis", QPen(ink, a->basePen().widthF()), s));
    a->setTickPen(scaledPen(a, "hbacBaseTick", QPen(ink, a->tickPen().widthF()), s));
    a->setSubTickPen(scaledPen(a, "hbacBaseSubTick", QPen(ink, a->subTickPen().widthF()), s));
    QPen g = a->grid()->pen();
    g.setColor(grid);
    a->grid()->setPen(g);
    QPen z = a->grid()->zeroLinePen();
    if (z.style() != Qt::NoPen) {
        z.setColor(grid);
        a->grid()->setZeroLinePen(z);
    }
}
} // namespace

QColor seriesColor(int i)
{
    static const QColor colors[] = {QColor(31, 119, 180), QColor(214, 39, 40), QColor(44, 160, 44),
                                    QColor(148, 103, 189), QColor(255, 127, 14), QColor(140, 86, 75),
                                    QColor(227, 119, 194), QColor(127, 127, 127), QColor(188, 189, 34),
                                    QColor(23, 190, 207)};
    constexpr int n = static_cast<int>(std::size(colors));
    return colors[((i % n) + n) % n];
}

QString subscriptDigits(const QString& digits)
{
    QString out;
    for (const QChar c : digits)
        out += QChar(0x2080 + (c.unicode() - '0'));
    return out;
}

QString screenText(const std::string& s)
{
    QString out = QString::fromStdString(s);
    static const QRegularExpression index(QStringLiteral("(?<=\\w)_(\\d+)\\b"));
    for (auto m = index.match(out); m.hasMatch(); m = index.match(out))
        out.replace(m.capturedStart(), m.capturedLength(), subscriptDigits(m.captured(1)));
    return out;
}

QString fourDigits(double v)
{
    return QString::number(v, 'g', 4);
}

QCPTextElement* addPlotTitle(QCustomPlot* plot, const QString& title, const QFont& base)
{
    plot->plotLayout()->insertRow(0);
    auto* t = new QCPTextElement(plot, title, QFont(base.family(), base.pointSize(), QFont::Bold));
    plot->plotLayout()->addElement(0, 0, t);
    return t;
}

void stylePlot(QCustomPlot* plot, const QFont& font, double lineScale, const QPalette& palette)
{
    const QColor base = palette.color(QPalette::Base);
    const QColor ink = palette.color(QPalette::Text);
    QColor grid = palette.color(QPalette::Mid);
    grid.setAlpha(140);
    QFont bold = font;
    bold.setBold(true);
    plot->setProperty(kLineScale, lineScale);
    plot->setProperty("hbacFont", font);
    plot->setProperty("hbacPalette", palette);
    plot->setBackground(base);
    for (QCPLayoutElement* e : plot->plotLayout()->elements(true)) {
        if (auto* t = qobject_cast<QCPTextElement*>(e)) {
            t->setFont(bold);
            t->setTextColor(ink);
        } else if (auto* r = qobject_cast<QCPAxisRect*>(e)) {
            for (QCPAxis* a : r->axes())
                styleAxis(a, font, ink, grid, lineScale);
        } else if (auto* c = qobject_cast<QCPColorScale*>(e)) {
            styleAxis(c->axis(), font, ink, grid, lineScale);
        }
    }
    if (plot->legend) {
        plot->legend->setFont(font);
        plot->legend->setTextColor(ink);
        QColor fill = base;
        fill.setAlpha(215);
        plot->legend->setBrush(fill);
        plot->legend->setBorderPen(QPen(grid));
    }
    for (int i = 0; i < plot->itemCount(); ++i)
        if (auto* t = qobject_cast<QCPItemText*>(plot->item(i))) {
            QFont f = font;
            f.setBold(t->font().bold());
            t->setFont(f);
            if (t->property("hbacPaletteText").toBool()) { // a label on the data, not on a map cell
                t->setColor(ink);
                QColor paper = base;
                paper.setAlpha(210);
                t->setBrush(paper);
            }
        }
    scalePlottables(plot);
    if (!plot->property(kStyled).toBool()) {
        // Plottables added later get the current line scale when the plot is next drawn.
        QObject::connect(plot, &QCustomPlot::beforeReplot, plot, [plot] { scalePlottables(plot); });
        plot->setProperty(kStyled, true);
    }
    plot->replot(QCustomPlot::rpQueuedReplot);
}

PlotLook plotLook(const QCustomPlot* plot)
{
    PlotLook look;
    look.font = plot->property("hbacFont").value<QFont>();
    look.lineScale = plot->property(kLineScale).isValid() ? plot->property(kLineScale).toDouble() : 1.0;
    look.palette = plot->property("hbacPalette").isValid() ? plot->property("hbacPalette").value<QPalette>() : QPalette();
    return look;
}

QStringList itemTexts(const QCustomPlot* plot)
{
    QStringList texts;
    for (int i = 0; i < plot->itemCount(); ++i)
        if (auto* t = qobject_cast<QCPItemText*>(plot->item(i)))
            texts << t->text();
    return texts;
}
