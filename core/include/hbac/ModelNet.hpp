#pragma once
// The model network (Sec. 2.2, eq. 19): system identification. From the scaled state s and the
// action y it predicts k_m * Delta s, the change of the scaled state over one step (or over N
// low-level steps for a high level), and is trained to minimise |k_m (Delta s - Delta s_pred)|^2.
// It is trained on random actions from random starts and then frozen; afterwards it only carries
// the critic's gradient back to the action (the Indirect BAC's feedback pathway).

#include "hbac/Config.hpp"
#include "hbac/GaussianNet.hpp"

namespace hbac {

class ModelNet {
public:
    using Vector = GaussianNet::Vector;

    ModelNet() = default;
    ModelNet(int states, int actions, const ModelParams& p)
        : net_(states + actions, p.net.hidden, states), act_(net_), pred_(Vector::Zero(states)),
          dOut_(Vector::Zero(states)),
          states_(states), params_(p)
    {
    }

    void initialize(Rng& rng) { net_.initialize(rng, params_.net.init); }

    int states() const { return states_; }
    int actions() const { return net_.inputs() - states_; }

    /// Predicted change of the scaled state, Delta s_pred (already divided by k_m), for (s, y).
    /// The activity is kept for actionGradient().
    const Vector& predict(const Eigen::Ref<const Vector>& s, const Eigen::Ref<const Vector>& y)
    {
        act_.input.head(states_) = s;
        act_.input.tail(actions()) = y;
        net_.forward(act_);
        pred_ = act_.output / params_.output_scale;
        return pred_;
    }

    /// One training step towards the observed change Delta s (eq. 19). Returns the squared error
    /// of the scaled prediction before the step.
    double learn(const Eigen::Ref<const Vector>& s, const Eigen::Ref<const Vector>& y,
                 const Eigen::Ref<const Vector>& delta)
    {
        act_.input.head(states_) = s;
        act_.input.tail(actions()) = y;
        net_.forward(act_);
        dOut_ = act_.output - params_.output_scale * delta;
        const double err = dOut_.squaredNorm();
        net_.descend(act_, dOut_, params_.net.learning_rate, params_.net.momentum);
        return err;
    }

    /// Squared error of the scaled prediction, without learning.
    double error(const Eigen::Ref<const Vector>& s, const Eigen::Ref<const Vector>& y,
                 const Eigen::Ref<const Vector>& delta)
    {
        predict(s, y);
        return (params_.output_scale * (pred_ - delta)).squaredNorm();
    }

    /// Chains dCost/d(Delta s_pred) back through the model of the last predict():
    /// writes dCost/dy to dy.
    void actionGradient(const Eigen::Ref<const Vector>& dCostDDelta, Vector& dy)
    {
        dOut_ = dCostDDelta / params_.output_scale;
        net_.inputGradient(act_, dOut_, states_, dy);
    }

    GaussianNet& net() { return net_; }
    const GaussianNet& net() const { return net_; }
    ModelParams& params() { return params_; }
    const ModelParams& params() const { return params_; }

private:
    GaussianNet net_;
    GaussianNet::Activity act_;
    Vector pred_;
    Vector dOut_;
    int states_ = 0;
    ModelParams params_;
};

} // namespace hbac
