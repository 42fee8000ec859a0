#pragma once
// One look for every plot of the workbench, whatever its zoom and palette: fonts from a base font
// (presenter mode and Ctrl +/- scale it), line widths scaled from each line's own width, and
// colours from the palette (light or dark). Applies to plottables added later too.

#include <QFont>
#include <QPalette>

class QCustomPlot;

/// Styles `plot`: its text in `font` (titles bold), its lines `lineScale` times their original
/// width, its background, axes, grid and legend in the colours of `palette`.
void stylePlot(QCustomPlot* plot, const QFont& font, double lineScale, const QPalette& palette);
