#include "hbac/Files.hpp"

#include <nlohmann/json.hpp>

#include <array>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <thread>

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

namespace hbac {

using nlohmann::json;

std::string quoted(const std::string& text)
{
    std::string q(1, '\'');
    if (text.size() <= kMaxQuoted)
        return q.append(text).append(1, '\'');
    return q.append(text, 0, kMaxQuoted).append("...' (").append(std::to_string(text.size())).append(" characters)");
}

namespace {


std::string cut(const std::string& s)
{
    return s.size() <= kMaxQuoted ? s : s.substr(0, kMaxQuoted) + "...";
}

std::string reason(int err)
{
    return std::strerror(err);
}

[[noreturn]] void cannotWrite(const std::string& path, const std::string& why)
{
    throw FileError("cannot write " + quoted(path) + ": " + why);
}

// Temporary files of the writes in progress, for removeTemporaryFiles() (a signal handler may
// read them at any time, so they are fixed buffers claimed with atomics).
constexpr int kSlots = 16;
constexpr std::size_t kPathMax = 4096;
std::array<std::atomic<bool>, kSlots> slotUsed{};
std::array<std::atomic<bool>, kSlots> slotReady{};
std::array<std::array<char, kPathMax>, kSlots> slotPath{};

int claimSlot(const std::string& path)
{
    if (path.size() + 1 > kPathMax)
        return -1;
    for (int i = 0; i < kSlots; ++i) {
        bool expected = false;
        if (slotUsed[static_cast<std::size_t>(i)].compare_exchange_strong(expected, true)) {
            auto& buf = slotPath[static_cast<std::size_t>(i)];
            std::memcpy(buf.data(), path.c_str(), path.size() + 1);
            slotReady[static_cast<std::size_t>(i)].store(true);
            return i;
        }
    }
    return -1;
}

void releaseSlot(int i)
{
    if (i < 0)
        return;
    slotReady[static_cast<std::size_t>(i)].store(false);
    slotUsed[static_cast<std::size_t>(i)].store(false);
}

/// The file a path names, through any symbolic links (the path itself when it is none).
std::string resolveLinks(const std::string& path)
{
    namespace fs = std::filesystem;
    fs::path p(path);
    for (int hops = 0; hops < 40; ++hops) {
        std::error_code ec;
        if (!fs::is_symlink(fs::symlink_status(p, ec)))
            return p.string();
        const fs::path to = fs::read_symlink(p, ec);
        if (ec)
            return p.string();
        p = to.is_absolute() ? to : p.parent_path() / to;
    }
    cannotWrite(path, reason(ELOOP));
}

/// Writes all of `text` to an open descriptor; returns 0 or the errno of the failure.
int writeAll(int fd, const std::string& text)
{
    const char* p = text.data();
    std::size_t left = text.size();
    while (left > 0) {
        const ssize_t n = ::write(fd, p, left);
        if (n < 0) {
            if (errno == EINTR)
                continue;
            return errno;
        }
        p += n;
        left -= static_cast<std::size_t>(n);
    }
    return 0;
}

/// A device, FIFO or socket: written where it is, never replaced.
void writeInPlace(const std::string& shown, const std::string& target, const std::string& text)
{
    const int fd = ::open(target.c_str(), O_WRONLY | O_CLOEXEC | O_NONBLOCK);
    if (fd < 0)
        cannotWrite(shown, errno == ENXIO ? "no process reads the FIFO" : reason(errno));
    const int flags = ::fcntl(fd, F_GETFL);
    if (flags >= 0)
        ::fcntl(fd, F_SETFL, flags & ~O_NONBLOCK);
    const int err = writeAll(fd, text);
    ::close(fd);
    if (err)
        cannotWrite(shown, reason(err));
}

std::string folderOf(const std::filesystem::path& p)
{
    const auto parent = p.parent_path();
    return parent.empty() ? std::string(".") : parent.string();
}

/// FOLDER/.NAME.SUFFIX-PID, beside the target.
std::string besideTarget(const std::filesystem::path& target, const char* suffix, long pid)
{
    std::string p = folderOf(target);
    return p.append("/.").append(target.filename().string()).append(suffix).append(std::to_string(pid));
}

/// Removes `.NAME.tmp-PID` files of the target whose process no longer exists.
void removeStaleTemporaries(const std::filesystem::path& target)
{
    namespace fs = std::filesystem;
    std::string prefix(1, '.');
    prefix.append(target.filename().string()).append(".tmp-");
    std::error_code ec;
    fs::directory_iterator it(folderOf(target), ec);
    if (ec)
        return;
    for (; it != fs::directory_iterator(); it.increment(ec)) {
        if (ec)
            return;
        const std::string name = it->path().filename().string();
        if (name.rfind(prefix, 0) != 0)
            continue;
        const std::string digits = name.substr(prefix.size());
        if (digits.empty() || digits.size() > 9 || digits.find_first_not_of("0123456789") != std::string::npos)
            continue;
        const pid_t pid = static_cast<pid_t>(std::stol(digits));
        if (pid == ::getpid() || pid <= 0)
            continue;
        if (::kill(pid, 0) != 0 && errno == ESRCH) {
            std::error_code rm;
            fs::remove(it->path(), rm);
        }
    }
}

void onSignal(int sig)
{
    removeTemporaryFiles();
    std::raise(sig); // the handler was reset (SA_RESETHAND): delivered when this returns
}

} // namespace

namespace {
/// A pass over JSON text that builds nothing: it counts values and depth, checks the top-level
/// keys, and keeps the string value of one top-level key, so a document that would be refused
/// costs about its size, not the tens of times more its tree would take.
class Scan final : public nlohmann::json_sax<json> {
public:
    Scan(const JsonShape& shape, std::string keep = {}) : shape_(shape), keep_(std::move(keep)) {}
    bool null() override { return value(); }
    bool boolean(bool) override { return value(); }
    bool number_integer(number_integer_t) override { return value(); }
    bool number_unsigned(number_unsigned_t) override { return value(); }
    bool number_float(number_float_t, const string_t&) override { return value(); }
    bool string(string_t& v) override
    {
        if (depth_ == 1 && atKept_)
            kept = v;
        return value();
    }
    bool binary(binary_t&) override { return value(); }
    bool start_object(std::size_t) override { return open(); }
    bool end_object() override { return close(); }
    bool start_array(std::size_t) override { return open(); }
    bool end_array() override { return close(); }
    bool key(string_t& k) override
    {
        if (depth_ != 1)
            return true;
        atKept_ = !keep_.empty() && k == keep_;
        if (!shape_.topKeys.empty() && std::find(shape_.topKeys.begin(), shape_.topKeys.end(), k) == shape_.topKeys.end())
            return refuse("has an unknown key " + hbac::quoted(k) + " (it takes " + list() + ")");
        return true;
    }
    bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception& e) override
    {
        return refuse("is not valid JSON: " + cut(e.what()));
    }

