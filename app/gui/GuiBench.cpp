#include "GuiBench.h"

#include "MainWindow.h"
#include "TrainingPlots.h"
#include "TrainingWorker.h"

#include "hbac/SweepReport.hpp"
#include "hbac/AgentFile.hpp"
#include "hbac/Config.hpp"
#include "hbac/Trainer.hpp"

#include <nlohmann/json.hpp>

#include <QApplication>
#include <QElapsedTimer>
#include <QEventLoop>
#include <QFile>
#include <QFileInfo>
#include <QTemporaryDir>
#include <QTimer>

#include <algorithm>
#include <iostream>
#include <vector>

namespace {
/// A 10 ms timer on the GUI thread recording how late each firing is [ms].
struct LatencyProbe {
    std::vector<double> latencies;
    QElapsedTimer tick;
    QTimer timer;
    LatencyProbe()
    {
        timer.setTimerType(Qt::PreciseTimer);
        timer.setInterval(10);
        QObject::connect(&timer, &QTimer::timeout, [this] {
            if (tick.isValid())
                latencies.push_back(std::max(0.0, static_cast<double>(tick.nsecsElapsed()) * 1e-6 - 10.0));
            tick.restart();
        });
    }
    void start() { timer.start(); }
    void stop() { timer.stop(); }
    /// Drops what was recorded and starts anew.
    void restart()
    {
        latencies.clear();
        tick.invalidate();
        timer.start();
    }
    /// The q-quantile of the recorded latencies (q = 1: the largest), 0 with none recorded.
    double quantile(double q) const
    {
        if (latencies.empty())
            return 0.0;
        std::vector<double> sorted = latencies;
        std::sort(sorted.begin(), sorted.end());
        return sorted[std::min(sorted.size() - 1, static_cast<std::size_t>(q * static_cast<double>(sorted.size())))];
    }
};

hbac::Config benchConfig()
{
    hbac::Config c; // the configuration of `hbac-cli bench`: Direct BAC, 50 Hz
    c.architecture = hbac::Architecture::Direct;
    c.experiment.max_trials = 1000000000;
    c.experiment.success_steps = 1000000000;
    return c;
}
} // namespace

int runGuiBench(double seconds, bool markdown)
{
    if (!(seconds > 0.0 && seconds <= 600.0))
        seconds = 6.0;
    const hbac::Config c = benchConfig();

    // Headless, on this thread: the fastest of three stretches (this machine has slow spells;
    // the window's run below is measured the same way).
    constexpr int kStretches = 3;
    double headless = 0.0;
    {
        hbac::Trainer t(c, 1);
        for (int i = 0; i < 20000; ++i)
            t.step();
        for (int k = 0; k < kStretches; ++k) {
            QElapsedTimer clock;
            clock.start();
            qint64 steps = 0;
            while (clock.nsecsElapsed() < static_cast<qint64>(seconds / 3 / kStretches * 1e9)) {
                for (int i = 0; i < 20000; ++i)
                    t.step();
                steps += 20000;
            }
            headless = std::max(headless, static_cast<double>(steps)
                                              / (static_cast<double>(clock.nsecsElapsed()) * 1e-9));
        }
    }

    // With the window open, at maximum speed, and 100,000 trials already in the plots.
    MainWindow w;
    w.setQuestions(nullptr); // a measurement never asks
    w.setPersistView(false);
    w.client().callNow(&TrainingWorker::load, c, quint64(1));
    QApplication::processEvents(); // deliver the first snapshot before the synthetic trials
    constexpr int kTrials = 100000;
    QVector<double> trial(kTrials), steps(kTrials);
    for (int i = 0; i < kTrials; ++i) {
        trial[i] = -kTrials + i + 1;
        steps[i] = 20.0 + (i * 7919 % 1000);
    }
    w.plots()->addTrials(trial, steps, {});
    w.setSpeedText("max");
    w.show();

    LatencyProbe probe;
    QEventLoop loop;
    QTimer warm, done, stretch;
    qint64 startSteps = 0, stretchSteps = 0;
    double gui = 0.0;
    QElapsedTimer clock, stretchClock;
    auto endStretch = [&] {
        const qint64 n = w.worker()->stepsDone();
        gui = std::max(gui, static_cast<double>(n - stretchSteps)
                                / (static_cast<double>(stretchClock.nsecsElapsed()) * 1e-9));
        stretchSteps = n;
        stretchClock.restart();
    };
    QObject::connect(&stretch, &QTimer::timeout, endStretch);
    warm.setSingleShot(true);
    done.setSingleShot(true);
    QObject::connect(&warm, &QTimer::timeout, [&] {
        startSteps = w.worker()->stepsDone();
        stretchSteps = startSteps;
        clock.start();
        stretchClock.start();
        stretch.start(static_cast<int>(seconds / 3 * 2 / kStretches * 1000));
        probe.restart();
        done.start(static_cast<int>(seconds / 3 * 2 * 1000));
    });
    // The last stretch counts too (the timers need not fire in the order they were due), unless
    // it is too short to measure.
    QObject::connect(&done, &QTimer::timeout, &loop, [&] {
        if (static_cast<double>(stretchClock.nsecsElapsed()) * 1e-9 > seconds / 3 * 2 / kStretches / 2)
            endStretch();
        loop.quit();
    });
    w.client().call(&TrainingWorker::start);
    warm.start(500);
    loop.exec();
    probe.stop();
    stretch.stop();
    const double guiMean = static_cast<double>(w.worker()->stepsDone() - startSteps)
        / (static_cast<double>(clock.nsecsElapsed()) * 1e-9);
    const int plotted = w.plots()->trialPoints();
    w.close();

    auto pct = [&probe](double q) { return probe.quantile(q); };
    nlohmann::json j;
    j["headless_steps_per_s"] = headless;
    j["gui_steps_per_s"] = gui;
    j["gui_mean_steps_per_s"] = guiMean;
    j["gui_over_headless"] = headless > 0 ? gui / headless : 0.0;
    j["timer_latency_p50_ms"] = pct(0.5);
    j["timer_latency_p99_ms"] = pct(0.99);
    j["timer_latency_max_ms"] = probe.quantile(1.0);
    j["timer_samples"] = probe.latencies.size();
    j["trials_plotted"] = plotted;
    j["configuration"] = "Direct BAC, 50 Hz, maximum speed; 100,000 trials preloaded in the plot; "
                         "steps/s are the fastest of three stretches each";
    if (markdown) {
        const auto n = [](double v, int digits = 0) { return hbac::groupedNumber(v, digits); };
        std::cout << "| headless steps/s | window open steps/s (fastest / mean) | ratio | GUI timer latency p50 / p99 / max |\n"
                     "|---|---|---|---|\n"
                  << "| " << n(headless) << " | " << n(gui) << " / " << n(guiMean) << " | "
                  << n(j["gui_over_headless"].get<double>(), 2) << " | " << n(pct(0.5), 2) << " / " << n(pct(0.99), 1)
                  << " / " << n(j["timer_latency_max_ms"].get<double>(), 1) << " ms |\n"
                  << std::flush;
        return 0;
    }
    std::cout << j.dump(2) << "\n";
    return 0;
}

