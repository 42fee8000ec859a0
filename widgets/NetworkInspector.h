#pragma once
// The network inspector: a live view of one network of the run (the action, model or critic
// network of any level), fed with hbac::NetworkView values computed by the training worker.
//
// NetworkDiagram draws the network: the inputs on the left, the Gaussian hidden units in the
// middle filled by their activation h_j = exp(-net_j^2), the outputs on the right, and every
// weight (W and the biases b into the hidden layer, V and the biases c into the outputs) as a
// line whose colour gives its sign and whose width and opacity give its size. Hovering a node or
// a weight shows its value.
//
// NetworkInspector adds the choice of level and network and, for a critic, a heat map of p over
// a slice of the state space, (theta, x) or (theta, theta_dot), with the current state marked.
// While it is visible it asks for a fresh view a few times a second (inspectionRequested); the
// answer comes back through setView. It holds no learning logic.

#include "hbac/Inspect.hpp"

#include <QWidget>

class QComboBox;
class QCPColorMap;
class QCPColorScale;
class QCPGraph;
class QCustomPlot;
class QLabel;
class QSplitter;
class QStackedWidget;
class QTimer;

class NetworkDiagram : public QWidget {
    Q_OBJECT
public:
    explicit NetworkDiagram(QWidget* parent = nullptr);

    void setView(const hbac::NetworkView& view);
    const hbac::NetworkView& view() const { return view_; }

    /// Nodes drawn in each column (the bias nodes apart).
    int inputNodes() const;
    int hiddenNodes() const;
    int outputNodes() const;
    /// Centres of the nodes, in widget coordinates.
    QPointF inputCentre(int i) const;
    QPointF hiddenCentre(int j) const;
    QPointF outputCentre(int k) const;
    /// What hovering at `at` shows: the value of the node or weight there, or an empty string.
    /// A hidden unit's text gives its activation as "h_j = exp(-net_j²) = " and the value with
    /// four decimals.
    QString toolTipAt(const QPointF& at) const;

    QSize sizeHint() const override;
    QSize minimumSizeHint() const override;

protected:
    void paintEvent(QPaintEvent*) override;
    bool event(QEvent* e) override;
    void mouseMoveEvent(QMouseEvent* e) override;
    void leaveEvent(QEvent* e) override;

private:
    /// A node or a weight of the drawing.
    struct Item {
        enum Type { None, Input, Hidden, Output, BiasIn, BiasHidden, WeightW, WeightB, WeightV, WeightC };
        Type type = None;
        int a = -1; ///< node index; for a weight, the row (hidden unit or output)
        int b = -1; ///< for a weight, the column (input or hidden unit)
        bool operator==(const Item& o) const { return type == o.type && a == o.a && b == o.b; }
    };
    struct Geometry {
        double r = 10;     ///< node radius
        double rBias = 6;  ///< bias node radius
        QVector<QPointF> in, hid, out;
        QPointF biasIn, biasHid;
        double headerY = 0;
        QRectF legend;
        double maxWidth = 6; ///< line width of the largest weight
    };
    struct Edge {
        Item item;
        QPointF from, to;
        double value;
        double size; ///< |value| relative to the largest of its layer, in [0, 1]
    };

    Geometry geometry() const;
    QVector<Edge> edges(const Geometry& g) const;
    Item itemAt(const QPointF& at) const;
    QString describe(const Item& it) const;
    int legendHeight(double width) const;
    void paintLegend(QPainter& p, const QRectF& area) const;

    hbac::NetworkView view_;
    Item hovered_;
};

class NetworkInspector : public QWidget {
    Q_OBJECT
public:
    explicit NetworkInspector(QWidget* parent = nullptr);

    /// The selection: level (1-based), network ("action", "model", "critic") and critic slice
    /// ("theta-x", "theta-theta_dot").
    int level() const;
    QString kind() const;
    QString sliceAxes() const;
    int gridSize() const { return grid_; }
    void setSelection(int level, const QString& kind);
    void setSliceAxes(const QString& axes);
    /// Grid points per axis of the critic slice (default 41).
    void setGridSize(int n);
    /// Interval between requests while visible (default 250 ms, 4 Hz).
    void setRefreshInterval(int ms);

    const hbac::NetworkView& currentView() const { return view_; }
    NetworkDiagram* diagram() const { return diagram_; }
    QCustomPlot* slicePlot() const { return plot_; }
    QComboBox* levelBox() const { return level_; }
    QComboBox* networkBox() const { return network_; }
    QComboBox* sliceBox() const { return axes_; }
    /// The "not available" text when the selected network does not exist, else empty.
    QString unavailableText() const;
    bool sliceShown() const;
    /// Where the slice's heat map draws a point (h, v) in its units, in plot coordinates.
    QPointF slicePixel(double h, double v) const;
    /// What hovering the heat map at a pixel of the plot shows (empty off the map).
    QString sliceToolTipAt(const QPointF& pixel) const;

signals:
    /// A fresh view is wanted (connect to TrainingWorker::inspect).
    void inspectionRequested(int level, const QString& kind, const QString& sliceAxes, int gridSize);

public slots:
    /// Shows a computed view; views for another selection than the current one are dropped.
    void setView(const hbac::NetworkView& view);
    /// Asks for a view now.
    void requestNow();

protected:
    void showEvent(QShowEvent* e) override;
    void hideEvent(QHideEvent* e) override;
    void changeEvent(QEvent* e) override;
    /// Side by side in a wide, low dock; one above the other in a tall one.
    void resizeEvent(QResizeEvent* e) override;

private:
    void onTimer();
    void applyFonts();
    void showSlice(const hbac::CriticSlice& s);
    void selectionChanged();

    QComboBox* level_;
    QComboBox* network_;
    QComboBox* axes_;
    QLabel* title_;
    QLabel* context_;
    QStackedWidget* stack_;
    QLabel* unavailable_;
    QSplitter* split_;
    NetworkDiagram* diagram_;
    QWidget* slicePanel_;
    QLabel* sliceNote_;
    QCustomPlot* plot_;
    QCPColorMap* map_;
    QCPColorScale* scale_;
    QCPGraph* markerOuter_;
    QCPGraph* markerInner_;
    QTimer* timer_;
    hbac::NetworkView view_;
    int grid_ = 41;
    bool awaiting_ = false;
    qint64 requestedAt_ = 0;
};
