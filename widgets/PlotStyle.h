#pragma once

#include <string>
// One look for every plot of the workbench, whatever its zoom and palette: fonts from a base font
// (presenter mode and Ctrl +/- scale it), line widths scaled from each line's own width, and
// colours from the palette (light or dark). Applies to plottables added later too.

#include <QColor>
#include <QFont>
#include <QPalette>
#include <QStringList>

class QCPTextElement;
class QCustomPlot;

/// Decimal digits as subscript digits ("15" → "₁₅"), as the paper writes indices (δ₅, Y₁).
QString subscriptDigits(const QString& digits);
/// The engine's text for the screen: an index written "_1" (Y_1) in subscript digits (Y₁).
QString screenText(const std::string& s);
/// A weight or value as the network inspector shows it: four significant digits.
QString fourDigits(double v);

/// The colour of series i of a plot (a qualitative palette, repeating after ten).
QColor seriesColor(int i);
/// Puts a bold title in `base`'s family and size above the plot.
QCPTextElement* addPlotTitle(QCustomPlot* plot, const QString& title, const QFont& base);

/// Styles `plot`: its text in `font` (titles bold), its lines `lineScale` times their original
/// width, its background, axes, grid and legend in the colours of `palette`.
void stylePlot(QCustomPlot* plot, const QFont& font, double lineScale, const QPalette& palette);

/// The arguments of the last stylePlot of a plot, to style it back after an export for print.
struct PlotLook {
    QFont font;
    double lineScale = 1.0;
    QPalette palette;
};
PlotLook plotLook(const QCustomPlot* plot);

/// The texts of a plot's text items, in the order they were added.
QStringList itemTexts(const QCustomPlot* plot);
