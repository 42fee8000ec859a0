// hbac-cli end to end: output formats, error handling (exit 2 with a message), determinism.
#include <QtTest>

#include <cmath>
#include <csignal>
#include <sys/types.h>

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QDir>
#include <QElapsedTimer>
#include <QImage>
#include <QRegularExpression>
#include <QTemporaryDir>

namespace {

struct Run {
    int code = -1;
    QString out;
    QString err;
};

Run cli(const QStringList& args)
{
    QProcess p;
    p.start(QStringLiteral(HBAC_CLI), args);
    if (!p.waitForFinished(300000))
        qFatal("hbac-cli did not finish");
    Run r;
    r.code = p.exitStatus() == QProcess::NormalExit ? p.exitCode() : -1;
    r.out = QString::fromUtf8(p.readAllStandardOutput());
    r.err = QString::fromUtf8(p.readAllStandardError());
    return r;
}

QString presetPath(const char* name)
{
    return QStringLiteral(HBAC_SOURCE_DIR "/presets/") + QString::fromLatin1(name);
}

QJsonObject json(const QString& text)
{
    QJsonParseError e;
    const auto d = QJsonDocument::fromJson(text.toUtf8(), &e);
    if (e.error != QJsonParseError::NoError)
        qWarning("not JSON: %s", qPrintable(text.left(400)));
    return d.object();
}

} // namespace

class TestCli : public QObject {
    Q_OBJECT
private slots:
    void initTestCase() { QLocale::setDefault(QLocale::c()); }

    void simulatePrintsCsv()
    {
        const Run r = cli({"simulate", "--rate", "50", "--state", "0,0,0.1,0", "--forces",
                           "0,10,-10"});
        QCOMPARE(r.code, 0);
        const QStringList lines = r.out.trimmed().split('\n');
        QCOMPARE(lines.size(), 5);
        QCOMPARE(lines[0], QString("t,x,x_dot,theta,theta_dot"));
        QCOMPARE(lines[1], QString("0,0,0,0.10000000000000001,0"));
        const QStringList last = lines[4].split(',');
        QCOMPARE(last.size(), 5);
        QVERIFY(std::abs(last[0].toDouble() - 0.06) < 1e-15);
        // 17 significant digits.
        QString theta = lines[2].split(',')[3];
        QVERIFY2(theta.remove('.').remove('-').size() >= 17, qPrintable(theta));
    }

    void simulateEulerAndParameters()
    {
        const Run a = cli({"simulate", "--rate", "50", "--integrator", "euler", "--state",
                           "0,1,0,0", "--forces", "0"});
        QCOMPARE(a.code, 0);
        // Euler: x advances by tau * x_dot exactly.
        QCOMPARE(a.out.trimmed().split('\n')[2].split(',')[1], QString("0.02"));
        const Run b = cli({"simulate", "--rate", "50", "--state", "0,0,0.1,0", "--forces", "0",
                           "--pole-length", "0.5"});
        const Run c = cli({"simulate", "--rate", "50", "--state", "0,0,0.1,0", "--forces", "0"});
        QCOMPARE(b.code, 0);
        QVERIFY(b.out != c.out); // a shorter pole falls faster
        QVERIFY(b.out.split('\n')[2].split(',')[4].toDouble()
                > c.out.split('\n')[2].split(',')[4].toDouble());
    }

    void simulateRejectsBadInput_data()
    {
        QTest::addColumn<QStringList>("args");
        QTest::addColumn<QString>("message");
        QTest::newRow("no rate") << QStringList{"simulate", "--state", "0,0,0,0", "--forces", "0"}
                                 << "--rate";
        QTest::newRow("bad state") << QStringList{"simulate", "--rate", "50", "--state", "0,0,0",
                                                  "--forces", "0"}
                                   << "expected 4 values";
        QTest::newRow("bad number") << QStringList{"simulate", "--rate", "fast", "--state",
                                                   "0,0,0,0", "--forces", "0"}
                                    << "not a number";
        QTest::newRow("bad integrator") << QStringList{"simulate", "--rate", "50", "--integrator",
                                                       "leapfrog", "--state", "0,0,0,0",
                                                       "--forces", "0"}
                                        << "rk4, euler";
        QTest::newRow("unknown option") << QStringList{"simulate", "--speed", "3"}
                                        << "unknown option";
        QTest::newRow("unknown command") << QStringList{"fly"} << "unknown command";
    }

    void simulateRejectsBadInput()
    {
        QFETCH(QStringList, args);
        QFETCH(QString, message);
        const Run r = cli(args);
        QCOMPARE(r.code, 2);
        QVERIFY2(r.err.contains(message), qPrintable(r.err));
    }

    void trainPrintsResult()
    {
        QTemporaryDir dir;
        const QString out = dir.filePath("r.json");
        const QString metrics = dir.filePath("m.csv");
        const Run r = cli({"train", "--preset", presetPath("table1-case2-indirect-25hz.json"),
                           "--seed", "3", "--set", "experiment.max_trials=40", "--out", out,
                           "--metrics", metrics});
        QCOMPARE(r.code, 0);
        const QJsonObject j = json(r.out);
        for (const char* key : {"preset", "seed", "success", "trials", "steps",
                                "trials_to_success", "steps_to_success", "phases",
                                "wall_seconds"})
            QVERIFY2(j.contains(key), key);
        QCOMPARE(j["seed"].toInt(), 3);
        QVERIFY(j["trials"].toInt() <= 40);
        QCOMPARE(j["phases"].toArray().size(), 1);
        const auto phase = j["phases"].toArray()[0].toObject();
        for (const char* key : {"name", "trials", "steps", "success"})
            QVERIFY2(phase.contains(key), key);
        QFile f(out);
        QVERIFY(f.open(QIODevice::ReadOnly));
        QCOMPARE(json(QString::fromUtf8(f.readAll()))["steps"].toInt(), j["steps"].toInt());
        QFile m(metrics);
        QVERIFY(m.open(QIODevice::ReadOnly));
        const QStringList rows = QString::fromUtf8(m.readAll()).trimmed().split('\n');
        QCOMPARE(rows[0], QString("phase,trial,steps"));
        QVERIFY(rows[1].startsWith("learning,1,"));
        QCOMPARE(rows.size() - 1, j["trials"].toInt());
    }

    void trainTwoLevelListsPhases()
    {
        const Run r = cli({"train", "--preset", presetPath("table2-indirect-erl.json"), "--seed",
                           "2", "--set", "phases.switching=budget", "--set",
                           "bac.model.train_steps=2000", "--set", "phases.control_budget_trials=20",
                           "--set", "bac2.model.train_steps=4000", "--set",
                           "phases.top_max_trials=5"});
        QCOMPARE(r.code, 0);
        const QJsonObject j = json(r.out);
        const QJsonArray phases = j["phases"].toArray();
        QCOMPARE(phases.size(), 4);
        const QStringList names{"I", "II", "III", "IV"};
        qint64 steps = 0;
        for (int k = 0; k < 4; ++k) {
            const QJsonObject p = phases[k].toObject();
            QCOMPARE(p["name"].toString(), names[k]);
            for (const char* key : {"trials", "steps", "success"})
                QVERIFY2(p.contains(key), key);
            steps += p["steps"].toInteger();
        }
        QCOMPARE(phases[0].toObject()["steps"].toInt(), 2000);
        QCOMPARE(phases[1].toObject()["trials"].toInt(), 20);
        QCOMPARE(phases[3].toObject()["trials"].toInt(), 5);
        QCOMPARE(j["success"].toBool(), phases[3].toObject()["success"].toBool());
        QCOMPARE(j["steps"].toInteger(), steps);

        const Run s = cli({"sweep", "--preset", presetPath("table2-direct-erl.json"), "--seeds",
                           "1-2", "--set", "phases.control_budget_trials=10", "--set",
                           "phases.top_max_trials=3"});
        QCOMPARE(s.code, 0);
        const QJsonArray sp = json(s.out)["phases"].toArray();
        QCOMPARE(sp.size(), 2);
        QCOMPARE(sp[0].toObject()["name"].toString(), QString("I"));
        QVERIFY(sp[0].toObject().contains("mean_trials"));
        QVERIFY(sp[1].toObject().contains("mean_steps"));
    }

    void trainRejectsBadInput_data()
    {
        QTest::addColumn<QStringList>("args");
        QTest::addColumn<QString>("message");
        const QString p = presetPath("table1-case2-indirect-25hz.json");
        QTest::newRow("unknown key") << QStringList{"train", "--preset", p, "--set", "bac.gama=0.9"}
                                     << "unknown key 'bac.gama'";
        QTest::newRow("out of range")
            << QStringList{"train", "--preset", p, "--set", "plant.servo_rate_hz=0"}
            << "out of range";
        QTest::newRow("not key=value") << QStringList{"train", "--preset", p, "--set", "gamma"}
                                       << "key=value";
        QTest::newRow("missing preset") << QStringList{"train", "--preset", "/no/such.json"}
                                        << "cannot open";
        QTest::newRow("bad seed") << QStringList{"train", "--preset", p, "--seed", "-4"}
                                  << "--seed";
        QTest::newRow("no preset") << QStringList{"train"} << "--preset";
    }

    void trainRejectsBadInput()
    {
        QFETCH(QStringList, args);
        QFETCH(QString, message);
        const Run r = cli(args);
        QCOMPARE(r.code, 2);
        QVERIFY2(r.err.contains(message), qPrintable(r.err));
        QVERIFY(r.out.isEmpty());
    }

    void helpListsEveryOption_data()
    {
        QTest::addColumn<QString>("command");
        QTest::addColumn<QStringList>("options");
        QTest::newRow("simulate") << "simulate"
                                  << QStringList{"--rate", "--state", "--forces", "--integrator",
                                                 "--cart-mass", "--pole-mass", "--pole-length", "--gravity"};
        QTest::newRow("train") << "train"
                               << QStringList{"--preset", "--seed", "--set", "--resume", "--steps", "--out",
                                              "--metrics", "--binned", "--bin-size", "--save-agent",
                                              "--plot", "--plot-size"};
        QTest::newRow("evaluate") << "evaluate" << QStringList{"--agent", "--steps", "--seed", "--out"};
        QTest::newRow("sweep") << "sweep"
                               << QStringList{"--preset", "--seeds", "--jobs", "--set", "--grid", "--shard",
                                              "--curves", "--out"};
        QTest::newRow("merge") << "merge" << QStringList{"SHARD.json", "--out"};
        QTest::newRow("reproduce") << "reproduce" << QStringList{"--table", "--jobs", "--json"};
        QTest::newRow("bench") << "bench" << QStringList{"--seconds"};
        QTest::newRow("keys") << "keys" << QStringList{"--markdown"};
    }

