#include "PlotLayout.h"

#include <qcustomplot.h>

#include <algorithm>

QCPTextElement* titleOf(QCustomPlot* plot)
{
    QList<QCPLayoutElement*> todo{plot->plotLayout()};
    while (!todo.isEmpty()) {
        QCPLayoutElement* e = todo.takeFirst();
        if (auto* t = qobject_cast<QCPTextElement*>(e))
            return t;
        if (auto* g = qobject_cast<QCPLayoutGrid*>(e))
            for (int i = 0; i < g->elementCount(); ++i)
                if (g->elementAt(i))
                    todo << g->elementAt(i);
    }
    return nullptr;
}

void placeLegend(QCustomPlot* plot, int width)
{
    QCPLayoutGrid* layout = plot->plotLayout();
    QCPLegend* legend = plot->legend;
    auto* title = qobject_cast<QCPTextElement*>(layout->element(0, 0));
    auto* head = qobject_cast<QCPLayoutGrid*>(layout->element(0, 0));
    if (!head) { // first call: the title row becomes [title | legend]
        head = new QCPLayoutGrid;
        layout->take(title);
        layout->simplify();
        layout->insertRow(0);
        layout->addElement(0, 0, head);
        head->addElement(0, 0, title);
        head->setColumnSpacing(4);
        layout->setRowStretchFactor(0, 0.001);
        legend->setFillOrder(QCPLegend::foColumnsFirst);
        legend->setWrap(0);
        legend->setMargins(QMargins(4, 1, 4, 1));
        legend->setRowSpacing(0);
        legend->setColumnSpacing(6);
    } else {
        title = qobject_cast<QCPTextElement*>(head->element(0, 0));
    }
    // For print (a journal column) the legend goes inside the axes, top right, on white: a row of
    // its own under axes that narrow would take a third of the figure.
    QCPLayoutInset* inset = plot->axisRect()->insetLayout();
    if (plot->property("hbacLegendInside").toBool()) {
        if (legend->layout() != inset) {
            legend->layout()->take(legend);
            if (auto* g = qobject_cast<QCPLayoutGrid*>(legend->layout()))
                g->simplify();
            layout->simplify();
            head->simplify();
            legend->setFillOrder(QCPLegend::foRowsFirst);
            inset->addElement(legend, Qt::AlignTop | Qt::AlignRight);
        }
        return;
    }
    legend->setFillOrder(QCPLegend::foColumnsFirst); // side by side outside the axes
    const int titleWidth = title ? QFontMetrics(title->font()).horizontalAdvance(title->text()) + 12 : 0;
    const int needed = titleWidth + legend->minimumOuterSizeHint().width() + 16;
    // A hidden legend (presenter mode) goes under the axes, where it takes no room from the title.
    const bool beside = legend->visible() && width >= needed;
    QCPLayoutGrid* want = beside ? head : layout;
    if (legend->layout() == want)
        return;
    legend->layout()->take(legend);
    if (auto* g = qobject_cast<QCPLayoutGrid*>(legend->layout()))
        g->simplify();
    layout->simplify();
    head->simplify();
    if (beside) {
        head->addElement(0, 1, legend);
        head->setColumnStretchFactor(1, 0.001);
    } else {
        const int row = layout->rowCount();
        layout->addElement(row, 0, legend);
        layout->setRowStretchFactor(row, 0.001);
    }
}

namespace {

/// About one tick label per 2.5 lines of text on each value axis, so a short plot is not crowded.
void fitTickCounts(QCustomPlot* plot, int axisHeight)
{
    for (QCPAxis* a : plot->axisRect()->axes(QCPAxis::atLeft | QCPAxis::atRight)) {
        const int line = QFontMetrics(a->tickLabelFont()).height();
        a->ticker()->setTickCount(std::clamp(axisHeight / std::max(1, line * 5 / 2), 2, 6));
    }
}

/// Tick labels along the bottom no closer than two label widths ("10000" at the plot's text size).
void fitBottomTicks(QCustomPlot* plot, int axisWidth)
{
    const int label = QFontMetrics(plot->xAxis->tickLabelFont()).horizontalAdvance(QStringLiteral("10000"));
    plot->xAxis->ticker()->setTickCount(std::clamp(axisWidth / std::max(1, 2 * label), 2, 6));
}

} // namespace

void fitToSize(QCustomPlot* plot, int width, int height)
{
    placeLegend(plot, width);
    const int em = QFontMetrics(plot->yAxis->tickLabelFont()).height();
    fitBottomTicks(plot, width - 6 * em);
    // The axes get what the title, legend, tick labels and axis label leave: about six lines.
    const int line = QFontMetrics(plot->xAxis->tickLabelFont()).height();
    fitTickCounts(plot, height - 6 * line);
}
