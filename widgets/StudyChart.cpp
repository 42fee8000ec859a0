#include "StudyChart.h"

#include "PlotStyle.h"

#include <nlohmann/json.hpp>
#include <qcustomplot.h>

#include <QVBoxLayout>

#include <algorithm>
#include <cmath>
#include <map>

namespace {
using json = nlohmann::json;

/// The keys of the grid whose values change tau_slow / tau_fast (by more than 20 %: the estimate of the pole's time constant moves a little with the servo rate) between two
/// cells that differ in that key alone.
std::vector<std::string> ratioKeys(const json& cells)
{
    std::vector<std::string> keys, moving;
    if (cells.empty())
        return moving;
    for (auto it = cells[0]["params"].begin(); it != cells[0]["params"].end(); ++it)
        keys.push_back(it.key());
    for (const auto& key : keys) {
        bool moves = false;
        for (std::size_t a = 0; a < cells.size() && !moves; ++a)
            for (std::size_t b = a + 1; b < cells.size() && !moves; ++b) {
                bool onlyKey = cells[a]["params"][key] != cells[b]["params"][key];
                for (const auto& other : keys)
                    if (other != key && cells[a]["params"][other] != cells[b]["params"][other])
                        onlyKey = false;
                const double ra = cells[a]["ratio"].get<double>(), rb = cells[b]["ratio"].get<double>();
                moves = onlyKey && std::abs(ra - rb) > 0.2 * std::max(ra, rb);
            }
        if (moves)
            moving.push_back(key);
    }
    return moving;
}
} // namespace

StudyChart::StudyChart(QWidget* parent)
    : QWidget(parent)
    , plot_(new QCustomPlot(this))
{
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(0, 0, 0, 0);
    layout->addWidget(plot_);
    plot_->setMinimumSize(320, 240);
}

