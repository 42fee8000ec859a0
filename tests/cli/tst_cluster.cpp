// Sharded sweeps on a real scheduler: a private single-node Slurm cluster (munged, slurmctld,
// slurmd) started for the test, the README's job array submitted to it as written, and the same
// for GNU parallel; each merge must equal the unsharded sweep byte for byte. Where the cluster
// cannot be started (not root, Slurm or munge missing), the test fails and says why.
#include <QtTest>

#include <QDir>
#include <QFile>
#include <QProcess>
#include <QRegularExpression>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QTemporaryDir>
#include <QThread>

namespace {

/// The runs of a sweep's output, over all its cells.
int runsIn(const QByteArray& sweep)
{
    const QJsonObject o = QJsonDocument::fromJson(sweep).object();
    int n = o.value("runs").toArray().size();
    for (const auto& cell : o.value("cells").toArray())
        n += cell.toObject().value("runs").toArray().size();
    return n;
}

struct Result {
    int code = -1;
    QString out;
    QString err;
};

const QString kSource = QStringLiteral(HBAC_SOURCE_DIR);
const QString kCli = QStringLiteral(HBAC_CLI);

/// Runs a shell command line in `dir` with `env`, as a user would type it.
Result shell(const QString& line, const QString& dir, const QProcessEnvironment& env,
             int timeoutMs = 1200000)
{
    QProcess p;
    p.setWorkingDirectory(dir);
    p.setProcessEnvironment(env);
    p.start(QStringLiteral("/bin/bash"), {"-c", line});
    Result r;
    if (!p.waitForFinished(timeoutMs)) {
        p.kill();
        p.waitForFinished();
        r.err = "timed out: " + line;
        return r;
    }
    r.code = p.exitStatus() == QProcess::NormalExit ? p.exitCode() : -1;
    r.out = QString::fromUtf8(p.readAllStandardOutput());
    r.err = QString::fromUtf8(p.readAllStandardError());
    return r;
}

/// The lines of the README's "```sh cluster" blocks (or those of another tag), in order.
QStringList readmeClusterLines(const QString& tag = QStringLiteral("cluster"))
{
    QFile f(kSource + "/README.md");
    if (!f.open(QIODevice::ReadOnly | QIODevice::Text))
        return {};
    QStringList out;
    bool in = false;
    for (const QString& line : QString::fromUtf8(f.readAll()).split('\n')) {
        if (line.startsWith("```")) {
            in = !in && line.trimmed() == "```sh " + tag;
            continue;
        }
        if (in && !line.trimmed().isEmpty() && !line.startsWith('#'))
            out << line;
    }
    return out;
}

QByteArray readAll(const QString& path)
{
    QFile f(path);
    return f.open(QIODevice::ReadOnly) ? f.readAll() : QByteArray();
}

} // namespace

class TestCluster : public QObject {
    Q_OBJECT

    QTemporaryDir cluster_;
    bool started_ = false;
    QProcessEnvironment env_ = QProcessEnvironment::systemEnvironment();

    /// A folder laid out as a checkout is (presets/, packaging/, build/app/hbac-cli), or as a
    /// user's folder with the package installed (presets only; hbac-cli on PATH).
    QString workFolder(QTemporaryDir& dir, bool checkout)
    {
        QFile::link(kSource + "/presets", dir.filePath("presets"));
        QFile::link(kSource + "/packaging", dir.filePath("packaging"));
        if (checkout) {
            QDir().mkpath(dir.filePath("build/app"));
            QFile::link(kCli, dir.filePath("build/app/hbac-cli"));
        }
        return dir.path();
    }

    /// Submits `line` (an sbatch command) in `dir`, waits for the whole array to leave the queue,
    /// and returns each task's "JobState=... ExitCode=..." as Slurm recorded it.
    QStringList submitAndWait(const QString& line, const QString& dir, const QProcessEnvironment& env)
    {
        const Result sub = shell(line, dir, env, 60000);
        if (sub.code != 0) {
            qWarning("sbatch failed: %s", qPrintable(sub.err));
            return {};
        }
        const auto m = QRegularExpression("Submitted batch job (\\d+)").match(sub.out);
        if (!m.hasMatch()) {
            qWarning("no job id in: %s", qPrintable(sub.out));
            return {};
        }
        const QString id = m.captured(1);
        QElapsedTimer clock;
        clock.start();
        while (clock.elapsed() < 1500000) {
            const Result q = shell("squeue -h -j " + id, dir, env, 30000);
            if (q.code == 0 && q.out.trimmed().isEmpty())
                break;
            QThread::msleep(500);
        }
        const Result show = shell("scontrol -o show job " + id, dir, env, 30000);
        QStringList tasks;
        const QRegularExpression state("JobState=(\\S+).*ExitCode=(\\S+)");
        for (const QString& t : show.out.split('\n', Qt::SkipEmptyParts)) {
            const auto s = state.match(t);
            tasks << (s.hasMatch() ? s.captured(1) + " " + s.captured(2) : t);
        }
        return tasks;
    }

private slots:
    void initTestCase()
    {
        QVERIFY(cluster_.isValid());
        const Result r = shell(kSource + "/tests/cluster/single-node-slurm.sh start " + cluster_.path(),
                               kSource, env_, 120000);
        QVERIFY2(r.code == 0, qPrintable("a single-node Slurm cluster could not be started, so the "
                                         "sweep scripts cannot be tested: " + r.err));
        started_ = true;
        env_.insert("SLURM_CONF", cluster_.filePath("slurm.conf"));
    }

