// hbac: the HBAC Workbench desktop program.
//   hbac [FILE] [--preset NAME] [--seed N] [--autostart] [--speed max|X]
//        [--screenshot PNG --after SECONDS] [--quit-after SECONDS] [--bench [--seconds S]] [--bench-open [FILE]]
// Without a display (no DISPLAY, WAYLAND_DISPLAY or QT_QPA_PLATFORM) it runs the preset headless
// and prints its result as JSON, as `hbac-cli train` does.

#include "GuiBench.h"
#include "ExperimentsPanel.h"
#include "MainWindow.h"
#include "TrainingWorker.h"

#include "hbac/Run.hpp"
#include "hbac/Version.hpp"

#include <nlohmann/json.hpp>

#include <QApplication>
#include <QIcon>
#include <QCommandLineParser>
#include <QDir>
#include <QFileInfo>
#include <QScreen>
#include <QSettings>
#include <QTemporaryDir>
#include <QTimer>

#include <chrono>
#include <cstdio>
#include <iostream>

namespace {
constexpr const char* kDefaultPreset = "table2-indirect-erl.json";

bool haveDisplay()
{
    return !qEnvironmentVariableIsEmpty("DISPLAY") || !qEnvironmentVariableIsEmpty("WAYLAND_DISPLAY")
        || !qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM");
}

/// A preset given by name (in the presets folder) or by path.
QString resolvePreset(const QString& name, const QString& dir)
{
    return QString::fromStdString(hbac::bundledPresetPath(name.toStdString(), dir.toStdString()));
}

int runHeadless(const QString& preset, quint64 seed)
{
    try {
        const hbac::Config c = hbac::loadPreset(preset.toStdString());
        if (seed == 0)
            seed = static_cast<quint64>(c.experiment.seed);
        const auto t0 = std::chrono::steady_clock::now();
        const auto r = hbac::runAnyExperiment(c, seed);
        const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        std::cerr << "hbac: no display; ran " << preset.toStdString() << " headless\n";
        std::cout << hbac::resultToJson(r, preset.toStdString(), secs).dump(2) << "\n";
        return 0;
    } catch (const std::exception& e) {
        std::cerr << "hbac: " << e.what() << "\n";
        return 2;
    }
}
} // namespace

