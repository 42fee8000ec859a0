#pragma once
// The figure of a study (`hbac-cli study`, hbac/Study.hpp): per panel, the frozen-policy success
// ratio with its 95 % Wilson interval (above) and the median plant steps to success (below, log
// scale) against tau_slow / tau_fast (log scale), one line per learner. A grid axis that does not
// change the ratio (the servo rate) gives one panel per value; the axes that change it are the
// points along each line.

#include <nlohmann/json_fwd.hpp>

#include <QString>
#include <QStringList>
#include <QWidget>

class QCustomPlot;

class StudyChart : public QWidget {
    Q_OBJECT
public:
    explicit StudyChart(QWidget* parent = nullptr);
    /// Draws a study's output; false with the problem in *error when it is not one.
    bool setStudy(const nlohmann::json& study, QString* error = nullptr);
    QCustomPlot* plot() const { return plot_; }
    /// The panels' titles, left to right ("plant.servo_rate_hz = 17"; one untitled panel: "").
    QStringList panelTitles() const { return panels_; }
    /// The learners, in the legend's order.
    QStringList learners() const { return learners_; }

private:
    QCustomPlot* plot_;
    QStringList panels_, learners_;
};