    void cleanupTestCase()
    {
        if (started_)
            shell(kSource + "/tests/cluster/single-node-slurm.sh stop " + cluster_.path(), kSource,
                  env_, 120000);
    }

    void readmeSlurmArrayEqualsTheUnshardedSweep()
    {
        const QStringList lines = readmeClusterLines();
        QCOMPARE(lines.size(), 3);
        const QString sbatch = lines[0], merge = lines[1];
        QVERIFY2(sbatch.startsWith("sbatch --array=1-8 packaging/slurm-sweep.sh "), qPrintable(sbatch));
        QVERIFY2(merge.startsWith("build/app/hbac-cli merge "), qPrintable(merge));

        // A fresh folder: no sweep-shards/ yet (the cause of every task failing before).
        QTemporaryDir dir;
        const QString work = workFolder(dir, true);
        const QStringList tasks = submitAndWait(sbatch, work, env_);
        QCOMPARE(tasks.size(), 8);
        for (const QString& t : tasks)
            QCOMPARE(t, QString("COMPLETED 0:0"));
        for (int i = 1; i <= 8; ++i)
            QVERIFY2(QFileInfo(dir.filePath(QString("sweep-shards/shard-%1.json").arg(i))).size() > 0,
                     qPrintable(QString::number(i)));
        const Result merged = shell(merge, work, env_);
        QVERIFY2(merged.code == 0, qPrintable(merged.err));

        // The unsharded sweep of the same preset, seeds and options, given as the script got them.
        const Result unsharded = shell(
            "eval \"set -- " + QString(sbatch).remove("sbatch --array=1-8 packaging/slurm-sweep.sh ")
                .replace('"', "\\\"") + "\"; build/app/hbac-cli sweep --preset \"$1\" --seeds \"$2\" $3",
            work, env_);
        QVERIFY2(unsharded.code == 0, qPrintable(unsharded.err));
        const QByteArray sweep = readAll(dir.filePath("sweep.json"));
        QVERIFY(sweep.contains("\"runs\""));
        QCOMPARE(sweep, unsharded.out.toUtf8());
        QCOMPARE(merged.out.toUtf8(), unsharded.out.toUtf8());
        // 3 grid cells × 8 seeds, each run once.
        QCOMPARE(runsIn(sweep), 24);
    }

    void installedPackageOnPathAndAFailingTask()
    {
        // With hbac-cli only on PATH (the installed package) and a bundled preset by name, the
        // script runs; a task that fails is FAILED with hbac-cli's exit status and its reason in
        // the task's log.
        QTemporaryDir dir, bin;
        const QString work = workFolder(dir, false);
        QVERIFY(QFile::link(kCli, bin.filePath("hbac-cli")));
        QProcessEnvironment env = env_;
        env.insert("PATH", bin.path() + ":" + env.value("PATH"));
        const QStringList ok = submitAndWait(
            "sbatch --array=1-2 packaging/slurm-sweep.sh table1-case6-direct-17hz 1-4", work, env);
        QCOMPARE(ok, QStringList({"COMPLETED 0:0", "COMPLETED 0:0"}));
        const Result merged = shell("hbac-cli merge sweep-shards/shard-*.json", work, env);
        QVERIFY2(merged.code == 0, qPrintable(merged.err));
        const Result unsharded = shell("hbac-cli sweep --preset table1-case6-direct-17hz --seeds 1-4",
                                       work, env);
        QCOMPARE(merged.out, unsharded.out);

        QTemporaryDir other;
        const QString work2 = workFolder(other, false);
        const QStringList failed = submitAndWait(
            "sbatch --array=1-2 packaging/slurm-sweep.sh presets/no-such-preset.json 1-4", work2, env);
        QCOMPARE(failed, QStringList({"FAILED 2:0", "FAILED 2:0"}));
        const QStringList logs = QDir(work2).entryList({"hbac-sweep-*.out"}, QDir::Files);
        QCOMPARE(logs.size(), 2);
        for (const QString& log : logs)
            QVERIFY2(readAll(other.filePath(log)).contains("cannot open preset"), qPrintable(log));
        QVERIFY(QDir(work2 + "/sweep-shards").isEmpty());
    }