    void helpListsEveryOption()
    {
        // COMMAND --help and -h: the command's options on stdout, exit 0, whatever else is given.
        QFETCH(QString, command);
        QFETCH(QStringList, options);
        for (const QStringList& args : QList<QStringList>{{command, "--help"},
                                                          {command, "-h"},
                                                          {command, "--jobs", "0", "--help"},
                                                          {"--help", command}}) {
            const Run r = cli(args);
            QVERIFY2(r.code == 0, qPrintable(args.join(' ') + "\n" + r.err));
            QVERIFY2(r.err.isEmpty(), qPrintable(r.err));
            QVERIFY2(r.out.contains("Usage: hbac-cli " + command), qPrintable(r.out));
            for (const QString& option : options)
                QVERIFY2(r.out.contains(QRegularExpression("\\n  " + QRegularExpression::escape(option) + "\\b")),
                         qPrintable(option + " missing from\n" + r.out));
        }
    }

    void overviewListsEveryCommand()
    {
        const QStringList commands{"simulate", "train", "evaluate", "sweep", "merge", "reproduce",
                                   "bench", "keys"};
        auto listsAll = [&](const QString& text) {
            for (const QString& c : commands)
                if (!text.contains(QRegularExpression("\\n  " + c + " +[A-Z]")))
                    return false;
            return text.contains("--version") && text.contains("--help");
        };
        for (const QStringList& args : QList<QStringList>{{"--help"}, {"-h"}}) {
            const Run r = cli(args);
            QCOMPARE(r.code, 0);
            QVERIFY(r.err.isEmpty());
            QVERIFY2(listsAll(r.out), qPrintable(r.out));
        }
        // No arguments: the same overview, on stderr, and exit 2.
        const Run none = cli({});
        QCOMPARE(none.code, 2);
        QVERIFY(none.out.isEmpty());
        QVERIFY2(listsAll(none.err), qPrintable(none.err));
        const Run v = cli({"--version"});
        QCOMPARE(v.code, 0);
        QVERIFY2(QRegularExpression("^hbac-cli \\d+\\.\\d+\\.\\d+\\n$").match(v.out).hasMatch(), qPrintable(v.out));
    }

    void numericOptionsRefuseBadValues_data()
    {
        // One spec per numeric option: the command around it, a value out of its range and what
        // the message then says the range is. Each gets rows for that value, for text that is
        // not a number ("12abc"), is not finite ("nan") or overflows a double ("1e400"), and,
        // for integer options, for a fraction. "@" stands for a fresh temporary folder.
        QTest::addColumn<QStringList>("args");
        QTest::addColumn<QString>("option");
        QTest::addColumn<QString>("value");
        QTest::addColumn<QString>("expected");
        const QStringList simulate{"simulate", "--rate", "50", "--state", "0,0,0,0", "--forces", "0"};
        // Train options come with outputs and a preset that trains for long: a bad value must
        // refuse at once, before anything is trained or written.
        const QStringList train{"train", "--preset", presetPath("table2-indirect-erl.json"),
                                "--save-agent", "@/agent.json", "--out", "@/result.json",
                                "--metrics", "@/trials.csv"};
        const QStringList evaluate{"evaluate", "--agent", "@/agent.json", "--out", "@/result.json"};
        const QStringList sweep{"sweep", "--preset", presetPath("table2-indirect-erl.json"), "--seeds",
                                "1-20", "--out", "@/result.json"};
        struct Spec {
            QStringList command;
            QString option;
            QString outOfRange;
            QString range;
            bool integer;
        };
        const QList<Spec> specs = {
            {simulate, "--rate", "0.5", "a number in [1, 1000] Hz", false},
            {simulate, "--cart-mass", "0", "a number in [0.001, 1000] kg", false},
            {simulate, "--pole-mass", "-0.1", "a number in [1e-04, 1000] kg", false},
            {simulate, "--pole-length", "0", "a number in [0.001, 100] m", false},
            {simulate, "--gravity", "-9.8", "a number in [0, 100] m/s^2", false},
            {simulate, "--state", "0,0,0", "expected 4 values x,xdot,theta,thetadot", false},
            {simulate, "--forces", "0,1e999", "is out of range", false},
            {train, "--seed", "9007199254740993", "an integer in [0, 9007199254740992]", true},
            {train, "--steps", "-1", "an integer in [0, 9007199254740992]", true},
            {train + QStringList{"--binned", "@/bins.csv"}, "--bin-size", "1000001",
             "an integer in [1, 1000000]", true},
            {train + QStringList{"--plot", "@/steps.svg"}, "--plot-size", "99x700",
             "WIDTHxHEIGHT (e.g. 1200x700), each an integer in [100, 8000]", true},
            {evaluate, "--steps", "0", "an integer in [1, 1000000000]", true},
            {evaluate, "--seed", "-1", "an integer in [0, 9007199254740992]", true},
            {evaluate, "--starts", "0", "an integer in [1, 100000]", true},
            {sweep, "--evaluate", "100001", "an integer in [1, 100000]", true},
            {sweep, "--seeds", "1-100001", "at most 100000", true},
            {sweep, "--jobs", "1025", "an integer in [1, 1024]", true},
            {sweep, "--shard", "3/2", "I/N (e.g. 2/3) with 1 <= I <= N <= 100000", true},
            {{"reproduce"}, "--jobs", "0", "an integer in [1, 1024]", true},
            {{"bench"}, "--seconds", "600.5", "a number in (0, 600] seconds", false},
        };
        for (const Spec& s : specs) {
            QStringList values{s.outOfRange, "12abc", "nan", "1e400"};
            if (s.integer)
                values << "2.5";
            for (const QString& v : values) {
                const QByteArray name = (s.command.first() + " " + s.option + " " + v).toUtf8();
                QTest::newRow(name.constData()) << s.command + QStringList{s.option, v} << s.option << v
                                                << (v == s.outOfRange ? s.range : QString());
            }
        }
    }

    void numericOptionsRefuseBadValues()
    {
        QFETCH(QStringList, args);
        QFETCH(QString, option);
        QFETCH(QString, value);
        QFETCH(QString, expected);
        QTemporaryDir dir;
        args.replaceInStrings(QRegularExpression("^@"), dir.path());
        const Run r = cli(args);
        QCOMPARE(r.code, 2);
        QVERIFY2(r.out.isEmpty(), qPrintable(r.out.left(300)));
        // One line naming the command, the option and the value as given.
        QVERIFY2(r.err.startsWith("hbac-cli " + args.first() + ": " + option + ": "), qPrintable(r.err));
        QVERIFY2(r.err.contains("'" + value + "'"), qPrintable(r.err));
        QVERIFY2(r.err.count('\n') == 1 && r.err.endsWith('\n'), qPrintable(r.err));
        if (!expected.isEmpty())
            QVERIFY2(r.err.contains(expected), qPrintable(r.err));
        // Nothing was run or written.
        QVERIFY2(QDir(dir.path()).isEmpty(QDir::AllEntries | QDir::Hidden | QDir::NoDotAndDotDot),
                 qPrintable(QDir(dir.path()).entryList(QDir::AllEntries | QDir::Hidden | QDir::NoDotAndDotDot).join(' ')));
    }

    void badUsageIsSaid_data()
    {
        QTest::addColumn<QStringList>("args");
        QTest::addColumn<QString>("message"); // the start of stderr
        const QString p = presetPath("table1-case2-indirect-25hz.json");
        QTest::newRow("unknown option") << QStringList{"train", "--preset", p, "--speed", "3"}
                                        << "hbac-cli train: unknown option '--speed' (options: --preset, --seed,";
        QTest::newRow("unknown option=value") << QStringList{"sweep", "--jobs=2", "--speeed=3"}
                                              << "hbac-cli sweep: unknown option '--speeed'";
        QTest::newRow("unknown short option") << QStringList{"keys", "-x"}
                                              << "hbac-cli keys: unknown option '-x' (options: --markdown)";
        QTest::newRow("unknown option, no command") << QStringList{"--speed"}
                                                    << "hbac-cli: unknown option '--speed'";
        QTest::newRow("unknown option before missing ones")
            << QStringList{"simulate", "--speed", "3"} << "hbac-cli simulate: unknown option '--speed'";
        QTest::newRow("unknown command") << QStringList{"fly"}
                                         << "hbac-cli: unknown command 'fly' (commands: simulate, train,";
        QTest::newRow("unknown command with options") << QStringList{"fly", "--rate", "3"}
                                                      << "hbac-cli: unknown command 'fly'";
        QTest::newRow("missing value") << QStringList{"simulate", "--state", "0,0,0,0", "--forces", "0", "--rate"}
                                       << "hbac-cli simulate: --rate needs a value";
        QTest::newRow("missing file") << QStringList{"train", "--preset"} << "hbac-cli train: --preset needs a value";
        QTest::newRow("missing repeatable value") << QStringList{"sweep", "--preset", p, "--seeds", "1", "--set"}
                                                  << "hbac-cli sweep: --set needs a value";
        QTest::newRow("missing option") << QStringList{"sweep", "--seeds", "1-2"}
                                        << "hbac-cli sweep: --preset is required";
        QTest::newRow("missing agent") << QStringList{"evaluate"} << "hbac-cli evaluate: --agent is required";
        QTest::newRow("missing preset") << QStringList{"train"} << "hbac-cli train: --preset is required";
        QTest::newRow("unexpected argument") << QStringList{"keys", "extra"}
                                             << "hbac-cli keys: unexpected argument 'extra'";
        QTest::newRow("second command") << QStringList{"keys", "bench"}
                                        << "hbac-cli keys: unexpected argument 'bench'";
        QTest::newRow("flag with a value") << QStringList{"keys", "--markdown=yes"}
                                           << "hbac-cli keys: --markdown takes no value";
        QTest::newRow("plot size without plot") << QStringList{"train", "--preset", p, "--plot-size", "800x600"}
                                                << "hbac-cli train: --plot-size requires --plot";
        QTest::newRow("set without =") << QStringList{"train", "--preset", p, "--set", "gamma"}
                                       << "hbac-cli train: --set: 'gamma' is not of the form key=value";
        QTest::newRow("bad table") << QStringList{"reproduce", "--table", "3"}
                                   << "hbac-cli reproduce: --table: '3' is not a table; expected 1, 2, ri or all";
        QTest::newRow("bad plot file") << QStringList{"train", "--preset", p, "--plot", "steps.gif"}
                                       << "hbac-cli train: --plot: 'steps.gif' must end in .png, .pdf or .svg";
        QTest::newRow("resume with seed") << QStringList{"train", "--resume", "a.json", "--seed", "3"}
                                          << "hbac-cli train: --resume continues an agent as it was saved";
    }

