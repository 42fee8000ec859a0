#include "hbac/SweepReport.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <locale>
#include <sstream>
#include <stdexcept>

namespace hbac {

std::string SweepReportRow::cellText() const
{
    std::string text;
    for (const auto& [key, value] : params)
        text += (text.empty() ? "" : " ") + key + "=" + value;
    return text;
}

namespace {

const nlohmann::json& field(const nlohmann::json& j, const std::string& key, const std::string& where)
{
    if (!j.is_object() || !j.contains(key))
        throw std::runtime_error("sweep result: " + where + " has no \"" + key + "\"");
    return j[key];
}

std::optional<double> maybe(const nlohmann::json& j, const char* key, const std::string& where)
{
    const nlohmann::json& v = field(j, key, where);
    if (v.is_null())
        return std::nullopt;
    if (!v.is_number())
        throw std::runtime_error("sweep result: " + where + "." + key + " is not a number");
    return v.get<double>();
}

SweepReportRow row(const nlohmann::json& cell, const std::string& where, const nlohmann::json& order)
{
    SweepReportRow r;
    if (cell.contains("params"))
        for (auto it = cell["params"].begin(); it != cell["params"].end(); ++it)
            r.params.emplace_back(it.key(), it.value().is_string() ? it.value().get<std::string>() : it.value().dump());
    r.experiments = field(cell, "experiments", where).get<int>();
    r.successes = field(cell, "successes", where).get<int>();
    if (cell.contains("diverged"))
        r.diverged = field(cell, "diverged", where).get<int>();
    const nlohmann::json& ci = field(cell, "successes_ci95", where);
    if (!ci.is_array() || ci.size() != 2)
        throw std::runtime_error("sweep result: " + where + ".successes_ci95 is not [low, high]");
    r.ciLow = ci[0].get<double>();
    r.ciHigh = ci[1].get<double>();
    r.meanTrials = maybe(cell, "mean_trials_to_success", where);
    r.sdTrials = maybe(cell, "sd_trials_to_success", where);
    r.medianTrials = maybe(cell, "median_trials_to_success", where);
    r.meanSteps = maybe(cell, "mean_steps_to_success", where);
    r.sdSteps = maybe(cell, "sd_steps_to_success", where);
    r.medianSteps = maybe(cell, "median_steps_to_success", where);
    if (cell.contains("phases"))
        for (const auto& p : cell["phases"])
            r.phases.push_back({field(p, "name", where + ".phases").get<std::string>(),
                                field(p, "mean_trials", where + ".phases").get<double>(),
                                field(p, "mean_steps", where + ".phases").get<double>()});
    if (cell.contains("successes_without_top_level")) {
        r.successesWithoutTopLevel = cell["successes_without_top_level"].get<int>();
        r.successesNeedingTopLevel = field(cell, "successes_needing_top_level", where).get<int>();
    }
    if (cell.contains("paired")) {
        const nlohmann::json& all = cell["paired"];
        // In the sweep's order where it names one (the object's keys are sorted).
        std::vector<std::string> names;
        for (auto it = all.begin(); it != all.end(); ++it)
            names.push_back(it.key());
        if (order.is_array() && order.size() == names.size())
            names = order.get<std::vector<std::string>>();
        for (const std::string& name : names) {
            const nlohmann::json& c = field(all, name, where + ".paired");
            SweepReportRow::Control k;
            k.name = name;
            k.successes = field(c, "control", where + ".paired." + name).get<int>();
            k.treatmentOnly = field(c, "treatment_only", where + ".paired." + name).get<int>();
            k.controlOnly = field(c, "control_only", where + ".paired." + name).get<int>();
            k.p = field(c, "p", where + ".paired." + name).get<double>();
            k.medianDifference = maybe(c, "median_paired_steps_difference", where + ".paired." + name);
            if (c.contains("needing_top_level")) {
                const nlohmann::json& n = c["needing_top_level"];
                const std::string at = where + ".paired." + name + ".needing_top_level";
                k.needingTopLevel = SweepReportRow::Control::Needing{
                    field(n, "treatment", at).get<int>(), field(n, "control", at).get<int>(),
                    field(n, "treatment_only", at).get<int>(), field(n, "control_only", at).get<int>(),
                    field(n, "p", at).get<double>()};
            }
            r.controls.push_back(k);
        }
    }
    return r;
}

} // namespace

std::string groupedNumber(double v, int digits)
{
    std::ostringstream o;
    o << std::fixed << std::setprecision(digits) << std::abs(v);
    const std::string s = o.str();
    const std::size_t whole = std::min(s.find('.'), s.size());
    std::string out = v < 0 && std::stod(s) != 0.0 ? "\u2212" : "";
    for (std::size_t k = 0; k < s.size(); ++k) {
        if (k > 0 && k < whole && (whole - k) % 3 == 0)
            out += ',';
        out += s[k];
    }
    return out;
}

std::string formatP(double p)
{
    if (p < 0.001)
        return "p < 0.001";
    std::ostringstream os;
    os.imbue(std::locale::classic());
    os << "p = " << std::setprecision(3) << p;
    return os.str();
}

std::string controlsSummary(const SweepReportRow& row)
{
    if (row.controls.empty())
        return "—";
    std::ostringstream out;
    out.imbue(std::locale::classic());
    for (std::size_t k = 0; k < row.controls.size(); ++k) {
        const auto& c = row.controls[k];
        out << (k ? "; " : "") << c.name << " " << c.successes << "/" << row.experiments << " (" << c.treatmentOnly
            << " : " << c.controlOnly << ", " << formatP(c.p) << ")";
    }
    return out.str();
}

namespace {
std::string whole(double v)
{
    std::ostringstream os;
    os.imbue(std::locale::classic());
    os << static_cast<long long>(std::llround(v));
    return os.str();
}

std::string meanMedian(const std::optional<double>& mean, const std::optional<double>& median)
{
    return mean ? whole(*mean) + " (" + whole(median.value_or(*mean)) + ")" : std::string("—");
}
} // namespace

std::string successRatio(int successes, int experiments, double lo, double hi)
{
    return std::to_string(successes) + "/" + std::to_string(experiments) + " (" + whole(100.0 * lo) + "\u2013"
        + whole(100.0 * hi) + " %)";
}

std::string sweepMarkdown(const nlohmann::json& sweep)
{
    const SweepReport report = sweepReport(sweep);
    const bool grid = !report.rows.empty() && !report.rows.front().params.empty();
    std::vector<std::string> controls;
    if (!report.rows.empty())
        for (const auto& c : report.rows.front().controls)
            controls.push_back(c.name);
    std::ostringstream out;
    out.imbue(std::locale::classic());
    out << "|" << (grid ? " cell |" : "") << " SR (95 % CI) | N_ave (median) | M_ave (median) |";
    for (const std::string& name : controls)
        out << " `" << name << "`: SR, ours only : its only, p, median Δ steps |";
    out << "\n|";
    for (std::size_t k = 0; k < (grid ? 4 : 3) + controls.size(); ++k)
        out << "---|";
    out << "\n";
    for (const SweepReportRow& r : report.rows) {
        out << "|";
        if (grid)
            out << " " << r.cellText() << " |";
        out << " " << successRatio(r.successes, r.experiments, r.ciLow, r.ciHigh)
            << (r.diverged > 0 ? ", " + std::to_string(r.diverged) + " diverged" : "") << " | "
            << meanMedian(r.meanTrials, r.medianTrials) << " | "
            << meanMedian(r.meanSteps, r.medianSteps) << " |";
        for (const auto& c : r.controls) {
            out << " " << c.successes << "/" << r.experiments << ", " << c.treatmentOnly << " : " << c.controlOnly
                << ", " << formatP(c.p) << ", ";
            if (c.medianDifference)
                out << (*c.medianDifference > 0 ? "+" : "") << whole(*c.medianDifference);
            else
                out << "—";
            if (const auto& n = c.needingTopLevel)
                out << "; needing the top level " << n->treatment << " against " << n->control << " ("
                    << n->treatmentOnly << " : " << n->controlOnly << ", " << formatP(n->p) << ")";
            out << " |";
        }
        out << "\n";
    }
    return out.str();
}

SweepReport sweepReport(const nlohmann::json& sweep)
{
    SweepReport report;
    try {
        if (sweep.contains("cells")) {
            const auto& cells = sweep["cells"];
            for (std::size_t c = 0; c < cells.size(); ++c)
                report.rows.push_back(row(cells[c], "cells[" + std::to_string(c) + "]", sweep.value("controls", nlohmann::json())));
        } else {
            report.rows.push_back(row(sweep, "the sweep", sweep.value("controls", nlohmann::json())));
        }
    } catch (const nlohmann::json::exception& e) {
        throw std::runtime_error(std::string("sweep result: ") + e.what());
    }
    report.cancelled = sweep.value("cancelled", false);
    return report;
}

} // namespace hbac
