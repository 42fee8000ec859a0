#include "SweepTableModel.h"

#include <cmath>

namespace {
/// "mean ± sd" over the successful runs: "—" without a success; a single one has no spread
/// ("mean ± —").
QString meanSd(const std::optional<double>& mean, const std::optional<double>& sd)
{
    if (!mean)
        return QStringLiteral("—");
    return sd ? QString("%1 ± %2").arg(std::llround(*mean)).arg(std::llround(*sd))
              : QString("%1 ± —").arg(std::llround(*mean));
}

/// A median, rounded like the means; "—" without a success.
QString rounded(const std::optional<double>& v)
{
    return v ? QString::number(std::llround(*v)) : QStringLiteral("—");
}
} // namespace

SweepTableModel::SweepTableModel(QObject* parent)
    : QAbstractTableModel(parent)
{
}

const QStringList& SweepTableModel::columns()
{
    static const QStringList c{"experiment", "cell", "SR", "SR 95 % CI", "paper SR", "N_ave ± sd", "N_ave median",
                               "paper N_ave", "M_ave ± sd", "M_ave median", "paper M_ave",
                               "phases: mean trials / steps", "top level at zero",
                               "controls: successes (ours only : its only, exact p)"};
    return c;
}

void SweepTableModel::clear()
{
    beginResetModel();
    rows_.clear();
    endResetModel();
}

void SweepTableModel::add(const Source& source, const hbac::SweepReport& report)
{
    if (report.rows.empty())
        return;
    const int first = static_cast<int>(rows_.size());
    beginInsertRows({}, first, first + static_cast<int>(report.rows.size()) - 1);
    for (const auto& r : report.rows)
        rows_.push_back({source, r});
    endInsertRows();
}

int SweepTableModel::rowCount(const QModelIndex& parent) const
{
    return parent.isValid() ? 0 : static_cast<int>(rows_.size());
}

int SweepTableModel::columnCount(const QModelIndex& parent) const
{
    return parent.isValid() ? 0 : static_cast<int>(columns().size());
}

QString SweepTableModel::text(int row, int column) const
{
    if (row < 0 || row >= rowCount() || column < 0 || column >= columnCount())
        return {};
    const Row& r = rows_[static_cast<std::size_t>(row)];
    const hbac::SweepReportRow& c = r.report;
    switch (column) {
    case 0:
        return r.source.experiment;
    case 1:
        return QString::fromStdString(c.cellText());
    case 2:
        return QString("%1/%2").arg(c.successes).arg(c.experiments);
    case 3:
        return QString("%1–%2 %").arg(std::llround(100.0 * c.ciLow)).arg(std::llround(100.0 * c.ciHigh));
    case 4:
        return r.source.paperSr;
    case 5:
        return meanSd(c.meanTrials, c.sdTrials);
    case 6:
        return rounded(c.medianTrials);
    case 7:
        return r.source.paperN;
    case 8:
        return meanSd(c.meanSteps, c.sdSteps);
    case 9:
        return rounded(c.medianSteps);
    case 10:
        return r.source.paperM;
    case 11: {
        QStringList phases;
        for (const auto& p : c.phases)
            phases << QString("%1: %2 / %3")
                          .arg(QString::fromStdString(p.name))
                          .arg(std::llround(p.meanTrials))
                          .arg(std::llround(p.meanSteps));
        return phases.join("  ");
    }
    case 12:
        return c.successesWithoutTopLevel ? tr("%1/%2 (%3 need it)")
                                                .arg(*c.successesWithoutTopLevel)
                                                .arg(c.experiments)
                                                .arg(c.successesNeedingTopLevel.value_or(0))
                                          : QStringLiteral("—");
    case 13:
        return QString::fromStdString(hbac::controlsSummary(c));
    }
    return {};
}

QVariant SweepTableModel::data(const QModelIndex& index, int role) const
{
    if (!index.isValid() || role != Qt::DisplayRole)
        return {};
    return text(index.row(), index.column());
}

QVariant SweepTableModel::headerData(int section, Qt::Orientation orientation, int role) const
{
    if (orientation != Qt::Horizontal || section < 0 || section >= columnCount())
        return QAbstractTableModel::headerData(section, orientation, role);
    if (role == Qt::DisplayRole)
        return columns()[section];
    if (role == Qt::ToolTipRole && section == kIntervalColumn)
        return tr("95 % Wilson score interval of the success ratio (Wilson 1927)");
    if (role == Qt::ToolTipRole && section == columnCount() - 1)
        return tr("Each control on the same seeds: its successes, the seeds only ours solved : only the "
                  "control solved, and the exact two-sided McNemar p of those discordant pairs");
    return {};
}

QString SweepTableModel::csv() const
{
    auto quote = [](QString s) {
        if (s.contains(',') || s.contains('"') || s.contains('\n'))
            s = "\"" + s.replace('"', "\"\"") + "\"";
        return s;
    };
    QStringList header;
    for (const QString& c : columns())
        header << quote(c);
    QString out = header.join(',') + "\n";
    for (int r = 0; r < rowCount(); ++r) {
        QStringList row;
        for (int c = 0; c < columnCount(); ++c)
            row << quote(text(r, c));
        out += row.join(',') + "\n";
    }
    return out;
}

QString SweepTableModel::markdown() const
{
    auto cell = [](QString s) { return s.replace('|', "\\|"); };
    QStringList header, rule;
    for (const QString& c : columns()) {
        header << cell(c);
        rule << "---";
    }
    QString out = "| " + header.join(" | ") + " |\n|" + rule.join("|") + "|\n";
    for (int r = 0; r < rowCount(); ++r) {
        QStringList row;
        for (int c = 0; c < columnCount(); ++c) {
            const QString t = text(r, c);
            row << (t.isEmpty() ? QStringLiteral(" ") : cell(t));
        }
        out += "| " + row.join(" | ") + " |\n";
    }
    return out;
}