    void badUsageIsSaid()
    {
        QFETCH(QStringList, args);
        QFETCH(QString, message);
        const Run r = cli(args);
        QCOMPARE(r.code, 2);
        QVERIFY2(r.out.isEmpty(), qPrintable(r.out.left(300)));
        QVERIFY2(r.err.startsWith(message), qPrintable(r.err));
        QVERIFY2(r.err.count('\n') == 1, qPrintable(r.err));
    }

    void integersAreReadExactly()
    {
        // Decimal, whatever the leading zeros; an exponent that leaves it whole is fine.
        const Run r = cli({"sweep", "--preset", presetPath("table1-case2-indirect-25hz.json"), "--seeds",
                           "010-1.1e1", "--set", "experiment.max_trials=3", "--jobs", "1e0"});
        QCOMPARE(r.code, 0);
        const QJsonArray runs = json(r.out)["runs"].toArray();
        QCOMPARE(runs.size(), 2);
        QCOMPARE(runs[0].toObject()["seed"].toInt(), 10);
        QCOMPARE(runs[1].toObject()["seed"].toInt(), 11);
        // Text that only rounds to an integer, or is beyond 64 bits, is refused rather than cut.
        for (const char* seed : {"1.0000000000000001", "18446744073709551621", "0x10", " 5"}) {
            const Run bad = cli({"train", "--preset", presetPath("table1-case2-indirect-25hz.json"),
                                 "--seed", seed});
            QCOMPARE(bad.code, 2);
            QVERIFY2(bad.err.contains("--seed: '" + QString(seed) + "'"), qPrintable(bad.err));
        }
    }

    void malformedPresetIsAnError()
    {
        QTemporaryDir dir;
        QFile f(dir.filePath("bad.json"));
        QVERIFY(f.open(QIODevice::WriteOnly));
        f.write("{\"plant\": {\"servo_rate_hz\": 50,}");
        f.close();
        const Run r = cli({"train", "--preset", f.fileName()});
        QCOMPARE(r.code, 2);
        QVERIFY2(r.err.contains("not valid JSON"), qPrintable(r.err));
    }

    void failedWriteKeepsOldFile()
    {
        QTemporaryDir dir;
        const Run r = cli({"train", "--preset", presetPath("table1-case2-indirect-25hz.json"),
                           "--set", "experiment.max_trials=5", "--out",
                           dir.filePath("missing-dir/r.json")});
        QCOMPARE(r.code, 1);
        QVERIFY(r.err.contains("cannot write"));
    }

    void sweepIsIndependentOfJobs()
    {
        const QString p = presetPath("table1-case6-direct-17hz.json");
        const QStringList base{"sweep", "--preset", p, "--seeds", "1-4", "--set",
                               "experiment.max_trials=200"};
        const Run one = cli(base + QStringList{"--jobs", "1"});
        const Run two = cli(base + QStringList{"--jobs", "2"});
        QCOMPARE(one.code, 0);
        QCOMPARE(two.code, 0);
        QJsonObject a = json(one.out), b = json(two.out);
        for (const char* key : {"experiments", "successes", "successes_ci95", "mean_trials_to_success",
                                "median_trials_to_success", "sd_trials_to_success", "mean_steps_to_success",
                                "median_steps_to_success", "sd_steps_to_success", "runs"})
            QVERIFY2(a.contains(key), key);
        QCOMPARE(a["experiments"].toInt(), 4);
        QCOMPARE(a["runs"].toArray().size(), 4);
        a.remove("wall_seconds");
        b.remove("wall_seconds");
        QCOMPARE(QJsonDocument(a).toJson(), QJsonDocument(b).toJson());
    }

    void trainIsDeterministic()
    {
        const QStringList args{"train", "--preset", presetPath("table1-case4-direct-50hz.json"),
                               "--seed", "8", "--set", "experiment.max_trials=100"};
        QJsonObject a = json(cli(args).out), b = json(cli(args).out);
        a.remove("wall_seconds");
        b.remove("wall_seconds");
        QCOMPARE(QJsonDocument(a).toJson(), QJsonDocument(b).toJson());
    }

    void benchPrintsRates()
    {
        const Run r = cli({"bench", "--seconds", "0.2"});
        QCOMPARE(r.code, 0);
        const QJsonObject j = json(r.out);
        QVERIFY(j["direct_bac_steps_per_s"].toDouble() > 0.0);
        QVERIFY(j["indirect_bac_steps_per_s"].toDouble() > 0.0);
    }

    void guiScriptedRunSavesAScreenshot()
    {
        QTemporaryDir dir;
        const QString png = dir.filePath("shot.png");
        QProcess p;
        QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
        // The window fits its screen: a screen of 1920 x 1080 (the offscreen default is 800 x 800).
        env.insert("QT_QPA_PLATFORM", "offscreen:configfile=" HBAC_SOURCE_DIR "/tests/app/screens/1920x1080.json");
        p.setProcessEnvironment(env);
        p.start(QStringLiteral(HBAC_GUI), {"--preset", "table1-case2-indirect-25hz", "--seed", "2",
                                           "--autostart", "--speed", "max", "--screenshot", png,
                                           "--after", "1.5", "--quit-after", "2.5"});
        QVERIFY(p.waitForFinished(30000));
        QCOMPARE(p.exitStatus(), QProcess::NormalExit);
        QCOMPARE(p.exitCode(), 0);
        QImage img(png);
        QVERIFY2(!img.isNull(), qPrintable(QString::fromUtf8(p.readAllStandardError())));
        QVERIFY(img.width() >= 800 && img.height() >= 600);
    }

    void guiWithoutDisplayRunsHeadless()
    {
        QProcess p;
        QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
        env.remove("DISPLAY");
        env.remove("WAYLAND_DISPLAY");
        env.remove("QT_QPA_PLATFORM");
        p.setProcessEnvironment(env);
        p.start(QStringLiteral(HBAC_GUI), {"--preset", "table1-case3-indirect-17hz", "--seed", "4"});
        QVERIFY(p.waitForFinished(60000));
        QCOMPARE(p.exitCode(), 0);
        const QJsonObject j = json(QString::fromUtf8(p.readAllStandardOutput()));
        QCOMPARE(j["seed"].toInt(), 4);
        QVERIFY(j.contains("success"));
        QVERIFY(j["preset"].toString().endsWith("table1-case3-indirect-17hz.json"));
    }

    void plotsHeadless_data()
    {
        QTest::addColumn<QString>("ext");
        QTest::newRow("png") << "png";
        QTest::newRow("pdf") << "pdf";
        QTest::newRow("svg") << "svg";
    }

    void plotsHeadless()
    {
        QFETCH(QString, ext);
        QTemporaryDir dir;
        const QString file = dir.filePath("steps." + ext);
        const Run r = cli({"train", "--preset", presetPath("ri-indirect.json"), "--steps", "60000",
                           "--plot", file, "--plot-size", "800x450"});
        QCOMPARE(r.code, 0);
        QFile f(file), d(dir.filePath("steps-delta." + ext));
        QVERIFY(f.open(QIODevice::ReadOnly));
        QVERIFY(d.open(QIODevice::ReadOnly));
        const QByteArray head = f.read(8);
        if (ext == "png")
            QCOMPARE(QImage(file).size(), QSize(800, 450));
        else if (ext == "pdf")
            QVERIFY(head.startsWith("%PDF-"));
        else
            QVERIFY(f.readAll().contains("<svg"));
        QVERIFY(d.size() > 500);
        const Run bad = cli({"train", "--preset", presetPath("ri-indirect.json"), "--steps", "10",
                             "--plot", dir.filePath("x.bmp")});
        QCOMPARE(bad.code, 2);
    }

    void saveResumeAndEvaluate()
    {
        QTemporaryDir dir;
        const QString a = dir.filePath("a.json"), b = dir.filePath("b.json"), c = dir.filePath("c.json");
        const QString p = presetPath("table2-indirect-erl.json");
        QCOMPARE(cli({"train", "--preset", p, "--seed", "6", "--steps", "40000", "--save-agent", a}).code, 0);
        const Run resumed = cli({"train", "--resume", a, "--steps", "30000", "--save-agent", b});
        QCOMPARE(resumed.code, 0);
        const Run straight = cli({"train", "--preset", p, "--seed", "6", "--steps", "70000",
                                  "--save-agent", c});
        QJsonObject r1 = json(resumed.out), r2 = json(straight.out);
        r1.remove("wall_seconds");
        r2.remove("wall_seconds");
        QCOMPARE(QJsonDocument(r1).toJson(), QJsonDocument(r2).toJson()); // the preset's name too
        QFile fb(b), fc(c);
        QVERIFY(fb.open(QIODevice::ReadOnly) && fc.open(QIODevice::ReadOnly));
        QCOMPARE(fb.readAll(), fc.readAll()); // the saved agents are the same, byte for byte

        const Run e = cli({"evaluate", "--agent", c, "--steps", "2000", "--seed", "3"});
        QCOMPARE(e.code, 0);
        const QJsonObject ej = json(e.out);
        QVERIFY(ej.contains("steps_balanced"));
        QVERIFY(ej.contains("failed"));
        QVERIFY(ej["steps_balanced"].toInt() <= 2000);
        QCOMPARE(cli({"evaluate", "--agent", c, "--steps", "2000", "--seed", "3"}).out, e.out);
    }

