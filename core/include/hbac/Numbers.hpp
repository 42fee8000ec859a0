#pragma once
// One grammar for every number the program reads from text: `--set KEY=VALUE`, the command line's
// options, the window's fields. Decimal notation only, optionally signed, with a fraction and an
// exponent ("50", "-0.1", "+2", "1e-3"); no hexadecimal ("0x10"), no spaces on either side, no
// "inf" or "nan"; an integer is read exactly, digit by digit.

#include <cstdint>
#include <string>
#include <string_view>

namespace hbac {

/// A value read from text, or why the text does not give one ("is out of range").
template <class T>
struct Reading {
    T value{};
    std::string problem; ///< empty when `value` is good
};

/// An integer in [low, high] ("12", "-0", "+3", "010", "1e5", "2.50e1"; not "1.5", "1.0000000000000001").
Reading<std::int64_t> readDecimalInteger(std::string_view text, std::int64_t low, std::int64_t high);

/// A finite number ("50", "-0.1", "+2", "1e-3"; not "nan", "inf", "0x10", " 1").
Reading<double> readDecimalNumber(std::string_view text);

/// A number as messages show it: up to 15 significant digits, no trailing zeros ("2.4", "1e+06").
std::string formatNumber(double v);

} // namespace hbac
