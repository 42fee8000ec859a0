#include "hbac/GaussianNet.hpp"

#include <Eigen/Core>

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
    // Coefficient-based products (lazyProduct) avoid the general matrix-vector kernel, whose
    // set-up costs more than the arithmetic at these sizes; the exponentials are vectorised.
    a.net.noalias() = w_.W.lazyProduct(a.input) + w_.b;
    a.hidden = (-a.net.array().square()).exp().matrix();
    a.output.noalias() = w_.V.lazyProduct(a.hidden) + w_.c;
}

void GaussianNet::backward(Activity& a, const Vector& dOut, Weights* grad, Vector* dIn) const
{
    // d exp(-n^2) / dn = -2 n exp(-n^2)
    a.hiddenDelta.noalias() = w_.V.transpose().lazyProduct(dOut);
    a.hiddenDelta.array() *= -2.0 * a.net.array() * a.hidden.array();
    if (grad) {
        grad->V.noalias() += dOut.lazyProduct(a.hidden.transpose());
        grad->c += dOut;
        grad->W.noalias() += a.hiddenDelta.lazyProduct(a.input.transpose());
        grad->b += a.hiddenDelta;
    }
    if (dIn)
        dIn->noalias() = w_.W.transpose().lazyProduct(a.hiddenDelta);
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
