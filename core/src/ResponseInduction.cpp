#include "hbac/ResponseInduction.hpp"

#include <cmath>

namespace hbac {

ResponseInduction::ResponseInduction(const GaussianNet& action, int planOffset, int plans)
    : planOffset_(planOffset)
    , plans_(plans)
    , unit_(action)
    , one_(Vector::Ones(action.outputs()))
    , dInUnit_(Vector::Zero(action.inputs()))
{
}

double ResponseInduction::term(double deltaI, double deltaJ, double k1, double k2, int plans,
                               bool gradient)
{
    const double scale = gradient ? 2.0 * k1 / (k2 * k2) : k1 * k2;
    return scale * deltaI * deltaJ * std::exp(-deltaI * deltaI / (k2 * k2)) / plans;
}

void ResponseInduction::apply(const GaussianNet& action, GaussianNet::Activity& a,
                              const Vector& dInput, const InductionParams& p,
                              GaussianNet::Weights& grad, Vector& delta)
{
    const Vector* hiddenDelta = &a.hiddenDelta;
    const Vector* dIn = &dInput;
    if (p.mode == InductionMode::Action) {
        // dy/dY: a unit error at the action output, through the same activities.
        unit_.input = a.input;
        unit_.net = a.net;
        unit_.hidden = a.hidden;
        unit_.output = a.output;
        action.backward(unit_, one_, nullptr, &dInUnit_);
        hiddenDelta = &unit_.hiddenDelta;
        dIn = &dInUnit_;
    }
    for (int i = 0; i < plans_; ++i)
        delta(i) = (*dIn)(planOffset_ + i);
    if (p.mode == InductionMode::Off || p.k1 == 0.0)
        return;
    for (int i = 0; i < plans_; ++i) {
        const Eigen::Index col = planOffset_ + i;
        for (Eigen::Index j = 0; j < grad.W.rows(); ++j)
            grad.W(j, col) -= term(delta(i), (*hiddenDelta)(j), p.k1, p.k2, plans_, p.gradient);
    }
}

} // namespace hbac
