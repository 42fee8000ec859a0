#include "hbac/RunSpec.hpp"

#include "hbac/Roles.hpp"

#include <iterator>

namespace hbac {

namespace {

const char* romanNumeral(int i)
{
    static const char* names[] = {"I", "II", "III", "IV", "V", "VI", "VII", "VIII", "IX", "X", "XI", "XII"};
    static_assert(std::size(names) >= 2 * kMaxLevels, "two phases a level");
    return names[i];
}

} // namespace

RunSpec specOf(const Config& c)
{
    RunSpec spec;
    const int n = c.hierarchy.levels;
    const int np = c.hierarchy.plans;
    int period = 1;
    for (int i = 0; i < n; ++i) {
        LevelSpec L;
        L.plans = i < n - 1 ? np : 0;
        L.actions = i == 0 ? 1 : np;
        L.period = period;
        if (i + 1 < n)
            period *= levelPeriod(c.hierarchy, i + 1);
        L.role = levelParams(c, i).role;
        if (L.role == LevelRole::Auto)
            L.role = i == n - 1 ? LevelRole::External : (i == 0 ? LevelRole::TrackTheta : LevelRole::TrackXDot);
        spec.levels.push_back(L);
    }
    if (n > 1 && c.hierarchy.roles == RoleChoice::Auto) {
        // The low level gets the fast variables' set-point to hold; the levels above see the
        // slow variables only and set it from them.
        const RoleEstimate e = estimateRoles(c, kRoleDataSeed);
        spec.levels[0].role = lowLevelRole(e);
        const char* names[] = {"x", "x_dot", "theta", "theta_dot"};
        for (int i = 1; i < n; ++i)
            for (std::size_t k = 0; k < std::size(names); ++k)
                spec.levels[static_cast<std::size_t>(i)].sees[k] = !isFast(e, names[k]);
    }
    if (n == 1) {
        spec.phases.push_back(PhaseSpec{"learning", 0, PhaseKind::Control});
        return spec;
    }
    int k = 0;
    for (int i = 0; i < n; ++i) {
        if (c.architecture == Architecture::Indirect)
            spec.phases.push_back(PhaseSpec{romanNumeral(k++), i, PhaseKind::Model});
        spec.phases.push_back(PhaseSpec{romanNumeral(k++), i, PhaseKind::Control});
    }
    return spec;
}

} // namespace hbac
