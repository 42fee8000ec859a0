#pragma once
// External reinforcement of Sec. 3.1, as a cost (see Config.hpp for the sign convention).
//   distance: r = sqrt((theta / theta_r)^2 + (x / x_r)^2)                        (eq. 22)
//   failure:  r = 1 when the trial fails, 0 otherwise (the failure-driven alternative)

#include "hbac/CartPole.hpp"
#include "hbac/Config.hpp"

#include <cmath>

namespace hbac {

inline double reinforcement(const ReinforcementParams& p, const CartPoleState& s, bool failed)
{
    if (p.kind == ReinforcementKind::Failure)
        return failed ? 1.0 : 0.0;
    const double thetaR = p.theta_range_deg * 3.14159265358979323846 / 180.0;
    const double a = s.theta / thetaR;
    const double b = s.x / p.x_range;
    return std::sqrt(a * a + b * b);
}

} // namespace hbac
