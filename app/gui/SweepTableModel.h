#pragma once
// The Experiments panel's table: a row per grid cell of each sweep shown (hbac::SweepReport),
// with the columns of the paper's Tables 1 and 2 and ours beside the paper's. The CSV and
// Markdown exports are written from this model, not from a view.

#include "hbac/SweepReport.hpp"

#include <QAbstractTableModel>
#include <QStringList>

#include <vector>

class SweepTableModel : public QAbstractTableModel {
    Q_OBJECT
public:
    /// What a row shows besides its report: the experiment's name and the paper's figures.
    struct Source {
        QString experiment, paperSr, paperN, paperM;
    };

    explicit SweepTableModel(QObject* parent = nullptr);

    static const QStringList& columns();
    /// The column of the success ratio's interval, explained in its header's tooltip.
    static constexpr int kIntervalColumn = 3;

    void clear();
    /// Appends a row for each row of `report`.
    void add(const Source& source, const hbac::SweepReport& report);

    int rowCount(const QModelIndex& parent = {}) const override;
    int columnCount(const QModelIndex& parent = {}) const override;
    QVariant data(const QModelIndex& index, int role = Qt::DisplayRole) const override;
    QVariant headerData(int section, Qt::Orientation orientation, int role = Qt::DisplayRole) const override;

    /// The text of a cell, as shown.
    QString text(int row, int column) const;
    /// The table as CSV (a header of the columns, then one line per row) or as Markdown.
    QString csv() const;
    QString markdown() const;

private:
    struct Row {
        Source source;
        hbac::SweepReportRow report;
    };
    std::vector<Row> rows_;
};
