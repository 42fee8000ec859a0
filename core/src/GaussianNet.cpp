#include "hbac/GaussianNet.hpp"

#include <cmath>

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

void GaussianNet::forward(Activity& a) const
{
    const Eigen::Index nh = w_.W.rows();
    const Eigen::Index ni = w_.W.cols();
    for (Eigen::Index j = 0; j < nh; ++j) {
        double s = w_.b(j);
        for (Eigen::Index i = 0; i < ni; ++i)
            s += w_.W(j, i) * a.input(i);
        a.net(j) = s;
        a.hidden(j) = std::exp(-s * s);
    }
    const Eigen::Index no = w_.V.rows();
    for (Eigen::Index k = 0; k < no; ++k) {
        double s = w_.c(k);
        for (Eigen::Index j = 0; j < nh; ++j)
            s += w_.V(k, j) * a.hidden(j);
        a.output(k) = s;
    }
}

void GaussianNet::backward(Activity& a, const Vector& dOut, Weights* grad, Vector* dIn) const
{
    const Eigen::Index nh = w_.W.rows();
    const Eigen::Index ni = w_.W.cols();
    const Eigen::Index no = w_.V.rows();
    for (Eigen::Index j = 0; j < nh; ++j) {
        double dh = 0.0;
        for (Eigen::Index k = 0; k < no; ++k)
            dh += w_.V(k, j) * dOut(k);
        // d exp(-n^2) / dn = -2 n exp(-n^2)
        a.hiddenDelta(j) = dh * (-2.0 * a.net(j) * a.hidden(j));
    }
    if (grad) {
        for (Eigen::Index k = 0; k < no; ++k) {
            for (Eigen::Index j = 0; j < nh; ++j)
                grad->V(k, j) += dOut(k) * a.hidden(j);
            grad->c(k) += dOut(k);
        }
        for (Eigen::Index j = 0; j < nh; ++j) {
            const double d = a.hiddenDelta(j);
            for (Eigen::Index i = 0; i < ni; ++i)
                grad->W(j, i) += d * a.input(i);
            grad->b(j) += d;
        }
    }
    if (dIn) {
        for (Eigen::Index i = 0; i < ni; ++i) {
            double s = 0.0;
            for (Eigen::Index j = 0; j < nh; ++j)
                s += w_.W(j, i) * a.hiddenDelta(j);
            (*dIn)(i) = s;
        }
    }
}

void GaussianNet::update(const Weights& g, double lr, double momentum)
{
    dw_.W = momentum * dw_.W - lr * g.W;
    dw_.b = momentum * dw_.b - lr * g.b;
    dw_.V = momentum * dw_.V - lr * g.V;
    dw_.c = momentum * dw_.c - lr * g.c;
    w_.W += dw_.W;
    w_.b += dw_.b;
    w_.V += dw_.V;
    w_.c += dw_.c;
}

} // namespace hbac
