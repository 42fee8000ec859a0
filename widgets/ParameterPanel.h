#pragma once
// Editors for the parameters a user changes while a run goes on: units, ranges and tooltips come
// from the parameter table of the core (each tooltip says what the key does, with its equation).
// An edit is emitted as text for the core to validate; keys that apply only on reset say so.

#include <nlohmann/json_fwd.hpp>

#include <QMap>
#include <QString>
#include <QStringList>
#include <QWidget>

class QAbstractSpinBox;
class QFormLayout;

class ParameterPanel : public QWidget {
    Q_OBJECT
public:
    explicit ParameterPanel(QWidget* parent = nullptr);

    /// Rebuilds the editors for these keys with values from a configuration (as nested JSON).
    void setKeys(const QStringList& keys, const nlohmann::json& config);
    /// Updates the shown values without emitting edits.
    void setValues(const nlohmann::json& config);
    QAbstractSpinBox* editor(const QString& key) const { return editors_.value(key); }
    QStringList keys() const { return editors_.keys(); }

signals:
    void edited(const QString& key, const QString& value);

private:
    QFormLayout* form_;
    QMap<QString, QAbstractSpinBox*> editors_;
};
