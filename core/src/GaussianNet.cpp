#include "hbac/GaussianNet.hpp"

#include "hbac/Fields.hpp"
#include "hbac/StateJson.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>

namespace hbac {

GaussianNet::Weights::Weights(int inputs, int hidden, int outputs)
    : W(Matrix::Zero(hidden, inputs))
    , b(Vector::Zero(hidden))
    , V(Matrix::Zero(outputs, hidden))
    , c(Vector::Zero(outputs))
{
}

void GaussianNet::Weights::setZero()
{
    W.setZero();
    b.setZero();
    V.setZero();
    c.setZero();
}

GaussianNet::Activity::Activity(const GaussianNet& n)
    : input(Vector::Zero(n.inputs()))
    , net(Vector::Zero(n.hidden()))
    , hidden(Vector::Zero(n.hidden()))
    , output(Vector::Zero(n.outputs()))
    , hiddenDelta(Vector::Zero(n.hidden()))
{
}

GaussianNet::GaussianNet(int inputs, int hidden, int outputs)
    : w_(inputs, hidden, outputs)
    , dw_(inputs, hidden, outputs)
    , dHidden_(Vector::Zero(hidden))
{
}

void GaussianNet::initialize(Rng& rng, const NetInit& init)
{
    for (Eigen::Index j = 0; j < w_.W.rows(); ++j) {
        for (Eigen::Index i = 0; i < w_.W.cols(); ++i)
            w_.W(j, i) = rng.uniform(-init.input_weight, init.input_weight);
        w_.b(j) = rng.uniform(-init.bias, init.bias);
    }
    for (Eigen::Index k = 0; k < w_.V.rows(); ++k)
        for (Eigen::Index j = 0; j < w_.V.cols(); ++j)
            w_.V(k, j) = rng.uniform(-init.output_weight, init.output_weight);
    w_.c.setZero();
    dw_.setZero();
}

namespace {

/// exp(x) for x <= 0, to within a few units in the last place: x = k ln 2 + r with
/// |r| <= ln 2 / 2, e^r from its Taylor series to r^13 (first omitted term below 5e-18), and the
/// factor 2^k built in the exponent bits. Arguments below -700 are treated as -700 (e^-700 is
/// about 1e-304). Branch-free plain arithmetic, so the loops that call it vectorise, and the
/// results are the same on every IEEE-754 machine.
inline double expNonPositive(double x)
{
    constexpr double kLog2e = 1.4426950408889634;
    constexpr double kLn2Hi = 6.93147180369123816490e-01; // ln 2 split so that k * kLn2Hi is exact
    constexpr double kLn2Lo = 1.90821492927058770002e-10;
    constexpr double kRound = 6755399441055744.0; // 1.5 * 2^52: adding it rounds to an integer
    x = std::max(x, -700.0);
    const double t = x * kLog2e + kRound;
    const double k = t - kRound;
    const double r = (x - k * kLn2Hi) - k * kLn2Lo;
    double p = 1.0 / 6227020800.0;
    p = p * r + 1.0 / 479001600.0;
    p = p * r + 1.0 / 39916800.0;
    p = p * r + 1.0 / 3628800.0;
    p = p * r + 1.0 / 362880.0;
    p = p * r + 1.0 / 40320.0;
    p = p * r + 1.0 / 5040.0;
    p = p * r + 1.0 / 720.0;
    p = p * r + 1.0 / 120.0;
    p = p * r + 1.0 / 24.0;
    p = p * r + 1.0 / 6.0;
    p = p * r + 0.5;
    p = p * r + 1.0;
    p = p * r + 1.0;
    // The low bits of t hold k; 2^k has the biased exponent k + 1023 (>= 13 here).
    const std::int64_t ki = std::bit_cast<std::int64_t>(t) - std::bit_cast<std::int64_t>(kRound);
    return p * std::bit_cast<double>(static_cast<std::uint64_t>(ki + 1023) << 52);
}

} // namespace

double GaussianNet::gaussian(double net)
{
    return expNonPositive(-net * net);
}

void GaussianNet::forward(Activity& a) const
{
    // Plain loops over contiguous column-major storage: at these sizes they beat general matrix
    // kernels, and the inner loops over hidden units vectorise.
    const Eigen::Index nh = w_.W.rows(), ni = w_.W.cols(), no = w_.V.rows();
    const double* W = w_.W.data();
    const double* x = a.input.data();
    double* net = a.net.data();
    double* h = a.hidden.data();
    for (Eigen::Index j = 0; j < nh; ++j)
        net[j] = w_.b(j);
    for (Eigen::Index i = 0; i < ni; ++i) {
        const double xi = x[i];
        const double* col = W + i * nh;
        for (Eigen::Index j = 0; j < nh; ++j)
            net[j] += col[j] * xi;
    }
    for (Eigen::Index j = 0; j < nh; ++j)
        h[j] = expNonPositive(-net[j] * net[j]);
    const double* V = w_.V.data();
    for (Eigen::Index k = 0; k < no; ++k) {
        double o = w_.c(k);
        for (Eigen::Index j = 0; j < nh; ++j)
            o += V[k + j * no] * h[j];
        a.output(k) = o;
    }
}

namespace {

/// dE/dw of one backward pass into `grad`: with `Set`, 0.0 + term (the sum a zeroed buffer
/// would hold, signed zeros included) without the zeroing.
template <bool Set>
void gradientInto(GaussianNet::Weights& grad, const double* dOut, const double* h, const double* delta,
                  const double* x, Eigen::Index nh, Eigen::Index ni, Eigen::Index no)
{
    auto put = [](double& g, double term) {
        if constexpr (Set)
            g = 0.0 + term;
        else
            g += term;
    };
    double* gV = grad.V.data();
    for (Eigen::Index j = 0; j < nh; ++j)
        for (Eigen::Index k = 0; k < no; ++k)
            put(gV[k + j * no], dOut[k] * h[j]);
    for (Eigen::Index k = 0; k < no; ++k)
        put(grad.c(k), dOut[k]);
    double* gW = grad.W.data();
    for (Eigen::Index i = 0; i < ni; ++i) {
        const double xi = x[i];
        double* col = gW + i * nh;
        for (Eigen::Index j = 0; j < nh; ++j)
            put(col[j], delta[j] * xi);
    }
    for (Eigen::Index j = 0; j < nh; ++j)
        put(grad.b(j), delta[j]);
}

/// dE/dnet_j into a.hiddenDelta for dE/do = dOut: d exp(-n^2) / dn = -2 n exp(-n^2).
void hiddenDeltas(const GaussianNet::Weights& w, GaussianNet::Activity& a, const double* dOut)
{
    const Eigen::Index nh = w.W.rows(), no = w.V.rows();
    const double* V = w.V.data();
    const double* net = a.net.data();
    const double* h = a.hidden.data();
    double* delta = a.hiddenDelta.data();
    for (Eigen::Index j = 0; j < nh; ++j) {
        double dh = 0.0;
        for (Eigen::Index k = 0; k < no; ++k)
            dh += V[k + j * no] * dOut[k];
        delta[j] = dh * (-2.0 * net[j] * h[j]);
    }
}

/// dE/dx_i = sum_j W_ji dE/dnet_j of the inputs first, ..., first + count - 1, into out.
void inputsGradient(const GaussianNet::Weights& w, const double* delta, Eigen::Index first, Eigen::Index count,
                    double* out)
{
    const Eigen::Index nh = w.W.rows();
    const double* W = w.W.data();
    for (Eigen::Index i = 0; i < count; ++i) {
        const double* col = W + (first + i) * nh;
        double s = 0.0;
        for (Eigen::Index j = 0; j < nh; ++j)
            s += col[j] * delta[j];
        out[i] = s;
    }
}

} // namespace

void GaussianNet::backward(Activity& a, const Vector& dOut, Weights* grad, Vector* dIn, Gradient mode) const
{
    const Eigen::Index nh = w_.W.rows(), ni = w_.W.cols(), no = w_.V.rows();
    hiddenDeltas(w_, a, dOut.data());
    const double* h = a.hidden.data();
    const double* delta = a.hiddenDelta.data();
    if (grad) {
        if (mode == Gradient::Set)
            gradientInto<true>(*grad, dOut.data(), h, delta, a.input.data(), nh, ni, no);
        else
            gradientInto<false>(*grad, dOut.data(), h, delta, a.input.data(), nh, ni, no);
    }
    if (dIn)
        inputsGradient(w_, delta, 0, ni, dIn->data());
}

void GaussianNet::inputGradient(Activity& a, const Vector& dOut, Eigen::Index first, Vector& dIn) const
{
    hiddenDeltas(w_, a, dOut.data());
    inputsGradient(w_, a.hiddenDelta.data(), first, dIn.size(), dIn.data());
}

namespace {

/// One momentum step of n weights, Delta_w = momentum * Delta_w - lr * dE/dw(i), then w += Delta_w:
/// update() takes dE/dw from a gradient buffer, descend() as it computes it.
template <class Gradient>
void momentumStep(double* __restrict w, double* __restrict dw, Eigen::Index n, double lr, double momentum,
                  Gradient gradient)
{
    for (Eigen::Index i = 0; i < n; ++i) {
        dw[i] = momentum * dw[i] - lr * gradient(i);
        w[i] += dw[i];
    }
}

} // namespace

void GaussianNet::update(const Weights& g, double lr, double momentum)
{
    auto step = [lr, momentum](double* w, double* dw, const double* grad, Eigen::Index n) {
        momentumStep(w, dw, n, lr, momentum, [grad](Eigen::Index i) { return grad[i]; });
    };
    step(w_.W.data(), dw_.W.data(), g.W.data(), w_.W.size());
    step(w_.b.data(), dw_.b.data(), g.b.data(), w_.b.size());
    step(w_.V.data(), dw_.V.data(), g.V.data(), w_.V.size());
    step(w_.c.data(), dw_.c.data(), g.c.data(), w_.c.size());
}

void GaussianNet::descend(Activity& a, const Vector& dOut, double lr, double momentum)
{
    const Eigen::Index nh = w_.W.rows(), ni = w_.W.cols(), no = w_.V.rows();
    hiddenDeltas(w_, a, dOut.data());
    const double* __restrict h = a.hidden.data();
    const double* __restrict delta = a.hiddenDelta.data();
    const double* __restrict x = a.input.data();
    const double* __restrict g = dOut.data();
    // Each term as backward() would have written it to a zeroed buffer: 0.0 + term.
    auto step = [lr, momentum](double* w, double* dw, Eigen::Index n, auto term) {
        momentumStep(w, dw, n, lr, momentum, [&term](Eigen::Index i) { return 0.0 + term(i); });
    };
    for (Eigen::Index i = 0; i < ni; ++i) {
        const double xi = x[i];
        step(w_.W.data() + i * nh, dw_.W.data() + i * nh, nh, [&](Eigen::Index j) { return delta[j] * xi; });
    }
    step(w_.b.data(), dw_.b.data(), nh, [&](Eigen::Index j) { return delta[j]; });
    for (Eigen::Index j = 0; j < nh; ++j) {
        const double hj = h[j];
        step(w_.V.data() + j * no, dw_.V.data() + j * no, no, [&](Eigen::Index k) { return g[k] * hj; });
    }
    step(w_.c.data(), dw_.c.data(), no, [&](Eigen::Index k) { return g[k]; });
}

void GaussianNet::setState(const State& s)
{
    using statejson::requireSize;
    const Eigen::Index ni = w_.W.cols(), nh = w_.W.rows(), no = w_.V.rows();
    for (const auto& [w, prefix] : {std::pair{&s.weights, ""}, std::pair{&s.momentum, "d"}}) {
        const std::string p = prefix;
        requireSize(w->W, nh, ni, p + "W");
        requireSize(w->b, nh, p + "b");
        requireSize(w->V, no, nh, p + "V");
        requireSize(w->c, no, p + "c");
    }
    w_ = s.weights;
    dw_ = s.momentum;
}

void to_json(nlohmann::json& j, const GaussianNet::State& s)
{
    j = fields::toJson(s);
}

void from_json(const nlohmann::json& j, GaussianNet::State& s)
{
    fields::fromJson(j, s);
}

} // namespace hbac