    std::string problem;             ///< why the text is refused; empty when it is not
    std::optional<std::string> kept; ///< the kept key's string value

private:
    bool value()
    {
        if (depth_ == 1)
            atKept_ = false;
        if (++values_ > shape_.maxValues)
            return refuse("holds more than " + std::to_string(shape_.maxValues) + " values");
        return true;
    }
    bool open()
    {
        if (!value())
            return false;
        if (++depth_ > kMaxJsonDepth)
            return refuse("nests arrays or objects more than " + std::to_string(kMaxJsonDepth) + " levels deep");
        return true;
    }
    bool close()
    {
        --depth_;
        return true;
    }
    bool refuse(const std::string& why)
    {
        if (problem.empty())
            problem = why;
        return false;
    }
    std::string list() const
    {
        std::string out;
        for (const auto& k : shape_.topKeys)
            out += (out.empty() ? "" : ", ") + k;
        return out;
    }
    const JsonShape& shape_;
    std::string keep_;
    std::size_t values_ = 0;
    int depth_ = 0;
    bool atKept_ = false;
};

/// Runs `scan` over `text`; throws FileError naming `what` when it refuses the text.
void run(Scan& scan, const std::string& text, const std::string& what)
{
    if (!json::sax_parse(text, &scan) || !scan.problem.empty())
        throw FileError(what + " " + (scan.problem.empty() ? std::string("is not valid JSON") : scan.problem));
}
} // namespace

