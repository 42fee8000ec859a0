#pragma once
// The critic network (Sec. 2.2): predicts p_t, the discounted sum of future reinforcements
// (eq. 10; costs here, see Config.hpp), trained by TD(0):
//   r_hat_t = r_{t+1} + gamma p_{t+1} - p_t                                   (eq. 20)
//   Delta w_c = eta r_hat grad_w p_t + momentum                               (eq. 30)
// When a trial fails at t+1 the prediction p_{t+1} is replaced by the failure value (the cost of
// staying at the failing state forever; BacParams::failure_value).

#include "hbac/Config.hpp"
#include "hbac/GaussianNet.hpp"

namespace hbac {

class Critic {
public:
    using Vector = GaussianNet::Vector;

    Critic() = default;
    Critic(int inputs, const NetParams& p)
        : net_(inputs, p.hidden, 1), act_(net_), probe_(net_),
          one_(Vector::Ones(1)), params_(p)
    {
    }

    void initialize(Rng& rng) { net_.initialize(rng, params_.init); }

    /// p for an input (does not disturb the activities used for learning).
    double predict(const Vector& input)
    {
        probe_.input = input;
        net_.forward(probe_);
        return probe_.output(0);
    }

    /// The TD target r_{t+1} + gamma * next (eq. 20).
    static double target(double r, double gamma, double next) { return r + gamma * next; }

    /// One TD(0) step (eqs. 20, 30) on p(input) towards `target`. Returns the TD error r_hat.
    double learn(const Vector& input, double target)
    {
        act_.input = input;
        net_.forward(act_);
        const double tdError = target - act_.output(0);
        tdErrorOut_(0) = -tdError; // dE/dp for E = r_hat^2 / 2
        net_.descend(act_, tdErrorOut_, params_.learning_rate, params_.momentum);
        return tdError;
    }

    /// dp/d(input) at an input, of the inputs first, ..., first + dIn.size() - 1 (written to
    /// dIn). Returns p.
    double inputGradient(const Vector& input, Eigen::Index first, Vector& dIn)
    {
        probe_.input = input;
        net_.forward(probe_);
        net_.inputGradient(probe_, one_, first, dIn);
        return probe_.output(0);
    }

    GaussianNet& net() { return net_; }
    const GaussianNet& net() const { return net_; }
    GaussianNet::Activity& probeActivity() { return probe_; }
    NetParams& params() { return params_; }
    const NetParams& params() const { return params_; }

private:
    GaussianNet net_;
    GaussianNet::Activity act_;
    GaussianNet::Activity probe_;
    Vector one_;
    Vector tdErrorOut_ = Vector::Zero(1);
    NetParams params_;
};

} // namespace hbac
