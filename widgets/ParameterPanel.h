#pragma once
// The Parameters dock: a form over the parameter table of the core. Keys are grouped (plant, each
// level, Response Induction, phases, experiment) under human labels, with the key, its range and
// the equation it belongs to in the tooltip. A typed value is applied exactly as typed or refused
// inline, with the reason and the range, the value in force kept; values that differ from the
// preset as opened are marked and can be reverted one by one or all at once; edits can be undone
// and redone. Whether an edit applies at the next step or on reset comes from ParamInfo::live.

#include <nlohmann/json.hpp>

#include <QMap>
#include <QString>
#include <QStringList>
#include <QWidget>

class QLabel;
class QLineEdit;
class QPushButton;
class QToolButton;
class QUndoStack;
class QVBoxLayout;

class ParameterPanel : public QWidget {
    Q_OBJECT
public:
    explicit ParameterPanel(QWidget* parent = nullptr);

    /// Rebuilds the form for these keys. `config` holds the values in force and `preset` the
    /// values of the preset as opened (what "modified" and "revert" refer to); both are nested
    /// JSON as configToJson writes it. The undo history starts afresh.
    void setKeys(const QStringList& keys, const nlohmann::json& config, const nlohmann::json& preset);
    /// Shows the values in force without emitting edits (after an edit was applied or refused
    /// elsewhere, or the run was reset), and updates the modified marks.
    void setValues(const nlohmann::json& config);
    /// Shows an error under a key's field (empty: clears it).
    void setError(const QString& key, const QString& message);

    /// Types `text` into a key's field as a user would and presses Enter: applied or refused.
    /// Returns false when it was refused (the reason is then error(key)).
    bool enter(const QString& key, const QString& text);
    void revert(const QString& key);
    void revertAll();

    QLineEdit* editor(const QString& key) const;
    QStringList keys() const { return rows_.keys(); }
    QString error(const QString& key) const;
    bool isModified(const QString& key) const;
    /// The human label of a key ("Discount γ"), without its unit.
    static QString label(const QString& key);
    /// A number as the form shows it: as many significant digits as it needs, never rounded.
    static QString formatValue(const nlohmann::json& value);
    QUndoStack* undoStack() const { return undo_; }

signals:
    void edited(const QString& key, const QString& value);

private:
    struct Row {
        QLabel* label = nullptr;
        QLineEdit* edit = nullptr;
        QLabel* error = nullptr;
        QToolButton* revert = nullptr;
        QString shown;  ///< the value in force, as shown
        QString preset; ///< the preset's value
        QString range;  ///< "a number in [0, 10]"
    };
    /// Validates `text` for `key` against the values in force; the error message, or empty.
    QString check(const QString& key, const QString& text) const;
    void commit(const QString& key);
    void apply(const QString& key, const QString& value); // shows and emits (from the undo stack)
    void updateMark(const QString& key);

    QVBoxLayout* groups_;
    QPushButton* revertAll_;
    QMap<QString, Row> rows_;
    nlohmann::json config_ = nlohmann::json::object();
    QUndoStack* undo_;
    friend class ParameterEdit;
};