    // The README's study on the cluster, with --quick: the array's shards merge into exactly
    // the unsharded study, and the merged result draws; the same with GNU parallel.
    void readmeStudyOnSlurmEqualsTheUnshardedStudy()
    {
        const QStringList lines = readmeClusterLines("cluster-study");
        QCOMPARE(lines.size(), 3);
        const QString sbatch = lines[0], merge = lines[1], draw = lines[2];
        QVERIFY2(sbatch.startsWith("sbatch --array=1-8 packaging/slurm-sweep.sh --study "), qPrintable(sbatch));
        const QString spec = QString(sbatch).remove("sbatch --array=1-8 packaging/slurm-sweep.sh --study ");
        QTemporaryDir dir;
        const QString work = workFolder(dir, true);
        const QStringList tasks = submitAndWait(QString(sbatch).replace("--array=1-8", "--array=1-3") + " --quick", work, env_);
        QCOMPARE(tasks, QStringList({"COMPLETED 0:0", "COMPLETED 0:0", "COMPLETED 0:0"}));
        const Result merged = shell(merge, work, env_);
        QVERIFY2(merged.code == 0, qPrintable(merged.err));
        const Result unsharded = shell("build/app/hbac-cli study --spec " + spec + " --quick", work, env_);
        QVERIFY2(unsharded.code == 0, qPrintable(unsharded.err));
        const QByteArray study = readAll(dir.filePath("study.json"));
        QVERIFY(study.contains("\"time_scales\""));
        QCOMPARE(study, unsharded.out.toUtf8());
        const Result drawn = shell(draw, work, env_);
        QVERIFY2(drawn.code == 0, qPrintable(drawn.err));
        QVERIFY(drawn.out.startsWith("| plant.pole_length |"));
        QVERIFY(QFileInfo(dir.filePath("study.png")).size() > 0 && QFileInfo(dir.filePath("study.svg")).size() > 0);
        QVERIFY(readAll(dir.filePath("study.csv")).startsWith("plant.pole_length,plant.servo_rate_hz,"));
        const Result parallel = shell("packaging/parallel-sweep.sh 3 --study " + spec + " --quick", work, env_);
        QVERIFY2(parallel.code == 0, qPrintable(parallel.err));
        QCOMPARE(parallel.out, unsharded.out);
    }

    void readmeParallelSweepEqualsTheUnshardedSweep()
    {
        const QStringList lines = readmeClusterLines();
        QCOMPARE(lines.size(), 3);
        const QString line = lines[2];
        QVERIFY2(line.startsWith("packaging/parallel-sweep.sh 4 ") && line.endsWith("> grid.json"),
                 qPrintable(line));
        QTemporaryDir dir, tmp;
        const QString work = workFolder(dir, true);
        QProcessEnvironment env = env_;
        env.insert("TMPDIR", tmp.path());
        const Result r = shell(line, work, env);
        QVERIFY2(r.code == 0, qPrintable(r.err));
        const QString args = QString(line).remove("packaging/parallel-sweep.sh 4 ").remove(" > grid.json");
        const QStringList words = args.split(' ');
        const Result unsharded = shell("build/app/hbac-cli sweep --preset " + words[0] + " --seeds "
                                           + words[1] + " " + words.mid(2).join(' '),
                                       work, env);
        QVERIFY2(unsharded.code == 0, qPrintable(unsharded.err));
        const QByteArray grid = readAll(dir.filePath("grid.json"));
        QCOMPARE(runsIn(grid), 24);
        QCOMPARE(grid, unsharded.out.toUtf8());
        QVERIFY2(QDir(tmp.path()).isEmpty(), "the shards' folder was left behind");

        // A shard that fails stops the sweep with its reason and a non-zero status, and leaves
        // no folder behind either.
        const Result bad = shell("packaging/parallel-sweep.sh 3 presets/no-such-preset.json 1-6", work, env);
        QVERIFY(bad.code != 0);
        QVERIFY2(bad.err.contains("cannot open preset"), qPrintable(bad.err));
        QVERIFY(bad.out.isEmpty());
        QVERIFY2(QDir(tmp.path()).isEmpty(), "the shards' folder was left behind");
        const Result usage = shell("packaging/parallel-sweep.sh x presets/ri-indirect.json 1-6", work, env);
        QCOMPARE(usage.code, 2);
        QVERIFY2(usage.err.contains("N must be a positive integer"), qPrintable(usage.err));
    }
};

QTEST_GUILESS_MAIN(TestCluster)
#include "tst_cluster.moc"
