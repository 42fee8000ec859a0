#include "hbac/Roles.hpp"

#include "hbac/CartPole.hpp"
#include "hbac/Rng.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>

namespace hbac {

namespace {

Eigen::Vector4d asVector(const CartPoleState& s)
{
    return {s.x, s.x_dot, s.theta, s.theta_dot};
}

CartPoleState startState(const StartParams& p, Rng& rng)
{
    CartPoleState s;
    s.x = rng.uniform(-p.x, p.x);
    s.x_dot = rng.uniform(-p.x_dot, p.x_dot);
    const double theta = p.theta_deg * M_PI / 180.0;
    s.theta = rng.uniform(-theta, theta);
    s.theta_dot = rng.uniform(-p.theta_dot, p.theta_dot);
    return s;
}

} // namespace

RoleEstimate estimateRoles(const Config& config, std::uint64_t seed, int samples)
{
    if (samples < 100)
        throw ConfigError("roles: at least 100 samples are needed, got " + std::to_string(samples));
    const CartPole plant(config.plant);
    Rng rng(Rng::mix(seed, 0x726f6c6573ULL)); // "roles"
    // Regressors [s_t, y_t, 1] and targets s_t+1, one row per transition.
    Eigen::MatrixXd X(samples, 6), Y(samples, 4);
    CartPoleState s = startState(config.start, rng);
    for (int k = 0; k < samples; ++k) {
        const double y = rng.uniform(-1.0, 1.0);
        const CartPoleState next = plant.step(s, plant.force(y));
        X.row(k) << asVector(s).transpose(), y, 1.0;
        Y.row(k) = asVector(next).transpose();
        s = plant.failed(next) ? startState(config.start, rng) : next;
    }
    // Least squares over every transition.
    const Eigen::MatrixXd coef = X.colPivHouseholderQr().solve(Y); // 6 x 4
    const Eigen::Matrix4d phi = coef.topRows(4).transpose();
    RoleEstimate out;
    out.samples = samples;
    out.tau = plant.tau();
    out.fitRms = std::sqrt((X * coef - Y).squaredNorm() / static_cast<double>(Y.size()));

    Eigen::EigenSolver<Eigen::Matrix4d> eig(phi);
    const Eigen::Matrix4cd right = eig.eigenvectors();
    const Eigen::Matrix4cd left = right.inverse(); // rows: left eigenvectors, normalised to right
    for (int m = 0; m < 4; ++m) {
        const std::complex<double> mu = eig.eigenvalues()[m];
        RoleMode mode;
        mode.re = mu.real();
        mode.im = mu.imag();
        const double rate = std::abs(std::log(std::abs(mu)));
        mode.timeConstant = rate > out.tau / kSlowestTimeConstant ? out.tau / rate : kSlowestTimeConstant;
        mode.growing = std::abs(mu) > 1.0;
        out.modes.push_back(mode);
    }
    static const char* names[] = {"x", "x_dot", "theta", "theta_dot"};
    for (int i = 0; i < 4; ++i) {
        RoleVariable v;
        v.name = names[i];
        double total = 0.0, best = -1.0;
        for (int m = 0; m < 4; ++m) {
            const double p = std::abs(right(i, m) * left(m, i));
            total += p;
            if (p > best) {
                best = p;
                v.mode = m;
            }
        }
        v.participation = total > 0.0 ? best / total : 0.0;
        v.timeConstant = out.modes[static_cast<std::size_t>(v.mode)].timeConstant;
        out.variables.push_back(v);
    }
    // Fast: below the widest gap between the (log) time constants.
    std::vector<double> sorted;
    for (const auto& v : out.variables)
        sorted.push_back(std::log(v.timeConstant));
    std::sort(sorted.begin(), sorted.end());
    double gap = -1.0, cut = sorted.back();
    for (std::size_t k = 0; k + 1 < sorted.size(); ++k)
        if (sorted[k + 1] - sorted[k] > gap) {
            gap = sorted[k + 1] - sorted[k];
            cut = 0.5 * (sorted[k] + sorted[k + 1]);
        }
    // Only a gap of ten times or more separates fast from slow; a narrower one is noise, and then
    // no variable is fast.
    for (auto& v : out.variables)
        v.fast = gap >= std::log(kRoleSeparation) && std::log(v.timeConstant) < cut;
    double fastest = kSlowestTimeConstant;
    for (const auto& v : out.variables) {
        fastest = std::min(fastest, v.timeConstant);
        if (v.fast)
            out.fastTime = std::max(out.fastTime, v.timeConstant);
    }
    if (out.fastTime == 0.0)
        out.fastTime = fastest;
    out.slowTime = trackTime(config.plant);
    return out;
}

double trackTime(const CartPoleParams& plant)
{
    const double a = plant.gravity * std::tan(plant.theta_limit_deg * 3.14159265358979323846 / 180.0);
    return a > 0.0 ? std::sqrt(2.0 * plant.x_limit / a) : std::numeric_limits<double>::infinity();
}

bool isFast(const RoleEstimate& e, const std::string& name)
{
    for (const auto& v : e.variables)
        if (v.name == name)
            return v.fast;
    return false;
}

LevelRole lowLevelRole(const RoleEstimate& e)
{
    // The low level holds a set-point of its fastest position variable; the level above sets it.
    const bool theta = isFast(e, "theta"), x = isFast(e, "x"), xDot = isFast(e, "x_dot");
    if (theta && !x)
        return LevelRole::TrackTheta;
    if (xDot && !theta)
        return LevelRole::TrackXDot;
    throw ConfigError("hierarchy.roles = auto: the time constants do not separate the pole from the "
                      "cart (fast: theta " + std::string(theta ? "yes" : "no") + ", x " +
                      (x ? "yes" : "no") + ", x_dot " + (xDot ? "yes" : "no") +
                      "; no gap of tenfold); set hierarchy.roles = explicit and bac.role instead");
}

LevelRole roleFromTimeConstants(const Config& config)
{
    return lowLevelRole(estimateRoles(config, kRoleDataSeed));
}

} // namespace hbac
