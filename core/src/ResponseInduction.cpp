#include "hbac/ResponseInduction.hpp"

#include <algorithm>
#include <cmath>

namespace hbac {

ResponseInduction::ResponseInduction(const GaussianNet& action, int planOffset, int plans)
    : planOffset_(planOffset)
    , plans_(plans)
    , unit_(action)
    , one_(Vector::Ones(action.outputs()))
    , dInUnit_(Vector::Zero(action.inputs()))
{
    if (plans < 2)
        return;
    // Every corner of +-0.25 in each scaled state input (the inputs before the plan), the plan 0.
    const int states = std::min(planOffset, 4);
    const int corners = 1 << states;
    probes_ = GaussianNet::Matrix::Zero(corners, action.inputs());
    for (int m = 0; m < corners; ++m)
        for (int i = 0; i < states; ++i)
            probes_(m, i) = (m >> i) & 1 ? 0.25 : -0.25;
    probe_ = GaussianNet::Activity(action);
    g1_ = GaussianNet::Matrix::Zero(corners, action.hidden());
    g2_ = GaussianNet::Matrix::Zero(corners, action.hidden());
    sens_ = GaussianNet::Matrix::Zero(corners, plans);
    dSens_ = GaussianNet::Matrix::Zero(corners, plans);
}

double ResponseInduction::term(double deltaI, double deltaJ, double k1, double k2, int plans,
                               bool gradient)
{
    const double scale = gradient ? 2.0 * k1 / (k2 * k2) : k1 * k2;
    return scale * deltaI * deltaJ * std::exp(-deltaI * deltaI / (k2 * k2)) / plans;
}

double ResponseInduction::diversityPenalty(const GaussianNet& action)
{
    if (plans_ < 2 || probes_.rows() == 0)
        return 0.0;
    const auto& w = action.weights();
    const Eigen::Index nh = w.W.rows();
    for (Eigen::Index m = 0; m < probes_.rows(); ++m) {
        probe_.input = probes_.row(m).transpose();
        action.forward(probe_);
        for (Eigen::Index j = 0; j < nh; ++j) {
            const double n = probe_.net(j), h = probe_.hidden(j);
            g1_(m, j) = -2.0 * n * h;
            g2_(m, j) = (4.0 * n * n - 2.0) * h;
        }
        for (int k = 0; k < plans_; ++k) {
            double a = 0.0;
            for (Eigen::Index j = 0; j < nh; ++j)
                a += w.V(0, j) * g1_(m, j) * w.W(j, planOffset_ + k);
            sens_(m, k) = a;
        }
    }
    // cos^2 of each pair, and its gradient with respect to the sensitivities.
    dSens_.setZero();
    double sum = 0.0;
    const double pairs = 0.5 * plans_ * (plans_ - 1);
    for (int k = 0; k < plans_; ++k)
        for (int l = k + 1; l < plans_; ++l) {
            const auto ak = sens_.col(k), al = sens_.col(l);
            const double nk2 = ak.squaredNorm(), nl2 = al.squaredNorm();
            if (!(nk2 > 0.0 && nl2 > 0.0))
                continue;
            const double n = std::sqrt(nk2 * nl2);
            const double c = ak.dot(al) / n;
            sum += c * c;
            // d cos^2 / d ak = 2 cos (al / (|ak| |al|) - cos ak / |ak|^2), and alike for al.
            dSens_.col(k) += (2.0 * c / pairs) * (al / n - (c / nk2) * ak);
            dSens_.col(l) += (2.0 * c / pairs) * (ak / n - (c / nl2) * al);
        }
    return sum / pairs;
}

void ResponseInduction::addDiversityGradient(const GaussianNet& action, double weight,
                                             GaussianNet::Weights& grad)
{
    if (plans_ < 2 || weight == 0.0 || probes_.rows() == 0)
        return;
    diversityPenalty(action);
    const auto& w = action.weights();
    const Eigen::Index nh = w.W.rows(), ni = w.W.cols();
    for (Eigen::Index m = 0; m < probes_.rows(); ++m)
        for (int k = 0; k < plans_; ++k) {
            const double u = weight * dSens_(m, k);
            if (u == 0.0)
                continue;
            const Eigen::Index col = planOffset_ + k;
            for (Eigen::Index j = 0; j < nh; ++j) {
                const double wjk = w.W(j, col);
                grad.V(0, j) += u * g1_(m, j) * wjk;
                const double t = u * w.V(0, j) * g2_(m, j) * wjk;
                grad.b(j) += t;
                for (Eigen::Index i = 0; i < ni; ++i)
                    grad.W(j, i) += t * probes_(m, i);
                grad.W(j, col) += u * w.V(0, j) * g1_(m, j);
            }
        }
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
    if (p.mode == InductionMode::Off)
        return;
    if (p.k1 != 0.0 && p.gain != 0.0)
        for (int i = 0; i < plans_; ++i) {
            const Eigen::Index col = planOffset_ + i;
            for (Eigen::Index j = 0; j < grad.W.rows(); ++j)
                grad.W(j, col) -= p.gain * term(delta(i), (*hiddenDelta)(j), p.k1, p.k2, plans_, p.gradient);
        }
    addDiversityGradient(action, p.diversity, grad);
}

} // namespace hbac
