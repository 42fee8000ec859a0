// The one reader and writer of files: what each kind of path gets, and what is left behind.
#include "hbac/Config.hpp"
#include "hbac/Files.hpp"

#include <nlohmann/json.hpp>

#include <QtTest>
#include <QProcess>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

using namespace hbac;
namespace fs = std::filesystem;

namespace {
std::string readAll(const std::string& path)
{
    std::ifstream in(path, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

void put(const std::string& path, const std::string& text)
{
    std::ofstream(path, std::ios::binary) << text;
}

std::string errorOf(const std::function<void()>& f)
{
    try {
        f();
    } catch (const std::exception& e) {
        return e.what();
    }
    return "";
}

mode_t modeOf(const std::string& path)
{
    struct stat st {};
    ::lstat(path.c_str(), &st);
    return st.st_mode;
}

} // namespace

class TestFiles : public QObject {
    Q_OBJECT
    QTemporaryDir dir_;
    std::string at(const std::string& name) const { return dir_.filePath(QString::fromStdString(name)).toStdString(); }

private slots:
    // What kind a file is, from one top-level string: found past nested values without lexing
    // them (brackets and quotes inside strings skipped), and the same answer as a full scan in
    // every case the quick walk leaves to it (escapes, absence, other types); not JSON refused.
    void topLevelStringOfEveryShape_data()
    {
        QTest::addColumn<QString>("text");
        QTest::addColumn<QString>("expected"); ///< "-" for none, "!" for refused
        QTest::newRow("first") << "{\"format\": \"hbac-agent\", \"x\": 1}" << "hbac-agent";
        QTest::newRow("after nested values")
            << "{\"a\": {\"s\": \"x}]\\\"{\", \"t\": [1, \"]\", {\"c\": [2]}]}, \"b\": -1.5e3, \"c\": true, "
               "\"d\": null, \"format\": \"hbac-agent\"}"
            << "hbac-agent";
        QTest::newRow("escaped value") << "{\"a\": [1], \"format\": \"hb\\\"ac\"}" << "hb\"ac";
        QTest::newRow("escaped key") << "{\"form\\u0061t\": \"x\", \"z\": 1}" << "x";
        QTest::newRow("nested only") << "{\"a\": {\"format\": \"no\"}}" << "-";
        QTest::newRow("not a string") << "{\"format\": 4}" << "-";
        QTest::newRow("absent") << "{\"a\": 1}" << "-";
        QTest::newRow("empty object") << "{}" << "-";
        QTest::newRow("cut short inside") << "{\"a\": [1, 2, {\"format\": \"x\"" << "!";
        QTest::newRow("not JSON") << "hello" << "!";
        QTest::newRow("array") << "[\"format\", \"x\"]" << "-";
        QTest::newRow("given twice: the last") << "{\"format\": \"a\", \"b\": [], \"format\": \"b\"}" << "b";
        QTest::newRow("trailing text") << "{\"format\": \"a\"} x" << "!";
    }

    void topLevelStringOfEveryShape()
    {
        QFETCH(QString, text);
        QFETCH(QString, expected);
        std::string got;
        try {
            const auto v = hbac::topLevelString(text.toStdString(), "format", "file 't'");
            got = v ? *v : "-";
        } catch (const hbac::FileError&) {
            got = "!";
        }
        QCOMPARE(QString::fromStdString(got), expected);
        // The same from a file, which the window looks at in place.
        QTemporaryDir dir;
        const std::string path = dir.filePath("f.json").toStdString();
        {
            std::ofstream f(path, std::ios::binary);
            f << text.toStdString();
        }
        std::string fromFile;
        try {
            const auto v = hbac::topLevelStringOfFile(path, "format", "file");
            fromFile = v ? *v : "-";
        } catch (const hbac::FileError&) {
            fromFile = "!";
        }
        QCOMPARE(QString::fromStdString(fromFile), expected);
    }

    void topLevelStringOfFileRefusesWhatIsNotAFile()
    {
        QTemporaryDir dir;
        const std::string fifo = dir.filePath("fifo").toStdString();
        QCOMPARE(::mkfifo(fifo.c_str(), 0600), 0);
        QVERIFY_THROWS_EXCEPTION(hbac::FileError, hbac::topLevelStringOfFile(fifo, "format", "file"));
        QVERIFY_THROWS_EXCEPTION(hbac::FileError, hbac::topLevelStringOfFile(dir.path().toStdString(), "format", "file"));
        QVERIFY_THROWS_EXCEPTION(hbac::FileError, hbac::topLevelStringOfFile(dir.filePath("none").toStdString(), "format", "file"));
        const std::string empty = dir.filePath("empty.json").toStdString();
        std::ofstream(empty).close();
        QVERIFY_THROWS_EXCEPTION(hbac::FileError, hbac::topLevelStringOfFile(empty, "format", "file"));
    }

    void readsNameWhatIsWrong()
    {
        QVERIFY(errorOf([&] { readJsonFile(at("missing.json"), "preset"); }).find("No such file or directory") != std::string::npos);
        QVERIFY(errorOf([&] { readJsonFile(dir_.path().toStdString(), "preset"); }).find("is a directory") != std::string::npos);
        put(at("bad.json"), "{\"a\": ");
        QVERIFY(errorOf([&] { readJsonFile(at("bad.json"), "preset"); }).find("not valid JSON") != std::string::npos);
        put(at("ok.json"), "{\"a\": [1, {\"b\": 2}]}");
        QCOMPARE(readJsonFile(at("ok.json"), "preset")["a"][1]["b"].get<int>(), 2);
        // What is not a regular file is refused at once, not read (a FIFO would block for ever,
        // /dev/zero never end).
        const std::string fifo = at("input-fifo");
        QCOMPARE(::mkfifo(fifo.c_str(), 0600), 0);
        QVERIFY(errorOf([&] { readJsonFile(fifo, "preset"); }).find("is not a regular file (a FIFO)") != std::string::npos);
        QVERIFY(errorOf([] { readJsonFile("/dev/zero", "agent file"); }).find("is not a regular file (a device)") != std::string::npos);
    }

    void deepNestingIsRefusedQuickly_data()
    {
        QTest::addColumn<int>("depth");
        QTest::addColumn<bool>("arrays");
        QTest::addColumn<bool>("loads");
        QTest::newRow("63 arrays") << 63 << true << true;
        QTest::newRow("100000 arrays") << 100000 << true << false;
        QTest::newRow("100000 objects") << 100000 << false << false;
    }

    void deepNestingIsRefusedQuickly()
    {
        QFETCH(int, depth);
        QFETCH(bool, arrays);
        QFETCH(bool, loads);
        std::string text = "{\"description\": ";
        for (int i = 0; i < depth; ++i)
            text += arrays ? "[" : "{\"k\": ";
        text += "1";
        for (int i = 0; i < depth; ++i)
            text += arrays ? "]" : "}";
        text += "}";
        const std::string err = errorOf([&] { parseJson(text, "preset 'x'"); });
        QCOMPARE(err.empty(), loads);
        if (!loads) {
            QVERIFY2(err.find("more than 64 levels deep") != std::string::npos, err.c_str());
            QVERIFY(err.size() < 300);
        }
        // As a preset file: a ConfigError with the same reason.
        put(at("deep.json"), text);
        const std::string perr = errorOf([&] { loadPreset(at("deep.json")); });
        if (!loads)
            QVERIFY2(perr.find("levels deep") != std::string::npos, perr.c_str());
    }

    void longValuesAreQuotedShort()
    {
        const std::string key(60000, 'k');
        put(at("long.json"), "{\"" + key + "\": 1}");
        const std::string err = errorOf([&] { loadPreset(at("long.json")); });
        QVERIFY(err.find("unknown key") != std::string::npos);
        QVERIFY2(err.find(std::string(201, 'k')) == std::string::npos, "more than 200 characters quoted");
        QVERIFY(err.find("60000 characters") != std::string::npos);
        Config c;
        const std::string verr = errorOf([&] { setParameter(c, "bac.gamma", std::string(5000, '9') + "x"); });
        QVERIFY(!verr.empty() && verr.size() < 1000);
    }

    void writesReplaceRegularFilesKeepingTheirMode()
    {
        const std::string p = at("agent.json");
        put(p, "old");
        ::chmod(p.c_str(), 0600);
        writeFile(p, "new");
        QCOMPARE(readAll(p), std::string("new"));
        QCOMPARE(modeOf(p) & 07777, mode_t(0600));
        QVERIFY(S_ISREG(modeOf(p)));
    }

    void readOnlyFilesAreNotReplaced()
    {
        const std::string p = at("ro.json");
        put(p, "keep");
        ::chmod(p.c_str(), 0444);
        const std::string err = errorOf([&] { writeFile(p, "new"); });
        QVERIFY2(err.find("read-only") != std::string::npos, err.c_str());
        QCOMPARE(readAll(p), std::string("keep"));
        QCOMPARE(modeOf(p) & 07777, mode_t(0444));
        QVERIFY(errorOf([&] { checkWritable(p); }).find("read-only") != std::string::npos);
    }

    void symlinksAreWrittenThrough()
    {
        const std::string target = at("real.json"), link = at("link.json");
        put(target, "old");
        fs::create_symlink(target, link);
        writeFile(link, "new");
        QVERIFY(fs::is_symlink(link));
        QCOMPARE(readAll(target), std::string("new"));
    }

    void devicesAndFifosAreWrittenInPlace()
    {
        writeFile("/dev/null", "nothing");
        QVERIFY(S_ISCHR(modeOf("/dev/null")));
        const std::string full = errorOf([] { writeFile("/dev/full", std::string(100000, 'x')); });
        QVERIFY2(full.find("No space left on device") != std::string::npos, full.c_str());
        QVERIFY(S_ISCHR(modeOf("/dev/full")));
        const std::string fifo = at("fifo");
        QCOMPARE(::mkfifo(fifo.c_str(), 0600), 0);
        QVERIFY(errorOf([&] { writeFile(fifo, "x"); }).find("no process reads") != std::string::npos);
        std::string got;
        std::thread reader([&] { got = readAll(fifo); });
        // The write succeeds once the reader has the FIFO open: no fixed wait, a condition.
        for (bool written = false; !written;) {
            try {
                writeFile(fifo, "through the pipe");
                written = true;
            } catch (const FileError&) {
                std::this_thread::yield();
            }
        }
        reader.join();
        QCOMPARE(got, std::string("through the pipe"));
        QVERIFY(S_ISFIFO(modeOf(fifo)));
    }

    void errorsCarryTheReason()
    {
        QVERIFY(errorOf([&] { writeFile(dir_.path().toStdString(), "x"); }).find("Is a directory") != std::string::npos);
        QVERIFY(errorOf([] { writeFile("", "x"); }).find("empty") != std::string::npos);
        QVERIFY(errorOf([&] { writeFile(at("no-such-dir/x.json"), "x"); }).find("No such file or directory") != std::string::npos);
        QVERIFY(errorOf([&] { checkWritable(at("no-such-dir/x.json")); }).find("No such file or directory") != std::string::npos);
        QVERIFY(errorOf([&] { checkWritable(dir_.path().toStdString()); }).find("Is a directory") != std::string::npos);
        checkWritable(at("new.json"));
        QVERIFY(!fs::exists(at("new.json")));
        for (const auto& e : fs::directory_iterator(dir_.path().toStdString()))
            QVERIFY2(e.path().filename().string().find(".probe-") == std::string::npos, "a probe was left");
    }

    void immutableFilesAreNotReplaced()
    {
        // chattr +i: not even root may replace or change the file. Needs root and a filesystem
        // with attributes (ext4, tmpfs); without them the test fails and says so.
        const std::string p = at("immutable.json");
        put(p, "keep");
        QCOMPARE(QProcess::execute("chattr", {"+i", QString::fromStdString(p)}), 0);
        const std::string err = errorOf([&] { writeFile(p, "new"); });
        const std::string probe = errorOf([&] { checkWritable(p); });
        QProcess::execute("chattr", {"-i", QString::fromStdString(p)});
        QVERIFY2(err.find("cannot write") != std::string::npos
                     && err.find("Operation not permitted") != std::string::npos, err.c_str());
        QVERIFY2(!probe.empty(), "checkWritable let an immutable file through");
        QCOMPARE(readAll(p), std::string("keep"));
        for (const auto& e : fs::directory_iterator(dir_.path().toStdString()))
            QVERIFY2(e.path().filename().string().find("immutable.json.tmp-") == std::string::npos,
                     "a temporary file was left");
    }

    void aFullFilesystemKeepsTheOldFile()
    {
        // A real filesystem that fills up (a 64 KiB tmpfs; needs root): the reason is the
        // system's, the old file is intact and the partial temporary file is gone.
        const std::string mnt = at("small-fs");
        fs::create_directory(mnt);
        QVERIFY2(QProcess::execute("mount", {"-t", "tmpfs", "-o", "size=64k", "tmpfs",
                                             QString::fromStdString(mnt)}) == 0,
                 "cannot mount a small tmpfs (this test needs root)");
        const std::string p = mnt + "/agent.json";
        put(p, "the old agent");
        const std::string err = errorOf([&] { writeFile(p, std::string(1 << 20, 'x')); });
        const std::string old = readAll(p);
        std::vector<std::string> left;
        for (const auto& e : fs::directory_iterator(mnt))
            left.push_back(e.path().filename().string());
        QProcess::execute("umount", {QString::fromStdString(mnt)});
        QVERIFY2(err.find("No space left on device") != std::string::npos, err.c_str());
        QCOMPARE(old, std::string("the old agent"));
        QCOMPARE(left, std::vector<std::string>{"agent.json"});
    }

    void staleTemporariesOfKilledWritesAreRemoved()
    {
        const std::string p = at("stale.json");
        // A process that no longer exists, and one that does (pid 1).
        pid_t dead = ::fork();
        if (dead == 0)
            ::_exit(0);
        int status = 0;
        ::waitpid(dead, &status, 0);
        const std::string staleTmp = at(".stale.json.tmp-" + std::to_string(dead));
        const std::string liveTmp = at(".stale.json.tmp-1");
        put(staleTmp, "left by a killed write");
        put(liveTmp, "a write in progress");
        writeFile(p, "new");
        QVERIFY(!fs::exists(staleTmp));
        QVERIFY(fs::exists(liveTmp));
        QCOMPARE(readAll(p), std::string("new"));
    }
};

QTEST_GUILESS_MAIN(TestFiles)
#include "tst_files.moc"
