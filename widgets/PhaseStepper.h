#pragma once
// Phases I-IV (I-II for the Direct form) of the hierarchical BAC: what each does, which one runs,
// its progress and how it ends; a button advances to the next phase now, a check box lets the
// engine switch by itself. A finished phase shows its trials and steps.

#include "hbac/Records.hpp"

#include <QStringList>

#include <vector>

#include <QVector>
#include <QWidget>

struct Snapshot;
class QCheckBox;
class QLabel;
class QPushButton;
class QVBoxLayout;

class PhaseStepper : public QWidget {
    Q_OBJECT
public:
    explicit PhaseStepper(QWidget* parent = nullptr);

    /// The run's phases, each with what learns in it and what ends it (PhaseWording).
    void setPhases(const std::vector<hbac::Phase>& phases, const QStringList& descriptions,
                   const QStringList& criteria, int current, bool automatic, bool canAdvance);
    /// The phases of a snapshot; advancing is offered while a hierarchy runs.
    void showSnapshot(const Snapshot& s);
    QPushButton* advanceButton() const { return advance_; }
    QCheckBox* automaticBox() const { return auto_; }
    int current() const { return current_; }

signals:
    void advanceRequested();
    void automaticChanged(bool on);

private:
    QVBoxLayout* list_;
    class QScrollArea* scroll_ = nullptr;
    QVector<QLabel*> labels_;
    QPushButton* advance_;
    QCheckBox* auto_;
    int current_ = -1;
};
