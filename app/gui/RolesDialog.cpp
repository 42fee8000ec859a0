#include "RolesDialog.h"

#include "hbac/Roles.hpp"

#include <QDialogButtonBox>
#include <QHeaderView>
#include <QLabel>
#include <QTableWidget>
#include <QVBoxLayout>

#include <algorithm>
#include <cmath>

namespace {
QString seconds(double t)
{
    return t >= hbac::kSlowestTimeConstant ? QObject::tr("≥ 10⁶ s") : QString("%1 s").arg(t, 0, 'g', 3);
}

QTableWidget* table(const QStringList& header, QWidget* parent)
{
    auto* t = new QTableWidget(0, static_cast<int>(header.size()), parent);
    t->setHorizontalHeaderLabels(header);
    t->setEditTriggers(QAbstractItemView::NoEditTriggers);
    t->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
    t->verticalHeader()->setVisible(false);
    return t;
}

/// The table as large as its cells: every row and column in view without a scroll bar.
void fitToContents(QTableWidget* t)
{
    t->resizeColumnsToContents();
    t->resizeRowsToContents();
    t->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
    t->setVerticalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
    const int frame = 2 * t->frameWidth();
    t->setMinimumWidth(t->horizontalHeader()->length() + frame + 2);
    t->setFixedHeight(t->horizontalHeader()->sizeHint().height() + t->verticalHeader()->length() + frame + 2);
}

void addRow(QTableWidget* t, const QStringList& cells)
{
    const int r = t->rowCount();
    t->insertRow(r);
    for (int c = 0; c < cells.size(); ++c)
        t->setItem(r, c, new QTableWidgetItem(cells[c]));
}
} // namespace

RolesDialog::RolesDialog(const hbac::Config& config, quint64 seed, QWidget* parent)
    : QDialog(parent)
{
    setObjectName("rolesDialog");
    setWindowTitle(tr("Roles of the state variables"));
    auto* v = new QVBoxLayout(this);
    const hbac::RoleEstimate e = hbac::estimateRoles(config, seed);
    QStringList low, high;
    for (const auto& var : e.variables)
        (var.fast ? low : high) << QString::fromStdString(var.name);
    auto* head = new QLabel(
        tr("<p>From %1 transitions of the plant under random actions at %2 Hz (seed %3), a linear model "
           "s<sub>t+1</sub> = Φ s<sub>t</sub> + Γ y<sub>t</sub> + c fitted by least squares (residual %4). "
           "Each eigenvalue μ of Φ is a mode with the time constant T = τ / |ln |μ||; a variable takes the "
           "T of the mode it takes part in most, and the widest gap (at least tenfold) splits fast from "
           "slow (Sec. 6, docs/roles.md).</p><p><b>Low level (fast):</b> %5 &nbsp; <b>High level (slow):</b> %6</p>")
            .arg(e.samples)
            .arg(config.plant.servo_rate_hz)
            .arg(seed)
            .arg(e.fitRms, 0, 'g', 2)
            .arg(low.isEmpty() ? tr("none: the variables do not separate") : low.join(", "),
                 high.join(", ")),
        this);
    head->setWordWrap(true);
    v->addWidget(head);
    variables_ = table({tr("variable"), tr("time constant"), tr("role"), tr("mode"), tr("its part in that mode")}, this);
    variables_->setObjectName("rolesVariables");
    for (const auto& var : e.variables)
        addRow(variables_, {QString::fromStdString(var.name), seconds(var.timeConstant),
                            var.fast ? tr("fast") : tr("slow"), QString::number(var.mode + 1),
                            QString("%1 %").arg(std::lround(100.0 * var.participation))});
    v->addWidget(variables_);
    modes_ = table({tr("mode"), tr("eigenvalue μ of Φ"), tr("time constant"), tr("grows or decays")}, this);
    modes_->setObjectName("rolesModes");
    for (std::size_t m = 0; m < e.modes.size(); ++m) {
        const auto& mode = e.modes[m];
        addRow(modes_, {QString::number(m + 1),
                        mode.im == 0.0 ? QString::number(mode.re, 'f', 5)
                                       : QString("%1 %2 %3i").arg(mode.re, 0, 'f', 5).arg(mode.im < 0 ? "−" : "+").arg(std::abs(mode.im), 0, 'f', 5),
                        seconds(mode.timeConstant), mode.growing ? tr("grows") : tr("decays")});
    }
    v->addWidget(modes_);
    fitToContents(variables_);
    fitToContents(modes_);
    // The text as wide as the tables (it wraps), the dialog as large as its content.
    head->setMaximumWidth(std::max(variables_->minimumWidth(), modes_->minimumWidth()) + 40);
    auto* buttons = new QDialogButtonBox(QDialogButtonBox::Close, this);
    connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::close);
    v->addWidget(buttons);
    v->setSizeConstraint(QLayout::SetFixedSize);
}
