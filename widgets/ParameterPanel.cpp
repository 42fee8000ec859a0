#include "ParameterPanel.h"

#include "hbac/Config.hpp"

#include <QGridLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QToolButton>
#include <QUndoStack>
#include <QVBoxLayout>

#include <cmath>

namespace {
const nlohmann::json* lookup(const nlohmann::json& j, const std::string& key)
{
    const nlohmann::json::json_pointer ptr(hbac::parameterPointer(hbac::canonicalKey(key)));
    return j.contains(ptr) ? &j.at(ptr) : nullptr;
}

/// The table's spelling of a key (an alias such as bac.noise is levels[0].noise).
QString canonical(const QString& key)
{
    return QString::fromStdString(hbac::canonicalKey(key.toStdString()));
}

int levelsOf(const nlohmann::json& config)
{
    const nlohmann::json* v = lookup(config, "hierarchy.levels");
    return v && v->is_number_integer() ? v->get<int>() : 1;
}

/// The level (0-based) of a key levels[i].*, or -1.
int levelOf(const QString& key)
{
    return hbac::levelOfKey(key.toStdString());
}

/// The group a key is shown in, and the order of the groups.
QString groupOf(const QString& key, int levels)
{
    if (key.startsWith("plant."))
        return ParameterPanel::tr("Plant");
    if (const int i = levelOf(key); i >= 0) {
        if (levels <= 1)
            return ParameterPanel::tr("BAC");
        if (i == 0)
            return ParameterPanel::tr("Low level (level 1)");
        if (i == levels - 1)
            return levels == 2 ? ParameterPanel::tr("High level (level 2)") : ParameterPanel::tr("Top level (level %1)").arg(i + 1);
        return ParameterPanel::tr("Level %1").arg(i + 1);
    }
    if (key.startsWith("ri."))
        return ParameterPanel::tr("Response Induction");
    if (key.startsWith("phases.") || key.startsWith("hierarchy."))
        return ParameterPanel::tr("Phases and hierarchy");
    return ParameterPanel::tr("Experiment");
}

/// Plant, the levels from the bottom up, Response Induction, phases and hierarchy, the rest.
int groupRank(const QString& key)
{
    if (key.startsWith("plant."))
        return 0;
    if (const int i = levelOf(key); i >= 0)
        return 1 + i;
    if (key.startsWith("ri."))
        return 1 + hbac::kMaxLevels;
    if (key.startsWith("hierarchy.") || key.startsWith("phases."))
        return 2 + hbac::kMaxLevels;
    return 3 + hbac::kMaxLevels;
}

double numberOf(const QString& text, bool* ok)
{
    return text.toDouble(ok);
}
} // namespace

/// One edit of one key, undoable.
class ParameterEdit : public QUndoCommand {
public:
    ParameterEdit(ParameterPanel* panel, QString key, QString before, QString after)
        : panel_(panel)
        , key_(std::move(key))
        , before_(std::move(before))
        , after_(std::move(after))
    {
        setText(ParameterPanel::tr("%1: %2 → %3").arg(ParameterPanel::label(key_), before_, after_));
    }
    void redo() override { panel_->apply(key_, after_); }
    void undo() override { panel_->apply(key_, before_); }

private:
    ParameterPanel* panel_;
    QString key_, before_, after_;
};

ParameterPanel::ParameterPanel(QWidget* parent)
    : QWidget(parent)
    , undo_(new QUndoStack(this))
{
    auto* v = new QVBoxLayout(this);
    auto* bar = new QHBoxLayout;
    revertAll_ = new QPushButton(tr("Revert all"), this);
    revertAll_->setObjectName("revertAll");
    revertAll_->setToolTip(tr("Set every value back to the preset's"));
    connect(revertAll_, &QPushButton::clicked, this, &ParameterPanel::revertAll);
    // Undo and redo: a button each, enabled while the stack has something to undo (redo).
    auto stackButton = [this](const char* name, const QString& text, const QString& tip,
                              void (QUndoStack::*act)(), void (QUndoStack::*can)(bool)) {
        auto* b = new QToolButton(this);
        b->setObjectName(name);
        b->setText(text);
        b->setToolTip(tip);
        b->setEnabled(false);
        connect(b, &QToolButton::clicked, undo_, act);
        connect(undo_, can, b, &QToolButton::setEnabled);
        return b;
    };
    auto* undo = stackButton("undoEdit", tr("Undo"), tr("Undo the last edit (Ctrl+Z)"), &QUndoStack::undo,
                             &QUndoStack::canUndoChanged);
    auto* redo = stackButton("redoEdit", tr("Redo"), tr("Redo the last edit undone (Ctrl+Shift+Z)"),
                             &QUndoStack::redo, &QUndoStack::canRedoChanged);
    bar->addWidget(undo);
    bar->addWidget(redo);
    bar->addStretch(1);
    bar->addWidget(revertAll_);
    v->addLayout(bar);
    groups_ = new QVBoxLayout;
    groups_->setSpacing(2);
    v->addLayout(groups_);
    v->addStretch(1);
}

