#pragma once
// The single-level Direct BAC step of the engine (HierarchicalBac with one level, DirectBac,
// ActionNet, Critic, GaussianNet) written as one loop: fixed-size Eigen storage, no virtual calls, no allocation,
// no caches to keep valid. `hbac-cli bench` times it beside the engine and prints the engine's
// ratio to it: how far the engine's structure is from what the same arithmetic costs. The
// arithmetic is the engine's, in the engine's order, so the two produce the same trajectory bit
// for bit (tst_experiment checks it); it takes the Config's parameters but only the
// architecture the bench runs (Direct, one level, 7 hidden units, no plans, a noise draw every
// step, top_policy learn).

#include "hbac/CartPole.hpp"
#include "hbac/Config.hpp"
#include "hbac/GaussianNet.hpp"
#include "hbac/Reinforcement.hpp"
#include "hbac/Rng.hpp"

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>

namespace cli {

class FusedDirectBac {
public:
    static constexpr int kIn = 4, kHidden = 7;

    FusedDirectBac(const hbac::Config& c, std::uint64_t seed)
        : c_(c), plant_(c.plant), init_(hbac::Rng::mix(seed, 1)), noise_(hbac::Rng::mix(seed, 2)),
          start_(hbac::Rng::mix(seed, 3))
    {
        if (c.architecture != hbac::Architecture::Direct || c.hierarchy.levels != 1 || c.levels[0].action.hidden != kHidden
            || c.levels[0].critic.hidden != kHidden || c.levels[0].noise_hold != 1 || c.phases.top_policy != hbac::TopPolicy::Learn)
            throw std::invalid_argument("FusedDirectBac: only the bench's configuration");
        action_.init(init_, c.levels[0].action.init);
        critic_.init(init_, c.levels[0].critic.init);
        startTrial();
    }

    void step()
    {
        const hbac::BacParams& p = c_.levels[0];
        if (!cached_) { // the engine's act(): the action at this input unless learn() left it
            scale(state_, in_);
            action_.forward(in_);
        }
        cached_ = false;
        const double clean = action_.out;
        const double applied = std::clamp(p.noise > 0.0 ? clean + p.noise * noise_.normal() : clean, -1.0, 1.0);
        const double cleanClipped = std::clamp(clean, -1.0, 1.0);
        const hbac::CartPoleState next = plant_.step(state_, plant_.force(applied));
        const bool failed = plant_.failed(next);
        const double r = hbac::reinforcement(c_.reinforcement, next, failed);
        ++stepInTrial_;
        ++steps_;
        if (!std::isfinite(next.x + next.x_dot + next.theta + next.theta_dot + r + applied))
            throw std::runtime_error("FusedDirectBac: diverged");
        Eigen::Matrix<double, kIn, 1> nextIn;
        scale(next, nextIn);
        // Action learning: dp/dy from the critic's input gradient at the noise-free action.
        Eigen::Matrix<double, kIn + 1, 1> x;
        x.head<kIn>() = in_;
        x(kIn) = cleanClipped;
        critic_.forward(x);
        double dy = critic_.inputGradientLast();
        dy += p.saturation_penalty * (clean - cleanClipped);
        action_.learn(dy, p.action.learning_rate, p.action.momentum);
        // Critic learning: TD(0) towards r + gamma p(next, clip(y(next))) or the failure target.
        double target;
        if (failed) {
            const double stay = p.failure_value * std::max(r, 1.0) / (1.0 - p.gamma);
            target = p.failure_target == hbac::FailureTarget::Cost ? r
                : p.failure_target == hbac::FailureTarget::Zero    ? 0.0
                                                                   : r + p.gamma * stay;
        } else {
            action_.forward(nextIn);
            x.head<kIn>() = nextIn;
            x(kIn) = std::clamp(action_.out, -1.0, 1.0);
            critic_.forward(x);
            target = r + p.gamma * critic_.out;
            cached_ = true;
        }
        x.head<kIn>() = in_;
        x(kIn) = applied;
        critic_.forward(x);
        const double td = target - critic_.out;
        if (!std::isfinite(td))
            throw std::runtime_error("FusedDirectBac: diverged");
        critic_.learn(-td, p.critic.learning_rate, p.critic.momentum);
        state_ = next;
        if (failed || stepInTrial_ >= c_.experiment.success_steps) {
            ++trials_;
            startTrial();
        } else {
            in_ = nextIn;
        }
    }