    void finishedAgentsLoadResumeAndEvaluate_data()
    {
        QTest::addColumn<QString>("preset");
        QTest::addColumn<QString>("seed");
        QTest::newRow("one level, success") << "table1-case2-indirect-25hz.json" << "1";
        QTest::newRow("one level, trial limit") << "table1-case5-direct-25hz.json" << "2";
        QTest::newRow("two levels, success") << "table2-direct-erl.json" << "1";
        QTest::newRow("response induction") << "ri-indirect.json" << "2";
    }

    void finishedAgentsLoadResumeAndEvaluate()
    {
        // Train to the end and save; resume the finished agent (nothing left to train) over its
        // own file; evaluate it. The resumed run prints the result of the run that saved it.
        QFETCH(QString, preset);
        QFETCH(QString, seed);
        QTemporaryDir dir;
        const QString a = dir.filePath("agent.json");
        const Run trained = cli({"train", "--preset", presetPath(preset.toLatin1().constData()),
                                 "--seed", seed, "--save-agent", a});
        QCOMPARE(trained.code, 0);
        QVERIFY(json(trained.out)["finished"].toBool());
        QFile f(a);
        QVERIFY(f.open(QIODevice::ReadOnly));
        const QByteArray saved = f.readAll();
        f.close();
        const Run resumed = cli({"train", "--resume", a, "--save-agent", a});
        QVERIFY2(resumed.code == 0, qPrintable(resumed.err));
        QJsonObject r1 = json(trained.out), r2 = json(resumed.out);
        r1.remove("wall_seconds");
        r2.remove("wall_seconds");
        QCOMPARE(QJsonDocument(r2).toJson(), QJsonDocument(r1).toJson());
        QVERIFY(f.open(QIODevice::ReadOnly));
        QCOMPARE(f.readAll(), saved); // saved again, the same bytes
        f.close();
        const Run e = cli({"evaluate", "--agent", a, "--steps", "1000"});
        QVERIFY2(e.code == 0, qPrintable(e.err));
        QVERIFY(json(e.out)["steps_balanced"].toInt() >= 1);
    }

    void workbenchOpensAFinishedAgentFile()
    {
        // hbac FILE with an agent saved after its run ended opens it (a file that does not load
        // makes a scripted run exit 2 with "agent not loaded").
        QTemporaryDir dir;
        const QString a = dir.filePath("finished.json");
        QCOMPARE(cli({"train", "--preset", presetPath("table2-direct-erl.json"), "--seed", "2",
                      "--save-agent", a}).code, 0);
        QProcess p;
        QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
        env.insert("QT_QPA_PLATFORM", "offscreen");
        p.setProcessEnvironment(env);
        p.start(QStringLiteral(HBAC_GUI), {a, "--quit-after", "1.5"});
        QVERIFY(p.waitForFinished(30000));
        const QString err = QString::fromUtf8(p.readAllStandardError());
        QVERIFY2(p.exitStatus() == QProcess::NormalExit && p.exitCode() == 0, qPrintable(err));
        QVERIFY2(!err.contains("not loaded"), qPrintable(err));
    }

    void hostileOutputPaths()
    {
        QTemporaryDir dir;
        const QString p = presetPath("table1-case2-indirect-25hz.json");
        // Read-only files are not replaced (exit 1, "read-only"), whichever option names them.
        for (const char* option : {"--out", "--save-agent", "--metrics"}) {
            const QString ro = dir.filePath(QString("ro%1.json").arg(option));
            QFile f(ro);
            QVERIFY(f.open(QIODevice::WriteOnly));
            f.write("keep");
            f.close();
            QVERIFY(f.setPermissions(QFile::ReadOwner | QFile::ReadGroup | QFile::ReadOther));
            const Run r = cli({"train", "--preset", p, "--steps", "10", option, ro});
            QCOMPARE(r.code, 1);
            QVERIFY2(r.err.contains("read-only"), qPrintable(r.err));
            QVERIFY(f.open(QIODevice::ReadOnly));
            QCOMPARE(f.readAll(), QByteArray("keep"));
            f.close();
            QCOMPARE(f.permissions() & (QFile::WriteOwner | QFile::WriteGroup | QFile::WriteOther), QFile::Permissions());
        }
        // A device is written in place, never replaced by a regular file.
        const Run toNull = cli({"train", "--preset", p, "--steps", "10", "--out", "/dev/null"});
        QCOMPARE(toNull.code, 0);
        QVERIFY(!QFileInfo("/dev/null").isFile());
        // A symbolic link is written through; its target keeps its mode.
        const QString target = dir.filePath("target.json"), link = dir.filePath("link.json");
        QFile t(target);
        QVERIFY(t.open(QIODevice::WriteOnly));
        t.close();
        QVERIFY(t.setPermissions(QFile::ReadOwner | QFile::WriteOwner));
        QVERIFY(QFile::link(target, link));
        QCOMPARE(cli({"train", "--preset", p, "--steps", "10", "--save-agent", link}).code, 0);
        QVERIFY(QFileInfo(link).isSymLink());
        QVERIFY(QFileInfo(target).size() > 1000);
        QCOMPARE(t.permissions() & (QFile::ReadGroup | QFile::ReadOther), QFile::Permissions());
        // The system's reason, and nothing else is written.
        Run r = cli({"train", "--preset", p, "--steps", "10", "--out", dir.path()});
        QCOMPARE(r.code, 1);
        QVERIFY2(r.err.contains("Is a directory"), qPrintable(r.err));
        r = cli({"train", "--preset", p, "--steps", "10", "--out", ""});
        QCOMPARE(r.code, 1);
        QVERIFY2(r.err.contains("empty"), qPrintable(r.err));
        r = cli({"sweep", "--preset", p, "--seeds", "1-2", "--out", dir.filePath("no/such/s.json")});
        QCOMPARE(r.code, 1);
        QVERIFY2(r.err.contains("No such file or directory"), qPrintable(r.err));
        for (const QString& name : QDir(dir.path()).entryList(QDir::Hidden | QDir::Files))
            QVERIFY2(!name.contains(".tmp-") && !name.contains(".probe-"), qPrintable(name));
    }

    void nothingRunsBeforeEveryOptionIsChecked()
    {
        // A bad option refuses at once: no training, and no agent or result half-made.
        QTemporaryDir dir;
        const QString p = presetPath("table2-indirect-erl.json");
        const QString agent = dir.filePath("a.json"), result = dir.filePath("r.json");
        const QList<QStringList> bad = {
            {"--bin-size", "0", "--binned", dir.filePath("b.csv")},
            {"--plot", dir.filePath("steps.gif")},
            {"--plot", dir.filePath("steps.svg"), "--plot-size", "10x10"},
            {"--metrics", dir.filePath("no/such/m.csv")},
        };
        for (const QStringList& extra : bad) {
            const Run r = cli(QStringList{"train", "--preset", p, "--save-agent", agent, "--out", result} + extra);
            QVERIFY2(r.code != 0, qPrintable(extra.join(' ')));
            // A run that trained first would print its result before the write failed.
            QVERIFY2(r.out.isEmpty(), qPrintable(extra.join(' ') + " trained first"));
            QVERIFY(!QFile::exists(agent));
            QVERIFY(!QFile::exists(result));
        }
        const Run seeds = cli({"sweep", "--preset", p, "--seeds", "-5"});
        QCOMPARE(seeds.code, 2);
        QVERIFY2(seeds.err.contains("'-5'") && seeds.err.contains("range"), qPrintable(seeds.err));
    }

    void hostileInputFiles()
    {
        QTemporaryDir dir;
        // Directories where files are expected: exit 2, said as such.
        const QList<QStringList> dirs = {{"train", "--preset", dir.path()},
                                         {"train", "--resume", dir.path()},
                                         {"evaluate", "--agent", dir.path()},
                                         {"merge", dir.path()}};
        for (const QStringList& args : dirs) {
            const Run r = cli(args);
            QCOMPARE(r.code, 2);
            QVERIFY2(r.err.contains("is a directory"), qPrintable(r.err));
        }
        // 100,000 nested arrays: refused at once, in a short message.
        QFile deep(dir.filePath("deep.json"));
        QVERIFY(deep.open(QIODevice::WriteOnly));
        // Under a key every kind of file may have at its top ("engine" for an agent), so that the
        // depth is what is refused.
        deep.write("{\"engine\": " + QByteArray(100000, '[') + QByteArray(100000, ']') + "}");
        deep.close();
        for (const QStringList& args : QList<QStringList>{{"train", "--preset", deep.fileName()},
                                                           {"evaluate", "--agent", deep.fileName()},
                                                           {"merge", deep.fileName()}}) {
            const Run r = cli(args);
            QCOMPARE(r.code, 2);
            QVERIFY2(r.err.contains("levels deep") && r.err.size() < 500, qPrintable(r.err.left(600)));
        }
    }

