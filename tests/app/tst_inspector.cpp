// The network inspector: the core's view of a network against an independent forward pass, the
// critic's slice against the trainer's own p, learning left bit-for-bit alone by inspection, the
// drawing and its tooltips, and the worker answering while it trains.
#include "NetworkInspector.h"
#include "TrainingWorker.h"

#include "hbac/AgentFile.hpp"
#include "hbac/Config.hpp"
#include "hbac/DirectBac.hpp"
#include "hbac/IndirectBac.hpp"
#include "hbac/Records.hpp"
#include "hbac/Inspect.hpp"
#include "hbac/Trainer.hpp"

#include <qcustomplot.h>

#include <QtTest>

#include <QComboBox>
#include <QHelpEvent>
#include <QSignalSpy>
#include <QThread>
#include <QToolTip>

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstring>
#include <memory>

using hbac::NetworkKind;

namespace {
constexpr double kDeg = 3.14159265358979323846 / 180.0;

hbac::Config preset(const char* name)
{
    return hbac::loadPreset(std::string(HBAC_SOURCE_DIR "/presets/") + name);
}

/// A single-level run (Indirect or Direct) at 50 Hz.
hbac::Config single(bool direct)
{
    return preset(direct ? "table1-case4-direct-50hz.json" : "table1-case1-indirect-50hz.json");
}

/// The two-level Indirect BAC, its model phases short so that a test reaches phase II.
hbac::Config twoLevel()
{
    hbac::Config c = preset("table2-indirect-erl.json");
    c.levels[0].model.train_steps = 400;
    c.levels[1].model.train_steps = 400;
    return c;
}

hbac::NetworkView look(const hbac::Trainer& t, int level, NetworkKind kind, int grid = 0)
{
    hbac::InspectRequest r;
    r.level = level;
    r.kind = kind;
    r.grid = grid;
    return hbac::inspect(t, r);
}

/// Lets pending layout requests run (before a screenshot).
void settle()
{
    QCoreApplication::sendPostedEvents();
    QCoreApplication::processEvents();
}

bool sameState(const hbac::CartPoleState& a, const hbac::CartPoleState& b)
{
    return std::memcmp(&a, &b, sizeof a) == 0;
}

/// Compares the view's activities with a forward pass of its own weights, written out here.
void checkForwardPass(const hbac::NetworkView& v)
{
    QVERIFY2(v.available, v.unavailable.c_str());
    const auto& w = v.weights;
    QCOMPARE(static_cast<int>(w.W.cols()), v.inputCount());
    QCOMPARE(static_cast<int>(w.W.rows()), v.hiddenCount());
    QCOMPARE(static_cast<int>(w.V.rows()), v.outputCount());
    QCOMPARE(static_cast<int>(v.inputs.size()), v.inputCount());
    QCOMPARE(static_cast<int>(v.outputs.size()), v.outputCount());
    QVERIFY(v.hiddenCount() > 0);
    for (int j = 0; j < v.hiddenCount(); ++j) {
        double net = w.b(j);
        for (int i = 0; i < v.inputCount(); ++i)
            net += w.W(j, i) * v.input(i);
        const double h = std::exp(-net * net);
        QVERIFY2(std::abs(v.net(j) - net) <= 1e-12 * (1 + std::abs(net)), qPrintable(QString::number(j)));
        QVERIFY2(std::abs(v.hidden(j) - h) <= 1e-13, qPrintable(QString::number(j)));
    }
    for (int k = 0; k < v.outputCount(); ++k) {
        double o = w.c(k);
        for (int j = 0; j < v.hiddenCount(); ++j)
            o += w.V(k, j) * std::exp(-v.net(j) * v.net(j));
        QVERIFY2(std::abs(v.output(k) - o) <= 1e-12 * (1 + std::abs(o)), qPrintable(QString::number(k)));
    }
}

/// The scaled state as the first four inputs (x / 2.4 m, ...), written out here.
void checkStateInputs(const hbac::NetworkView& v, const hbac::Config& c)
{
    const hbac::CartPoleState& s = v.state;
    QCOMPARE(v.input(0), s.x / c.inputs.x);
    QCOMPARE(v.input(1), s.x_dot / c.inputs.x_dot);
    QCOMPARE(v.input(2), s.theta / (c.inputs.theta_deg * kDeg));
    QCOMPARE(v.input(3), s.theta_dot / c.inputs.theta_dot);
    QCOMPARE(QString::fromStdString(v.inputs[2].name), QStringLiteral("θ"));
    QCOMPARE(v.inputs[2].toPhysical, c.inputs.theta_deg);
}
} // namespace