int runOpenBench(QString path, bool markdown)
{
    // Without a file, the agent of docs/results.md: Table 2's Indirect hierarchy, seed 1, stopped
    // in phase I with its 200,000 model samples and 60,000 held out, about 50 MB.
    QTemporaryDir scratch;
    if (path.isEmpty()) {
        hbac::Config c = hbac::loadPreset(MainWindow::presetsDirectory().toStdString() + "/table2-indirect-erl.json");
        hbac::setParameter(c, "bac.model.train_steps", "1000000");
        hbac::setParameter(c, "phases.switching", "budget");
        hbac::setParameter(c, "phases.model_validation_samples", "60000");
        hbac::Trainer t(c, 1);
        for (int i = 0; i < 270000 && !t.finished(); ++i)
            t.step();
        path = scratch.filePath("large-agent.json");
        hbac::saveAgent(t, QFile::encodeName(path).toStdString());
    }
    MainWindow w;
    w.setQuestions(nullptr);
    w.setPersistView(false);
    w.show();
    QApplication::processEvents();

    LatencyProbe probe;
    QEventLoop loop;
    QString refused;
    bool shown = false;
    QObject::connect(&w, &MainWindow::agentLoaded, &loop, [&] { shown = true; loop.quit(); });
    QObject::connect(&w, &MainWindow::agentRejected, &loop, [&](const QString& m) { refused = m; loop.quit(); });
    QObject::connect(&w, &MainWindow::presetRejected, &loop, [&](const QString& m) { refused = m; loop.quit(); });
    QElapsedTimer clock;
    probe.start();
    // Asked from the event loop, as a menu or a drop would, once the probe has ticked: the
    // latency covers the request too (a first tick only starts the probe's clock).
    QTimer::singleShot(100, &w, [&] {
        clock.start();
        if (!w.openFile(path) && refused.isEmpty()) {
            refused = "not opened";
            loop.quit();
        }
    });
    loop.exec();
    // The first snapshot of the loaded run reaches the window, and what the window does with it
    // is timed too: the probe goes on until a timer queued after it has fired.
    QEventLoop settle;
    QTimer::singleShot(0, &settle, &QEventLoop::quit);
    settle.exec();
    const double seconds = static_cast<double>(clock.nsecsElapsed()) * 1e-9;
    QTimer::singleShot(30, &settle, &QEventLoop::quit);
    settle.exec();
    probe.stop();
    w.close();
    nlohmann::json j;
    j["file"] = scratch.isValid() && path.startsWith(scratch.path()) ? std::string("(generated) large-agent.json")
                                                                     : path.toStdString();
    j["bytes"] = QFileInfo(path).size();
    j["opened"] = shown && refused.isEmpty();
    if (!refused.isEmpty())
        j["error"] = refused.toStdString();
    j["seconds_to_shown"] = seconds;
    j["timer_latency_p99_ms"] = probe.quantile(0.99);
    j["timer_latency_max_ms"] = probe.quantile(1.0);
    j["timer_samples"] = probe.latencies.size();
    if (markdown) {
        const auto n = [](double v, int digits = 0) { return hbac::groupedNumber(v, digits); };
        std::cout << "| agent file | opened | request to run shown | GUI timer latency p99 / max |\n"
                     "|---|---|---|---|\n"
                  << "| " << n(static_cast<double>(j["bytes"].get<qint64>()) / 1e6, 1) << " MB | "
                  << (j["opened"].get<bool>() ? "yes" : "no") << " | " << n(seconds, 1) << " s | "
                  << n(j["timer_latency_p99_ms"].get<double>(), 1) << " / "
                  << n(j["timer_latency_max_ms"].get<double>(), 1) << " ms |\n" << std::flush;
    } else {
        std::cout << j.dump(2) << "\n";
    }
    return j["opened"].get<bool>() ? 0 : 1;
}