    void interruptedSaveLeavesNothingBehind()
    {
        // SIGTERM while the new file is complete but not yet in place: the old file stays, the
        // temporary is removed.
        QTemporaryDir dir;
        const QString a = dir.filePath("agent.json");
        QFile f(a);
        QVERIFY(f.open(QIODevice::WriteOnly));
        f.write("old");
        f.close();
        QProcess p;
        QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
        env.insert("HBAC_TEST_WRITE_PAUSE_MS", "3000");
        p.setProcessEnvironment(env);
        p.start(QStringLiteral(HBAC_CLI), {"train", "--preset", presetPath("table1-case2-indirect-25hz.json"),
                                           "--steps", "100", "--save-agent", a});
        QVERIFY(p.waitForStarted());
        const QString tmp = dir.filePath(".agent.json.tmp-" + QString::number(p.processId()));
        QTRY_VERIFY_WITH_TIMEOUT(QFile::exists(tmp), 10000);
        p.terminate();
        QVERIFY(p.waitForFinished(10000));
        QCOMPARE(p.exitStatus(), QProcess::CrashExit);
        QVERIFY(!QFile::exists(tmp));
        QVERIFY(f.open(QIODevice::ReadOnly));
        QCOMPARE(f.readAll(), QByteArray("old"));
        f.close();
        // Ctrl+C (SIGINT) the same.
        QProcess q;
        q.setProcessEnvironment(env);
        q.start(QStringLiteral(HBAC_CLI), {"train", "--preset", presetPath("table1-case2-indirect-25hz.json"),
                                           "--steps", "100", "--save-agent", a});
        QVERIFY(q.waitForStarted());
        const QString tmp2 = dir.filePath(".agent.json.tmp-" + QString::number(q.processId()));
        QTRY_VERIFY_WITH_TIMEOUT(QFile::exists(tmp2), 10000);
        QCOMPARE(::kill(static_cast<pid_t>(q.processId()), SIGINT), 0);
        QVERIFY(q.waitForFinished(10000));
        QCOMPARE(q.exitStatus(), QProcess::CrashExit);
        QVERIFY(!QFile::exists(tmp2));
        QVERIFY(f.open(QIODevice::ReadOnly));
        QCOMPARE(f.readAll(), QByteArray("old"));
    }

    void traceFrozenPolicyAndControls()
    {
        QTemporaryDir dir;
        const QString p = presetPath("table1-case6-direct-17hz.json");
        const QString trace = dir.filePath("t.csv"), agent = dir.filePath("a.json");
        // --trace: one row per control step, trial and step counting from 1 and restarting
        // together.
        QCOMPARE(cli({"train", "--preset", p, "--steps", "3000", "--trace", trace, "--save-agent", agent}).code, 0);
        QFile f(trace);
        QVERIFY(f.open(QIODevice::ReadOnly));
        const QStringList rows = QString::fromUtf8(f.readAll()).trimmed().split('\n');
        QCOMPARE(rows[0], QString("phase,trial,step,x,x_dot,theta,theta_dot,y,r,p"));
        QCOMPARE(rows.size(), 3001);
        int trial = 1, step = 0;
        for (int k = 1; k < rows.size(); ++k) {
            const QStringList c = rows[k].split(',');
            QCOMPARE(c.size(), 10);
            QCOMPARE(c[0], QString("learning"));
            if (c[1].toInt() != trial) {
                QCOMPARE(c[1].toInt(), trial + 1);
                trial = c[1].toInt();
                step = 0;
            }
            QCOMPARE(c[2].toInt(), step + 1);
            step = c[2].toInt();
            bool number = false;
            QVERIFY(std::isfinite(c[5].toDouble(&number)) && number); // theta
        }
        QVERIFY(trial > 5);
        // evaluate --starts: the frozen policy from K random starts.
        const Run ev = cli({"evaluate", "--agent", agent, "--starts", "5", "--steps", "500"});
        QCOMPARE(ev.code, 0);
        const QJsonObject e = json(ev.out);
        QCOMPARE(e["starts"].toInt(), 5);
        QVERIFY(e["balanced"].toInt() >= 0 && e["balanced"].toInt() <= 5);
        QVERIFY(e["mean_steps"].toDouble() >= 1 && e["mean_steps"].toDouble() <= 500);
        for (const char* key : {"mean_abs_x", "mean_abs_theta_deg", "seed", "steps"})
            QVERIFY2(e.contains(key), key);
        // sweep --controls --evaluate: per run and in the summary.
        const Run sw = cli({"sweep", "--preset", presetPath("table2-indirect-erl.json"), "--seeds", "1-2",
                            "--controls", "--evaluate", "2"});
        QCOMPARE(sw.code, 0);
        const QJsonObject j = json(sw.out);
        QCOMPARE(j["successes_needing_top_level"].toInt(), 2);
        QCOMPARE(j["successes_without_top_level"].toInt(), 0);
        QVERIFY(j.contains("runs_working_frozen"));
        for (const auto& r : j["runs"].toArray()) {
            QCOMPARE(r.toObject()["success_without_top_level"].toBool(), false);
            QCOMPARE(r.toObject()["frozen_starts"].toInt(), 2);
        }
        // --controls is every control that applies: for a hierarchy without induction, the top
        // level at zero, the flat learner and the flat learner exploring in held steps; each
        // summarised as a paired table with its exact p.
        QCOMPARE(j["controls"].toArray(), QJsonArray({"top", "flat", "explore"}));
        for (const char* name : {"top", "flat", "explore"}) {
            const QJsonObject c = j["paired"].toObject()[name].toObject();
            QCOMPARE(c["both"].toInt() + c["treatment_only"].toInt() + c["control_only"].toInt() + c["neither"].toInt(), 2);
            QVERIFY(c["p"].toDouble() > 0.0 && c["p"].toDouble() <= 1.0);
            for (const auto& r : j["runs"].toArray())
                QVERIFY(r.toObject()["controls"].toObject().contains(name));
        }
        // --control NAME, repeatable; one that does not apply is refused by name.
        const Run named = cli({"sweep", "--preset", presetPath("table2-indirect-erl.json"), "--seeds", "1",
                               "--control", "flat", "--control", "flat", "--control", "level=2"});
        QCOMPARE(named.code, 0);
        QCOMPARE(json(named.out)["controls"].toArray(), QJsonArray({"flat", "level=2"}));
        for (const auto& [control, message] : std::vector<std::pair<QString, QString>>{
                 {"induction", "no Response Induction"}, {"level=1", "level 1 has no plan"}, {"florp", "unknown control 'florp'"}}) {
            const Run bad = cli({"sweep", "--preset", presetPath("table2-indirect-erl.json"), "--seeds", "1", "--control", control});
            QCOMPARE(bad.code, 2);
            QVERIFY2(bad.err.contains(message), qPrintable(bad.err));
        }
    }

    // figure5: phase II of each seed in bins, drawn, and read for what the figure shows; its
    // CSVs are train --binned's, its final delta_i the mean over phase II's last bin-size trials.
    void figure5DrawsAndReadsPhaseTwo()
    {
        QTemporaryDir dir;
        const QStringList sets{"--set", "phases.control_budget_steps=20000", "--set", "bac2.model.train_steps=4000",
                               "--set", "phases.top_max_trials=3"};
        const QString png = dir.filePath("f5.png"), prefix = dir.filePath("seed");
        const Run r = cli(QStringList{"figure5", "--preset", presetPath("ri-indirect.json"), "--seeds", "1-2", "--bin-size",
                                      "20", "--out", png, "--csv", prefix, "--jobs", "2"} + sets);
        QCOMPARE(r.code, 0);
        QVERIFY(QImage(png).width() == 1000 && QImage(png).height() == 700);
        const QJsonObject j = json(r.out);
        QCOMPARE(j["k1"].toDouble(), 0.35);
        QCOMPARE(j["bin"].toInt(), 20);
        const QJsonArray seeds = j["seeds"].toArray();
        QCOMPARE(seeds.size(), 2);
        int inBand = 0;
        for (const auto& v : seeds) {
            const QJsonObject s = v.toObject();
            const QString seed = QString::number(s["seed"].toInt());
            const QString binned = dir.filePath("binned" + seed + ".csv"), metrics = dir.filePath("metrics" + seed + ".csv");
            QCOMPARE(cli(QStringList{"train", "--preset", presetPath("ri-indirect.json"), "--seed", seed, "--binned", binned,
                                     "--bin-size", "20", "--metrics", metrics} + sets).code, 0);
            QFile a(prefix + seed + ".csv"), b(binned), m(metrics);
            QVERIFY(a.open(QIODevice::ReadOnly) && b.open(QIODevice::ReadOnly) && m.open(QIODevice::ReadOnly));
            QCOMPARE(a.readAll(), b.readAll());
            std::vector<double> deltas; // phase II's trials, in order
            for (const QByteArray& line : m.readAll().split('\n'))
                if (line.startsWith("II,"))
                    deltas.push_back(line.split(',')[3].toDouble());
            QCOMPARE(s["phase_ii_trials"].toDouble(), double(deltas.size()));
            double sum = 0.0;
            const std::size_t from = deltas.size() - std::min<std::size_t>(20, deltas.size());
            for (std::size_t k = from; k < deltas.size(); ++k)
                sum += deltas[k];
            const double last = sum / static_cast<double>(deltas.size() - from);
            QVERIFY2(std::abs(s["final_delta"].toDouble() - last) <= 1e-6 * std::max(1.0, last),
                     qPrintable(QString("%1 against %2").arg(s["final_delta"].toDouble()).arg(last)));
            const bool band = last >= 0.175 && last <= 0.525;
            QCOMPARE(s["within_band"].toBool(), band);
            inBand += band;
        }
        QCOMPARE(j["within_band"].toInt(), inBand);
        // Figure 5 is of response induction: a preset without it is refused by name.
        const Run bad = cli({"figure5", "--preset", presetPath("table2-indirect-erl.json"), "--out", png});
        QCOMPARE(bad.code, 2);
        QVERIFY2(bad.err.contains("needs a Response Induction preset"), qPrintable(bad.err));
    }

