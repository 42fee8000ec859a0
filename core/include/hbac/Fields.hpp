#pragma once
// One field list per state type. A State value declares each of its fields once, with its key in
// the agent file and what a loaded value must satisfy:
//
//     template <class S, class F> static void fields(S& s, F&& f)
//     {
//         f("step_in_trial", s.stepInTrial, Range{0, 2e9});
//         f("model_phase.best", s.bestValidation, Nullable{});
//         ...
//     }
//
// and its JSON form, its reading with the dotted path of any error, and its comparison come from
// that list (fields::toJson, fields::fromJson, fields::firstDifference). A dotted key is a nested
// object ("model_phase.best" is {"model_phase": {"best": ...}}), written through a JSON pointer.
// What the type of a field does not say is given beside it:
//   Range{lo, hi}  an integer, or the entries of a list of integers, in [lo, hi];
//   Nullable{}     a number that may be NaN (null) or infinite ("inf", "-inf"), or a list of them;
//   AsMatrix{}     a vector written in the matrix form {"rows", "cols", "data"} (one column);
//   NullAsEmpty{}  a vector that a null reads as empty (files of format 1);
//   Optional{}     may be absent (it then has its default, and is not written while it has it);
//   MayBeAbsent{}  may be absent in files of earlier builds (it then has its default; always
//                  written).
// A std::optional field is absent when empty. Invariants between fields and against the
// configuration are checked by whoever puts the state in place (setRunState, setState).
//
// How a field is added to a state: docs/state-fields.md.