class TestInspector : public QObject {
    Q_OBJECT
private slots:
    void initTestCase()
    {
        QLocale::setDefault(QLocale::c());
        qRegisterMetaType<hbac::Config>("hbac::Config");
    }

    void aLevelIsShownWhatItSees()
    {
        // hierarchy.roles = auto: the high level sees x and x_dot only; the inspector shows its
        // networks at the inputs the run gives them (theta, theta_dot 0), the low level's at all four.
        hbac::Config c = preset("roles-auto.json");
        hbac::Trainer t(c, 4);
        for (int k = 0; k < 500; ++k)
            t.step();
        QVERIFY(std::abs(t.state().theta) > 0.0);
        const hbac::NetworkView high = look(t, 2, NetworkKind::Action);
        QCOMPARE(high.input(0), high.state.x / c.inputs.x);
        QCOMPARE(high.input(2), 0.0);
        QCOMPARE(high.input(3), 0.0);
        checkForwardPass(high);
        checkStateInputs(look(t, 1, NetworkKind::Action), c);
    }

    void activitiesAreAForwardPassOfTheWeights()
    {
        for (bool direct : {false, true}) {
            const hbac::Config c = single(direct);
            hbac::Trainer t(c, 11);
            while (t.run().pretrainingLeft() > 0)
                t.step();
            for (int k = 0; k < 300; ++k)
                t.step();
            for (NetworkKind kind : {NetworkKind::Action, NetworkKind::Model, NetworkKind::Critic}) {
                if (direct && kind == NetworkKind::Model)
                    continue;
                const hbac::NetworkView v = look(t, 1, kind);
                checkForwardPass(v);
                if (QTest::currentTestFailed())
                    return;
                checkStateInputs(v, c);
                QCOMPARE(v.totalSteps, qint64(300));
                QVERIFY(sameState(v.state, t.state()));
            }
            // The action network's output is the noise-free action y; the Direct critic sees it
            // (clipped) as its fifth input.
            const hbac::NetworkView a = look(t, 1, NetworkKind::Action);
            QCOMPARE(a.outputCount(), 1);
            QCOMPARE(QString::fromStdString(a.outputs[0].name), QStringLiteral("y"));
            const hbac::NetworkView cr = look(t, 1, NetworkKind::Critic);
            QCOMPARE(QString::fromStdString(cr.outputs[0].name), QStringLiteral("p"));
            QCOMPARE(cr.inputCount(), direct ? 5 : 4);
            if (direct)
                QCOMPARE(cr.input(4), std::clamp(a.output(0), -1.0, 1.0));
            // The weights are the live network's.
            const hbac::GaussianNet& live = t.run().level(0).bac->criticNetwork().net();
            QVERIFY(cr.weights.W == live.weights().W);
            QVERIFY(cr.weights.V == live.weights().V);
            QVERIFY(cr.weights.b == live.weights().b);
        }
        // Every network of both levels of a hierarchy, with the plan as level 1's fifth input.
        const hbac::Config c = twoLevel();
        hbac::Trainer t(c, 5);
        for (int k = 0; k < 1500; ++k)
            t.step();
        for (int level : {1, 2})
            for (NetworkKind kind : {NetworkKind::Action, NetworkKind::Model, NetworkKind::Critic}) {
                const hbac::NetworkView v = look(t, level, kind);
                checkForwardPass(v);
                if (QTest::currentTestFailed())
                    return;
                checkStateInputs(v, c);
            }
        const hbac::NetworkView a1 = look(t, 1, NetworkKind::Action);
        QCOMPARE(a1.inputCount(), 5);
        QCOMPARE(QString::fromStdString(a1.inputs[4].name), QStringLiteral("Y_1"));
        QCOMPARE(a1.input(4), t.plan(0));
        const hbac::NetworkView m2 = look(t, 2, NetworkKind::Model);
        QCOMPARE(m2.inputCount(), 5); // the state and the level's plan output
        QCOMPARE(QString::fromStdString(m2.inputs[4].name), QStringLiteral("Y_1"));
        QCOMPARE(m2.outputCount(), 4);
        QCOMPARE(QString::fromStdString(m2.outputs[2].name), QStringLiteral("Δθ"));
        QCOMPARE(look(t, 2, NetworkKind::Critic).inputCount(), 4); // the top level has no plan
    }

