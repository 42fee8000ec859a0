// Outputs never collide: no two outputs of a command are one file, no output is one of its
// inputs (after symbolic links, hard links, `.` and `..`), except `--resume F --save-agent F`;
// every collision is refused before any work, exit 2, naming both options, and the files are
// left as they were. Files are written before standard output, so closing it early loses none.
#include <QCryptographicHash>
#include <QFile>
#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QTemporaryDir>
#include <QtTest>

#include <csignal>
#include <cstring>

#include <signal.h>
#include <unistd.h>

namespace {
struct Result {
    int code = -1;
    QString err;
};

Result cli(const QString& dir, const QStringList& args)
{
    QProcess p;
    p.setWorkingDirectory(dir);
    p.start(QStringLiteral(HBAC_CLI), args);
    if (!p.waitForFinished(-1))
        qFatal("hbac-cli did not finish");
    return {p.exitStatus() == QProcess::NormalExit ? p.exitCode() : -1, QString::fromUtf8(p.readAllStandardError())};
}

QByteArray hashOf(const QString& path)
{
    QFile f(path);
    if (!f.open(QIODevice::ReadOnly))
        return {};
    return QCryptographicHash::hash(f.readAll(), QCryptographicHash::Sha256);
}
} // namespace

class TestOutputs : public QObject {
    Q_OBJECT

    QTemporaryDir dir_;

private slots:
    void initTestCase()
    {
        QVERIFY(dir_.isValid());
        const QString d = dir_.path();
        QVERIFY(QFile::copy(QStringLiteral(HBAC_SOURCE_DIR "/presets/table1-case4-direct-50hz.json"), d + "/p.json"));
        QCOMPARE(cli(d, {"train", "--preset", "p.json", "--steps", "100", "--save-agent", "a.json"}).code, 0);
        QVERIFY(QFile::link("a.json", d + "/link.json"));
        QCOMPARE(::link(QFile::encodeName(d + "/a.json").constData(), QFile::encodeName(d + "/hard.json").constData()), 0);
        QVERIFY(QDir(d).mkdir("sub"));
        QVERIFY(QFile::copy(QStringLiteral(HBAC_SOURCE_DIR "/presets/ri-indirect.json"), d + "/c1.csv"));
    }

    void collisionsAreRefusedNamingBoth_data()
    {
        QTest::addColumn<QStringList>("args");
        QTest::addColumn<QString>("message");
        const QString same = QStringLiteral("name the same file");
        const QString input = QStringLiteral("writing it would destroy what is read");
        QTest::newRow("resume over --out") << QStringList{"train", "--resume", "a.json", "--out", "a.json"}
                                           << "--out 'a.json' is the input of --resume: " + input;
        QTest::newRow("agent and result") << QStringList{"train", "--preset", "p.json", "--save-agent", "x", "--out", "x"}
                                          << "--out and --save-agent " + same;
        QTest::newRow("agent and metrics") << QStringList{"train", "--preset", "p.json", "--save-agent", "y", "--metrics", "y"}
                                           << "--save-agent and --metrics " + same;
        QTest::newRow("./z and z") << QStringList{"train", "--preset", "p.json", "--save-agent", "./z", "--trace", "z"}
                                   << "--save-agent and --trace " + same;
        QTest::newRow("binned and plot") << QStringList{"train", "--preset", "p.json", "--binned", "b.png", "--plot", "sub/../b.png"}
                                         << "--binned and --plot " + same;
        QTest::newRow("preset through ..") << QStringList{"train", "--preset", "p.json", "--out", "./sub/../p.json"}
                                           << "--out './sub/../p.json' is the input of --preset: " + input;
        QTest::newRow("symbolic link") << QStringList{"train", "--resume", "link.json", "--metrics", "a.json"}
                                       << "--metrics 'a.json' is the input of --resume: " + input;
        QTest::newRow("hard link") << QStringList{"train", "--resume", "hard.json", "--save-agent", "a.json", "--out", "a.json"}
                                   << "--out and --save-agent " + same;
        QTest::newRow("sweep over its preset") << QStringList{"sweep", "--preset", "p.json", "--seeds", "1-1", "--out", "p.json"}
                                               << "--out 'p.json' is the input of --preset: " + input;
        QTest::newRow("evaluate over its agent") << QStringList{"evaluate", "--agent", "a.json", "--out", "hard.json"}
                                                 << "--out 'hard.json' is the input of --agent: " + input;
        QTest::newRow("merge over a shard") << QStringList{"merge", "a.json", "--out", "./a.json"}
                                            << "--out './a.json' is the input of the shard: " + input;
        QTest::newRow("study CSV and JSON")
            << QStringList{"study", "--spec", "studies/time-scales", "--quick", "--csv", "q", "--out", "q"}
            << "--out and --csv " + same;
        QTest::newRow("figure5's seed CSV over its preset")
            << QStringList{"figure5", "--preset", "c1.csv", "--seeds", "1-2", "--csv", "c"}
            << "--csv (seed 1) 'c1.csv' is the input of --preset: " + input;
        QTest::newRow("roles over its preset") << QStringList{"roles", "--preset", "p.json", "--out", "p.json"}
                                               << "--out 'p.json' is the input of --preset: " + input;
    }