#include "hbac/CartPole.hpp"
#include "hbac/FieldTags.hpp"
#include "hbac/GaussianNet.hpp"
#include "hbac/StateJson.hpp"

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace hbac::fields {

using nlohmann::json;

template <class T>
concept HasFields = requires(T& t) { T::fields(t, [](const char*, auto&, auto&&...) {}); };

template <class T>
struct IsVector : std::false_type {};
template <class T, class A>
struct IsVector<std::vector<T, A>> : std::true_type {};
template <class T>
struct IsOptional : std::false_type {};
template <class T>
struct IsOptional<std::optional<T>> : std::true_type {};

template <class Tag, class... Tags>
inline constexpr bool has = (std::is_same_v<std::decay_t<Tags>, Tag> || ...);

template <class... Tags>
Range rangeOf(const Tags&... tags)
{
    Range r{0.0, -1.0};
    ((void)[&](const auto& t) {
        if constexpr (std::is_same_v<std::decay_t<decltype(t)>, Range>)
            r = t;
    }(tags), ...);
    return r;
}

template <class T>
json toJson(const T& s);
template <class T>
void fromJson(const json& j, T& s);

/// The JSON form of one field's value.
template <class T, class... Tags>
json write(const T& v, const Tags&...)
{
    using namespace statejson;
    if constexpr (std::is_same_v<T, double> && has<Nullable, Tags...>)
        return nullable(v);
    else if constexpr (std::is_same_v<T, std::vector<double>> && has<Nullable, Tags...>)
        return nullableNumbers(v);
    else if constexpr (std::is_same_v<T, GaussianNet::Vector>)
        return has<AsMatrix, Tags...> ? matrix(v) : vector(v);
    else if constexpr (std::is_same_v<T, Eigen::MatrixXd>)
        return matrix(v);
    else if constexpr (std::is_same_v<T, CartPoleState>)
        return state(v);
    else if constexpr (HasFields<T>)
        return toJson(v);
    else if constexpr (IsVector<T>::value) {
        if constexpr (HasFields<typename T::value_type>) {
            json a = json::array();
            for (const auto& e : v)
                a.push_back(toJson(e));
            return a;
        } else {
            return json(v);
        }
    } else
        return json(v);
}

/// One field's value from its JSON form; a StateError's path is relative to the field.
template <class T, class... Tags>
void read(const json& j, T& v, const Tags&... tags)
{
    using namespace statejson;
    if constexpr (std::is_same_v<T, bool>)
        v = boolean(j);
    else if constexpr (std::is_same_v<T, std::string>)
        v = string(j);
    else if constexpr (std::is_integral_v<T>) {
        static_assert(has<Range, Tags...>, "an integer field needs its Range");
        const Range r = rangeOf(tags...);
        v = static_cast<T>(integer(j, r.lo, r.hi));
    } else if constexpr (std::is_same_v<T, double>)
        v = has<Nullable, Tags...> ? nullableNumber(j) : number(j);
    else if constexpr (std::is_same_v<T, std::vector<int>>) {
        static_assert(has<Range, Tags...>, "a list of integers needs its Range");
        const Range r = rangeOf(tags...);
        v = ints(j, static_cast<int>(r.lo), static_cast<int>(r.hi));
    } else if constexpr (std::is_same_v<T, std::vector<double>>) {
        static_assert(has<Nullable, Tags...>, "a list of numbers is read as Nullable");
        v = nullableNumbersFrom(j);
    } else if constexpr (std::is_same_v<T, GaussianNet::Vector>) {
        if (has<NullAsEmpty, Tags...> && j.is_null()) {
            v = GaussianNet::Vector();
        } else if constexpr (has<AsMatrix, Tags...>) {
            const Eigen::MatrixXd m = matrixFrom(j);
            if (m.cols() != 1)
                fail("", "expected one column, found " + std::to_string(m.cols()));
            v = m.col(0);
        } else {
            v = vectorFrom(j);
        }
    } else if constexpr (std::is_same_v<T, Eigen::MatrixXd>)
        v = matrixFrom(j);
    else if constexpr (std::is_same_v<T, CartPoleState>)
        v = stateFrom(j);
    else if constexpr (HasFields<T>)
        fromJson(j, v);
    else if constexpr (IsVector<T>::value) {
        array(j);
        v.clear();
        v.reserve(j.size());
        for (std::size_t k = 0; k < j.size(); ++k)
            at(j, k, [&](const json& e) {
                v.emplace_back();
                read(e, v.back(), tags...);
                return 0;
            });
    } else
        v = j.get<T>();
}

/// "a.b.c" as the JSON pointer "/a/b/c".
inline json::json_pointer pointer(std::string_view key)
{
    std::string p = "/";
    for (const char c : key)
        p += c == '.' ? '/' : c;
    return json::json_pointer(p);
}

template <class V>
bool isDefault(const V& v)
{
    if constexpr (std::is_base_of_v<Eigen::EigenBase<V>, V>)
        return v.size() == 0;
    else
        return v == V{};
}

template <class T>
json toJson(const T& s)
{
    json j = json::object();
    T::fields(s, [&j](const char* key, const auto& v, const auto&... tags) {
        using V = std::decay_t<decltype(v)>;
        if constexpr (IsOptional<V>::value) {
            if (v)
                j[pointer(key)] = write(*v, tags...);
        } else {
            if constexpr (has<Optional, decltype(tags)...>)
                if (isDefault(v))
                    return;
            j[pointer(key)] = write(v, tags...);
        }
    });
    return j;
}

/// The value at a dotted key, or nullptr with `missing` the key up to its first absent part; an
/// error names the part that is not an object.
inline const json* find(const json& j, std::string_view key, std::string& missing)
{
    const json* at = &j;
    std::size_t start = 0;
    while (true) {
        const std::size_t dot = key.find('.', start);
        const std::size_t end = dot == std::string_view::npos ? key.size() : dot;
        if (!at->is_object())
            statejson::fail(std::string(key.substr(0, start == 0 ? 0 : start - 1)), "expected an object");
        const auto it = at->find(std::string(key.substr(start, end - start)));
        if (it == at->end()) {
            missing = std::string(key.substr(0, end));
            return nullptr;
        }
        at = &*it;
        if (dot == std::string_view::npos)
            return at;
        start = dot + 1;
    }
}

template <class T>
void fromJson(const json& j, T& s)
{
    if (!j.is_object())
        statejson::fail("", "expected an object");
    T::fields(s, [&j](const char* key, auto& v, const auto&... tags) {
        using V = std::decay_t<decltype(v)>;
        std::string missing;
        const json* at = find(j, key, missing);
        if (!at) {
            if constexpr (IsOptional<V>::value)
                v.reset();
            else if constexpr (has<Optional, decltype(tags)...> || has<MayBeAbsent, decltype(tags)...>)
                v = V{};
            else
                statejson::fail(missing, "missing");
            return;
        }
        try {
            if constexpr (IsOptional<V>::value) {
                v.emplace();
                read(*at, *v, tags...);
            } else {
                read(*at, v, tags...);
            }
        } catch (StateError& e) {
            e.prepend(key);
            throw;
        }
    });
}

/// Where `a` and `b` first differ, as the JSON pointer of the value in their JSON form
/// ("/levels/1/bac/critic/V/data/3"; keys in alphabetical order), or empty when they are the
/// same. Numbers are compared exactly (NaN equal to NaN).
template <class T>
std::string firstDifference(const T& a, const T& b)
{
    const json fa = toJson(a).flatten(), fb = toJson(b).flatten();
    for (auto it = fa.begin(); it != fa.end(); ++it) {
        const auto other = fb.find(it.key());
        if (other == fb.end() || *other != *it)
            return it.key();
    }
    for (auto it = fb.begin(); it != fb.end(); ++it)
        if (!fa.contains(it.key()))
            return it.key();
    return {};
}

} // namespace hbac::fields