namespace {
/// The string value of `key` in the top-level object of `text` (its last, as the parser keeps),
/// found without building or lexing what lies under the other keys: nested values are skipped
/// by matching brackets outside strings. Nothing when the key is absent, a key or that value is
/// not a plain string (escapes), or the text is not an object this simple walk understands to its
/// end; the full scan decides then.
std::optional<std::string> quickTopLevelString(std::string_view t, std::string_view key)
{
    std::size_t i = 0;
    const auto ws = [&] {
        while (i < t.size() && (t[i] == ' ' || t[i] == '\n' || t[i] == '\r' || t[i] == '\t'))
            ++i;
    };
    // A string from its opening quote; [from, to) is its raw text; false when cut short.
    const auto string = [&](std::size_t& from, std::size_t& to, bool& escaped) {
        from = ++i;
        escaped = false;
        while (i < t.size() && t[i] != '"') {
            if (t[i] == '\\') {
                escaped = true;
                ++i;
            }
            ++i;
        }
        if (i >= t.size())
            return false;
        to = i++;
        return true;
    };
    ws();
    if (i >= t.size() || t[i] != '{')
        return std::nullopt;
    ++i;
    std::optional<std::string> found;
    for (;;) {
        ws();
        if (i >= t.size() || t[i] != '"')
            return std::nullopt;
        std::size_t kf = 0, kt = 0;
        bool kEscaped = false;
        if (!string(kf, kt, kEscaped) || kEscaped)
            return std::nullopt;
        ws();
        if (i >= t.size() || t[i] != ':')
            return std::nullopt;
        ++i;
        ws();
        if (i >= t.size())
            return std::nullopt;
        const bool wanted = t.substr(kf, kt - kf) == key;
        if (t[i] == '"') {
            std::size_t vf = 0, vt = 0;
            bool vEscaped = false;
            if (!string(vf, vt, vEscaped))
                return std::nullopt;
            if (wanted) {
                if (vEscaped)
                    return std::nullopt;
                found = std::string(t.substr(vf, vt - vf));
            }
        } else if (wanted) {
            return std::nullopt;
        } else if (t[i] == '{' || t[i] == '[') {
            int depth = 0;
            while (i < t.size()) {
                const char ch = t[i];
                if (ch == '"') {
                    std::size_t f = 0, e = 0;
                    bool esc = false;
                    if (!string(f, e, esc))
                        return std::nullopt;
                    continue;
                }
                ++i;
                if (ch == '{' || ch == '[')
                    ++depth;
                else if ((ch == '}' || ch == ']') && --depth == 0)
                    break;
            }
            if (depth != 0)
                return std::nullopt;
        } else {
            while (i < t.size() && t[i] != ',' && t[i] != '}')
                ++i;
        }
        ws();
        if (i >= t.size())
            return std::nullopt;
        if (t[i] == '}') {
            ++i;
            ws();
            return i == t.size() ? found : std::nullopt;
        }
        if (t[i] != ',')
            return std::nullopt;
        ++i;
    }
}

/// The same by the full scan, which also says why a text that is not JSON is refused.
std::optional<std::string> scannedTopLevelString(const std::string& text, const std::string& key, const std::string& what)
{
    const JsonShape any;
    Scan scan(any, key);
    run(scan, text, what);
    return scan.kept;
}
} // namespace

std::optional<std::string> topLevelString(const std::string& text, const std::string& key, const std::string& what)
{
    // An agent of 50 MB says what it is in a millisecond or so; anything else is scanned whole.
    if (auto quick = quickTopLevelString(text, key))
        return quick;
    return scannedTopLevelString(text, key, what);
}

json parseJson(const std::string& text, const std::string& what, const JsonShape& shape)
{
    Scan scan(shape);
    run(scan, text, what);
    try {
        return json::parse(text);
    } catch (const json::exception& e) {
        throw FileError(what + " is not valid JSON: " + cut(e.what()));
    }
}

