#pragma once
// The lesson beside the run: for a preset from presets/lessons/, its title and, for each phase,
// what to watch, the equation at work and what to try next, the running phase highlighted.

#include "hbac/Config.hpp"

#include <QWidget>

class QLabel;
class QTextBrowser;
struct Snapshot;

class LessonPanel : public QWidget {
    Q_OBJECT
public:
    explicit LessonPanel(QWidget* parent = nullptr);
    /// A lesson's plain-text notation as rich text: Greek letters (gamma, delta, theta, eta),
    /// subscripts (x_t, r_(t+1), k1), superscripts (gamma^k, x^(2)), sums, square roots and
    /// minus signs; preset keys (bac2.gamma) and numbers stay as written. HTML-escaped.
    static QString mathHtml(const QString& text);
    void setLesson(const hbac::Lesson& lesson);
    /// The phase running now, by name ("learning", "I", ...).
    void setPhase(const QString& phase);
    /// Whether the run has ended (no phase is running then).
    void setFinished(bool finished);
    /// The phases the run has, to point out steps for phases it does not have (and phases
    /// without a step).
    void setRunPhases(const QStringList& phases);
    /// The running phase, the run's phases and whether it has ended, from a snapshot.
    void showSnapshot(const Snapshot& s);
    /// What the lesson says about itself not fitting the run (empty when it fits).
    QString mismatch() const;
    bool hasLesson() const { return !lesson_.empty(); }
    /// Draws the text again (after a change of palette or font).
    void refresh() { render(); }
    QString phase() const { return phase_; }
    /// The text of the step shown for the running phase (empty when none).
    QString currentStepText() const;
    QTextBrowser* browser() const { return text_; }
    /// For a projector: only the running phase's step (the last one once the run has ended),
    /// its text as large as fits the panel without a scroll bar, down to the panel's own size.
    void setPresenting(bool on);
    bool presenting() const { return presenting_; }
    /// The lesson text's size against the panel's font: 1 unless presenting shrank it to fit.
    double textScale() const { return textScale_; }

protected:
    void resizeEvent(QResizeEvent* e) override;
    void changeEvent(QEvent* e) override;

private:
    void render();
    void fitText();
    void fitTitle();
    bool presenting_ = false;
    double textScale_ = 1.0;
    bool fitting_ = false;
    hbac::Lesson lesson_;
    QString phase_;
    QString shownPhase_; ///< the phase the last snapshot ran (setLesson forgets it)
    bool finished_ = false;
    QStringList runPhases_;
    QLabel* title_;
    QTextBrowser* text_;
};
