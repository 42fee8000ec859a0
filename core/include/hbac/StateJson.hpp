#pragma once
// Reading and writing the State values of engines, levels and networks as JSON. Each State type
// has to_json/from_json beside it (GaussianNet.hpp, Bac.hpp, HierarchicalBac.hpp, ...); they are
// built from the pieces here. A problem with a value throws StateError with the dotted path of
// the field ("levels[1].bac.critic.V.data[2]: not a finite number"): each reader adds its own
// key to the path of an error from below with in().

#include "hbac/CartPole.hpp"
#include "hbac/GaussianNet.hpp"
#include "hbac/Rng.hpp"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace hbac {

class StateError : public std::runtime_error {
public:
    StateError(std::string path, std::string why);
    const std::string& path() const { return path_; }
    const std::string& why() const { return why_; }
    /// Puts `key` in front of the path ("b" + "c.d" -> "b.c.d"; "[2]" + "c" -> "[2].c").
    void prepend(const std::string& key);

private:
    std::string path_;
    std::string why_;
};

namespace statejson {

using nlohmann::json;

/// At most this many entries in one array of a state (trials, samples).
inline constexpr std::size_t kMaxEntries = 100'000'000;
/// No network weight, momentum term, network input or action, model sample or plant state
/// variable of a run that has not diverged comes near this (the largest in the shipped presets'
/// trained agents is about 200); a file with more is refused before a step could overflow.
inline constexpr double kMaxStateMagnitude = 1e6;

[[noreturn]] void fail(const std::string& path, const std::string& why);

/// Runs f(j[key]) and puts `key` in front of the path of any StateError it throws; a missing key
/// is an error naming it.
template <class F>
auto in(const json& j, const std::string& key, F&& f) -> decltype(f(j))
{
    if (!j.is_object())
        fail("", "expected an object");
    const auto it = j.find(key);
    if (it == j.end())
        fail(key, "missing");
    try {
        return f(*it);
    } catch (StateError& e) {
        e.prepend(key);
        throw;
    }
}

/// The same for entry k of an array.
template <class F>
auto at(const json& a, std::size_t k, F&& f) -> decltype(f(a))
{
    try {
        return f(a[k]);
    } catch (StateError& e) {
        e.prepend("[" + std::to_string(k) + "]");
        throw;
    }
}

double number(const json& v);                       ///< a finite number
double bounded(const json& v);                      ///< a number within ±kMaxStateMagnitude
double nullableNumber(const json& v);               ///< a number, null (NaN) or "inf"/"-inf"
json nullable(double v);                            ///< NaN as null, infinities as "inf"/"-inf"
std::int64_t integer(const json& v, double lo, double hi);
bool boolean(const json& v);
std::string string(const json& v);
/// An array, of `n` entries unless n is max().
const json& array(const json& v, std::size_t n = std::numeric_limits<std::size_t>::max());

double number(const json& j, const std::string& key);
std::int64_t integer(const json& j, const std::string& key, double lo, double hi);
bool boolean(const json& j, const std::string& key);

json vector(const GaussianNet::Vector& v);
GaussianNet::Vector vectorFrom(const json& v);
/// {"rows", "cols", "data"} with data in column-major order.
json matrix(const Eigen::MatrixXd& m);
Eigen::MatrixXd matrixFrom(const json& v);
json state(const CartPoleState& s);
CartPoleState stateFrom(const json& v);
std::vector<int> ints(const json& v, int lo, int hi);
std::vector<double> nullableNumbersFrom(const json& v);
json nullableNumbers(const std::vector<double>& v);

/// Fails with `path` unless `v` has n entries.
void requireSize(const GaussianNet::Vector& v, Eigen::Index n, const std::string& path);
void requireSize(const Eigen::MatrixXd& m, Eigen::Index rows, Eigen::Index cols, const std::string& path);

} // namespace statejson

void to_json(nlohmann::json& j, const Rng::State& s);
void from_json(const nlohmann::json& j, Rng::State& s);
/// A generator as its state.
void to_json(nlohmann::json& j, const Rng& r);
void from_json(const nlohmann::json& j, Rng& r);

} // namespace hbac