    void missingNetworksSayWhy()
    {
        hbac::Trainer direct(single(true), 3);
        const hbac::NetworkView m = look(direct, 1, NetworkKind::Model);
        QVERIFY(!m.available);
        QVERIFY(QString::fromStdString(m.unavailable).contains("Direct BAC has no model"));
        QCOMPARE(m.hiddenCount(), 0);
        const hbac::NetworkView l2 = look(direct, 2, NetworkKind::Critic);
        QVERIFY(!l2.available);
        QVERIFY(QString::fromStdString(l2.unavailable).contains("single-level"));
        hbac::Trainer two(twoLevel(), 3);
        QVERIFY(!look(two, 3, NetworkKind::Action).available);
        QVERIFY(!look(two, 0, NetworkKind::Action).available);
        QVERIFY(look(two, 2, NetworkKind::Action).available);
        QVERIFY(hbac::networkKindFromString("Critic") == NetworkKind::Critic);
        QVERIFY(!hbac::networkKindFromString("actor"));
        QVERIFY(hbac::sliceAxesFromString("theta-theta_dot") == hbac::SliceAxes::ThetaThetaDot);
    }

    void sliceThroughTheStateMatchesTheCriticValue()
    {
        struct Case {
            hbac::Config config;
            int steps;
        };
        for (const Case& cs : {Case{single(false), 400}, Case{single(true), 400}, Case{twoLevel(), 1500}}) {
            hbac::Trainer t(cs.config, 21);
            for (int k = 0; k < cs.steps; ++k)
                t.step();
            for (hbac::SliceAxes axes : {hbac::SliceAxes::ThetaX, hbac::SliceAxes::ThetaThetaDot}) {
                const bool rate = axes == hbac::SliceAxes::ThetaThetaDot;
                const hbac::CartPoleState s = t.state();
                const double vNow = rate ? s.theta_dot : s.x;
                // A grid centred on the current state: its middle point is the state.
                hbac::InspectRequest r;
                r.level = 1;
                r.kind = NetworkKind::Critic;
                r.axes = axes;
                r.grid = 21;
                r.hMin = s.theta / kDeg - 4.0;
                r.hMax = s.theta / kDeg + 4.0;
                r.vMin = vNow - 0.5;
                r.vMax = vNow + 0.5;
                const hbac::NetworkView v = hbac::inspect(t, r);
                QVERIFY(v.slice);
                const hbac::CriticSlice& sl = *v.slice;
                QCOMPARE(sl.n, 21);
                QCOMPARE(static_cast<int>(sl.p.size()), 21 * 21);
                const double p = t.criticValue();
                QVERIFY2(std::abs(sl.at(10, 10) - p) <= 1e-9 * (1 + std::abs(p)),
                         qPrintable(QString("%1 vs %2").arg(sl.at(10, 10)).arg(p)));
                QVERIFY(std::abs(sl.pState - p) <= 1e-12 * (1 + std::abs(p)));
                QVERIFY(std::abs(v.output(0) - p) <= 1e-12 * (1 + std::abs(p)));
                QVERIFY(std::abs(sl.hState - s.theta / kDeg) < 1e-12);
                QVERIFY(sl.pMax > sl.pMin); // p varies over the slice
                // Another grid point: the state with theta and the slice variable moved there.
                hbac::CartPoleState q = s;
                q.theta = sl.h(3) * kDeg;
                (rate ? q.theta_dot : q.x) = sl.v(17);
                hbac::InspectRequest rq = r;
                rq.hMin = rq.hMax = sl.h(3);
                rq.vMin = rq.vMax = sl.v(17);
                rq.grid = 2;
                QVERIFY(std::abs(hbac::inspect(t, rq).slice->at(1, 1) - sl.at(3, 17)) < 1e-12);
            }
            // Default ranges: the failure limits, and +-inputs.theta_dot for theta_dot.
            hbac::NetworkView d = look(t, 1, NetworkKind::Critic, 9);
            QVERIFY(d.slice);
            QCOMPARE(d.slice->hMin, -cs.config.plant.theta_limit_deg);
            QCOMPARE(d.slice->hMax, cs.config.plant.theta_limit_deg);
            QCOMPARE(d.slice->vMin, -cs.config.plant.x_limit);
            QCOMPARE(d.slice->vMax, cs.config.plant.x_limit);
            QCOMPARE(QString::fromStdString(d.slice->vUnit), QStringLiteral("m"));
        }
    }

