#include "hbac/StateJson.hpp"

#include <cmath>

namespace hbac {

StateError::StateError(std::string path, std::string why)
    : std::runtime_error(path + ": " + why), path_(std::move(path)), why_(std::move(why))
{
}

void StateError::prepend(const std::string& key)
{
    if (path_.empty())
        path_ = key;
    else if (path_.front() == '[')
        path_ = key + path_;
    else
        path_ = key + "." + path_;
    static_cast<std::runtime_error&>(*this) = std::runtime_error(path_ + ": " + why_);
}

namespace statejson {

void fail(const std::string& path, const std::string& why)
{
    throw StateError(path, why);
}

double number(const json& v)
{
    if (!v.is_number())
        fail("", "expected a number");
    const double d = v.get<double>();
    if (!std::isfinite(d))
        fail("", "not a finite number");
    return d;
}

double nullableNumber(const json& v)
{
    if (v.is_null())
        return std::numeric_limits<double>::quiet_NaN();
    if (v.is_string()) {
        if (v == "inf")
            return std::numeric_limits<double>::infinity();
        if (v == "-inf")
            return -std::numeric_limits<double>::infinity();
    }
    if (!v.is_number())
        fail("", "expected a number, null or \"inf\"");
    return v.get<double>();
}

json nullable(double v)
{
    if (std::isnan(v))
        return nullptr;
    if (std::isinf(v))
        return v > 0 ? "inf" : "-inf";
    return v;
}

std::int64_t integer(const json& v, double lo, double hi)
{
    const double d = number(v);
    if (std::floor(d) != d || d < lo || d > hi)
        fail("", "expected an integer in [" + std::to_string(static_cast<long long>(lo)) + ", "
                     + std::to_string(static_cast<long long>(hi)) + "]");
    return static_cast<std::int64_t>(d);
}

bool boolean(const json& v)
{
    if (!v.is_boolean())
        fail("", "expected true or false");
    return v.get<bool>();
}

std::string string(const json& v)
{
    if (!v.is_string())
        fail("", "expected a string");
    return v.get<std::string>();
}

const json& array(const json& v, std::size_t n)
{
    if (!v.is_array())
        fail("", "expected an array");
    if (v.size() > kMaxEntries)
        fail("", "too many entries");
    if (n != std::numeric_limits<std::size_t>::max() && v.size() != n)
        fail("", "expected " + std::to_string(n) + " entries, found " + std::to_string(v.size()));
    return v;
}

double number(const json& j, const std::string& key)
{
    return in(j, key, [](const json& v) { return number(v); });
}

std::int64_t integer(const json& j, const std::string& key, double lo, double hi)
{
    return in(j, key, [&](const json& v) { return integer(v, lo, hi); });
}

bool boolean(const json& j, const std::string& key)
{
    return in(j, key, [](const json& v) { return boolean(v); });
}

double bounded(const json& v)
{
    const double d = number(v);
    if (!(std::abs(d) <= kMaxStateMagnitude))
        fail("", "magnitude above 1e6, which no trained network's weight and no plant state reaches");
    return d;
}

json vector(const GaussianNet::Vector& v)
{
    json a = json::array();
    for (Eigen::Index i = 0; i < v.size(); ++i)
        a.push_back(v(i));
    return a;
}

GaussianNet::Vector vectorFrom(const json& v)
{
    const json& a = array(v);
    if (a.size() > 1'000'000)
        fail("", "too many entries");
    GaussianNet::Vector out(static_cast<Eigen::Index>(a.size()));
    for (std::size_t i = 0; i < a.size(); ++i)
        out(static_cast<Eigen::Index>(i)) = at(a, i, [](const json& x) { return bounded(x); });
    return out;
}

json matrix(const Eigen::MatrixXd& m)
{
    json data = json::array();
    for (Eigen::Index i = 0; i < m.size(); ++i)
        data.push_back(m.data()[i]);
    return {{"rows", m.rows()}, {"cols", m.cols()}, {"data", data}};
}

Eigen::MatrixXd matrixFrom(const json& v)
{
    // Sizes are bounded, and must agree with the data, before anything is allocated; whether
    // they fit the architecture is checked by the owner's setState().
    const auto rows = integer(v, "rows", 0, 10000);
    const auto cols = integer(v, "cols", 0, 10000);
    if (rows * cols > 1'000'000)
        fail("", "too many entries");
    const json& d = in(v, "data", [&](const json& a) -> const json& {
        return array(a, static_cast<std::size_t>(rows * cols));
    });
    Eigen::MatrixXd m(rows, cols);
    in(v, "data", [&](const json&) {
        for (Eigen::Index i = 0; i < m.size(); ++i)
            m.data()[i] = at(d, static_cast<std::size_t>(i), [](const json& x) { return bounded(x); });
        return 0;
    });
    return m;
}

json state(const CartPoleState& s)
{
    return json::array({s.x, s.x_dot, s.theta, s.theta_dot});
}

CartPoleState stateFrom(const json& v)
{
    array(v, 4);
    double x[4];
    for (std::size_t i = 0; i < 4; ++i)
        x[i] = at(v, i, [](const json& e) { return bounded(e); });
    return CartPoleState{x[0], x[1], x[2], x[3]};
}

std::vector<int> ints(const json& v, int lo, int hi)
{
    array(v);
    std::vector<int> out;
    out.reserve(v.size());
    for (std::size_t i = 0; i < v.size(); ++i)
        out.push_back(static_cast<int>(at(v, i, [&](const json& e) { return integer(e, lo, hi); })));
    return out;
}

std::vector<double> nullableNumbersFrom(const json& v)
{
    array(v);
    std::vector<double> out;
    out.reserve(v.size());
    for (std::size_t i = 0; i < v.size(); ++i)
        out.push_back(at(v, i, [](const json& e) { return nullableNumber(e); }));
    return out;
}

json nullableNumbers(const std::vector<double>& v)
{
    json a = json::array();
    for (double d : v)
        a.push_back(nullable(d));
    return a;
}

void requireSize(const GaussianNet::Vector& v, Eigen::Index n, const std::string& path)
{
    if (v.size() != n)
        fail(path, "expected " + std::to_string(n) + " entries, found " + std::to_string(v.size()));
}

void requireSize(const Eigen::MatrixXd& m, Eigen::Index rows, Eigen::Index cols, const std::string& path)
{
    if (m.rows() != rows || m.cols() != cols)
        fail(path, "size " + std::to_string(m.rows()) + "x" + std::to_string(m.cols())
                       + " does not match the architecture's " + std::to_string(rows) + "x"
                       + std::to_string(cols));
}

} // namespace statejson

void to_json(nlohmann::json& j, const Rng::State& s)
{
    j = {{"words", s.words}, {"has_spare", s.hasSpare}, {"spare", s.spare}};
}

void from_json(const nlohmann::json& j, Rng::State& s)
{
    using namespace statejson;
    in(j, "words", [&](const json& w) {
        array(w, 4);
        for (std::size_t i = 0; i < 4; ++i) {
            if (!w[i].is_number_unsigned())
                fail("[" + std::to_string(i) + "]", "expected an unsigned integer");
            s.words[i] = w[i].get<std::uint64_t>();
        }
        if (s.words[0] == 0 && s.words[1] == 0 && s.words[2] == 0 && s.words[3] == 0)
            fail("", "the all-zero state is not a valid generator state");
        return 0;
    });
    s.hasSpare = boolean(j, "has_spare");
    s.spare = number(j, "spare");
}

void to_json(nlohmann::json& j, const Rng& r)
{
    to_json(j, r.state());
}

void from_json(const nlohmann::json& j, Rng& r)
{
    r.setState(j.get<Rng::State>());
}

} // namespace hbac