namespace {
/// Opens `path` for reading as readFile does: a regular file within kMaxJsonFileBytes, else a
/// FileError saying why. Returns the descriptor and fills `opened`.
int openRegular(const std::string& path, const std::string& kind, struct stat& opened)
{
    const std::string what = kind + " " + quoted(path);
    struct stat st {};
    if (path.empty())
        throw FileError("cannot open " + kind + " '': the file name is empty");
    if (::stat(path.c_str(), &st) != 0)
        throw FileError("cannot open " + what + ": " + reason(errno));
    if (S_ISDIR(st.st_mode))
        throw FileError(what + " is a directory, not a file");
    // A FIFO or a device could block for ever or never end: only regular files are read.
    if (!S_ISREG(st.st_mode))
        throw FileError(what + " is not a regular file (" + (S_ISFIFO(st.st_mode) ? "a FIFO" : S_ISSOCK(st.st_mode) ? "a socket" : "a device")
                        + "): give a file");
    if (static_cast<std::size_t>(st.st_size) > kMaxJsonFileBytes)
        throw FileError(what + " is larger than " + std::to_string(kMaxJsonFileBytes >> 20) + " MiB");
    // O_NONBLOCK: a file replaced by a FIFO since the check still does not block the open.
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
    if (fd < 0)
        throw FileError("cannot open " + what + ": " + reason(errno));
    if (::fstat(fd, &opened) != 0 || !S_ISREG(opened.st_mode)) {
        ::close(fd);
        throw FileError(what + " is not a regular file: give a file");
    }
    return fd;
}
} // namespace

std::string readFile(const std::string& path, const std::string& kind)
{
    const std::string what = kind + " " + quoted(path);
    struct stat opened {};
    const int fd = openRegular(path, kind, opened);
    // Read straight into a string of the file's size (it may still grow or shrink meanwhile).
    std::string text;
    text.reserve(static_cast<std::size_t>(opened.st_size) + 1);
    char buf[65536];
    for (;;) {
        const ssize_t n = ::read(fd, buf, sizeof buf);
        if (n < 0) {
            if (errno == EINTR)
                continue;
            const int err = errno;
            ::close(fd);
            throw FileError("cannot read " + what + ": " + reason(err));
        }
        if (n == 0)
            break;
        text.append(buf, static_cast<std::size_t>(n));
        if (text.size() > kMaxJsonFileBytes) {
            ::close(fd);
            throw FileError(what + " is larger than " + std::to_string(kMaxJsonFileBytes >> 20) + " MiB");
        }
    }
    ::close(fd);
    return text;
}

std::optional<std::string> topLevelStringOfFile(const std::string& path, const std::string& key, const std::string& kind)
{
    // Mapped rather than read: a 50 MB agent is looked at in tens of milliseconds, not copied.
    struct stat opened {};
    const int fd = openRegular(path, kind, opened);
    std::optional<std::string> quick;
    if (opened.st_size > 0) {
        void* p = ::mmap(nullptr, static_cast<std::size_t>(opened.st_size), PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd, 0);
        if (p != MAP_FAILED) {
            quick = quickTopLevelString(std::string_view(static_cast<const char*>(p), static_cast<std::size_t>(opened.st_size)), key);
            ::munmap(p, static_cast<std::size_t>(opened.st_size));
        }
    }
    ::close(fd);
    if (quick)
        return quick;
    return scannedTopLevelString(readFile(path, kind), key, kind + " " + quoted(path));
}

json readJsonFile(const std::string& path, const std::string& kind, const JsonShape& shape)
{
    return parseJson(readFile(path, kind), kind + " " + quoted(path), shape);
}

bool sameFile(const std::string& a, const std::string& b)
{
    namespace fs = std::filesystem;
    std::error_code ea, eb;
    const fs::file_status sa = fs::status(a, ea), sb = fs::status(b, eb);
    const bool existA = !ea && fs::exists(sa), existB = !eb && fs::exists(sb);
    if ((existA && !fs::is_regular_file(sa) && !fs::is_directory(sa))
        || (existB && !fs::is_regular_file(sb) && !fs::is_directory(sb)))
        return false;
    if (existA && existB) {
        std::error_code e;
        const bool same = fs::equivalent(a, b, e);
        return !e && same;
    }
    if (existA != existB)
        return false;
    std::error_code e1, e2;
    const fs::path ra = fs::weakly_canonical(fs::absolute(a, e1), e1);
    const fs::path rb = fs::weakly_canonical(fs::absolute(b, e2), e2);
    return !e1 && !e2 ? ra == rb : fs::absolute(a).lexically_normal() == fs::absolute(b).lexically_normal();
}

