#include "hbac/Records.hpp"

#include "hbac/Fields.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace hbac {

namespace {
constexpr double kDeg = 3.14159265358979323846 / 180.0;
} // namespace

CartPoleState randomStart(const StartParams& p, Rng& rng)
{
    CartPoleState s;
    s.x = rng.uniform(-p.x, p.x);
    s.x_dot = rng.uniform(-p.x_dot, p.x_dot);
    s.theta = rng.uniform(-p.theta_deg, p.theta_deg) * kDeg;
    s.theta_dot = rng.uniform(-p.theta_dot, p.theta_dot);
    return s;
}

const char* nonFiniteState(const CartPoleState& s)
{
    if (!std::isfinite(s.x))
        return "plant state x";
    if (!std::isfinite(s.x_dot))
        return "plant state x_dot";
    if (!std::isfinite(s.theta))
        return "plant state theta";
    if (!std::isfinite(s.theta_dot))
        return "plant state theta_dot";
    return nullptr;
}

std::string ExperimentResult::endedBy() const
{
    if (diverged)
        return "diverged";
    if (success)
        return "success";
    return phases.empty() ? std::string() : phases.back().endedBy;
}

void scaleState(const InputScaling& k, const CartPoleState& s, GaussianNet::Vector& out)
{
    out(0) = s.x / k.x;
    out(1) = s.x_dot / k.x_dot;
    out(2) = s.theta / (k.theta_deg * kDeg);
    out(3) = s.theta_dot / k.theta_dot;
}

namespace {
std::string number(double v)
{
    if (std::isnan(v))
        return "";
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.9g", v);
    return buf;
}

bool hasDiversity(const ExperimentResult& r)
{
    return r.plans > 1 && r.trialDiversity.size() == r.trialSteps.size();
}

std::string metricsHeader(const ExperimentResult& r, const char* trialColumns)
{
    std::string h = std::string("phase,") + trialColumns + ",steps";
    for (int i = 0; i < r.plans; ++i)
        h += ",delta_" + std::to_string(i + 1);
    if (hasDiversity(r))
        h += ",diversity";
    return h + "\n";
}

std::string phaseName(const ExperimentResult& r, std::size_t t)
{
    const auto k = static_cast<std::size_t>(t < r.trialPhase.size() ? r.trialPhase[t] : 0);
    return k < r.phases.size() ? r.phases[k].name : "learning";
}
} // namespace

std::string metricsCsv(const ExperimentResult& r)
{
    std::string out = metricsHeader(r, "trial");
    int inPhase = 0;
    for (std::size_t t = 0; t < r.trialSteps.size(); ++t) {
        inPhase = (t > 0 && r.trialPhase[t] == r.trialPhase[t - 1]) ? inPhase + 1 : 1;
        out += phaseName(r, t) + "," + std::to_string(inPhase) + "," + std::to_string(r.trialSteps[t]);
        for (int i = 0; i < r.plans; ++i)
            out.append(",").append(number(r.trialDelta[t * static_cast<std::size_t>(r.plans) + static_cast<std::size_t>(i)]));
        if (hasDiversity(r))
            out.append(",").append(number(r.trialDiversity[t]));
        out += "\n";
    }
    return out;
}

std::string binnedMetricsCsv(const ExperimentResult& r, int bin)
{
    std::string out = metricsHeader(r, "first_trial,last_trial");
    const std::size_t n = r.trialSteps.size();
    std::size_t t = 0;
    while (t < n) {
        // One phase at a time, in bins of `bin` trials.
        std::size_t end = t;
        while (end < n && r.trialPhase[end] == r.trialPhase[t])
            ++end;
        for (std::size_t b = t; b < end; b += static_cast<std::size_t>(bin)) {
            const std::size_t e = std::min(end, b + static_cast<std::size_t>(bin));
            double steps = 0.0, diversity = 0.0;
            int diversityCount = 0;
            std::vector<double> sum(static_cast<std::size_t>(r.plans), 0.0);
            std::vector<int> cnt(static_cast<std::size_t>(r.plans), 0);
            for (std::size_t k = b; k < e; ++k) {
                steps += r.trialSteps[k];
                if (hasDiversity(r) && !std::isnan(r.trialDiversity[k])) {
                    diversity += r.trialDiversity[k];
                    ++diversityCount;
                }
                for (int i = 0; i < r.plans; ++i) {
                    const double d = r.trialDelta[k * static_cast<std::size_t>(r.plans) + static_cast<std::size_t>(i)];
                    if (!std::isnan(d)) {
                        sum[static_cast<std::size_t>(i)] += d;
                        ++cnt[static_cast<std::size_t>(i)];
                    }
                }
            }
            out += phaseName(r, b) + "," + std::to_string(b - t + 1) + "," + std::to_string(e - t) + ","
                + number(steps / static_cast<double>(e - b));
            for (int i = 0; i < r.plans; ++i) {
                const auto ii = static_cast<std::size_t>(i);
                out.append(",").append(number(cnt[ii] ? sum[ii] / cnt[ii] : std::nan("")));
            }
            if (hasDiversity(r))
                out.append(",").append(number(diversityCount ? diversity / diversityCount : std::nan("")));
            out += "\n";
        }
        t = end;
    }
    return out;
}

nlohmann::json resultToJson(const ExperimentResult& r, const std::string& preset, double wallSeconds)
{
    using nlohmann::json;
    json j;
    j["preset"] = preset;
    j["seed"] = r.seed;
    j["success"] = r.success;
    j["ended_by"] = r.endedBy();
    if (r.diverged)
        j["diverged"] = {{"what", r.diverged->what}, {"step", r.diverged->step}};
    j["trials"] = r.trials;
    j["steps"] = r.steps;
    j["trials_to_success"] = r.trialsToSuccess ? json(*r.trialsToSuccess) : json(nullptr);
    j["steps_to_success"] = r.stepsToSuccess ? json(*r.stepsToSuccess) : json(nullptr);
    j["model_training_steps"] = r.modelTrainingSteps;
    j["model_error"] = r.modelError;
    json phases = json::array();
    for (const auto& p : r.phases) {
        json pj = {{"name", p.name},   {"trials", p.trials}, {"steps", p.steps},
                   {"success", p.success}, {"level", p.level + 1}, {"kind", nameOf(p.kind)},
                   {"ended_by", p.endedBy}};
        if (p.kind == PhaseKind::Model && p.modelError >= 0.0)
            pj["model_error"] = p.modelError;
        if (!std::isnan(p.diversity))
            pj["diversity"] = p.diversity;
        phases.push_back(pj);
    }
    j["phases"] = phases;
    j["wall_seconds"] = wallSeconds;
    return j;
}

void to_json(nlohmann::json& j, const Phase& p)
{
    j = fields::toJson(p);
}

void from_json(const nlohmann::json& j, Phase& p)
{
    fields::fromJson(j, p);
}

} // namespace hbac