QString ParameterPanel::label(const QString& key)
{
    // The table's label (hbac/ParameterTable.cpp), else words made from the key.
    if (const hbac::ParamInfo* info = hbac::findParameter(key.toStdString()); info && !info->label.empty())
        return QString::fromStdString(info->label);
    const qsizetype dot = key.indexOf(QLatin1Char('.'));
    QString words = dot < 0 ? key : key.mid(dot + 1);
    words.replace('.', ' ').replace('_', ' ');
    if (!words.isEmpty())
        words[0] = words[0].toUpper();
    return words;
}

QString ParameterPanel::formatValue(const nlohmann::json& value)
{
    if (value.is_number_integer())
        return QString::number(value.get<long long>());
    if (!value.is_number())
        return value.is_string() ? QString::fromStdString(value.get<std::string>()) : QString();
    const double v = value.get<double>();
    if (std::isfinite(v) && v == std::floor(v) && std::abs(v) < 1e15)
        return QString::number(static_cast<long long>(v)); // 50, not 5e+01
    // The shortest text that reads back as the same double (scientific below 1e-4: 1e-06).
    for (int digits = 1; digits <= 17; ++digits) {
        const QString text = QString::number(v, 'g', digits);
        if (text.toDouble() == v)
            return text;
    }
    return QString::number(v, 'g', 17);
}

void ParameterPanel::setKeys(const QStringList& keys, const nlohmann::json& config, const nlohmann::json& preset)
{
    undo_->clear();
    while (QLayoutItem* item = groups_->takeAt(0)) {
        delete item->widget();
        delete item;
    }
    rows_.clear();
    config_ = config;
    const int levels = levelsOf(config);
    QStringList ordered;
    for (const QString& k : keys)
        ordered << canonical(k);
    std::stable_sort(ordered.begin(), ordered.end(),
                     [](const QString& a, const QString& b) { return groupRank(a) < groupRank(b); });
    QGroupBox* box = nullptr;
    QGridLayout* grid = nullptr;
    QString current;
    for (const QString& key : ordered) {
        const hbac::ParamInfo* info = hbac::findParameter(key.toStdString());
        if (!info || (info->type != hbac::ParamInfo::Type::Real && info->type != hbac::ParamInfo::Type::Integer))
            continue;
        const QString group = groupOf(key, levels);
        if (group != current || !box) {
            current = group;
            box = new QGroupBox(group, this);
            grid = new QGridLayout(box);
            // Compact rows, the labels given the room (so that they do not wrap): a small
            // screen's dock shows six fields or more.
            grid->setContentsMargins(6, 2, 6, 2);
            grid->setVerticalSpacing(2);
            grid->setColumnStretch(0, 3);
            grid->setColumnStretch(1, 2);
            groups_->addWidget(box);
        }
        const QString unit = QString::fromStdString(info->unit);
        const QString range = tr("%1 in [%2, %3]%4")
                                  .arg(info->type == hbac::ParamInfo::Type::Integer ? tr("an integer") : tr("a number"))
                                  .arg(formatValue(info->min), formatValue(info->max))
                                  .arg(unit.isEmpty() ? QString() : " " + unit);
        const QString alias = QString::fromStdString(hbac::legacyKey(key.toStdString()));
        const QString named = alias == key ? key : tr("%1 (formerly %2)").arg(key, alias);
        QString tip = QString::fromStdString(info->doc) + "\n\n" + tr("key: %1 · %2").arg(named, range);
        tip += info->live ? tr("\nAn edit applies at the next step of the running experiment.")
                          : tr("\nAn edit applies when the run is reset (Ctrl+R).");
        Row row;
        row.range = range;
        // The label, then the key a lesson or the command line names it by (in grey).
        QString text = label(key).toHtmlEscaped();
        if (key.endsWith(".diversity"))
            text = tr("k<sub>d</sub>, the weight of diverse responses");
        if (!unit.isEmpty())
            text += QString(" [%1]").arg(unit.toHtmlEscaped());
        if (!info->live)
            text += tr(" (on reset)");
        text += QString(" <span style='color:gray'>%1</span>").arg(key.toHtmlEscaped());
        row.label = new QLabel(text, box);
        row.label->setTextFormat(Qt::RichText);
        row.label->setObjectName("label:" + key);
        row.label->setToolTip(tip);
        row.label->setWordWrap(true);
        row.edit = new QLineEdit(box);
        row.edit->setObjectName(key);
        row.edit->setToolTip(tip);
        row.edit->setMinimumWidth(row.edit->fontMetrics().horizontalAdvance("0.000000000") + 12);
        row.revert = new QToolButton(box);
        row.revert->setObjectName("revert:" + key);
        row.revert->setText(QString::fromUtf8("↺"));
        row.error = new QLabel(box);
        row.error->setObjectName("error:" + key);
        row.error->setWordWrap(true);
        row.error->setStyleSheet("color: #c62828;");
        row.error->setVisible(false);
        const nlohmann::json* p = lookup(preset, key.toStdString());
        row.preset = p ? formatValue(*p) : QString();
        row.revert->setToolTip(tr("Back to the preset's value, %1").arg(row.preset));
        const int r = grid->rowCount();
        grid->addWidget(row.label, r, 0);
        grid->addWidget(row.edit, r, 1);
        grid->addWidget(row.revert, r, 2);
        grid->addWidget(row.error, r + 1, 0, 1, 3);
        connect(row.edit, &QLineEdit::editingFinished, this, [this, key] { commit(key); });
        connect(row.revert, &QToolButton::clicked, this, [this, key] { revert(key); });
        rows_.insert(key, row);
    }
    setValues(config);
}