    void collisionsAreRefusedNamingBoth()
    {
        QFETCH(QStringList, args);
        QFETCH(QString, message);
        const QString d = dir_.path();
        const QByteArray agent = hashOf(d + "/a.json"), preset = hashOf(d + "/p.json"), ri = hashOf(d + "/c1.csv");
        const Result r = cli(d, args);
        QCOMPARE(r.code, 2);
        QVERIFY2(r.err.contains(message), qPrintable(r.err));
        QCOMPARE(hashOf(d + "/a.json"), agent);
        QCOMPARE(hashOf(d + "/p.json"), preset);
        QCOMPARE(hashOf(d + "/c1.csv"), ri);
        for (const char* made : {"x", "y", "z", "q", "b.png"})
            QVERIFY2(!QFile::exists(d + "/" + made), made);
    }

    // What may share a file: the documented resume in place, and devices.
    void allowedSharesWork()
    {
        const QString d = dir_.path();
        QCOMPARE(cli(d, {"train", "--resume", "a.json", "--save-agent", "a.json", "--steps", "10"}).code, 0);
        QCOMPARE(cli(d, {"train", "--preset", "p.json", "--steps", "10", "--out", "/dev/null", "--metrics", "/dev/null"}).code, 0);
    }

    // simulate takes the parameter table's ranges and a force within plant.force_max's: what
    // printed "-nan" rows before is refused, naming the option.
    void simulateTakesThePlantsRanges_data()
    {
        QTest::addColumn<QStringList>("args");
        QTest::addColumn<QString>("message");
        QTest::newRow("huge forces") << QStringList{"--forces", "1e308,-1e308"} << "--forces";
        QTest::newRow("huge pole mass") << QStringList{"--forces", "1", "--pole-mass", "1e300"} << "--pole-mass";
        QTest::newRow("hexadecimal") << QStringList{"--forces", "0x10"} << "--forces";
        QTest::newRow("huge state") << QStringList{"--forces", "1", "--state", "0,1e300,0,0"} << "--state";
    }

    void simulateTakesThePlantsRanges()
    {
        QFETCH(QStringList, args);
        QFETCH(QString, message);
        QStringList all{"simulate", "--rate", "50"};
        if (!args.contains("--state"))
            all << "--state" << "0,0,0.1,0";
        const Result r = cli(dir_.path(), all + args);
        QCOMPARE(r.code, 2);
        QVERIFY2(r.err.contains(message) && r.err.contains("out of range") != r.err.contains("not a number"),
                 qPrintable(r.err));
    }

    // A name longer than the file system takes: a sentence naming it, exit 2 for an input and 1
    // for an output, as for any file that cannot be opened or written.
    void longNamesAreSaidInWords()
    {
        const QString d = dir_.path();
        const QString name = QString(300, 'a');
        for (const QStringList& args : QList<QStringList>{{"train", "--preset", name},
                                                           {"evaluate", "--agent", name},
                                                           {"merge", name},
                                                           {"sweep", "--preset", name, "--seeds", "1-1"}}) {
            const Result r = cli(d, args);
            QCOMPARE(r.code, 2);
            QVERIFY2(r.err.contains("cannot open") && r.err.contains("(300 characters): File name too long"), qPrintable(r.err));
        }
        const Result out = cli(d, {"train", "--preset", "p.json", "--out", name + ".json"});
        QCOMPARE(out.code, 1);
        QVERIFY2(out.err.contains("cannot write") && out.err.contains("File name too long"), qPrintable(out.err));
    }

