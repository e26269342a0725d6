#include "fuzz/fuzz_support.h"

#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace dvr::fuzz {

namespace {

struct Scratch {
    std::string path;
    Scratch() {
        const char *tmp = std::getenv("TMPDIR");
        std::string pattern = std::string(tmp && *tmp ? tmp : "/tmp") + "/dvr-fuzz-XXXXXX";
        if (!mkdtemp(pattern.data())) throw std::runtime_error("cannot make a scratch directory");
        path = pattern;
    }
    ~Scratch() {
        std::error_code ec;
        std::filesystem::remove_all(path, ec);
    }
};

}  // namespace

const std::string &scratch_directory() {
    static Scratch scratch;
    return scratch.path;
}

std::string write_scratch_file(const std::string &name, const std::uint8_t *data, std::size_t size) {
    std::string path = scratch_directory() + "/" + name;
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char *>(data), static_cast<std::streamsize>(size));
    if (!out) throw std::runtime_error("cannot write " + path);
    return path;
}

std::string write_scratch_chain(const std::string &stem, const std::uint8_t *data, std::size_t size) {
    const std::string input(reinterpret_cast<const char *>(data), size);
    const std::string separator = "\n//--\n";
    std::string first;
    std::size_t begin = 0;
    for (int file = 0; file < 4; ++file) {
        const std::size_t end = file == 3 ? std::string::npos : input.find(separator, begin);
        const std::string piece = input.substr(begin, end == std::string::npos ? std::string::npos : end - begin);
        const std::string path = write_scratch_file(stem + std::to_string(file) + ".json",
                                                    reinterpret_cast<const std::uint8_t *>(piece.data()), piece.size());
        if (file == 0) first = path;
        if (end == std::string::npos) {
            for (int rest = file + 1; rest < 4; ++rest) {
                std::error_code ec;
                std::filesystem::remove(scratch_directory() + "/" + stem + std::to_string(rest) + ".json", ec);
            }
            break;
        }
        begin = end + separator.size();
    }
    return first;
}

}  // namespace dvr::fuzz
