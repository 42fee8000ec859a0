// The Gaussian-unit network: forward pass, gradients against finite differences, momentum.
#include "hbac/GaussianNet.hpp"

#include <QtTest>

#include <bit>
#include <cmath>
#include <cstdint>
#include <vector>
#include <functional>

using hbac::GaussianNet;
using Vector = GaussianNet::Vector;

namespace {

/// Loss used for the checks: E = sum_k u_k o_k + 0.5 * sum_k o_k^2, so dE/do = u + o.
double loss(const Vector& o, const Vector& u)
{
    return u.dot(o) + 0.5 * o.squaredNorm();
}

GaussianNet makeNet(int in, int hid, int out, std::uint64_t seed)
{
    GaussianNet n(in, hid, out);
    hbac::Rng rng(seed);
    n.initialize(rng, hbac::NetInit{1.5, 1.0, 0.8});
    for (Eigen::Index k = 0; k < n.weights().c.size(); ++k)
        n.weights().c(k) = 0.1 * static_cast<double>(k + 1);
    return n;
}

double relErr(double a, double b)
{
    return std::abs(a - b) / std::max(1e-6, std::abs(a) + std::abs(b));
}

} // namespace

class TestGaussianNet : public QObject {
    Q_OBJECT
private slots:
    void forwardIsGaussianThenLinear()
    {
        GaussianNet n = makeNet(3, 4, 2, 7);
        GaussianNet::Activity a(n);
        a.input << 0.3, -0.7, 1.1;
        n.forward(a);
        const auto& w = n.weights();
        for (int k = 0; k < 2; ++k) {
            double o = w.c(k);
            for (int j = 0; j < 4; ++j) {
                double net = w.b(j);
                for (int i = 0; i < 3; ++i)
                    net += w.W(j, i) * a.input(i);
                o += w.V(k, j) * std::exp(-net * net);
            }
            QVERIFY(std::abs(a.output(k) - o) < 1e-14);
        }
    }

    void gaussianIsAccurate()
    {
        double worst = 0.0;
        for (double n = -30.0; n <= 30.0; n += 0.001) {
            const double ref = std::exp(-n * n);
            const double got = GaussianNet::gaussian(n);
            if (ref > 1e-300)
                worst = std::max(worst, std::abs(got - ref) / ref);
            else
                QVERIFY(got < 1e-300);
        }
        QVERIFY2(worst < 1e-14, qPrintable(QString::number(worst)));
        QCOMPARE(GaussianNet::gaussian(0.0), 1.0);
    }

    void gradientsMatchFiniteDifferences_data()
    {
        QTest::addColumn<int>("inputs");
        QTest::addColumn<int>("hidden");
        QTest::addColumn<int>("outputs");
        QTest::newRow("critic 4-7-1") << 4 << 7 << 1;
        QTest::newRow("direct critic 5-7-1") << 5 << 7 << 1;
        QTest::newRow("model 5-7-4") << 5 << 7 << 4;
        QTest::newRow("wide 6-12-3") << 6 << 12 << 3;
    }