bool StudyChart::setStudy(const json& study, QString* error)
{
    const auto fail = [error](const QString& why) {
        if (error)
            *error = why;
        return false;
    };
    if (!study.is_object() || !study.contains("cells") || !study["cells"].is_array() || !study.contains("learners")
        || !study["learners"].is_array() || study["learners"].empty())
        return fail(tr("not a study result (fields 'cells' and 'learners'; the output of hbac-cli study)"));
    const json& cells = study["cells"];
    try {
        for (const auto& c : cells) {
            if (!c.at("params").is_object())
                return fail(tr("a cell's settings ('params') are not an object"));
            if (!(c.at("ratio").get<double>() > 0.0))
                return fail(tr("a cell's ratio is not a positive number"));
        }
        learners_.clear();
        for (const auto& l : study["learners"])
            learners_ << QString::fromStdString(l.at("name").get<std::string>());
        // Panels: the cells grouped by the settings that do not change the ratio.
        const auto moving = ratioKeys(cells);
        std::map<std::string, std::vector<std::size_t>> groups;
        std::vector<std::string> order;
        for (std::size_t k = 0; k < cells.size(); ++k) {
            std::string title;
            for (auto it = cells[k]["params"].begin(); it != cells[k]["params"].end(); ++it)
                if (std::find(moving.begin(), moving.end(), it.key()) == moving.end())
                    title += (title.empty() ? "" : ", ") + it.key() + " = " + it.value().get<std::string>();
            if (!groups.count(title))
                order.push_back(title);
            groups[title].push_back(k);
        }
        plot_->clearPlottables();
        plot_->setAutoAddPlottableToLegend(false);
        plot_->plotLayout()->clear();
        // Two rows: the panels (a grid of their own: titles, success, steps) and the legend.
        auto* grid = new QCPLayoutGrid;
        plot_->plotLayout()->addElement(0, 0, grid);
        panels_.clear();
        auto* legend = new QCPLegend;
        plot_->plotLayout()->addElement(1, 0, legend);
        legend->setLayer(QStringLiteral("legend"));
        const QFont font = this->font();
        auto* margins = new QCPMarginGroup(plot_);
        double lowest = 1e300, highest = 0.0, fewest = 1e300, most = 1.0;
        for (const auto& c : cells) {
            lowest = std::min(lowest, c["ratio"].get<double>());
            highest = std::max(highest, c["ratio"].get<double>());
            for (const auto& l : c.at("learners"))
                if (!l.at("median_plant_steps_to_success").is_null()) {
                    fewest = std::min(fewest, l["median_plant_steps_to_success"].get<double>());
                    most = std::max(most, l["median_plant_steps_to_success"].get<double>());
                }
        }
        if (fewest > most)
            fewest = 1.0;
        for (std::size_t p = 0; p < order.size(); ++p) {
            panels_ << QString::fromStdString(order[p]);
            const int col = static_cast<int>(p);
            QFont bold = font;
            bold.setBold(true);
            auto* title = new QCPTextElement(plot_, panels_.back().isEmpty() ? tr("all cells") : panels_.back(), bold);
            grid->addElement(0, col, title);
            auto* top = new QCPAxisRect(plot_);
            auto* bottom = new QCPAxisRect(plot_);
            grid->addElement(1, col, top);
            grid->addElement(2, col, bottom);
            if (col == 0) {
                top->setMarginGroup(QCP::msLeft, margins);
                bottom->setMarginGroup(QCP::msLeft, margins);
            }
            for (QCPAxisRect* r : {top, bottom}) {
                QCPAxis* x = r->axis(QCPAxis::atBottom);
                x->setScaleType(QCPAxis::stLogarithmic);
                x->setTicker(QSharedPointer<QCPAxisTickerLog>(new QCPAxisTickerLog));
                x->setRange(lowest / 1.4, highest * 1.4);
            }
            top->axis(QCPAxis::atLeft)->setRange(-0.05, 1.05);
            top->axis(QCPAxis::atLeft)->setLabel(col == 0 ? tr("success ratio (frozen policy)") : QString());
            QCPAxis* steps = bottom->axis(QCPAxis::atLeft);
            steps->setScaleType(QCPAxis::stLogarithmic);
            steps->setTicker(QSharedPointer<QCPAxisTickerLog>(new QCPAxisTickerLog));
            steps->setRange(fewest / 2.0, most * 2.0);
            steps->setLabel(col == 0 ? tr("median plant steps to success") : QString());
            steps->setNumberFormat(QStringLiteral("eb"));
            steps->setNumberPrecision(0);
            bottom->axis(QCPAxis::atBottom)->setLabel(QString::fromUtf8("\u03c4 slow / \u03c4 fast"));
            std::vector<std::size_t> members = groups[order[p]];
            std::sort(members.begin(), members.end(), [&](std::size_t a, std::size_t b) {
                return cells[a]["ratio"].get<double>() < cells[b]["ratio"].get<double>();
            });
            for (int li = 0; li < learners_.size(); ++li) {
                const std::string name = learners_[li].toStdString();
                QVector<double> x, ratio, low, high, sx, sy;
                for (std::size_t k : members) {
                    const json& s = cells[k]["learners"].at(name);
                    const int n = s.at("experiments").get<int>();
                    if (n == 0)
                        continue;
                    const double r = static_cast<double>(s.at("successes").get<int>()) / n;
                    // Spread the learners a little along x so that their bars do not cover each other.
                    const double at = cells[k]["ratio"].get<double>() * std::pow(1.04, li - 0.5 * static_cast<double>(learners_.size() - 1));
                    x << at;
                    ratio << r;
                    low << r - s.at("ratio_ci95")[0].get<double>();
                    high << s.at("ratio_ci95")[1].get<double>() - r;
                    if (!s.at("median_plant_steps_to_success").is_null()) {
                        sx << at;
                        sy << s["median_plant_steps_to_success"].get<double>();
                    }
                }
                const QPen pen(seriesColor(li), 2);
                QCPGraph* g = plot_->addGraph(top->axis(QCPAxis::atBottom), top->axis(QCPAxis::atLeft));
                g->setData(x, ratio, true);
                g->setPen(pen);
                g->setScatterStyle(QCPScatterStyle(QCPScatterStyle::ssCircle, 6));
                g->setName(learners_[li]);
                auto* bars = new QCPErrorBars(top->axis(QCPAxis::atBottom), top->axis(QCPAxis::atLeft));
                bars->setDataPlottable(g);
                bars->setData(low, high);
                bars->setPen(QPen(seriesColor(li), 1));
                bars->removeFromLegend();
                QCPGraph* gs = plot_->addGraph(bottom->axis(QCPAxis::atBottom), bottom->axis(QCPAxis::atLeft));
                gs->setData(sx, sy, true);
                gs->setPen(pen);
                gs->setScatterStyle(QCPScatterStyle(QCPScatterStyle::ssCircle, 6));
                gs->removeFromLegend();
                if (p == 0)
                    legend->addItem(new QCPPlottableLegendItem(legend, g));
            }
        }
        // The legend below the panels, in as many columns as fit.
        legend->setFillOrder(QCPLayoutGrid::foColumnsFirst);
        legend->setBorderPen(Qt::NoPen);
        legend->setWrap(static_cast<int>(learners_.size() + 1) / 2);
        plot_->plotLayout()->setRowStretchFactor(1, 0.001);
        grid->setRowStretchFactor(0, 0.001);
        plot_->setBackground(Qt::white);
        plot_->replot();
    } catch (const json::exception& e) {
        return fail(tr("not a study result: %1").arg(QString::fromUtf8(e.what())));
    }
    return true;
}
