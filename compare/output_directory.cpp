#include "compare/output_directory.h"

#include "core/cancellation.h"
#include "core/error.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <signal.h>
#include <stdio.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <map>
#include <mutex>
#include <random>

namespace dvr {

namespace fs = std::filesystem;

namespace {

// The targets this process holds locked, with their lock's file descriptor and a count of holders.
struct HeldLock {
    int fd = -1;
    int holders = 0;
};
std::mutex held_mutex;
std::map<fs::path, HeldLock> held;

fs::path lock_path(const fs::path &target) { return target.parent_path() / lock_name(target); }

// Takes the flock on .NAME.lock without waiting. The holder unlinks the file before releasing it,
// so after locking, the file must still be the one at the path (same inode); else retry.
int acquire(const fs::path &target, const std::string &dir) {
    const fs::path path = lock_path(target);
    for (int attempt = 0; attempt < 100; ++attempt) {
        const int fd = open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
        if (fd < 0)
            throw_input_error(target.parent_path().string(), "cannot write here ({}: {})", lock_name(target),
                              std::strerror(errno));
        if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
            const int error = errno;
            close(fd);
            if (error == EWOULDBLOCK)
                throw_input_error(dir, "another process is writing this directory (lock {} held); not replacing it",
                                  lock_name(target));
            throw_input_error(path.string(), "cannot lock: {}", std::strerror(error));
        }
        struct stat opened {}, named {};
        if (fstat(fd, &opened) == 0 && stat(path.c_str(), &named) == 0 && opened.st_ino == named.st_ino &&
            opened.st_dev == named.st_dev)
            return fd;
        close(fd);  // the previous holder removed it between our open and our flock
    }
    throw_input_error(path.string(), "cannot lock: it keeps being replaced");
}

void release(const fs::path &target, int fd) {
    unlink(lock_path(target).c_str());  // before unlocking: a waiting opener then sees a new inode
    close(fd);
}

// Temporaries .NAME.tmp-PID-RANDOM of processes that no longer run. Called under the lock, so no
// live writer of this target can own one on this machine.
void remove_stale_temporaries(const fs::path &target) {
    const std::string prefix = temporary_prefix(target);
    std::error_code ec;
    for (const auto &entry : fs::directory_iterator(target.parent_path(), ec)) {
        const std::string name = entry.path().filename().string();
        if (name.rfind(prefix, 0) != 0) continue;
        const long pid = std::strtol(name.c_str() + prefix.size(), nullptr, 10);
        if (pid > 0 && (pid == long(getpid()) || kill(pid_t(pid), 0) == 0 || errno != ESRCH)) continue;
        std::error_code remove_ec;
        fs::remove_all(entry.path(), remove_ec);
    }
}

// Puts `temp` at `target`: one atomic exchange when the target exists (the old directory is then at
// `temp`, removed by the caller), else a rename that refuses to replace anything.
void swap_into_place(const fs::path &temp, const fs::path &target) {
    const bool exists = fs::exists(target);
    const unsigned flags = exists ? RENAME_EXCHANGE : RENAME_NOREPLACE;
    if (renameat2(AT_FDCWD, temp.c_str(), AT_FDCWD, target.c_str(), flags) == 0) return;
    if (errno != EINVAL && errno != ENOSYS)
        throw_input_error(target.string(), "cannot move the finished directory into place: {}", std::strerror(errno));
    // A file system without renameat2's flags: two renames, the old directory kept aside meanwhile.
    if (exists) {
        const fs::path aside = fmt::format("{}-old", temp.string());
        fs::rename(target, aside);
        fs::rename(temp, target);
        fs::rename(aside, temp);
    } else {
        fs::rename(temp, target);
    }
}

}  // namespace

std::string temporary_prefix(const fs::path &target) { return fmt::format(".{}.tmp-", target.filename().string()); }
std::string lock_name(const fs::path &target) { return fmt::format(".{}.lock", target.filename().string()); }

void check_output_directory(const std::string &dir, const std::string &marker, const std::string &kind) {
    const fs::path target = fs::absolute(dir);
    if (fs::exists(target) && !fs::is_directory(target)) throw_input_error(dir, "exists and is not a directory");
    if (fs::is_directory(target) && !fs::is_empty(target) && !fs::exists(target / marker))
        throw_input_error(dir, "exists and is not a {} directory (no {}); not replacing it", kind, marker);
}

OutputDirectoryLock::OutputDirectoryLock(const std::string &dir, const std::string &marker, const std::string &kind)
    : target_(fs::absolute(dir).lexically_normal()) {
    if (target_.filename().empty()) target_ = target_.parent_path();  // "out/" names "out"
    check_output_directory(dir, marker, kind);
    std::lock_guard lock(held_mutex);
    HeldLock &h = held[target_];
    if (h.holders == 0) {
        std::error_code ec;
        fs::create_directories(target_.parent_path(), ec);
        if (ec) {
            held.erase(target_);
            throw_input_error(target_.parent_path().string(), "cannot create directory: {}", ec.message());
        }
        try {
            h.fd = acquire(target_, dir);
        } catch (...) {
            held.erase(target_);
            throw;
        }
        owner_ = true;
    }
    ++h.holders;
    fd_ = h.fd;
}

OutputDirectoryLock::~OutputDirectoryLock() {
    std::lock_guard lock(held_mutex);
    auto it = held.find(target_);
    if (it == held.end()) return;
    if (--it->second.holders == 0) {
        release(target_, it->second.fd);
        held.erase(it);
    }
}

void write_directory_atomically(const std::string &dir, const std::string &marker, const std::string &kind,
                                const std::function<void(const fs::path &)> &write) {
    const OutputDirectoryLock lock(dir, marker, kind);
    fs::path target = fs::absolute(dir).lexically_normal();
    if (target.filename().empty()) target = target.parent_path();
    remove_stale_temporaries(target);
    std::error_code ec;
    std::random_device random;
    const fs::path temp =
        target.parent_path() / fmt::format("{}{}-{:08x}", temporary_prefix(target), long(getpid()), random());
    fs::create_directories(temp, ec);
    if (ec) throw_input_error(temp.string(), "cannot create directory: {}", ec.message());
    try {
        write(temp);
        throw_if_cancelled();  // interrupted while writing: the temporary goes, the target stays
        swap_into_place(temp, target);
    } catch (const InputError &e) {
        fs::remove_all(temp, ec);
        // Name the file the user asked for, not its temporary: "out/image.exr: cannot write ...".
        std::string message = e.what();
        for (size_t at; (at = message.find(temp.string())) != std::string::npos;)
            message.replace(at, temp.string().size(), target.string());
        throw InputError(message);
    } catch (...) {
        fs::remove_all(temp, ec);
        throw;
    }
    fs::remove_all(temp, ec);  // the replaced directory, now at the temporary's name
}

}  // namespace dvr
