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

}  // namespace dvr::fuzz