void checkWritable(const std::string& path)
{
    if (path.empty())
        cannotWrite(path, "the file name is empty");
    const std::string target = resolveLinks(path);
    struct stat st {};
    if (::stat(target.c_str(), &st) == 0) {
        if (S_ISDIR(st.st_mode))
            cannotWrite(path, reason(EISDIR));
        if (!S_ISREG(st.st_mode)) {
            if (::access(target.c_str(), W_OK) != 0)
                cannotWrite(path, reason(errno));
            return;
        }
        if ((st.st_mode & 0222) == 0)
            cannotWrite(path, "it is read-only");
        // Opening for writing (without truncating, so nothing changes) is refused for what the
        // mode does not show: an immutable or append-only file (chattr +i, +a), which the
        // rename at the end of a write could not replace either.
        const int existing = ::open(target.c_str(), O_WRONLY | O_CLOEXEC | O_NOCTTY);
        if (existing < 0)
            cannotWrite(path, reason(errno));
        ::close(existing);
    } else if (errno != ENOENT) {
        cannotWrite(path, reason(errno));
    }
    const std::filesystem::path t(target);
    const std::string probe = besideTarget(t, ".probe-", ::getpid());
    const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
    if (fd < 0)
        cannotWrite(path, reason(errno));
    ::close(fd);
    ::unlink(probe.c_str());
}

void writeFile(const std::string& path, const std::string& text)
{
    if (path.empty())
        cannotWrite(path, "the file name is empty");
    const std::string target = resolveLinks(path);
    struct stat st {};
    const bool exists = ::stat(target.c_str(), &st) == 0;
    if (!exists && errno != ENOENT)
        cannotWrite(path, reason(errno));
    if (exists && S_ISDIR(st.st_mode))
        cannotWrite(path, reason(EISDIR));
    if (exists && !S_ISREG(st.st_mode)) {
        writeInPlace(path, target, text);
        return;
    }
    if (exists && (st.st_mode & 0222) == 0)
        cannotWrite(path, "it is read-only");

    const std::filesystem::path t(target);
    removeStaleTemporaries(t);
    const std::string tmp = besideTarget(t, ".tmp-", ::getpid());
    const int slot = claimSlot(tmp);
    int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0 && errno == EEXIST) { // this process's own, from a write that was cut short
        ::unlink(tmp.c_str());
        fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    }
    if (fd < 0) {
        const int err = errno;
        releaseSlot(slot);
        cannotWrite(path, reason(err));
    }
    auto fail = [&](int err) {
        ::close(fd);
        ::unlink(tmp.c_str());
        releaseSlot(slot);
        cannotWrite(path, reason(err));
    };
    if (const int err = writeAll(fd, text))
        fail(err);
    if (exists && ::fchmod(fd, st.st_mode & 07777) != 0)
        fail(errno);
    if (::fsync(fd) != 0 && errno != EINVAL)
        fail(errno);
    if (::close(fd) != 0) {
        const int err = errno;
        ::unlink(tmp.c_str());
        releaseSlot(slot);
        cannotWrite(path, reason(err));
    }
    // For tests of an interrupted write: a pause between the complete temporary file and the
    // rename, in milliseconds.
    if (const char* pause = std::getenv("HBAC_TEST_WRITE_PAUSE_MS"))
        std::this_thread::sleep_for(std::chrono::milliseconds(std::atoi(pause)));
    if (::rename(tmp.c_str(), target.c_str()) != 0) {
        const int err = errno;
        ::unlink(tmp.c_str());
        releaseSlot(slot);
        cannotWrite(path, reason(err));
    }
    releaseSlot(slot);
}

void removeTemporaryFiles() noexcept
{
    for (int i = 0; i < kSlots; ++i)
        if (slotReady[static_cast<std::size_t>(i)].load())
            ::unlink(slotPath[static_cast<std::size_t>(i)].data());
}

void removeTemporaryFilesOnSignals()
{
    struct sigaction sa {};
    sa.sa_handler = onSignal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = SA_RESETHAND;
    // Every signal whose default ends the process and that a handler may catch; SIGPIPE too:
    // a closed standard output ends the program, but not with a temporary left behind.
    for (const int sig : {SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGUSR1, SIGUSR2, SIGPIPE, SIGALRM, SIGVTALRM, SIGPROF,
                          SIGXCPU, SIGXFSZ, SIGPOLL})
        ::sigaction(sig, &sa, nullptr);
}

} // namespace hbac