    void inspectionLeavesLearningBitIdentical()
    {
        struct Case {
            hbac::Config config;
            int steps;
        };
        for (const Case& cs : {Case{single(false), 3000}, Case{single(true), 3000}, Case{twoLevel(), 3000}}) {
            hbac::Trainer a(cs.config, 8), b(cs.config, 8);
            // Through the single level's pretraining, and 3000 steps beyond it.
            const std::int64_t steps = cs.steps + a.run().pretrainingLeft();
            const int levels = a.levels();
            for (std::int64_t k = 0; k < steps; ++k) {
                if (k % 3 == 0) {
                    const int level = 1 + static_cast<int>((k / 3) % levels);
                    const auto kind = static_cast<NetworkKind>((k / 3) % 3);
                    hbac::InspectRequest r;
                    r.level = level;
                    r.kind = kind;
                    r.grid = 7;
                    r.axes = (k / 7) % 2 ? hbac::SliceAxes::ThetaX : hbac::SliceAxes::ThetaThetaDot;
                    (void)hbac::inspect(a, r);
                    (void)hbac::inspect(a, hbac::InspectRequest{});
                }
                const hbac::StepInfo& ia = a.step();
                const hbac::StepInfo& ib = b.step();
                QVERIFY(sameState(ia.state, ib.state));
                QCOMPARE(ia.action, ib.action);
                QCOMPARE(ia.reinforcement, ib.reinforcement);
                if (a.finished())
                    break;
            }
            QCOMPARE(a.totalSteps(), b.totalSteps());
            QCOMPARE(a.trials(), b.trials());
            QVERIFY(a.trials() > 3);
            for (int i = 0; i < a.trials(); ++i)
                QCOMPARE(a.trialSteps(i), b.trialSteps(i));
            // Every weight, momentum term, generator state and counter.
            QVERIFY(hbac::agentToJson(a) == hbac::agentToJson(b));
        }
    }

