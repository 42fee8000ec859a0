#pragma once
// The lesson beside the run: for a preset from presets/lessons/, its title and, for each phase,
// what to watch, the equation at work and what to try next, the running phase highlighted.

#include "hbac/Config.hpp"

#include <QWidget>

class QTextBrowser;

class LessonPanel : public QWidget {
    Q_OBJECT
public:
    explicit LessonPanel(QWidget* parent = nullptr);
    void setLesson(const hbac::Lesson& lesson);
    /// The phase running now, by name ("learning", "I", ...).
    void setPhase(const QString& phase);
    bool hasLesson() const { return !lesson_.empty(); }
    /// Draws the text again (after a change of palette or font).
    void refresh() { render(); }
    QString phase() const { return phase_; }
    /// The text of the step shown for the running phase (empty when none).
    QString currentStepText() const;
    QTextBrowser* browser() const { return text_; }

private:
    void render();
    hbac::Lesson lesson_;
    QString phase_;
    QTextBrowser* text_;
};
