#include "ParameterPanel.h"

#include "hbac/Config.hpp"

#include <nlohmann/json.hpp>

#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QLabel>
#include <QSpinBox>

#include <cmath>

namespace {
const nlohmann::json* lookup(const nlohmann::json& j, const std::string& key)
{
    const nlohmann::json* node = &j;
    std::size_t start = 0;
    while (true) {
        const auto dot = key.find('.', start);
        const std::string part = key.substr(start, dot == std::string::npos ? dot : dot - start);
        if (!node->is_object() || !node->contains(part))
            return nullptr;
        node = &(*node)[part];
        if (dot == std::string::npos)
            return node;
        start = dot + 1;
    }
}
} // namespace

ParameterPanel::ParameterPanel(QWidget* parent)
    : QWidget(parent)
{
    form_ = new QFormLayout(this);
    form_->setFieldGrowthPolicy(QFormLayout::AllNonFixedFieldsGrow);
}

void ParameterPanel::setKeys(const QStringList& keys, const nlohmann::json& config)
{
    while (form_->rowCount() > 0)
        form_->removeRow(0);
    editors_.clear();
    for (const QString& key : keys) {
        const hbac::ParamInfo* info = hbac::findParameter(key.toStdString());
        if (!info)
            continue;
        QString tip = QString::fromStdString(info->doc) + "\n\nkey: " + key;
        const bool live = hbac::appliesLive(info->key);
        if (!live)
            tip += tr("\nThis edit applies when the run is reset.");
        QAbstractSpinBox* box = nullptr;
        if (info->type == hbac::ParamInfo::Type::Integer) {
            auto* s = new QSpinBox(this);
            s->setRange(static_cast<int>(std::max(info->min, -2e9)), static_cast<int>(std::min(info->max, 2e9)));
            connect(s, &QSpinBox::editingFinished, this, [this, key, s] {
                emit edited(key, QString::number(s->value()));
            });
            box = s;
        } else if (info->type == hbac::ParamInfo::Type::Real) {
            auto* d = new QDoubleSpinBox(this);
            d->setDecimals(info->max <= 1.0 ? 4 : 3);
            d->setRange(info->min, info->max);
            d->setSingleStep(info->max <= 1.0 ? 0.01 : (info->max <= 100 ? 0.1 : 1.0));
            d->setKeyboardTracking(false);
            connect(d, &QDoubleSpinBox::valueChanged, this, [this, key](double v) {
                emit edited(key, QString::number(v, 'g', 12));
            });
            box = d;
        } else {
            continue;
        }
        box->setObjectName(key);
        box->setToolTip(tip);
        QString label = key;
        if (!info->unit.empty())
            label += QString(" [%1]").arg(QString::fromStdString(info->unit));
        if (!live)
            label += tr(" (on reset)");
        auto* l = new QLabel(label, this);
        l->setToolTip(tip);
        form_->addRow(l, box);
        editors_.insert(key, box);
    }
    setValues(config);
}

void ParameterPanel::setValues(const nlohmann::json& config)
{
    for (auto it = editors_.begin(); it != editors_.end(); ++it) {
        const nlohmann::json* v = lookup(config, it.key().toStdString());
        if (!v || !v->is_number())
            continue;
        const QSignalBlocker block(it.value());
        if (auto* s = qobject_cast<QSpinBox*>(it.value()))
            s->setValue(v->get<int>());
        else if (auto* d = qobject_cast<QDoubleSpinBox*>(it.value()))
            d->setValue(v->get<double>());
    }
}