    void widgetDrawsTheNetworkAndNamesValues()
    {
        hbac::Trainer t(single(false), 4);
        for (int k = 0; k < 200; ++k)
            t.step();
        NetworkInspector w;
        QSignalSpy requests(&w, &NetworkInspector::inspectionRequested);
        w.setRefreshInterval(50);
        w.resize(720, 860);
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        QVERIFY(requests.count() >= 1);
        QCOMPARE(requests.last().at(0).toInt(), 1);
        QCOMPARE(requests.last().at(1).toString(), QStringLiteral("critic"));
        QCOMPARE(requests.last().at(2).toString(), QStringLiteral("theta-x"));
        QCOMPARE(requests.last().at(3).toInt(), w.gridSize());

        w.setView(look(t, 1, NetworkKind::Critic, w.gridSize()));
        QVERIFY(w.unavailableText().isEmpty());
        QVERIFY(w.sliceShown());
        NetworkDiagram* d = w.diagram();
        QCOMPARE(d->inputNodes(), 4);
        QCOMPARE(d->hiddenNodes(), 7);
        QCOMPARE(d->outputNodes(), 1);
        const hbac::NetworkView& v = w.currentView();
        for (int j = 0; j < 7; ++j) {
            const QString tip = d->toolTipAt(d->hiddenCentre(j));
            const QString n = QString::number(j + 1);
            const QString act = "h_" + n + " = exp(−net_" + n + "²) = " + QString::number(v.hidden(j), 'f', 4);
            QVERIFY2(tip.contains(act), qPrintable(tip + " / " + act));
        }
        // The real tooltip event shows the same text.
        const QPoint at = d->hiddenCentre(2).toPoint();
        QHelpEvent help(QEvent::ToolTip, at, d->mapToGlobal(at));
        QApplication::sendEvent(d, &help);
        QTRY_VERIFY(QToolTip::isVisible());
        QCOMPARE(QToolTip::text(), d->toolTipAt(d->hiddenCentre(2)));
        QToolTip::hideText();
        // An input shows its scaled value and its value in plant units; a weight between two
        // nodes shows its value; empty space shows nothing.
        QVERIFY(d->toolTipAt(d->inputCentre(2)).contains(QStringLiteral("θ = ")));
        QVERIFY(d->toolTipAt(d->inputCentre(2)).contains(QStringLiteral(" deg")));
        QVERIFY(d->toolTipAt(d->outputCentre(0)).contains(QStringLiteral("p = ")));
        const QPointF mid = (d->inputCentre(3) + d->hiddenCentre(6)) / 2;
        QVERIFY2(d->toolTipAt(mid).startsWith(QStringLiteral("Weight W_7,4")), qPrintable(d->toolTipAt(mid)));
        QVERIFY(d->toolTipAt(mid).contains(QString::number(v.weights.W(6, 3), 'g', 4)));
        QVERIFY(d->toolTipAt(QPointF(2, 2)).isEmpty());
        // The heat map at the current state reads p there (to the grid's resolution).
        QCustomPlot* plot = w.slicePlot();
        plot->replot();
        const QString sliceTip = w.sliceToolTipAt(w.slicePixel(0.0, 0.0));
        QVERIFY2(sliceTip.contains(QStringLiteral("θ = 0 deg, x = 0 m")), qPrintable(sliceTip));
        QCOMPARE(plot->xAxis->label(), QStringLiteral("pole angle θ [deg]"));
        QCOMPARE(plot->yAxis->label(), QStringLiteral("cart position x [m]"));

        // A request follows the timer while visible, and none while hidden.
        QTRY_VERIFY_WITH_TIMEOUT(requests.count() >= 3, 10000);
        const QString shot = qEnvironmentVariable("HBAC_INSPECTOR_SHOT");
        if (!shot.isEmpty()) {
            settle(), w.grab().save(shot + "-critic.png");
            QFont big = w.font();
            big.setPointSizeF(big.pointSizeF() * 1.6);
            w.setFont(big);
            w.resize(1000, 1180);
            w.setView(look(t, 1, NetworkKind::Critic, w.gridSize()));
            settle(), w.grab().save(shot + "-critic-large.png");
            w.setFont(QFont());
            w.resize(720, 860);
            QPalette dark = w.palette();
            dark.setColor(QPalette::Window, QColor(45, 45, 48));
            dark.setColor(QPalette::WindowText, QColor(225, 225, 225));
            dark.setColor(QPalette::Base, QColor(30, 30, 32));
            dark.setColor(QPalette::Text, QColor(225, 225, 225));
            dark.setColor(QPalette::Button, QColor(45, 45, 48));
            dark.setColor(QPalette::ButtonText, QColor(225, 225, 225));
            const QPalette light = w.palette();
            w.setPalette(dark);
            w.setSliceAxes("theta-theta_dot");
            hbac::InspectRequest r;
            r.grid = w.gridSize();
            r.axes = hbac::SliceAxes::ThetaThetaDot;
            w.setView(hbac::inspect(t, r));
            settle(), w.grab().save(shot + "-critic-dark.png");
            w.setPalette(light);
            w.setSliceAxes("theta-x");
        }
        // Hidden, it asks for nothing: its refresh timer is stopped, and shown again it runs.
        auto* refresh = w.findChild<QTimer*>("refreshTimer");
        QVERIFY(refresh && refresh->isActive());
        w.hide();
        QVERIFY(!refresh->isActive());
        w.show();
        QVERIFY(refresh->isActive());

        // The action network of a hierarchy's level 1: the plan input makes five.
        hbac::Trainer two(twoLevel(), 6);
        for (int k = 0; k < 800; ++k)
            two.step();
        w.setSelection(1, "action");
        QCOMPARE(requests.last().at(1).toString(), QStringLiteral("action"));
        QCOMPARE(requests.last().at(3).toInt(), 0); // no slice but for a critic
        w.setView(look(two, 1, NetworkKind::Critic)); // an answer for the old selection: dropped
        QVERIFY(w.currentView().kind == NetworkKind::Critic);
        QCOMPARE(w.currentView().inputCount(), 4);
        w.setView(look(two, 1, NetworkKind::Action));
        QCOMPARE(d->inputNodes(), 5);
        QVERIFY(!w.sliceShown());
        QVERIFY(d->toolTipAt(d->inputCentre(4)).contains(QString::fromUtf8("Y₁")));
        if (!shot.isEmpty())
            settle(), w.grab().save(shot + "-action.png");

        // Networks the run lacks.
        hbac::Trainer direct(single(true), 4);
        w.setSelection(1, "model");
        w.setView(look(direct, 1, NetworkKind::Model));
        QVERIFY(w.unavailableText().contains(QStringLiteral("Not available")));
        QVERIFY(w.unavailableText().contains(QStringLiteral("Direct BAC has no model")));
        QCOMPARE(d->hiddenNodes(), 0);
        if (!shot.isEmpty())
            settle(), w.grab().save(shot + "-unavailable.png");
        w.setSelection(2, "critic");
        w.setView(look(direct, 2, NetworkKind::Critic, 11));
        QVERIFY(w.unavailableText().contains(QStringLiteral("single-level")));
        QVERIFY(w.levelBox()->itemText(1).contains(QStringLiteral("not in this run")));
        w.setSelection(1, "critic");
        w.setView(look(direct, 1, NetworkKind::Critic, 11));
        QVERIFY(w.unavailableText().isEmpty());
        QCOMPARE(d->inputNodes(), 5); // the Direct critic sees the action too
    }