void ParameterPanel::setValues(const nlohmann::json& config)
{
    config_ = config;
    for (auto it = rows_.begin(); it != rows_.end(); ++it) {
        const nlohmann::json* v = lookup(config, it.key().toStdString());
        if (!v || !v->is_number())
            continue;
        it->shown = formatValue(*v);
        if (it->edit->text() != it->shown) {
            const QSignalBlocker block(it->edit);
            it->edit->setText(it->shown);
        }
        updateMark(it.key());
    }
}

void ParameterPanel::setError(const QString& given, const QString& message)
{
    const QString key = canonical(given);
    auto it = rows_.find(key);
    if (it == rows_.end())
        return;
    it->error->setText(message);
    it->error->setVisible(!message.isEmpty());
}

QString ParameterPanel::check(const QString& key, const QString& text) const
{
    if (text.isEmpty())
        return tr("no value; %1 takes %2").arg(key, rows_.value(key).range);
    try {
        hbac::Config c = hbac::configFromJson(config_);
        hbac::setParameter(c, key.toStdString(), text.toStdString());
        hbac::validate(c);
    } catch (const std::exception& e) {
        return QString::fromUtf8(e.what());
    }
    return {};
}

void ParameterPanel::commit(const QString& key)
{
    auto it = rows_.find(key);
    if (it == rows_.end())
        return;
    const QString text = it->edit->text().trimmed();
    if (text == it->shown) {
        setError(key, {});
        return;
    }
    const QString problem = check(key, text);
    if (!problem.isEmpty()) {
        // Refused: the reason under the field, the value in force kept.
        setError(key, tr("Not applied: %1. Kept %2.").arg(problem, it->shown));
        const QSignalBlocker block(it->edit);
        it->edit->setText(it->shown);
        return;
    }
    setError(key, {});
    undo_->push(new ParameterEdit(this, key, it->shown, text));
}

bool ParameterPanel::enter(const QString& given, const QString& text)
{
    const QString key = canonical(given);
    auto it = rows_.find(key);
    if (it == rows_.end())
        return false;
    it->edit->setText(text);
    commit(key);
    return error(key).isEmpty();
}

void ParameterPanel::apply(const QString& key, const QString& value)
{
    auto it = rows_.find(key);
    if (it == rows_.end())
        return;
    {
        const QSignalBlocker block(it->edit);
        it->edit->setText(value);
    }
    it->shown = value;
    updateMark(key);
    emit edited(key, value);
}

void ParameterPanel::revert(const QString& given)
{
    const QString key = canonical(given);
    auto it = rows_.find(key);
    if (it == rows_.end() || !isModified(key))
        return;
    setError(key, {});
    undo_->push(new ParameterEdit(this, key, it->shown, it->preset));
}

void ParameterPanel::revertAll()
{
    QStringList modified;
    for (auto it = rows_.cbegin(); it != rows_.cend(); ++it)
        if (isModified(it.key()))
            modified << it.key();
    if (modified.isEmpty())
        return;
    undo_->beginMacro(tr("Revert all"));
    for (const QString& key : modified)
        revert(key);
    undo_->endMacro();
}

QLineEdit* ParameterPanel::editor(const QString& given) const
{
    const QString key = canonical(given);
    const auto it = rows_.find(key);
    return it == rows_.end() ? nullptr : it->edit;
}

QString ParameterPanel::error(const QString& given) const
{
    const QString key = canonical(given);
    const auto it = rows_.find(key);
    return it == rows_.end() ? QString() : it->error->text();
}

bool ParameterPanel::isModified(const QString& given) const
{
    const QString key = canonical(given);
    const auto it = rows_.find(key);
    if (it == rows_.end() || it->preset.isEmpty())
        return false;
    bool okA = false, okB = false;
    const double a = numberOf(it->shown, &okA), b = numberOf(it->preset, &okB);
    return okA && okB ? a != b : it->shown != it->preset;
}

void ParameterPanel::updateMark(const QString& key)
{
    auto it = rows_.find(key);
    if (it == rows_.end())
        return;
    const bool modified = isModified(key);
    QFont f = it->label->font();
    f.setBold(modified);
    it->label->setFont(f);
    QString text = it->label->text();
    const QString mark = QString::fromUtf8("● ");
    if (modified && !text.startsWith(mark))
        it->label->setText(mark + text);
    else if (!modified && text.startsWith(mark))
        it->label->setText(text.mid(mark.size()));
    it->revert->setEnabled(modified);
    it->edit->setAccessibleDescription(modified ? tr("modified from the preset's %1").arg(it->preset) : QString());
}
