#include "io/foreign_image.h"

#include <dlfcn.h>

#include <cstring>
#include <filesystem>
#include <mutex>
#include <system_error>
#include <vector>

#include "core/error.h"
#include "io/oiio_reader.h"

namespace dvr {

namespace {

namespace fs = std::filesystem;

using ReadRgba = decltype(&dvr_oiio_read_rgba);

// The module beside the running program, else where the build put it.
ReadRgba load_reader(std::string &failure) {
    std::vector<std::string> candidates;
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    if (!ec) candidates.push_back((exe.parent_path() / DVR_OIIO_READER_NAME).string());
    candidates.push_back(DVR_OIIO_READER_PATH);
    for (const std::string &candidate : candidates) {
        if (!fs::exists(candidate, ec)) continue;
        void *module = dlopen(candidate.c_str(), RTLD_NOW | RTLD_LOCAL);
        if (!module) {
            failure = dlerror();
            return nullptr;
        }
        if (void *symbol = dlsym(module, "dvr_oiio_read_rgba")) return reinterpret_cast<ReadRgba>(symbol);
        failure = candidate + " has no dvr_oiio_read_rgba";
        return nullptr;
    }
    failure = std::string("the image reader module ") + DVR_OIIO_READER_NAME + " is not beside the program nor at " +
              DVR_OIIO_READER_PATH;
    return nullptr;
}

}  // namespace

Image read_foreign_image(const std::string &path) {
    static std::once_flag once;
    static ReadRgba read = nullptr;
    static std::string failure;
    std::error_code ec;
    if (!fs::exists(path, ec)) throw_input_error(path, "file not found");
    std::call_once(once, [] { read = load_reader(failure); });
    if (!read) throw_input_error(path, "cannot read images of other formats: {}", failure);
    int width = 0, height = 0;
    std::vector<float> rgba;
    std::string error;
    if (!read(path.c_str(), &width, &height, &rgba, &error))
        throw_input_error(path, "cannot read the image: {}", error.empty() ? "unknown error" : error);
    Image image(width, height);
    std::memcpy(&image.pixels[0].x, rgba.data(), rgba.size() * sizeof(float));
    return image;
}

}  // namespace dvr
