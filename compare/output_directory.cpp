#include "compare/output_directory.h"

#include "core/cancellation.h"
#include "core/error.h"

#include <fmt/format.h>

#include <random>

namespace dvr {

namespace fs = std::filesystem;

void check_output_directory(const std::string &dir, const std::string &marker, const std::string &kind) {
    const fs::path target = fs::absolute(dir);
    if (fs::exists(target) && !fs::is_directory(target)) throw_input_error(dir, "exists and is not a directory");
    if (fs::is_directory(target) && !fs::is_empty(target) && !fs::exists(target / marker))
        throw_input_error(dir, "exists and is not a {} directory (no {}); not replacing it", kind, marker);
}

void write_directory_atomically(const std::string &dir, const std::string &marker, const std::string &kind,
                                const std::function<void(const fs::path &)> &write) {
    check_output_directory(dir, marker, kind);
    const fs::path target = fs::absolute(dir);
    std::error_code ec;
    fs::create_directories(target.parent_path(), ec);
    if (ec) throw_input_error(target.parent_path().string(), "cannot create directory: {}", ec.message());
    std::random_device random;
    const fs::path temp = target.parent_path() / fmt::format(".{}.tmp-{:08x}", target.filename().string(), random());
    fs::create_directories(temp, ec);
    if (ec) throw_input_error(temp.string(), "cannot create directory: {}", ec.message());
    try {
        write(temp);
        throw_if_cancelled();  // interrupted while writing: the temporary goes, the target stays
        if (fs::exists(target)) fs::remove_all(target);
        fs::rename(temp, target);
    } catch (...) {
        fs::remove_all(temp, ec);
        throw;
    }
}

}  // namespace dvr
