#include "core/file_stamp.h"

#include "core/error.h"

#include <sys/stat.h>

#include <cerrno>
#include <cstring>

namespace dvr {

namespace {

std::int64_t nanoseconds(const timespec &t) { return std::int64_t(t.tv_sec) * 1000000000 + t.tv_nsec; }

}  // namespace

FileStamp stamp_file(const std::string &path) {
    struct stat s {};
    if (stat(path.c_str(), &s) != 0) throw_input_error(path, "cannot read: {}", std::strerror(errno));
    FileStamp f;
    f.device = std::uint64_t(s.st_dev);
    f.inode = std::uint64_t(s.st_ino);
    f.size = std::int64_t(s.st_size);
    f.modified_ns = nanoseconds(s.st_mtim);
    f.changed_ns = nanoseconds(s.st_ctim);
    return f;
}

void check_unchanged(const std::string &path, const FileStamp &before) {
    struct stat s {};
    if (stat(path.c_str(), &s) != 0)
        throw_input_error(path, "changed while it was read (it is gone now: {}); read it again once it is complete",
                          std::strerror(errno));
    FileStamp after;
    after.device = std::uint64_t(s.st_dev);
    after.inode = std::uint64_t(s.st_ino);
    after.size = std::int64_t(s.st_size);
    after.modified_ns = nanoseconds(s.st_mtim);
    after.changed_ns = nanoseconds(s.st_ctim);
    if (after == before) return;
    std::string what;
    if (after.device != before.device || after.inode != before.inode)
        what = "replaced by another file";
    else if (after.size != before.size)
        what = fmt::format("size {} -> {} bytes", before.size, after.size);
    else
        what = "modified";
    throw_input_error(path, "changed while it was read ({}); read it again once it is complete", what);
}

}  // namespace dvr
