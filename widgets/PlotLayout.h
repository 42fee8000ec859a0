#pragma once
// Fitting a plot of TrainingPlots to the size it is drawn at, on screen or in an export.

class QCustomPlot;
class QCPTextElement;

/// The title of a plot made by TrainingPlots::makePlot (its first text element).
QCPTextElement* titleOf(QCustomPlot* plot);

/// Keeps a plot's legend out of the data: beside the title when the title row has room for both,
/// else in a row of its own under the axes; its entries side by side. Decided again before every
/// replot, as the plot's width changes.
void placeLegend(QCustomPlot* plot, int width);

/// The legend placed and the tick counts set for the plot drawn at width x height.
void fitToSize(QCustomPlot* plot, int width, int height);
