#pragma once
// Run → Roles of the state variables: which are fast and which slow for the open preset's plant,
// from random-action data (Sec. 6, hbac/Roles.hpp), with the data they came from: the samples,
// the fit, each mode of the fitted transition matrix and each variable's share in it.

#include "hbac/Config.hpp"

#include <QDialog>

class QTableWidget;

class RolesDialog : public QDialog {
    Q_OBJECT
public:
    RolesDialog(const hbac::Config& config, quint64 seed, QWidget* parent = nullptr);
    QTableWidget* variables() const { return variables_; }
    QTableWidget* modes() const { return modes_; }

private:
    QTableWidget* variables_;
    QTableWidget* modes_;
};
