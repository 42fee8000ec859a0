#pragma once
// A feed-forward network with one hidden layer of Gaussian units and linear outputs, the building
// block of every network in Jameson (1990) ("a single hidden layer with (seven) Gaussian
// activation functions and an output layer with linear activation functions", Sec. 2.2).
//
//   net_j = b_j + sum_i W_ji x_i          h_j = exp(-net_j^2)
//   o_k   = c_k + sum_j V_kj h_j
//
// backward() gives the gradient of a scalar loss with respect to the weights and to the inputs
// (the BAC chains critic -> model -> action through input gradients). update() applies gradient
// descent with momentum: Delta_w(t) = -eta * dE/dw + alpha * Delta_w(t-1).
//
// All buffers are allocated at construction; forward, backward and update do not allocate.

#include "hbac/FieldTags.hpp"
#include "hbac/Rng.hpp"

#include <Eigen/Core>

#include <nlohmann/json_fwd.hpp>

namespace hbac {

struct NetInit {
    double input_weight = 0.5;  ///< W_ji ~ U(-a, a)
    double bias = 1.0;          ///< b_j ~ U(-a, a)
    double output_weight = 0.1; ///< V_kj ~ U(-a, a); c_k = 0
    /// An action network's weights from its plan inputs ~ U(-a, a); below 0: as input_weight.
    /// Applied by the hierarchy, which knows which inputs are plans.
    double plan_weight = -1.0;
};

class GaussianNet {
public:
    using Vector = Eigen::VectorXd;
    using Matrix = Eigen::MatrixXd;

    /// Weights (or a gradient, or momentum terms) of one network.
    struct Weights {
        Matrix W; ///< hidden x inputs
        Vector b; ///< hidden
        Matrix V; ///< outputs x hidden
        Vector c; ///< outputs
        Weights() = default;
        Weights(int inputs, int hidden, int outputs);
        void setZero();
        bool allFinite() const { return W.allFinite() && b.allFinite() && V.allFinite() && c.allFinite(); }
    };

    /// Activities of one forward pass, plus the backpropagated deltas of one backward pass.
    struct Activity {
        Vector input;  ///< x
        Vector net;    ///< net_j
        Vector hidden; ///< h_j
        Vector output; ///< o_k
        Vector hiddenDelta; ///< dE/dnet_j from the last backward()
        Activity() = default;
        explicit Activity(const GaussianNet& n);
    };

    GaussianNet() = default;
    GaussianNet(int inputs, int hidden, int outputs);

    int inputs() const { return static_cast<int>(w_.W.cols()); }
    int hidden() const { return static_cast<int>(w_.W.rows()); }
    int outputs() const { return static_cast<int>(w_.V.rows()); }

    void initialize(Rng& rng, const NetInit& init);

    /// The hidden-unit activation exp(-net^2), as forward() computes it.
    static double gaussian(double net);

    /// Forward pass on a.input (which the caller fills); fills net, hidden and output.
    void forward(Activity& a) const;

    /// How backward() gives dE/dw: added to *grad, or written over it (exactly as if *grad were
    /// zeroed first and then added to: 0.0 + term, which keeps a zero's sign as the sum had it).
    enum class Gradient { Add, Set };
    /// Backward pass for dE/do = dOut. Stores dE/dnet in a.hiddenDelta; adds dE/dw to *grad (or,
    /// with Gradient::Set, writes it there) when grad is not null; writes dE/dx to *dIn when dIn is
    /// not null.
    void backward(Activity& a, const Vector& dOut, Weights* grad, Vector* dIn,
                  Gradient mode = Gradient::Add) const;

    /// dE/dx_i for dE/do = dOut, of the inputs first, ..., first + dIn.size() - 1 only (written to
    /// dIn(i - first)), as backward() writes them; stores dE/dnet in a.hiddenDelta.
    void inputGradient(Activity& a, const Vector& dOut, Eigen::Index first, Vector& dIn) const;

    /// Gradient descent with momentum on a gradient dE/dw.
    void update(const Weights& grad, double learningRate, double momentum);

    /// backward(a, dOut, &grad, nullptr, Gradient::Set) then update(grad, learningRate,
    /// momentum), in one pass and without a gradient buffer: the same numbers, bit for bit (each
    /// weight's term 0.0 + dE/dw, then its momentum step). Stores dE/dnet in a.hiddenDelta.
    void descend(Activity& a, const Vector& dOut, double learningRate, double momentum);

    /// Everything that carries over from one step to the next: the weights and the momentum
    /// terms (the activities are recomputed by every pass).
    struct State {
        Weights weights;
        Weights momentum;
        template <class S, class F>
        static void fields(S& s, F&& f)
        {
            f("W", s.weights.W);
            f("b", s.weights.b, fields::AsMatrix{});
            f("V", s.weights.V);
            f("c", s.weights.c, fields::AsMatrix{});
            f("dW", s.momentum.W);
            f("db", s.momentum.b, fields::AsMatrix{});
            f("dV", s.momentum.V);
            f("dc", s.momentum.c, fields::AsMatrix{});
        }
    };
    State state() const { return State{w_, dw_}; }
    /// Throws StateError naming the matrix whose size differs from this network's.
    void setState(const State& s);

    /// Direct access (tests, eq. 64 of response induction).
    Weights& weights() { return w_; }
    const Weights& weights() const { return w_; }
    Weights& momentumTerms() { return dw_; }
    const Weights& momentumTerms() const { return dw_; }
    /// Whether every weight and momentum term is a finite number.
    bool allFinite() const { return w_.allFinite() && dw_.allFinite(); }

private:
    Weights w_;
    Weights dw_; // last weight change, for momentum
    Vector dHidden_;
};

/// {"W", "b", "V", "c", "dW", "db", "dV", "dc"}: the weights and the momentum terms.
void to_json(nlohmann::json& j, const GaussianNet::State& s);
void from_json(const nlohmann::json& j, GaussianNet::State& s);

} // namespace hbac