    // The generated tables of the docs are what their commands print: docs/generate.sh --check
    // reruns two cheap ones (Table 1 case 4 at 1,000 steps, a sweep's table; Table 2's phases,
    // `hbac-cli table`) and compares; a doctored copy fails; timings are left alone.
    void docsTablesAreWhatTheirCommandsPrint()
    {
        const QString cheap = "table1-case4-direct-50hz.json --seeds 1-30 --set experiment.success_steps=1000|"
                              "tables/table2-phases.json";
        auto generate = [](const QStringList& args, const QString& only) {
            QProcess p;
            QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
            env.insert("HBAC_CLI", QStringLiteral(HBAC_CLI));
            env.insert("ONLY", only);
            p.setProcessEnvironment(env);
            p.start("bash", QStringList{QStringLiteral(HBAC_SOURCE_DIR) + "/docs/generate.sh"} + args);
            if (!p.waitForFinished(300000))
                qFatal("generate.sh did not finish");
            return std::make_pair(p.exitCode(), QString::fromUtf8(p.readAllStandardError()));
        };
        const QString results = QStringLiteral(HBAC_SOURCE_DIR) + "/docs/results.md";
        // With --check a timing is not rerun even when ONLY names it.
        const auto [code, err] = generate({"--check", results}, cheap + "|bench");
        QVERIFY2(code == 0, qPrintable(err));
        QVERIFY2(err.contains("2 blocks checked, 3 timings left as they are"), qPrintable(err));
        QTemporaryDir dir;
        const QString copy = dir.filePath("results.md");
        QVERIFY(QFile::copy(results, copy));
        QFile f(copy);
        QVERIFY(f.open(QIODevice::ReadOnly));
        QString text = QString::fromUtf8(f.readAll());
        f.close();
        const qsizetype at = text.indexOf("experiment.success_steps=1000 --jobs 2 --markdown -->");
        QVERIFY(at > 0);
        const qsizetype row = text.indexOf("\n| ", text.indexOf("|---|", at)) + 1; // the block's first row
        QVERIFY2(row > at, "the block does not hold its row");
        text.insert(row + 2, "9"); // "| 28/30" becomes "| 928/30"
        const qsizetype phases = text.indexOf("tables/table2-phases.json");
        QVERIFY(phases > 0);
        const qsizetype phaseRow = text.indexOf("\n| Indirect BAC", phases) + 1;
        QVERIFY(phaseRow > phases);
        text.insert(text.indexOf(" |\n", phaseRow), "9"); // phase I done "10/10" becomes "10/109"

        QVERIFY(f.open(QIODevice::WriteOnly | QIODevice::Truncate));
        f.write(text.toUtf8());
        f.close();
        const auto [bad, why] = generate({"--check", copy}, cheap);
        QCOMPARE(bad, 1);
        QVERIFY2(why.contains("differ from what their commands print") && why.contains("-| 9") && why.contains("10/109 |"),
                 qPrintable(why));
        // Without --check it writes the blocks back as their commands print them.
        QCOMPARE(generate({copy}, cheap).first, 0);
        QVERIFY(f.open(QIODevice::ReadOnly));
        QFile original(results);
        QVERIFY(original.open(QIODevice::ReadOnly));
        QVERIFY2(f.readAll() == original.readAll(), "regenerating the doctored copy did not give the docs back");
    }

    void stepsBoundThePretraining()
    {
        // The single level's model pretraining runs as steps, so --steps bounds it however large
        // the preset makes it (2,000,000 samples × 10 passes here: some 20 s in all), and a run
        // saved during it goes on from there.
        QTemporaryDir dir;
        const QString a = dir.filePath("a.json");
        // Bounded: the file says 10 of its pretraining steps were done, not all of them.
        const Run r = cli({"train", "--preset", presetPath("table1-case2-indirect-25hz.json"), "--set",
                           "bac.model.train_steps=2000000", "--set", "bac.model.epochs=10", "--steps", "10",
                           "--save-agent", a});
        QCOMPARE(r.code, 0);
        QCOMPARE(json(r.out)["steps"].toInteger(), 0);
        auto engine = [&a] {
            QFile f(a);
            f.open(QIODevice::ReadOnly);
            return QJsonDocument::fromJson(f.readAll()).object()["engine"].toObject();
        };
        QCOMPARE(engine()["pretraining_done"].toInteger(), 10);
        QCOMPARE(cli({"train", "--resume", a, "--steps", "5", "--save-agent", a}).code, 0);
        QCOMPARE(engine()["pretraining_done"].toInteger(), 15);
        QCOMPARE(engine()["total_steps"].toInteger(), 0);
    }

    void scriptedRunsLeaveTheSettingsAlone()
    {
        // The user's settings (in XDG_CONFIG_HOME) are neither read nor written by a scripted run
        // or the bench; the bench ends by itself and prints its JSON.
        QTemporaryDir home;
        const QString conf = home.filePath("hbac-workbench/HBAC Workbench.conf");
        QVERIFY(QDir().mkpath(home.filePath("hbac-workbench")));
        QFile f(conf);
        QVERIFY(f.open(QIODevice::WriteOnly));
        const QByteArray before = "[view]\nzoom=nan\n[files]\nlastPreset=/nonexistent/x.json\n";
        f.write(before);
        f.close();
        QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
        env.insert("QT_QPA_PLATFORM", "offscreen");
        env.insert("XDG_CONFIG_HOME", home.path());
        const QList<QStringList> runs = {
            {"--preset", "table1-case2-indirect-25hz", "--quit-after", "1"},
            {"--preset", "table1-case2-indirect-25hz", "--screenshot", home.filePath("s.png"), "--after", "0.5"},
            {"--bench", "--seconds", "3"},
        };
        for (const QStringList& args : runs) {
            QProcess p;
            p.setProcessEnvironment(env);
            p.start(QStringLiteral(HBAC_GUI), args);
            QVERIFY2(p.waitForFinished(600000), qPrintable(args.join(' '))); // it ends by itself
            QCOMPARE(p.exitCode(), 0);
            if (args.first() == "--bench")
                QVERIFY(json(QString::fromUtf8(p.readAllStandardOutput())).contains("gui_steps_per_s"));
            QVERIFY(f.open(QIODevice::ReadOnly));
            QCOMPARE(f.readAll(), before);
            f.close();
        }
    }

    void plainStartSurvivesAHostileLastPreset()
    {
        // The settings' last preset nests 100,000 arrays: a plain start says so, forgets it and
        // opens the default preset instead of crashing.
        QTemporaryDir home;
        QFile deep(home.filePath("deep.json"));
        QVERIFY(deep.open(QIODevice::WriteOnly));
        deep.write("{\"description\": " + QByteArray(100000, '[') + QByteArray(100000, ']') + "}");
        deep.close();
        QVERIFY(QDir().mkpath(home.filePath("hbac-workbench")));
        QFile conf(home.filePath("hbac-workbench/HBAC Workbench.conf"));
        QVERIFY(conf.open(QIODevice::WriteOnly));
        conf.write("[files]\nlastPreset=" + deep.fileName().toUtf8() + "\n");
        conf.close();
        QProcess p;
        QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
        env.insert("QT_QPA_PLATFORM", "offscreen");
        env.insert("XDG_CONFIG_HOME", home.path());
        p.setProcessEnvironment(env);
        p.start(QStringLiteral(HBAC_GUI), QStringList{});
        QVERIFY(p.waitForStarted());
        QString err;
        auto forgotten = [&] {
            QFile c(conf.fileName());
            return c.open(QIODevice::ReadOnly) && !c.readAll().contains("deep.json");
        };
        QElapsedTimer clock;
        clock.start();
        while (clock.elapsed() < 30000 && !(err.contains("levels deep") && forgotten())) {
            QVERIFY(!p.waitForFinished(200)); // still running: it did not crash
            err += QString::fromUtf8(p.readAllStandardError());
        }
        QVERIFY(!p.waitForFinished(1500)); // and goes on, with the default preset open
        p.terminate();
        QVERIFY(p.waitForFinished(10000));
        QVERIFY2(err.contains("levels deep"), qPrintable(err.left(500)));
        QVERIFY(forgotten());
    }

    void readmeExamplesRun()
    {
        // Every hbac-cli line of the README's shell blocks, in order, in a temporary folder that
        // has the presets beside it as in the checkout; each must exit 0.
        QFile readme(QStringLiteral(HBAC_SOURCE_DIR "/README.md"));
        QVERIFY(readme.open(QIODevice::ReadOnly | QIODevice::Text));
        const QStringList lines = QString::fromUtf8(readme.readAll()).split('\n');
        QStringList commands;
        bool inShell = false;
        QString pending;
        for (const QString& line : lines) {
            if (line.startsWith("```")) {
                inShell = !inShell && line.trimmed() == "```sh";
                continue;
            }
            if (!inShell)
                continue;
            QString text = pending + line;
            if (text.endsWith('\\')) {
                text.chop(1);
                pending = text + ' ';
                continue;
            }
            pending.clear();
            if (text.startsWith("build/app/hbac-cli "))
                commands << text;
        }
        QVERIFY2(commands.size() >= 15, qPrintable(QString::number(commands.size())));
        QTemporaryDir dir;
        QVERIFY(QFile::link(QStringLiteral(HBAC_SOURCE_DIR "/presets"), dir.filePath("presets")));
        for (const QString& command : commands) {
            QString c = command;
            c.replace(0, QStringLiteral("build/app/hbac-cli").size(), QStringLiteral(HBAC_CLI));
            QProcess p;
            p.setWorkingDirectory(dir.path());
            p.start(QStringLiteral("/bin/sh"), {"-c", c});
            QVERIFY(p.waitForFinished(600000));
            const QString err = QString::fromUtf8(p.readAllStandardError());
            QVERIFY2(p.exitStatus() == QProcess::NormalExit && p.exitCode() == 0,
                     qPrintable(command + "\n" + err.left(2000)));
        }
        // What the examples wrote is there.
        for (const char* f : {"result.json", "trials.csv", "agent.json", "bins.csv", "steps.svg",
                              "curves.json", "s1.json", "s2.json", "s3.json"})
            QVERIFY2(QFileInfo(dir.filePath(f)).size() > 0, f);
    }

    void badAgentFilesExitTwo()
    {
        QTemporaryDir dir;
        QFile f(dir.filePath("bad.json"));
        QVERIFY(f.open(QIODevice::WriteOnly));
        f.write(R"({"format": "hbac-agent", "format_version": 99})");
        f.close();
        Run r = cli({"evaluate", "--agent", f.fileName()});
        QCOMPARE(r.code, 2);
        QVERIFY2(r.err.contains("newer"), qPrintable(r.err));
        r = cli({"train", "--resume", dir.filePath("missing.json")});
        QCOMPARE(r.code, 2);
        QVERIFY(r.err.contains("cannot open"));
        r = cli({"train", "--resume", f.fileName(), "--seed", "3"});
        QCOMPARE(r.code, 2);
    }

