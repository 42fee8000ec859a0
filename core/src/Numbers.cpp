#include "hbac/Numbers.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <sstream>
#include <string>

namespace hbac {

namespace {
bool isDigit(char c)
{
    return c >= '0' && c <= '9';
}

/// Removes and returns the leading decimal digits of `s`.
std::string_view takeDigits(std::string_view& s)
{
    const auto n = static_cast<std::size_t>(std::find_if_not(s.begin(), s.end(), isDigit) - s.begin());
    const std::string_view digits = s.substr(0, n);
    s.remove_prefix(n);
    return digits;
}

} // namespace

/// An integer in decimal notation, optionally signed and with a fraction or exponent that leave
/// it whole ("12", "-0", "+3", "010", "1e5", "2.50e1"). It is read exactly, digit by digit: text
/// that only rounds to an integer ("1.0000000000000001") is not one, and nothing is truncated.
Reading<std::int64_t> readDecimalInteger(std::string_view text, std::int64_t low, std::int64_t high)
{
    std::string_view s = text;
    bool negative = false;
    if (!s.empty() && (s.front() == '+' || s.front() == '-')) {
        negative = s.front() == '-';
        s.remove_prefix(1);
    }
    std::string digits(takeDigits(s));
    std::int64_t scale = 0; // the value is digits * 10^scale
    if (!s.empty() && s.front() == '.') {
        s.remove_prefix(1);
        const std::string_view fraction = takeDigits(s);
        digits += fraction;
        scale -= static_cast<std::int64_t>(fraction.size());
    }
    if (digits.empty())
        return {0, "is not an integer"};
    if (!s.empty() && (s.front() == 'e' || s.front() == 'E')) {
        s.remove_prefix(1);
        bool negativeExponent = false;
        if (!s.empty() && (s.front() == '+' || s.front() == '-')) {
            negativeExponent = s.front() == '-';
            s.remove_prefix(1);
        }
        std::string_view e = takeDigits(s);
        if (e.empty())
            return {0, "is not an integer"};
        e.remove_prefix(std::min(e.find_first_not_of('0'), e.size() - 1));
        // An exponent beyond a million is as good as infinite here: it is capped, not wrapped.
        std::int64_t exponent = 1000000;
        if (e.size() < 8)
            std::from_chars(e.data(), e.data() + e.size(), exponent);
        scale += negativeExponent ? -exponent : exponent;
    }
    if (!s.empty())
        return {0, "is not an integer"};

    // Leading zeros say nothing; trailing zeros move into the scale.
    digits.erase(0, std::min(digits.find_first_not_of('0'), digits.size()));
    while (!digits.empty() && digits.back() == '0') {
        digits.pop_back();
        ++scale;
    }
    std::int64_t value = 0;
    if (!digits.empty()) {
        if (scale < 0)
            return {0, "is not an integer"};
        if (static_cast<std::int64_t>(digits.size()) + scale > 18) // beyond every range used here
            return {0, "is out of range"};
        digits.append(static_cast<std::size_t>(scale), '0');
        std::from_chars(digits.data(), digits.data() + digits.size(), value);
        value = negative ? -value : value;
    }
    if (value < low || value > high)
        return {value, "is out of range"};
    return {value, ""};
}

/// A finite number in decimal notation ("50", "-0.1", "+2", "1e-3"; not "nan", "inf", "0x10").
Reading<double> readDecimalNumber(std::string_view text)
{
    std::string_view s = text;
    if (s.size() > 1 && s.front() == '+' && s[1] != '+' && s[1] != '-')
        s.remove_prefix(1);
    double v = 0.0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (end != s.data() + s.size() || (ec != std::errc() && ec != std::errc::result_out_of_range))
        return {0.0, "is not a number"};
    if (ec == std::errc::result_out_of_range) // too large, or too small to tell from zero
        return {0.0, "is out of range"};
    if (!std::isfinite(v))
        return {v, "is not a finite number"};
    return {v, ""};
}

std::string formatNumber(double v)
{
    std::ostringstream os;
    os.precision(15);
    os << v;
    return os.str();
}

} // namespace hbac
