#include "PhaseStepper.h"
#include "Snapshot.h"

#include <QCheckBox>
#include <QLabel>
#include <QPushButton>
#include <QScrollArea>
#include <QTimer>
#include <QHBoxLayout>
#include <QVBoxLayout>

PhaseStepper::PhaseStepper(QWidget* parent)
    : QWidget(parent)
{
    // The controls above, always in view; the phases below them scroll (vertically only).
    auto* v = new QVBoxLayout(this);
    v->setContentsMargins(4, 4, 4, 4);
    auto* cards = new QWidget;
    list_ = new QVBoxLayout(cards);
    list_->setContentsMargins(0, 0, 0, 0);
    list_->addStretch(1);
    scroll_ = new QScrollArea(this);
    scroll_->setObjectName("phaseList");
    scroll_->setWidget(cards);
    scroll_->setWidgetResizable(true);
    scroll_->setFrameShape(QFrame::NoFrame);
    scroll_->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
    advance_ = new QPushButton(tr("Advance to next phase"), this);
    advance_->setObjectName("advancePhase");
    advance_->setToolTip(tr("End the running phase now, freeze what it trained, and start the "
                            "next one (Ctrl+N)"));
    auto_ = new QCheckBox(tr("Switch phases automatically"), this);
    auto_->setObjectName("autoSwitch");
    auto_->setToolTip(tr("Let the engine end a phase when its criterion is met (the model's "
                         "validation error has stopped improving; the low level tracks random "
                         "plans for K trials in a row). Otherwise phases end at their budgets."));
    // One above the other: side by side they would set the panel's least width (at projector
    // text size, more than a third of a 1024 px screen).
    auto* controls = new QVBoxLayout;
    controls->addWidget(advance_, 0, Qt::AlignLeft);
    controls->addWidget(auto_);
    v->addLayout(controls);
    v->addWidget(scroll_, 1);
    connect(advance_, &QPushButton::clicked, this, &PhaseStepper::advanceRequested);
    connect(auto_, &QCheckBox::toggled, this, &PhaseStepper::automaticChanged);
}

void PhaseStepper::setPhases(const std::vector<hbac::Phase>& rows, const QStringList& descriptions,
                             const QStringList& criteria, int current, bool automatic, bool canAdvance)
{
    const auto n = static_cast<qsizetype>(rows.size());
    while (labels_.size() < n) {
        auto* l = new QLabel;
        l->setWordWrap(true);
        l->setTextFormat(Qt::RichText);
        l->setFrameShape(QFrame::StyledPanel);
        l->setMargin(6);
        list_->insertWidget(list_->count() - 1, l); // above the stretch
        labels_.push_back(l);
    }
    while (labels_.size() > n)
        delete labels_.takeLast();
    for (int i = 0; i < n; ++i) {
        const hbac::Phase& r = rows[static_cast<std::size_t>(i)];
        const QString endedBy = QString::fromStdString(r.endedBy);
        QString status;
        if (r.finished)
            status = tr("done (%1): %2 trials, %3 steps%4")
                         .arg(endedBy == "caller" ? tr("advanced by hand") : endedBy)
                         .arg(r.trials)
                         .arg(r.steps)
                         .arg(r.success ? QString() : tr(", criterion not met"));
        else if (i == current)
            status = tr("<b>running</b>: %1 trials, %2 steps").arg(r.trials).arg(r.steps);
        else
            status = tr("waiting");
        labels_[i]->setText(QString("<b>Phase %1</b> — %2<br><small>ends: %3</small><br>%4")
                                .arg(QString::fromStdString(r.name).toHtmlEscaped(),
                                     descriptions.value(i).toHtmlEscaped(), criteria.value(i).toHtmlEscaped(), status));
        labels_[i]->setAutoFillBackground(true);
        // The running phase on a tint of the highlight colour, readable in light and dark palettes.
        QPalette pal = palette();
        if (i == current && !r.finished) {
            const QColor h = pal.color(QPalette::Highlight), w = pal.color(QPalette::Window);
            pal.setColor(QPalette::Window, QColor((3 * w.red() + h.red()) / 4, (3 * w.green() + h.green()) / 4,
                                                  (3 * w.blue() + h.blue()) / 4));
        }
        labels_[i]->setPalette(pal);
    }
    if (current != current_ && current >= 0 && current < labels_.size()) {
        // Keep the running phase in view, once laid out (a label made just now has no geometry).
        QTimer::singleShot(0, this, [this, current] {
            if (current < labels_.size())
                scroll_->ensureWidgetVisible(labels_[current]);
        });
    }
    current_ = current;
    advance_->setEnabled(canAdvance);
    const QSignalBlocker block(auto_);
    auto_->setChecked(automatic);
}

void PhaseStepper::showSnapshot(const Snapshot& s)
{
    setPhases(s.phases, s.phaseDescriptions, s.phaseCriteria, s.phaseIndex, s.automatic, s.hierarchical && !s.finished);
}