    std::int64_t steps() const { return steps_; }
    int trials() const { return trials_; }
    const hbac::CartPoleState& state() const { return state_; }
    /// The action network's input weights, for comparing with the engine's.
    const Eigen::Matrix<double, kHidden, kIn>& actionW() const { return action_.W; }
    const Eigen::Matrix<double, kHidden, kIn + 1>& criticW() const { return critic_.W; }

private:
    /// A Gaussian network with one output, as GaussianNet computes it (the same loops).
    template <int In>
    struct Net {
        Eigen::Matrix<double, kHidden, In> W, dW, gW;
        Eigen::Matrix<double, kHidden, 1> b, db, net, h, delta;
        Eigen::Matrix<double, 1, kHidden> V, dV;
        double c = 0.0, dc = 0.0, out = 0.0;
        Eigen::Matrix<double, In, 1> x;

        void init(hbac::Rng& rng, const hbac::NetInit& a)
        {
            for (int j = 0; j < kHidden; ++j) {
                for (int i = 0; i < In; ++i)
                    W(j, i) = rng.uniform(-a.input_weight, a.input_weight);
                b(j) = rng.uniform(-a.bias, a.bias);
            }
            for (int j = 0; j < kHidden; ++j)
                V(0, j) = rng.uniform(-a.output_weight, a.output_weight);
            dW.setZero(), db.setZero(), dV.setZero();
        }
        void forward(const Eigen::Matrix<double, In, 1>& input)
        {
            x = input;
            for (int j = 0; j < kHidden; ++j)
                net(j) = b(j);
            for (int i = 0; i < In; ++i)
                for (int j = 0; j < kHidden; ++j)
                    net(j) += W(j, i) * x(i);
            for (int j = 0; j < kHidden; ++j)
                h(j) = hbac::GaussianNet::gaussian(net(j));
            out = c;
            for (int j = 0; j < kHidden; ++j)
                out += V(0, j) * h(j);
        }
        /// d out / d input(In - 1) at the last forward (the critic's action input).
        double inputGradientLast()
        {
            for (int j = 0; j < kHidden; ++j)
                delta(j) = V(0, j) * 1.0 * (-2.0 * net(j) * h(j));
            double s = 0.0;
            for (int j = 0; j < kHidden; ++j)
                s += W(j, In - 1) * delta(j);
            return s;
        }
        /// One momentum step along -dOut * d out / d weights at the last forward.
        void learn(double dOut, double lr, double momentum)
        {
            for (int j = 0; j < kHidden; ++j)
                delta(j) = V(0, j) * dOut * (-2.0 * net(j) * h(j));
            for (int i = 0; i < In; ++i)
                for (int j = 0; j < kHidden; ++j)
                    gW(j, i) = 0.0 + delta(j) * x(i);
            for (int i = 0; i < In; ++i)
                for (int j = 0; j < kHidden; ++j) {
                    dW(j, i) = momentum * dW(j, i) - lr * gW(j, i);
                    W(j, i) += dW(j, i);
                }
            for (int j = 0; j < kHidden; ++j) {
                db(j) = momentum * db(j) - lr * (0.0 + delta(j));
                b(j) += db(j);
            }
            for (int j = 0; j < kHidden; ++j) {
                dV(0, j) = momentum * dV(0, j) - lr * (0.0 + dOut * h(j));
                V(0, j) += dV(0, j);
            }
            dc = momentum * dc - lr * (0.0 + dOut);
            c += dc;
        }
    };

    void startTrial()
    {
        const hbac::StartParams& s = c_.start;
        state_.x = start_.uniform(-s.x, s.x);
        state_.x_dot = start_.uniform(-s.x_dot, s.x_dot);
        state_.theta = start_.uniform(-s.theta_deg, s.theta_deg) * (3.14159265358979323846 / 180.0);
        state_.theta_dot = start_.uniform(-s.theta_dot, s.theta_dot);
        stepInTrial_ = 0;
        cached_ = false;
    }
    void scale(const hbac::CartPoleState& s, Eigen::Matrix<double, kIn, 1>& out) const
    {
        const hbac::InputScaling& k = c_.inputs;
        out(0) = s.x / k.x;
        out(1) = s.x_dot / k.x_dot;
        out(2) = s.theta / (k.theta_deg * (3.14159265358979323846 / 180.0));
        out(3) = s.theta_dot / k.theta_dot;
    }

    hbac::Config c_;
    hbac::CartPole plant_;
    hbac::Rng init_, noise_, start_;
    Net<kIn> action_;
    Net<kIn + 1> critic_;
    hbac::CartPoleState state_{};
    Eigen::Matrix<double, kIn, 1> in_;
    bool cached_ = false;
    int stepInTrial_ = 0, trials_ = 0;
    std::int64_t steps_ = 0;
};

} // namespace cli