    void bundledPresetsByName()
    {
        // The tests run in the build tree; the bundled presets are found from the executable.
        const Run byName = cli({"train", "--preset", "lessons/2-single-level-25hz", "--set",
                                "experiment.max_trials=3"});
        QCOMPARE(byName.code, 0);
        const Run byPath = cli({"train", "--preset", presetPath("lessons/2-single-level-25hz.json"),
                                "--set", "experiment.max_trials=3"});
        QCOMPARE(json(byName.out)["trials"], json(byPath.out)["trials"]);
        QCOMPARE(json(byName.out)["steps"], json(byPath.out)["steps"]);
        const Run missing = cli({"train", "--preset", "no-such-preset"});
        QCOMPARE(missing.code, 2);
        QVERIFY2(missing.err.contains("cannot open preset 'no-such-preset'"), qPrintable(missing.err));
    }

    void workbenchRefusesBadScriptedInput()
    {
        QTemporaryDir dir;
        QFile bad(dir.filePath("bad.json"));
        QVERIFY(bad.open(QIODevice::WriteOnly));
        bad.write(R"({"lesson": {"title": "t", "steps": [{"phase": "I", "wacth": "x"}]}})");
        bad.close();
        auto gui = [&](const QStringList& args) {
            QProcess p;
            QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
            env.insert("QT_QPA_PLATFORM", "offscreen");
            env.insert("HOME", dir.path());
            env.insert("XDG_CONFIG_HOME", dir.filePath("config"));
            p.setProcessEnvironment(env);
            p.start(QStringLiteral(HBAC_GUI), args + QStringList{"--quit-after", "5"});
            if (!p.waitForFinished(60000))
                qFatal("hbac did not finish");
            return std::pair{p.exitCode(), QString::fromUtf8(p.readAllStandardError())};
        };
        auto [code, err] = gui({bad.fileName()});
        QCOMPARE(code, 2);
        QVERIFY2(err.contains("unknown key 'wacth' in steps[0]"), qPrintable(err));
        std::tie(code, err) = gui({"--speed", "fast"});
        QCOMPARE(code, 2);
        QVERIFY2(err.contains("--speed: expected max or a factor in [0.1, 4], not 'fast'"), qPrintable(err));
        std::tie(code, err) = gui({"--sweep", "3-1"});
        QCOMPARE(code, 2);
        QVERIFY2(err.contains("A <= B"), qPrintable(err));
        std::tie(code, err) = gui({"--sweep", "1-2", "--grid", "ri.k9=1"});
        QCOMPARE(code, 2);
        QVERIFY2(err.contains("unknown key 'ri.k9'"), qPrintable(err));
        std::tie(code, err) = gui({"--preset", "no-such"});
        QCOMPARE(code, 2);
        QVERIFY2(err.contains("cannot open preset"), qPrintable(err));
    }

    void highDpiScreenshotsHaveTwiceThePixels()
    {
        QTemporaryDir dir;
        QSize sizes[2];
        for (int k = 0; k < 2; ++k) {
            const QString png = dir.filePath(QString("shot%1.png").arg(k));
            QProcess p;
            QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
            // The same logical screen, 1920 x 1080, at one and at two pixels per point.
            env.insert("QT_QPA_PLATFORM", QString("offscreen:configfile=" HBAC_SOURCE_DIR "/tests/app/screens/%1.json")
                                              .arg(k == 1 ? "3840x2160" : "1920x1080"));
            env.insert("HOME", dir.path());
            env.insert("XDG_CONFIG_HOME", dir.filePath("config"));
            if (k == 1)
                env.insert("QT_SCALE_FACTOR", "2");
            p.setProcessEnvironment(env);
            p.start(QStringLiteral(HBAC_GUI), {"--preset", "table1-case3-indirect-17hz", "--screenshot",
                                               png, "--after", "0.3"});
            QVERIFY(p.waitForFinished(60000));
            QCOMPARE(p.exitCode(), 0);
            sizes[k] = QImage(png).size();
        }
        QVERIFY(sizes[0].width() > 600);
        QCOMPARE(sizes[1], sizes[0] * 2);
    }

    void shardsMergeToTheUnshardedSweep()
    {
        QTemporaryDir dir;
        const QStringList base{"sweep", "--preset", presetPath("table1-case6-direct-17hz.json"),
                               "--seeds", "1-7", "--set", "experiment.max_trials=120",
                               "--grid", "bac.noise=0.1,0.2", "--jobs", "2", "--curves"};
        const Run whole = cli(base);
        QCOMPARE(whole.code, 0);
        // --curves keeps every run's trial lengths, one per trial.
        const QJsonObject run = json(whole.out)["cells"].toArray()[1].toObject()["runs"].toArray()[3].toObject();
        QCOMPARE(run["trial_steps"].toArray().size(), run["trials"].toInt());
        QStringList files;
        for (int i = 1; i <= 3; ++i) {
            const QString f = dir.filePath(QString("shard%1.json").arg(i));
            const Run r = cli(base + QStringList{"--shard", QString("%1/3").arg(i), "--out", f});
            QCOMPARE(r.code, 0);
            QVERIFY(json(r.out)["shard"].toString() == QString("%1/3").arg(i));
            files << f;
        }
        const Run merged = cli(QStringList{"merge"} + QStringList{files[2], files[0], files[1]});
        QCOMPARE(merged.code, 0);
        QCOMPARE(merged.out, whole.out); // bit for bit
        const QJsonObject j = json(whole.out);
        QCOMPARE(j["cells"].toArray().size(), 2);
        QCOMPARE(j["cells"].toArray()[1].toObject()["params"].toObject()["bac.noise"].toString(), QString("0.2"));
        QCOMPARE(j["cells"].toArray()[0].toObject()["experiments"].toInt(), 7);
        // A missing shard, or one from another sweep, is an error.
        Run bad = cli({"merge", files[0], files[1]});
        QCOMPARE(bad.code, 2);
        QVERIFY2(bad.err.contains("3/3 is missing"), qPrintable(bad.err));
        bad = cli({"merge", files[0], files[0], files[1]});
        QCOMPARE(bad.code, 2);
        QVERIFY(bad.err.contains("twice"));
    }

    // The shipped time-scale study, --quick: JSON, CSV, the figure as PNG and SVG, the Markdown
    // table; the same read back with --result; in two shards merged (bit for bit); bad specs and
    // misuse refused by name.
    void quickStudyWritesEveryOutput()
    {
        QTemporaryDir dir;
        const QString spec = presetPath("studies/time-scales.json");
        const QString out = dir.filePath("study.json"), csv = dir.filePath("study.csv"), fig = dir.filePath("fig");
        const Run r = cli({"study", "--spec", spec, "--quick", "--jobs", "2", "--out", out, "--csv", csv, "--figure", fig,
                           "--plot-size", "1200x700"});
        QCOMPARE(r.code, 0);
        QVERIFY2(r.err.contains("hbac-cli study: "), qPrintable(r.err));
        QFile f(out);
        QVERIFY(f.open(QIODevice::ReadOnly));
        const QByteArray written = f.readAll();
        QCOMPARE(QString::fromUtf8(written), r.out);
        const QJsonObject j = json(r.out);
        QVERIFY(j["study"].toObject()["quick"].toBool());
        QCOMPARE(j["budget"].toInt(), 20000);
        const QJsonArray learners = j["learners"].toArray(), cells = j["cells"].toArray();
        QCOMPARE(learners.size(), 6);
        QCOMPARE(cells.size(), 4); // each axis's first and last value
        // The ratio spans 1.5 decades in the shipped grid's corners.
        double lo = 1e300, hi = 0.0;
        for (const auto& c : cells) {
            lo = std::min(lo, c.toObject()["ratio"].toDouble());
            hi = std::max(hi, c.toObject()["ratio"].toDouble());
        }
        QVERIFY2(std::log10(hi / lo) >= 1.45, qPrintable(QString("%1 to %2").arg(lo).arg(hi)));
        for (const auto& l : learners)
            for (const auto& c : l.toObject()["sweep"].toObject()["cells"].toArray())
                for (const auto& run : c.toObject()["runs"].toArray())
                    QVERIFY(run.toObject()["plant_steps"].toInteger() <= 20000);
        QFile c(csv);
        QVERIFY(c.open(QIODevice::ReadOnly));
        const QList<QByteArray> rows = c.readAll().trimmed().split('\n');
        QCOMPARE(rows.size(), 1 + 4 * 6);
        QVERIFY(rows[0].startsWith("plant.pole_length,plant.servo_rate_hz,tau_fast_s,tau_slow_s,ratio,learner"));
        QCOMPARE(QImage(fig + ".png").size(), QSize(1200, 700));
        QFile svg(fig + ".svg");
        QVERIFY(svg.open(QIODevice::ReadOnly) && svg.readAll().contains("<svg"));
        // Read back: the same table and CSV from the file; a doctored file is refused.
        const Run md = cli({"study", "--result", out, "--markdown"});
        QCOMPARE(md.code, 0);
        QVERIFY2(md.out.startsWith("| plant.pole_length | plant.servo_rate_hz | τ_slow/τ_fast | flat |"), qPrintable(md.out));
        QCOMPARE(md.out.count('\n'), 2 + 4 + 2);
        QJsonObject doctored = j;
        QJsonArray dc = doctored["cells"].toArray();
        QJsonObject c0 = dc[0].toObject();
        QJsonObject ls = c0["learners"].toObject();
        QJsonObject flat = ls["flat"].toObject();
        flat["successes"] = 2;
        ls["flat"] = flat;
        c0["learners"] = ls;
        dc[0] = c0;
        doctored["cells"] = dc;
        QFile d(dir.filePath("doctored.json"));
        QVERIFY(d.open(QIODevice::WriteOnly));
        d.write(QJsonDocument(doctored).toJson());
        d.close();
        Run bad = cli({"study", "--result", d.fileName(), "--markdown"});
        QCOMPARE(bad.code, 2);
        QVERIFY2(bad.err.contains("field 'cells' is not what its runs give"), qPrintable(bad.err));
        // Two shards merge into the whole.
        QStringList shards;
        for (int i = 1; i <= 2; ++i) {
            shards << dir.filePath(QString("s%1.json").arg(i));
            QCOMPARE(cli({"study", "--spec", spec, "--quick", "--shard", QString("%1/2").arg(i), "--out", shards.back()}).code, 0);
        }
        const Run merged = cli({"merge", shards[1], shards[0]});
        QCOMPARE(merged.code, 0);
        QCOMPARE(merged.out, r.out);
        bad = cli({"merge", shards[0]});
        QCOMPARE(bad.code, 2);
        QVERIFY2(bad.err.contains("2/2 is missing"), qPrintable(bad.err));
        // Misuse and bad specs.
        bad = cli({"study"});
        QCOMPARE(bad.code, 2);
        QVERIFY2(bad.err.contains("--spec FILE") && bad.err.contains("--result FILE"), qPrintable(bad.err));
        bad = cli({"study", "--result", out, "--quick"});
        QCOMPARE(bad.code, 2);
        QVERIFY2(bad.err.contains("go with --spec"), qPrintable(bad.err));
        QFile broken(dir.filePath("broken.json"));
        QVERIFY(broken.open(QIODevice::WriteOnly));
        broken.write("{\"learners\": [], \"grid\": [], \"seeds\": [1, 2], \"success\": \"policy\", \"budget\": 10}");
        broken.close();
        bad = cli({"study", "--spec", broken.fileName()});
        QCOMPARE(bad.code, 2);
        QVERIFY2(bad.err.contains("learners: expected an array of 1 to 32 learners"), qPrintable(bad.err));
        bad = cli({"study", "--spec", dir.filePath("none.json")});
        QCOMPARE(bad.code, 2);
        QVERIFY2(bad.err.contains("none.json"), qPrintable(bad.err));
        bad = cli({"study", "--result", presetPath("table2-indirect-erl.json")});
        QCOMPARE(bad.code, 2);
        QVERIFY2(bad.err.contains("is not a study's output"), qPrintable(bad.err));
    }

