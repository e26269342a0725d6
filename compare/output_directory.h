// Output directories written whole or not at all: everything goes into a temporary sibling
// (.NAME.tmp-PID-RANDOM) that is swapped into place by one atomic rename at the end, so a failure, a
// signal or a kill never leaves a half-written directory where the target was. An existing directory
// is replaced only when it is empty or holds the marker file of its kind (render.json, report.json,
// probe.json, verify.json, study.json, match.json), so a user's other folder is never removed. A lock beside the
// target (.NAME.lock, flock(2)) makes a second process writing the same directory fail at once
// instead of mixing files; temporaries left by killed processes are removed by the next write.
#pragma once

#include <filesystem>
#include <functional>
#include <string>

namespace dvr {

// Throws InputError when `dir` exists and may not be replaced: "DIR: exists and is not a KIND
// directory (no MARKER); not replacing it".
void check_output_directory(const std::string &dir, const std::string &marker, const std::string &kind);

// Holds the lock on an output directory (check_output_directory first) for as long as it lives; a
// command takes it before its long work so that a second writer fails at once: "DIR: another
// process is writing this directory (lock .NAME.lock held); not replacing it". Within one process
// a lock already held is shared (write_directory_atomically takes it again without blocking).
class OutputDirectoryLock {
  public:
    OutputDirectoryLock(const std::string &dir, const std::string &marker, const std::string &kind);
    ~OutputDirectoryLock();
    OutputDirectoryLock(const OutputDirectoryLock &) = delete;
    OutputDirectoryLock &operator=(const OutputDirectoryLock &) = delete;

  private:
    std::filesystem::path target_;
    bool owner_ = false;  // this object took the lock (not shared from an outer one)
    int fd_ = -1;
};

// Under the lock: removes temporaries of this target left by processes that no longer run, `write`
// fills a fresh temporary sibling, which then replaces `dir` atomically (renameat2 RENAME_EXCHANGE;
// where the file system lacks it, two renames). On any exception, Cancelled included, the
// temporary is removed and `dir` is as it was.
void write_directory_atomically(const std::string &dir, const std::string &marker, const std::string &kind,
                                const std::function<void(const std::filesystem::path &)> &write);

// The name prefix of a target's temporaries and the lock's name, for tests and cleaning tools.
std::string temporary_prefix(const std::filesystem::path &target);  // ".NAME.tmp-"
std::string lock_name(const std::filesystem::path &target);         // ".NAME.lock"

}  // namespace dvr