int main(int argc, char** argv)
{
    // Options that decide whether a GUI starts at all are read before QApplication exists.
    bool wantsVersion = false, wantsHelp = false;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        wantsVersion = wantsVersion || a == "--version";
        wantsHelp = wantsHelp || a == "--help" || a == "-h";
    }
    if (wantsVersion) {
        std::cout << "hbac " << hbac::kVersion << "\n";
        return 0;
    }
    if (wantsHelp && !haveDisplay())
        qputenv("QT_QPA_PLATFORM", "offscreen"); // --help needs no display
    const bool display = haveDisplay();
    if (!display) {
        // Parse the few options that matter headless without a QApplication.
        QString preset = QString::fromLatin1(kDefaultPreset), file;
        quint64 seed = 0; // the preset's own
        for (int i = 1; i < argc; ++i) {
            const std::string a = argv[i];
            if (a == "--preset" && i + 1 < argc)
                preset = QString::fromLocal8Bit(argv[++i]);
            else if (a == "--seed" && i + 1 < argc)
                seed = std::strtoull(argv[++i], nullptr, 10);
            else if (a.rfind("--", 0) != 0)
                file = QString::fromLocal8Bit(argv[i]);
        }
        QCoreApplication app(argc, argv);
        return runHeadless(file.isEmpty() ? resolvePreset(preset, MainWindow::presetsDirectory()) : file,
                           seed);
    }

    QApplication app(argc, argv);
    QGuiApplication::setDesktopFileName(QStringLiteral("org.hbacworkbench.HbacWorkbench"));
    QApplication::setWindowIcon(QIcon::fromTheme(QStringLiteral("org.hbacworkbench.HbacWorkbench"),
                                                 QIcon(QStringLiteral(":/org.hbacworkbench.HbacWorkbench.svg"))));
    QApplication::setApplicationName("HBAC Workbench");
    QApplication::setOrganizationName("hbac-workbench");
    QApplication::setApplicationVersion(hbac::kVersion);
    QCommandLineParser cli;
    cli.setApplicationDescription("HBAC Workbench: hierarchical backpropagated adaptive critics");
    cli.addHelpOption();
    cli.addPositionalArgument("file", "a preset (JSON) to open");
    QCommandLineOption presetOpt("preset", "open the bundled preset NAME", "NAME");
    QCommandLineOption seedOpt("seed", "seed of the run (default: the preset's experiment.seed)", "N", "0");
    QCommandLineOption autostartOpt("autostart", "start training at once");
    QCommandLineOption speedOpt("speed", "playback speed: max or a factor in [0.1, 4]", "SPEED", "1");
    QCommandLineOption shotOpt("screenshot", "save a screenshot of the window", "PNG");
    QCommandLineOption afterOpt("after", "seconds before the screenshot (with --sweep or --reproduce: after it ends)",
                                "SECONDS", "3");
    QCommandLineOption quitOpt("quit-after", "quit after this many seconds", "SECONDS");
    QCommandLineOption benchOpt("bench", "measure training speed with the window open and the GUI "
                                         "thread's responsiveness; prints JSON");
    QCommandLineOption benchOpenOpt("bench-open", "measure how long the window takes to open the agent "
                                                  "FILE (without FILE: a 50 MB agent it writes first) and its "
                                                  "responsiveness meanwhile; prints JSON");
    QCommandLineOption secondsOpt("seconds", "length of the bench", "S", "6");
    QCommandLineOption markdownOpt("markdown", "with --bench or --bench-open: print a table (Markdown) instead of JSON");
    QCommandLineOption versionOpt("version", "print the version");
    QCommandLineOption panelOpt("panel", "bring a panel to the front: " + MainWindow::panelNames().join(", "),
                                "NAME");
    QCommandLineOption sweepOpt("sweep", "run the preset over seeds A-B in the Experiments panel", "A-B");
    QCommandLineOption gridOpt("grid", "with --sweep: a grid, e.g. \"ri.k1=0.2,0.35 ri.k2=0.07,0.14\"",
                               "AXES");
    QCommandLineOption reproduceOpt("reproduce", "run the paper's experiments in the Experiments panel");
    QCommandLineOption studyOpt("study", "open a study's result (hbac-cli study --out FILE) in the Experiments panel", "FILE");
    QCommandLineOption presenterOpt("presenter", "start in presenter mode (large text and lines)");
    QCommandLineOption themeOpt("theme", "system, light or dark", "THEME");
    QCommandLineOption zoomOpt("zoom", "zoom factor of text and lines, 0.5 to 3", "FACTOR");
    cli.addOptions({presetOpt, seedOpt, autostartOpt, speedOpt, shotOpt, afterOpt, quitOpt,
                    benchOpt, benchOpenOpt, secondsOpt, markdownOpt, versionOpt, panelOpt, sweepOpt, gridOpt, reproduceOpt, studyOpt, presenterOpt,
                    themeOpt, zoomOpt});
    cli.process(app);

    bool ok = true;
    const quint64 seed = cli.value(seedOpt).toULongLong(&ok);
    if (!ok) {
        std::cerr << "hbac: --seed: '" << cli.value(seedOpt).toStdString() << "' is not a number\n";
        return 2;
    }
    // A scripted run (--screenshot, --quit-after, --bench) leaves the user's session alone: it
    // neither reads nor writes the user's settings (they go to a folder of its own, removed when
    // it ends), and never opens a dialog.
    const bool scripted = cli.isSet(shotOpt) || cli.isSet(quitOpt);
    QTemporaryDir scriptedSettings;
    if (scripted || cli.isSet(benchOpt) || cli.isSet(benchOpenOpt)) {
        QSettings::setDefaultFormat(QSettings::IniFormat);
        QSettings::setPath(QSettings::IniFormat, QSettings::UserScope, scriptedSettings.path());
    }
    if (cli.isSet(benchOpenOpt))
        return runOpenBench(cli.positionalArguments().value(0), cli.isSet(markdownOpt));
    if (cli.isSet(benchOpt))
        return runGuiBench(cli.value(secondsOpt).toDouble(), cli.isSet(markdownOpt));
    MainWindow w;
    const QString defaultPreset = resolvePreset(QString::fromLatin1(kDefaultPreset), MainWindow::presetsDirectory());
    QString preset = defaultPreset;
    if (cli.isSet(presetOpt))
        preset = resolvePreset(cli.value(presetOpt), MainWindow::presetsDirectory());
    if (scripted)
        w.setQuestions(nullptr); // scripted runs never ask
    // What does not load is said on stderr too (and, run by hand, in a dialog).
    QObject::connect(&w, &MainWindow::presetRejected, [](const QString& m) {
        std::cerr << "hbac: preset not loaded: " << m.toStdString() << "\n";
    });
    QObject::connect(&w, &MainWindow::agentRejected, [scripted](const QString& m) {
        std::cerr << "hbac: agent not loaded: " << m.toStdString() << "\n";
        if (scripted)
            QCoreApplication::exit(2);
    });
    if (!cli.positionalArguments().isEmpty()) {
        // Run by hand, the preset first: a file that does not load then leaves a run to look at
        // (and a dialog that says why), not an empty window.
        if (!scripted)
            w.openPreset(preset, seed);
        if (!w.openFile(cli.positionalArguments().first(), !scripted, seed) && scripted)
            return 2;
    } else {
        const QString last = QSettings().value("files/lastPreset").toString();
        const bool useLast = !cli.isSet(presetOpt) && !last.isEmpty() && QFileInfo(last).isFile() && !scripted;
        if (useLast) {
            // The session's last preset, when none is asked for; one that no longer loads is
            // forgotten, and the default opens instead (said on stderr).
            if (!w.openPreset(last, seed, false)) {
                QSettings().remove("files/lastPreset");
                w.openPreset(defaultPreset, seed);
            }
        } else if (!w.openPreset(preset, seed) && scripted) {
            return 2;
        }
    }
    const QString speed = cli.value(speedOpt);
    bool speedOk = speed == "max" || speed == "maximum";
    if (!speedOk) {
        const double f = speed.toDouble(&speedOk);
        speedOk = speedOk && f >= 0.1 && f <= 4.0;
    }
    if (!speedOk) {
        std::cerr << "hbac: --speed: expected max or a factor in [0.1, 4], not '" << speed.toStdString() << "'\n";
        return 2;
    }
    w.setSpeedText(speed);
    if (scripted)
        w.setPersistView(false); // a scripted run leaves the user's session as it was
    if (cli.isSet(themeOpt) && !w.setTheme(cli.value(themeOpt))) {
        std::cerr << "hbac: --theme: expected system, light or dark, not '" << cli.value(themeOpt).toStdString() << "'\n";
        return 2;
    }
    if (cli.isSet(zoomOpt)) {
        bool zok = false;
        const double z = cli.value(zoomOpt).toDouble(&zok);
        if (!zok || z < 0.5 || z > 3.0) {
            std::cerr << "hbac: --zoom: expected a factor in [0.5, 3], not '" << cli.value(zoomOpt).toStdString() << "'\n";
            return 2;
        }
        w.setZoom(z);
    }
    if (cli.isSet(presenterOpt) || scripted)
        w.setPresenterMode(cli.isSet(presenterOpt)); // scripted runs do not inherit the session's
    w.show();
    if (cli.isSet(panelOpt) && !w.showPanel(cli.value(panelOpt))) {
        std::cerr << "hbac: --panel: unknown panel '" << cli.value(panelOpt).toStdString()
                  << "' (one of " << MainWindow::panelNames().join(", ").toStdString() << ")\n";
        return 2;
    }
    if (cli.isSet(gridOpt) && !cli.isSet(sweepOpt)) {
        std::cerr << "hbac: --grid goes with --sweep A-B\n";
        return 2;
    }
    if (cli.isSet(reproduceOpt)) {
        w.experiments()->reproducePaper();
        if (!w.experiments()->running()) {
            std::cerr << "hbac: --reproduce: " << w.experiments()->lastError().toStdString() << "\n";
            return 2;
        }
    }
    if (cli.isSet(studyOpt)) {
        QString why;
        if (!w.experiments()->openStudy(cli.value(studyOpt), &why)) {
            std::cerr << "hbac: --study: " << why.toStdString() << "\n";
            return 2;
        }
        w.showPanel(QStringLiteral("experiments"));
    }
    if (cli.isSet(sweepOpt)) {
        const QStringList ab = cli.value(sweepOpt).split('-');
        bool okA = false, okB = false;
        const quint64 a = ab.value(0).toULongLong(&okA);
        const quint64 b = ab.size() == 2 ? ab.value(1).toULongLong(&okB) : a;
        if (!okA || (ab.size() == 2 && !okB) || ab.size() > 2 || b < a
            || !w.experiments()->runSweep(a, b, cli.value(gridOpt))) {
            const QString why = w.experiments()->lastError();
            std::cerr << "hbac: --sweep: cannot run seeds '" << cli.value(sweepOpt).toStdString()
                      << "' with grid '" << cli.value(gridOpt).toStdString() << "'"
                      << (why.isEmpty() ? std::string(": expected seeds A-B with A <= B") : ": " + why.toStdString()) << "\n";
            return 2;
        }
    }
    if (cli.isSet(autostartOpt))
        w.client().call(&TrainingWorker::start);
    if (cli.isSet(shotOpt)) {
        // With --sweep the wait starts when the sweep has finished.
        const QString png = cli.value(shotOpt);
        const int ms = static_cast<int>(cli.value(afterOpt).toDouble() * 1000);
        const bool quitSet = cli.isSet(quitOpt);
        auto shoot = [&w, png, quitSet] {
            const bool saved = w.grab().save(png, "PNG");
            std::cerr << (saved ? "hbac: saved " : "hbac: could not save ") << png.toStdString() << "\n";
            if (!quitSet)
                w.close();
        };
        if (cli.isSet(sweepOpt) || cli.isSet(reproduceOpt))
            QObject::connect(w.experiments(), &ExperimentsPanel::finished, &w,
                             [ms, shoot] { QTimer::singleShot(ms, shoot); });
        else
            QTimer::singleShot(ms, &w, shoot);
    }
    if (cli.isSet(quitOpt))
        QTimer::singleShot(static_cast<int>(cli.value(quitOpt).toDouble() * 1000), &w, &QWidget::close);
    return app.exec();
}
