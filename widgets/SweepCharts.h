#pragma once
// Charts of a sweep over seeds and grid cells: learning curves across seeds (the median trial
// length with the interquartile range shaded, several overlaid), and heatmaps of a grid over one
// or two keys (success ratio, and mean trials to success). Both draw what they are given; the
// numbers come from the core (hbac/LearningCurve.hpp) and the sweep's JSON.

#include "hbac/LearningCurve.hpp"

#include <QStringList>
#include <QVector>
#include <QWidget>

class QCheckBox;
class QCustomPlot;
class QCPColorMap;

class CurveBandPlot : public QWidget {
    Q_OBJECT
public:
    explicit CurveBandPlot(QWidget* parent = nullptr);
    /// Adds a median line and its shaded band, in the next colour.
    void addBand(const QString& name, const hbac::CurveBand& band);
    void clear();
    int bandCount() const { return bands_; }
    QCustomPlot* plot() const { return plot_; }
    void setLogSteps(bool on);

private:
    QCustomPlot* plot_;
    QCheckBox* log_;
    int bands_ = 0;
};

class SweepHeatmap : public QWidget {
    Q_OBJECT
public:
    explicit SweepHeatmap(QWidget* parent = nullptr);
    /// Cell (ix, iy) is index iy * xValues.size() + ix of both value vectors. A one-key grid has
    /// an empty yKey and one yValue. NaN mean trials: no success in that cell.
    void setGrid(const QString& xKey, const QStringList& xValues, const QString& yKey,
                 const QStringList& yValues, const QVector<double>& successRatio,
                 const QVector<double>& meanTrials, const QStringList& cellText = {});
    /// Shows no map, and `message` in its place.
    void clear(const QString& message);
    bool hasGrid() const { return nx_ > 0; }
    /// The text of each cell of the success map, in the order iy * nx + ix.
    QStringList cellTexts() const;
    QCustomPlot* successPlot() const { return success_; }
    QCustomPlot* trialsPlot() const { return trials_; }
    QList<QCustomPlot*> plots() const { return {success_, trials_}; }
    /// The pixel (in the success plot's coordinates) at the centre of a cell.
    QPoint cellCentre(int ix, int iy) const;

signals:
    void cellClicked(int ix, int iy);

private:
    QCustomPlot* makeMap(const QString& title, QCPColorMap** map);
    void fill(QCustomPlot* plot, QCPColorMap* map, const QVector<double>& values, bool ratio,
              const QStringList& labels);
    QCustomPlot* success_;
    QCustomPlot* trials_;
    QCPColorMap* successMap_ = nullptr;
    QCPColorMap* trialsMap_ = nullptr;
    int nx_ = 0, ny_ = 0;
};