    void gridExpandsEveryCombination()
    {
        const Run r = cli({"sweep", "--preset", presetPath("table1-case2-indirect-25hz.json"), "--seeds",
                           "1-2", "--set", "experiment.max_trials=20", "--grid", "bac.gamma=0.9,0.95,0.97",
                           "--grid", "plant.servo_rate_hz=25,17"});
        QCOMPARE(r.code, 0);
        const QJsonArray cells = json(r.out)["cells"].toArray();
        QCOMPARE(cells.size(), 6);
        QCOMPARE(cells[0].toObject()["params"].toObject()["bac.gamma"].toString(), QString("0.9"));
        QCOMPARE(cells[1].toObject()["params"].toObject()["plant.servo_rate_hz"].toString(), QString("17"));
        QCOMPARE(cells[5].toObject()["params"].toObject()["bac.gamma"].toString(), QString("0.97"));
        const Run bad = cli({"sweep", "--preset", presetPath("table1-case2-indirect-25hz.json"),
                             "--seeds", "1-2", "--grid", "bac.gama=0.9"});
        QCOMPARE(bad.code, 2);
        QVERIFY(bad.err.contains("unknown key 'bac.gama'"));
    }

    void reproducePrintsPaperBesideOurs()
    {
        const Run r = cli({"reproduce", "--table", "2", "--jobs", "2"});
        QCOMPARE(r.code, 0);
        QVERIFY(r.out.startsWith("| experiment | seeds | paper SR"));
        QVERIFY(r.out.contains("| our SR (95 % CI) | our N_ave (median) | our M_ave (median) | ours beside each "
                               "control: its successes (ours only : its only, exact p) "
                               "| ours in the paper's setting: SR (95 % CI), N_ave |\n"));
        // Beside the top level held at zero and the flat learner; Table 2 has no paper-setting
        // preset: a dash in that column.
        QVERIFY2(r.out.contains(QString::fromUtf8("| top 0/10 (10 : 0, p = 0.00195); flat ")), qPrintable(r.out));
        QVERIFY2(r.out.contains(QString::fromUtf8(") | — |\n")), qPrintable(r.out));
        QVERIFY(r.out.contains("| Table 2: two-level Indirect (ERL) | 10 | 9/10 |"));
        QCOMPARE(r.out.count("\n| Table 2"), 2);
    }

    void reproduceJsonHasEveryRow()
    {
        const Run r = cli({"reproduce", "--table", "2", "--jobs", "2", "--json"});
        QCOMPARE(r.code, 0);
        const QJsonObject j = json(r.out);
        QCOMPARE(j["table"].toString(), QString("2"));
        QCOMPARE(j["jobs"].toInt(), 2);
        QVERIFY(j["wall_seconds"].isDouble());
        const QJsonArray rows = j["rows"].toArray();
        QCOMPARE(rows.size(), 2);
        const QJsonObject row = rows[0].toObject();
        QCOMPARE(row["label"].toString(), QString("Table 2: two-level Indirect (ERL)"));
        QCOMPARE(row["table"].toString(), QString("2"));
        QCOMPARE(row["preset"].toString(), QString("table2-indirect-erl.json"));
        QCOMPARE(row["seeds"].toInt(), 10);
        const QJsonObject paper = row["paper"].toObject();
        QCOMPARE(paper["success_ratio"].toString(), QString("9/10"));
        QCOMPARE(paper["mean_trials_to_success"].toString(), QString("160 (IV)"));
        QCOMPARE(paper["mean_steps_to_success"].toString(), QString::fromUtf8("≈300,000"));
        // Ours is the sweep's output: its summary follows from its runs.
        const QJsonObject ours = row["ours"].toObject();
        QCOMPARE(ours["experiments"].toInt(), 10);
        const QJsonArray runs = ours["runs"].toArray();
        QCOMPARE(runs.size(), 10);
        int successes = 0;
        for (const auto& run : runs)
            successes += run.toObject()["success"].toBool() ? 1 : 0;
        QCOMPARE(ours["successes"].toInt(), successes);
        const QJsonArray ci = ours["successes_ci95"].toArray();
        QCOMPARE(ci.size(), 2);
        QVERIFY(0.0 <= ci[0].toDouble() && ci[0].toDouble() <= successes / 10.0
                && successes / 10.0 <= ci[1].toDouble() && ci[1].toDouble() <= 1.0);
        QCOMPARE(rows[1].toObject()["label"].toString(), QString("Table 2: two-level Direct (ERL)"));
        // The Markdown row says the same: "S/10 (lo–hi %) | mean (median) | mean (median) |
        // control/10 (N need it)".
        const Run md = cli({"reproduce", "--table", "2", "--jobs", "2"});
        QCOMPARE(md.code, 0);
        auto whole = [](const QJsonValue& v) { return QString::number(std::llround(v.toDouble())); };
        const QString expected
            = QString::fromUtf8("| Table 2: two-level Indirect (ERL) | 10 | 9/10 | 160 (IV) | ≈300,000 | ")
            + QString("%1/10 (%2–%3 %) | ")
                  .arg(successes)
                  .arg(whole(100.0 * ci[0].toDouble()), whole(100.0 * ci[1].toDouble()))
            + QString("%1 (%2) | ").arg(whole(ours["mean_trials_to_success"]), whole(ours["median_trials_to_success"]))
            + QString("%1 (%2) | ").arg(whole(ours["mean_steps_to_success"]), whole(ours["median_steps_to_success"]))
            + [&ours] {
                  QStringList parts;
                  for (const char* name : {"top", "flat"}) {
                      const QJsonObject c = ours["paired"].toObject()[name].toObject();
                      const double p = c["p"].toDouble();
                      parts << QString("%1 %2/10 (%3 : %4, %5)")
                                   .arg(name)
                                   .arg(c["control"].toInt())
                                   .arg(c["treatment_only"].toInt())
                                   .arg(c["control_only"].toInt())
                                   .arg(p < 0.001 ? QString("p < 0.001") : "p = " + QString::number(p, 'g', 3));
                  }
                  return parts.join("; ");
              }()
            + QString::fromUtf8(" | — |\n");
        QVERIFY2(md.out.contains(expected), qPrintable(expected + "\nnot in\n" + md.out));
        QVERIFY(row["paper_setting"].isNull());
    }

    // Table 1 beside the paper's own setting (presets/paper/): every row runs the same seeds
    // with that preset, and what it reports is what `sweep` prints for it.
    void reproduceRunsThePaperSettingBesideOurs()
    {
        const Run r = cli({"reproduce", "--table", "1", "--jobs", "2", "--json"});
        QCOMPARE(r.code, 0);
        const QJsonArray rows = json(r.out)["rows"].toArray();
        QCOMPARE(rows.size(), 6);
        for (const auto& v : rows) {
            const QJsonObject row = v.toObject();
            const QJsonObject setting = row["paper_setting"].toObject();
            QCOMPARE(setting["preset"].toString(), "paper/" + row["preset"].toString());
            const QJsonObject theirs = setting["ours"].toObject();
            QCOMPARE(theirs["experiments"].toInt(), 30);
            QCOMPARE(theirs["runs"].toArray().size(), 30);
            QVERIFY(theirs["successes_ci95"].toArray().size() == 2);
            // A different experiment from ours: the same seeds end differently.
            QVERIFY(theirs["runs"] != row["ours"].toObject()["runs"]);
        }
        const Run sweep = cli({"sweep", "--preset", presetPath("paper/table1-case2-indirect-25hz.json"),
                               "--seeds", "1-30", "--jobs", "2"});
        QCOMPARE(sweep.code, 0);
        const QJsonObject expected = json(sweep.out);
        const QJsonObject got = rows[1].toObject()["paper_setting"].toObject()["ours"].toObject();
        for (const char* key : {"successes", "successes_ci95", "mean_trials_to_success", "median_steps_to_success", "runs"})
            QVERIFY2(got[key] == expected[key], key);
    }

    void keysAndVersion()
    {
        const Run k = cli({"keys"});
        QCOMPARE(k.code, 0);
        QVERIFY(k.out.contains("plant.servo_rate_hz = 50"));
        const Run v = cli({"--version"});
        QCOMPARE(v.code, 0);
        QVERIFY(v.out.startsWith("hbac-cli "));
        QProcess g;
        g.start(QStringLiteral(HBAC_GUI), {"--version"});
        QVERIFY(g.waitForFinished(10000));
        QVERIFY(QString::fromUtf8(g.readAllStandardOutput()).startsWith("hbac "));
    }
};

QTEST_GUILESS_MAIN(TestCli)
#include "tst_cli.moc"
