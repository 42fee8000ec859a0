#pragma once
// The names of an enum's values, in one table beside the enum (HBAC_NAMES), from which the
// parameter table's choices, presets, agent files and every message take them: nameOf(value),
// fromString<Enum>(text) and namesOf<Enum>() in the table's order.

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace hbac {

/// Specialised for each named enum by HBAC_NAMES: `table`, its values with their names.
template <class E>
struct Names;

template <class E>
concept Named = requires { Names<E>::table; };

template <Named E>
std::string nameOf(E e)
{
    for (const auto& [value, name] : Names<E>::table)
        if (value == e)
            return std::string(name);
    return "?"; // a value outside the table: not made by any reader
}

template <Named E>
std::optional<E> fromString(std::string_view text)
{
    for (const auto& [value, name] : Names<E>::table)
        if (name == text)
            return value;
    return std::nullopt;
}

template <Named E>
std::vector<std::string> namesOf()
{
    std::vector<std::string> out;
    for (const auto& entry : Names<E>::table)
        out.emplace_back(entry.second);
    return out;
}

} // namespace hbac

/// Declares the names of enum E (inside namespace hbac): HBAC_NAMES(Integrator, {Integrator::Rk4,
/// "rk4"}, {Integrator::Euler, "euler"}).
#define HBAC_NAMES(E, ...)                                                                  \
    template <>                                                                            \
    struct Names<E> {                                                                      \
        static constexpr std::pair<E, std::string_view> table[] = {__VA_ARGS__};           \
    }
