#pragma once
// The one way files are read and written: presets, agents, lessons, shards, results, metrics.
//
// Reading (readJsonFile, parseJson): a missing file, a directory or an unreadable file is said as
// such; JSON nesting deeper than kMaxJsonDepth is refused while parsing (before it can exhaust the
// stack or the memory); errors quote at most kMaxQuoted characters of what they name.
//
// Writing (writeFile): a regular file is replaced only once the new content is complete (written
// beside it, then renamed over it), keeping the old file's mode; a symbolic link is written
// through to its target; a device or FIFO is written in place (never renamed over); a read-only
// file is never replaced. Errors carry the operating system's reason. The temporary file is
// removed on every error, and by removeTemporaryFiles() (for a signal handler); temporaries of the
// same target left by a process that was killed are removed the next time the target is written.

#include <nlohmann/json_fwd.hpp>

#include <cstddef>
#include <stdexcept>
#include <optional>
#include <string>
#include <vector>

namespace hbac {

inline constexpr int kMaxJsonDepth = 64;
inline constexpr std::size_t kMaxQuoted = 200;
/// The largest file readJsonFile reads.
inline constexpr std::size_t kMaxJsonFileBytes = std::size_t(1) << 30;

class FileError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// `text` in single quotes, cut to kMaxQuoted characters ("..." and the full length after it).
std::string quoted(const std::string& text);

/// What a JSON document may hold, checked in a pass that builds nothing before the document is
/// built: at most `maxValues` values (numbers, strings, arrays, objects...), nesting at most
/// kMaxJsonDepth deep, and, when `topKeys` is not empty, only those keys at the top level.
struct JsonShape {
    std::size_t maxValues = 100'000'000; ///< an agent of 10,000,000 trials holds about 40,000,000
    std::vector<std::string> topKeys;
};

/// Parses JSON text; `what` names it in errors ("preset 'x.json'"). Throws FileError.
nlohmann::json parseJson(const std::string& text, const std::string& what, const JsonShape& shape = {});

/// Reads and parses a JSON file; `kind` names what it is ("preset", "agent file", ...).
/// Throws FileError.
nlohmann::json readJsonFile(const std::string& path, const std::string& kind, const JsonShape& shape = {});

/// The string value of a top-level key of a JSON document, found in a pass that builds nothing
/// (what kind of file it is, for a caller that must not build a large document to know);
/// nullopt when the document has no such key or it is not a string. Throws FileError when the
/// text is not JSON. A plain string value is found by a walk that skips the other keys' values
/// without lexing them (a 50 MB agent in milliseconds), so a text whose top-level object names
/// the key may be answered before a later part would be refused: the loader reads it in full.
std::optional<std::string> topLevelString(const std::string& text, const std::string& key, const std::string& what);
/// The same for a file, read as readFile reads it (`kind` names it in errors) but looked at in
/// place first: the window asks it of every file it opens, on its own thread.
std::optional<std::string> topLevelStringOfFile(const std::string& path, const std::string& key, const std::string& kind);

/// Reads a whole file (at most kMaxJsonFileBytes). Throws FileError.
std::string readFile(const std::string& path, const std::string& kind);

/// Writes `text` to `path` as described above. Throws FileError ("cannot write 'X': reason").
void writeFile(const std::string& path, const std::string& text);

/// Whether writeFile(path, ...) can be expected to succeed, checked before any work: the folder
/// exists and takes a new file (a probe is created and removed), the target is not a directory
/// or a read-only file. Throws FileError naming the reason.
void checkWritable(const std::string& path);

/// Whether two paths name one regular file: the same file (symbolic links, hard links, `.` and
/// `..` resolved) when both exist, else the same place once the existing part of each is
/// resolved. Devices, FIFOs and sockets (`/dev/null`) are never "one file": several outputs may
/// go to them.
bool sameFile(const std::string& a, const std::string& b);

/// Removes the temporary files of writes in progress; async-signal-safe (for SIGINT and SIGTERM
/// handlers).
void removeTemporaryFiles() noexcept;

/// Installs SIGINT and SIGTERM handlers that remove the temporary files of writes in progress and
/// then end the process as the signal would have.
void removeTemporaryFilesOnSignals();

} // namespace hbac
