#include "hbac/Statistics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace hbac {

Interval wilsonInterval(int successes, int n, double z)
{
    if (n < 0 || successes < 0 || successes > n)
        throw std::invalid_argument("wilsonInterval: expected 0 <= successes <= n");
    if (!std::isfinite(z) || z < 0.0)
        throw std::invalid_argument("wilsonInterval: expected a finite z >= 0");
    if (n == 0)
        return {0.0, 1.0};
    const double size = static_cast<double>(n);
    const double p = static_cast<double>(successes) / size;
    const double z2 = z * z;
    const double denominator = 1.0 + z2 / size;
    const double centre = (p + z2 / (2.0 * size)) / denominator;
    const double half = z / denominator * std::sqrt(p * (1.0 - p) / size + z2 / (4.0 * size * size));
    Interval out{std::max(0.0, centre - half), std::min(1.0, centre + half)};
    // At 0/n and n/n one bound is exactly 0 or 1; rounding would leave it a few ulps off.
    if (successes == 0)
        out.lo = 0.0;
    if (successes == n)
        out.hi = 1.0;
    return out;
}

double mcnemarExactP(int b, int c)
{
    if (b < 0 || c < 0)
        throw std::invalid_argument("mcnemarExactP: expected counts >= 0");
    const int n = b + c;
    const int k = std::min(b, c);
    if (n == 0 || 2 * k == n)
        return 1.0;
    // P(X <= k) = sum_{i <= k} C(n, i) / 2^n, each term from its logarithm (no overflow for any
    // n an int holds); the terms grow with i up to k < n / 2, so the sum adds the largest last.
    const double logHalfN = static_cast<double>(n) * std::log(0.5);
    const double logNFact = std::lgamma(static_cast<double>(n) + 1.0);
    double tail = 0.0;
    for (int i = 0; i <= k; ++i)
        tail += std::exp(logNFact - std::lgamma(i + 1.0) - std::lgamma(static_cast<double>(n - i) + 1.0) + logHalfN);
    return std::min(1.0, 2.0 * tail);
}

double median(std::vector<double> values)
{
    if (values.empty())
        return std::numeric_limits<double>::quiet_NaN();
    std::sort(values.begin(), values.end());
    const std::size_t mid = values.size() / 2;
    return values.size() % 2 == 1 ? values[mid] : (values[mid - 1] + values[mid]) / 2.0;
}

double sampleSd(const std::vector<double>& values)
{
    if (values.size() < 2)
        return std::numeric_limits<double>::quiet_NaN();
    // Two passes: the mean first, then the squared deviations from it (no cancellation).
    double mean = 0.0;
    for (double v : values)
        mean += v;
    mean /= static_cast<double>(values.size());
    double squares = 0.0;
    for (double v : values)
        squares += (v - mean) * (v - mean);
    return std::sqrt(squares / static_cast<double>(values.size() - 1));
}

} // namespace hbac