    void gradientsMatchFiniteDifferences()
    {
        QFETCH(int, inputs);
        QFETCH(int, hidden);
        QFETCH(int, outputs);
        GaussianNet n = makeNet(inputs, hidden, outputs, 11);
        GaussianNet::Activity a(n);
        hbac::Rng rng(5);
        for (int i = 0; i < inputs; ++i)
            a.input(i) = rng.uniform(-1.0, 1.0);
        Vector u(outputs);
        for (int k = 0; k < outputs; ++k)
            u(k) = rng.uniform(-1.0, 1.0);
        const Vector x0 = a.input;

        n.forward(a);
        const Vector dOut = u + a.output;
        GaussianNet::Weights g(inputs, hidden, outputs);
        Vector dIn(inputs);
        n.backward(a, dOut, &g, &dIn);

        auto evalLoss = [&]() {
            GaussianNet::Activity b(n);
            b.input = a.input;
            n.forward(b);
            return loss(b.output, u);
        };
        const double h = 1e-6;
        auto check = [&](double& param, double analytic, const char* what) {
            const double keep = param;
            param = keep + h;
            const double lp = evalLoss();
            param = keep - h;
            const double lm = evalLoss();
            param = keep;
            const double numeric = (lp - lm) / (2 * h);
            QVERIFY2(relErr(numeric, analytic) < 1e-6 || std::abs(numeric - analytic) < 1e-9,
                     qPrintable(QString("%1: numeric %2 analytic %3").arg(what).arg(numeric).arg(analytic)));
        };
        auto& w = n.weights();
        for (int j = 0; j < hidden; ++j) {
            for (int i = 0; i < inputs; ++i)
                check(w.W(j, i), g.W(j, i), "W");
            check(w.b(j), g.b(j), "b");
            for (int k = 0; k < outputs; ++k)
                check(w.V(k, j), g.V(k, j), "V");
        }
        for (int k = 0; k < outputs; ++k)
            check(w.c(k), g.c(k), "c");
        for (int i = 0; i < inputs; ++i)
            check(a.input(i), dIn(i), "input");
        QVERIFY(a.input == x0);
        QVERIFY(g.W.norm() > 1e-3); // the check exercised non-trivial gradients
        QVERIFY(dIn.norm() > 1e-3);
    }

    void backwardAccumulatesIntoGradient()
    {
        GaussianNet n = makeNet(2, 3, 1, 3);
        GaussianNet::Activity a(n);
        a.input << 0.2, 0.4;
        n.forward(a);
        Vector d = Vector::Ones(1);
        GaussianNet::Weights once(2, 3, 1), twice(2, 3, 1);
        n.backward(a, d, &once, nullptr);
        n.backward(a, d, &twice, nullptr);
        n.backward(a, d, &twice, nullptr);
        QVERIFY((twice.W - 2 * once.W).norm() < 1e-15);
        QVERIFY((twice.c - 2 * once.c).norm() < 1e-15);
    }

    /// Gradient::Set writes, over whatever the buffer held, what zeroing it and adding gives, bit
    /// for bit: signed zeros too (an input of 0 or -0, a zero dOut).
    void backwardSetEqualsZeroingThenAdding()
    {
        GaussianNet n = makeNet(3, 4, 2, 5);
        GaussianNet::Activity a(n);
        const double inputs[][3] = {{0.2, -0.4, 0.7}, {0.0, -0.0, 0.3}, {-0.0, 0.0, -0.0}};
        const double douts[][2] = {{1.0, -0.5}, {0.0, -0.0}, {-0.0, 2.0}};
        auto bits = [](const Eigen::MatrixXd& m) {
            std::vector<std::uint64_t> out;
            for (Eigen::Index i = 0; i < m.size(); ++i)
                out.push_back(std::bit_cast<std::uint64_t>(m.data()[i]));
            return out;
        };
        int signedZeros = 0;
        for (const auto& in : inputs)
            for (const auto& d : douts) {
                a.input << in[0], in[1], in[2];
                n.forward(a);
                Vector dOut(2);
                dOut << d[0], d[1];
                GaussianNet::Weights added(3, 4, 2), set(3, 4, 2);
                added.setZero();
                set.W.setConstant(7.0), set.b.setConstant(-3.0), set.V.setConstant(1e300), set.c.setConstant(-0.0);
                n.backward(a, dOut, &added, nullptr);
                n.backward(a, dOut, &set, nullptr, GaussianNet::Gradient::Set);
                QCOMPARE(bits(set.W), bits(added.W));
                QCOMPARE(bits(set.b), bits(added.b));
                QCOMPARE(bits(set.V), bits(added.V));
                QCOMPARE(bits(set.c), bits(added.c));
                for (Eigen::Index i = 0; i < added.W.size(); ++i)
                    signedZeros += added.W.data()[i] == 0.0;
            }
        QVERIFY(signedZeros > 0); // the zeros were exercised
    }

