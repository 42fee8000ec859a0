#pragma once
// The cart-pole drawn to scale: the track with its limits, the cart, the pole at its true angle,
// the force as an arrow scaled to its size, the plan as a ghost pole at the angle it asks for,
// the failure bounds, and trial and step counters. Holds no learning logic.

#include <QWidget>

#include <cmath>

struct Snapshot;

class CartPoleView : public QWidget {
    Q_OBJECT
public:
    struct Frame {
        double x = 0.0;         ///< cart position [m]
        double theta = 0.0;     ///< pole angle [rad], positive to the right
        double force = 0.0;     ///< force on the cart [N]
        double planAngle = std::nan(""); ///< angle the plan asks for [rad], NaN for none
        int trial = 0;
        int step = 0;
        QString phase;
        QString note; ///< shown instead of the counters when set (e.g. before the first trial)
    };

    explicit CartPoleView(QWidget* parent = nullptr);

    void setFrame(const Frame& f);
    /// The frame of a snapshot: the plant, the force, the plan's angle, the trial and step (or
    /// the model's pretraining still to run), and the phase of a hierarchy.
    void showSnapshot(const Snapshot& s);
    const Frame& frame() const { return frame_; }
    /// The heading over the cart-pole: its note, or the phase, trial and step.
    QString heading() const;
    /// The heading as last drawn: heading() itself, or cut short ("…") when even at the text's
    /// own size it did not fit the view's width.
    const QString& shownHeading() const { return shownHeading_; }
    /// Where the counters' text ends, at most: an upright pole's tip stays below it [px].
    double textBottom() const;
    /// The pole's length as drawn [px].
    double poleLengthPixels() const;
    void setLimits(double xLimit, double thetaLimitRad, double forceMax, double poleLength);
    /// Scales text and lines (presenter mode).
    void setScale(double s);

    /// Where the pole's tip is drawn, in widget coordinates (for tests and overlays).
    QPointF poleTip() const;
    QPointF pivot() const;

    QSize sizeHint() const override { return {720, 360}; }
    QSize minimumSizeHint() const override { return {320, 180}; }

protected:
    void paintEvent(QPaintEvent*) override;

private:
    double pixelsPerMetre() const;
    double trackY() const;

    /// The heading's font at `factor` times the text's size (kHeadingScale at most), bold; the
    /// state line's font.
    static constexpr double kHeadingScale = 1.5;
    QFont headingFont(double factor) const;
    QFont stateFont() const;
    Frame frame_;
    QString shownHeading_;
    double xLimit_ = 2.4;
    double thetaLimit_ = 12.0 * M_PI / 180.0;
    double forceMax_ = 10.0;
    double poleLength_ = 1.0;
    double scale_ = 1.0;
};