    // Every signal that ends the program and can be caught, delivered while a save is half
    // done (the new file complete, not yet in place): the old file stays, the temporary goes.
    void everySignalCleansItsTemporary_data()
    {
        QTest::addColumn<int>("signal");
        for (const int sig : {SIGHUP, SIGUSR1, SIGUSR2, SIGPIPE, SIGALRM, SIGQUIT, SIGXCPU})
            QTest::newRow(strsignal(sig)) << sig;
    }

    void everySignalCleansItsTemporary()
    {
        QFETCH(int, signal);
        QTemporaryDir dir;
        const QString a = dir.filePath("agent.json");
        QFile f(a);
        QVERIFY(f.open(QIODevice::WriteOnly));
        f.write("old");
        f.close();
        QProcess p;
        QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
        env.insert("HBAC_TEST_WRITE_PAUSE_MS", "60000"); // the write waits: the signal ends it
        p.setProcessEnvironment(env);
        p.start(QStringLiteral(HBAC_CLI), {"train", "--preset", QStringLiteral(HBAC_SOURCE_DIR "/presets/table1-case4-direct-50hz.json"),
                                           "--steps", "100", "--save-agent", a});
        QVERIFY(p.waitForStarted());
        const QString tmp = dir.filePath(".agent.json.tmp-" + QString::number(p.processId()));
        QTRY_VERIFY_WITH_TIMEOUT(QFile::exists(tmp), 600000);
        QCOMPARE(::kill(static_cast<pid_t>(p.processId()), signal), 0);
        QVERIFY(p.waitForFinished(-1));
        QCOMPARE(p.exitStatus(), QProcess::CrashExit);
        QVERIFY(!QFile::exists(tmp));
        QVERIFY(f.open(QIODevice::ReadOnly));
        QCOMPARE(f.readAll(), QByteArray("old"));
    }

    // An experiment that runs out of memory: exit 1 naming it, the rest of the sweep written.
    void outOfMemoryIsAnErrorAndKeepsTheRest()
    {
        QProcess p;
        p.setWorkingDirectory(dir_.path());
        QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
        env.insert("HBAC_TEST_OUT_OF_MEMORY_AT", "0");
        p.setProcessEnvironment(env);
        p.start(QStringLiteral(HBAC_CLI), {"sweep", "--preset", "p.json", "--seeds", "1-3", "--set", "experiment.max_trials=5",
                                           "--out", "partial.json"});
        QVERIFY(p.waitForFinished(-1));
        QCOMPARE(p.exitCode(), 1);
        QVERIFY(QString::fromUtf8(p.readAllStandardError()).contains("out of memory in 1 of 3 experiments"));
        QFile f(dir_.filePath("partial.json"));
        QVERIFY(f.open(QIODevice::ReadOnly));
        const QJsonObject o = QJsonDocument::fromJson(f.readAll()).object();
        QCOMPARE(o.value("experiments").toInt(), 2);
        QVERIFY(o.value("error").toString().contains("left out"));
    }

    // `sweep ... --out F | head -c1`: the file is written before standard output, so a reader
    // that stops early costs nothing.
    void closedStandardOutputLosesNoFile()
    {
        const QString d = dir_.path();
        QProcess p;
        p.setWorkingDirectory(d);
        p.start("sh", {"-c", QStringLiteral("'%1' sweep --preset p.json --seeds 1-3 --set experiment.max_trials=20 "
                                            "--out big.json | head -c1 >/dev/null").arg(QStringLiteral(HBAC_CLI))});
        QVERIFY(p.waitForFinished(-1));
        QFile f(d + "/big.json");
        QVERIFY(f.open(QIODevice::ReadOnly));
        QJsonParseError e;
        const QJsonDocument doc = QJsonDocument::fromJson(f.readAll(), &e);
        QCOMPARE(e.error, QJsonParseError::NoError);
        QCOMPARE(doc.object().value("experiments").toInt(), 3);
    }
};

QTEST_GUILESS_MAIN(TestOutputs)
#include "tst_outputs.moc"