    void descendAndInputGradientEqualBackwardAndUpdate()
    {
        // descend() is backward(Set) then update(), bit for bit, over many steps (momentum
        // carried), with signed zeros among the inputs and output gradients; inputGradient() is
        // the slice of backward()'s dE/dx it asks for.
        GaussianNet one = makeNet(5, 7, 2, 3), two = makeNet(5, 7, 2, 3);
        GaussianNet::Activity a(one), b(two);
        GaussianNet::Weights grad(5, 7, 2);
        hbac::Rng rng(21);
        auto bits = [](const GaussianNet::Weights& w) {
            std::vector<std::uint64_t> out;
            for (const Eigen::MatrixXd* m : {&w.W, &w.V})
                for (Eigen::Index i = 0; i < m->size(); ++i)
                    out.push_back(std::bit_cast<std::uint64_t>(m->data()[i]));
            for (const Eigen::VectorXd* v : {&w.b, &w.c})
                for (Eigen::Index i = 0; i < v->size(); ++i)
                    out.push_back(std::bit_cast<std::uint64_t>((*v)(i)));
            return out;
        };
        for (int step = 0; step < 300; ++step) {
            Vector x(5), dOut(2);
            for (Eigen::Index i = 0; i < 5; ++i)
                x(i) = step % 7 == 0 && i % 2 ? -0.0 : rng.uniform(-2.0, 2.0);
            dOut << (step % 5 == 0 ? -0.0 : rng.uniform(-1.0, 1.0)), rng.uniform(-1.0, 1.0);
            a.input = x, b.input = x;
            one.forward(a), two.forward(b);
            Vector full(5), slice(3);
            one.backward(a, dOut, &grad, &full, GaussianNet::Gradient::Set);
            two.inputGradient(b, dOut, 1, slice);
            QCOMPARE(slice, Vector(full.segment(1, 3)));
            one.update(grad, 0.05, 0.9);
            two.descend(b, dOut, 0.05, 0.9);
            QCOMPARE(bits(two.weights()), bits(one.weights()));
            QCOMPARE(bits(two.momentumTerms()), bits(one.momentumTerms()));
            QCOMPARE(b.hiddenDelta, a.hiddenDelta);
        }
    }

    void updateIsMomentumDescent()
    {
        GaussianNet n = makeNet(2, 3, 1, 9);
        const auto w0 = n.weights();
        GaussianNet::Weights g(2, 3, 1);
        g.W.setConstant(1.0);
        g.b.setConstant(2.0);
        g.V.setConstant(-1.0);
        g.c.setConstant(0.5);
        n.update(g, 0.1, 0.5);
        QVERIFY((n.weights().W - (w0.W.array() - 0.1).matrix()).norm() < 1e-15);
        QVERIFY((n.weights().c - (w0.c.array() - 0.05).matrix()).norm() < 1e-15);
        n.update(g, 0.1, 0.5); // second step: -0.1 g + 0.5 * (previous change)
        QVERIFY((n.weights().W - (w0.W.array() - 0.1 - 0.15).matrix()).norm() < 1e-14);
        QVERIFY((n.weights().V - (w0.V.array() + 0.1 + 0.15).matrix()).norm() < 1e-14);
        QVERIFY((n.momentumTerms().b.array() + 0.3).abs().maxCoeff() < 1e-14);
    }

    void descentLowersTheLoss()
    {
        GaussianNet n = makeNet(4, 7, 1, 21);
        GaussianNet::Activity a(n);
        a.input << 0.1, -0.2, 0.3, 0.4;
        Vector target = Vector::Constant(1, 2.0);
        double first = 0.0, last = 0.0;
        GaussianNet::Weights g(4, 7, 1);
        for (int it = 0; it < 200; ++it) {
            n.forward(a);
            const double e = 0.5 * (a.output - target).squaredNorm();
            if (it == 0)
                first = e;
            last = e;
            g.setZero();
            n.backward(a, a.output - target, &g, nullptr);
            n.update(g, 0.05, 0.5);
        }
        QVERIFY(first > 0.1);
        QVERIFY(last < 1e-6 * first);
    }
};

QTEST_GUILESS_MAIN(TestGaussianNet)
#include "tst_gaussiannet.moc"