    void workerAnswersWhileTraining()
    {
        auto* worker = new TrainingWorker;
        QThread thread;
        worker->moveToThread(&thread);
        connect(&thread, &QThread::finished, worker, &QObject::deleteLater);
        thread.start();
        // Stops the worker and its thread however the test ends.
        struct Stop {
            TrainingWorker* worker;
            QThread& thread;
            ~Stop()
            {
                QMetaObject::invokeMethod(worker, &TrainingWorker::shutdown, Qt::BlockingQueuedConnection);
                thread.quit();
                thread.wait();
            }
        } stop{worker, thread};
        QSignalSpy views(worker, &TrainingWorker::networkInspected);
        QMetaObject::invokeMethod(worker, "load", Q_ARG(hbac::Config, twoLevel()), Q_ARG(quint64, 9));
        QMetaObject::invokeMethod(worker, "setSpeed", Q_ARG(double, 1.0), Q_ARG(bool, true));
        QMetaObject::invokeMethod(worker, "start");
        QTRY_VERIFY_WITH_TIMEOUT(worker->stepsDone() > 2000, 10000);

        QMetaObject::invokeMethod(worker, "inspect", Q_ARG(int, 1), Q_ARG(QString, "critic"),
                                  Q_ARG(QString, "theta-theta_dot"), Q_ARG(int, 31));
        QTRY_VERIFY_WITH_TIMEOUT(views.count() == 1, 5000);
        const auto first = qvariant_cast<hbac::NetworkView>(views.at(0).at(0));
        QVERIFY(first.available);
        QCOMPARE(first.levels, 2);
        QVERIFY(first.slice);
        QCOMPARE(first.slice->n, 31);
        QCOMPARE(QString::fromStdString(first.slice->vName), QStringLiteral("dθ/dt"));
        QVERIFY(first.totalSteps > 2000);

        // The widget wired to the worker stays live while the run goes on.
        NetworkInspector w;
        w.setRefreshInterval(50);
        connect(&w, &NetworkInspector::inspectionRequested, worker, &TrainingWorker::inspect);
        connect(worker, &TrainingWorker::networkInspected, &w, &NetworkInspector::setView);
        w.setSelection(2, "action");
        w.show();
        QTRY_VERIFY_WITH_TIMEOUT(w.currentView().available && w.currentView().level == 2, 5000);
        const qint64 seen = w.currentView().totalSteps;
        QTRY_VERIFY_WITH_TIMEOUT(w.currentView().totalSteps > seen, 5000);
        QCOMPARE(w.diagram()->inputNodes(), 4);
        QVERIFY(worker->stepsDone() > first.totalSteps);

        // A request for a network that does not exist is answered with the reason.
        disconnect(&w, nullptr, worker, nullptr);
        const auto before = views.count();
        QMetaObject::invokeMethod(worker, "inspect", Q_ARG(int, 1), Q_ARG(QString, "thing"),
                                  Q_ARG(QString, "theta-x"), Q_ARG(int, 0));
        auto refused = [&] {
            for (auto i = before; i < views.count(); ++i) {
                const auto v = qvariant_cast<hbac::NetworkView>(views.at(i).at(0));
                if (!v.available && QString::fromStdString(v.unavailable).contains("Unknown network"))
                    return true;
            }
            return false;
        };
        QTRY_VERIFY_WITH_TIMEOUT(refused(), 5000);
    }
};

QTEST_MAIN(TestInspector)
#include "tst_inspector.moc"
