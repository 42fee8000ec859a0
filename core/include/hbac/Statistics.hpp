#pragma once
// Small statistics for sweep results: the Wilson score interval of a success ratio, and the
// median and the sample standard deviation of the trials and steps to success.

#include <vector>

namespace hbac {

/// The normal quantile of a two-sided 95 % interval, Φ⁻¹(0.975).
inline constexpr double kZ95 = 1.959963984540054;

/// A closed interval [lo, hi].
struct Interval {
    double lo = 0.0;
    double hi = 1.0;
};

/// The Wilson score interval of the proportion successes / n (E. B. Wilson, "Probable inference,
/// the law of succession, and statistical inference", JASA 22:209–212, 1927): with p = s / n,
///
///     centre = (p + z²/2n) / (1 + z²/n),  half = z / (1 + z²/n) · √(p(1 − p)/n + z²/4n²),
///
/// [centre − half, centre + half], as proportions in [0, 1]. Unlike the normal ("Wald")
/// interval it stays inside [0, 1] and does not collapse to a point at 0/n or n/n; the bound at
/// 0 (no success) or 1 (all successes) is exact. n = 0 gives [0, 1], nothing being known.
/// Throws std::invalid_argument unless 0 <= successes <= n and z >= 0 is finite.
Interval wilsonInterval(int successes, int n, double z = kZ95);

/// The exact two-sided McNemar test of paired outcomes (Q. McNemar, "Note on the sampling error
/// of the difference between correlated proportions or percentages", Psychometrika 12:153–157,
/// 1947), in its exact (binomial) form: of the n = b + c discordant pairs, b went one way and c
/// the other; under the null hypothesis each way has probability 1/2, and
///
///     p = min(1, 2 · P(X ≤ min(b, c))),  X ~ Binomial(n, 1/2).
///
/// 1 when there is no discordant pair. Throws std::invalid_argument for a negative count.
double mcnemarExactP(int b, int c);

/// The median of `values`: the middle value, or the mean of the two middle values of an even
/// count. NaN for no values.
double median(std::vector<double> values);

/// The sample standard deviation of `values` (divisor n − 1). NaN for fewer than two values.
double sampleSd(const std::vector<double>& values);

} // namespace hbac
