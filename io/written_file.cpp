#include "io/written_file.h"

#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <system_error>

#include "core/error.h"

namespace dvr {

namespace fs = std::filesystem;

std::string temporary_path(const std::string &path) {
    static std::atomic<unsigned> counter{0};
    return fmt::format("{}.tmp{}-{}", path, static_cast<long>(getpid()), counter.fetch_add(1));
}

void discard(const std::string &temporary) {
    std::error_code ec;
    fs::remove(temporary, ec);
}

void publish(const std::string &temporary, const std::string &path) {
    std::error_code ec;
    fs::rename(temporary, path, ec);
    if (ec) {
        const std::string cause = ec.message();
        discard(temporary);
        throw_input_error(path, "cannot move the written file into place: {}", cause);
    }
}

void write_whole_file(const std::string &path, const void *data, std::size_t size) {
    const std::string temporary = temporary_path(path);
    std::FILE *file = std::fopen(temporary.c_str(), "wb");
    if (!file) throw_input_error(path, "cannot write: {}", std::strerror(errno));
    const bool written = std::fwrite(data, 1, size, file) == size;
    const int error = errno;
    if (std::fclose(file) != 0 || !written) {
        discard(temporary);
        throw_input_error(path, "cannot write: {}", std::strerror(written ? errno : error));
    }
    publish(temporary, path);
}

}  // namespace dvr
