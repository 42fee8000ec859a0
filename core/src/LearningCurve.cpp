#include "hbac/LearningCurve.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hbac {

double quantile(std::vector<double>& values, double q)
{
    if (values.empty())
        return std::numeric_limits<double>::quiet_NaN();
    std::sort(values.begin(), values.end());
    const double h = (static_cast<double>(values.size()) - 1.0) * std::clamp(q, 0.0, 1.0);
    const auto lo = static_cast<std::size_t>(std::floor(h));
    const std::size_t hi = std::min(lo + 1, values.size() - 1);
    return values[lo] + (h - static_cast<double>(lo)) * (values[hi] - values[lo]);
}

int binFor(std::size_t longestRun, std::size_t points)
{
    if (points == 0 || longestRun <= points)
        return 1;
    return static_cast<int>((longestRun + points - 1) / points);
}

CurveBand learningCurve(const std::vector<std::vector<double>>& runs, int bin)
{
    CurveBand band;
    band.bin = std::max(1, bin);
    const auto b = static_cast<std::size_t>(band.bin);
    std::size_t longest = 0;
    for (const auto& r : runs)
        if (!r.empty()) {
            ++band.runs;
            longest = std::max(longest, r.size());
        }
    const std::size_t bins = (longest + b - 1) / b;
    band.trial.reserve(bins);
    band.median.reserve(bins);
    band.lower.reserve(bins);
    band.upper.reserve(bins);
    std::vector<double> at;
    at.reserve(band.runs);
    for (std::size_t k = 0; k < bins; ++k) {
        const std::size_t first = k * b, end = std::min(first + b, longest);
        at.clear();
        for (const auto& r : runs) {
            if (r.empty())
                continue;
            double sum = 0.0;
            for (std::size_t t = first; t < end; ++t)
                sum += t < r.size() ? r[t] : r.back();
            at.push_back(sum / static_cast<double>(end - first));
        }
        band.trial.push_back(0.5 * static_cast<double>(first + 1 + end));
        band.lower.push_back(quantile(at, 0.25));
        band.median.push_back(quantile(at, 0.5));
        band.upper.push_back(quantile(at, 0.75));
    }
    return band;
}

} // namespace hbac
