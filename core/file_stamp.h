// FileStamp: a file's identity, size and change times, taken before and after reading it, so that a
// volume file that another program rewrites, truncates, appends to or replaces while it is being read
// is an error naming the file instead of a volume made of two versions. What it cannot see: a file
// that was already half-written when the read began and does not change during the read.
#pragma once

#include <cstdint>
#include <string>

namespace dvr {

struct FileStamp {
    std::uint64_t device = 0, inode = 0;
    std::int64_t size = 0;
    std::int64_t modified_ns = 0, changed_ns = 0;  // st_mtim and st_ctim
    bool operator==(const FileStamp &) const = default;
};

// Throws InputError "PATH: cannot read: <reason>" when the file cannot be stat'ed.
FileStamp stamp_file(const std::string &path);

// Throws InputError "PATH: changed while it was read (size A -> B bytes | modified | replaced); read
// it again once it is complete" when the file's stamp is no longer `before`.
void check_unchanged(const std::string &path, const FileStamp &before);

// Calls `read()` between two stamps of `path` and returns what it returned.
template <typename Read>
auto read_unchanged(const std::string &path, Read &&read) {
    const FileStamp before = stamp_file(path);
    auto result = read();
    check_unchanged(path, before);
    return result;
}

}  // namespace dvr
