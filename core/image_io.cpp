// fmt (through core/error.h) comes before OpenImageIO: OIIO bundles fmt under the same include guards
// and would otherwise switch fmt to header-only with exceptions off (docs/dependencies.md).
// clang-format off
#include "core/error.h"
#include "core/image_io.h"

#include <OpenImageIO/imageio.h>
// clang-format on

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <system_error>

namespace dvr {

namespace {

namespace fs = std::filesystem;

// A unique temporary name beside the target (same directory, so the rename is atomic).
std::string temporary_path(const std::string &path) {
    static std::atomic<unsigned> counter{0};
    return fmt::format("{}.tmp{}-{}", path, static_cast<long>(getpid()), counter.fetch_add(1));
}

void publish(const std::string &temporary, const std::string &path) {
    std::error_code ec;
    fs::rename(temporary, path, ec);
    if (ec) {
        const std::string cause = ec.message();
        fs::remove(temporary, ec);
        throw_input_error(path, "cannot move the written file into place: {}", cause);
    }
}

// Writes one image of `spec` from `data` (format `type`) with the writer for `format`, via a temporary.
void write_image(const std::string &path, const char *format, const OIIO::ImageSpec &spec,
                 OIIO::TypeDesc type, const void *data) {
    auto out = OIIO::ImageOutput::create(format);
    if (!out) throw_input_error(path, "no {} writer: {}", format, OIIO::geterror());
    const std::string temporary = temporary_path(path);
    bool ok = out->open(temporary, spec) && out->write_image(type, data);
    std::string error = ok ? std::string() : out->geterror();
    ok = out->close() && ok;
    if (!ok) {
        if (error.empty()) error = out->geterror();
        std::error_code ec;
        fs::remove(temporary, ec);
        throw_input_error(path, "cannot write {}: {}", format, error.empty() ? "unknown error" : error);
    }
    publish(temporary, path);
}

void check_size(const std::string &path, int width, int height) {
    if (width <= 0 || height <= 0)
        throw_input_error(path, "cannot write an empty image ({} x {})", width, height);
}

unsigned char to_byte(float c) {
    if (!(c > 0.0f)) return 0;  // also NaN
    if (c >= 1.0f) return 255;
    return static_cast<unsigned char>(std::lround(c * 255.0f));
}

OIIO::ImageInput::unique_ptr open_input(const std::string &path) {
    std::error_code ec;
    if (!fs::exists(path, ec)) throw_input_error(path, "file not found");
    auto in = OIIO::ImageInput::open(path);
    if (!in) throw_input_error(path, "cannot read the image: {}", OIIO::geterror());
    return in;
}

void read_all(const std::string &path, OIIO::ImageInput &in, int channels, float *data) {
    if (!in.read_image(0, 0, 0, channels, OIIO::TypeDesc::FLOAT, data))
        throw_input_error(path, "cannot read the pixels: {}", in.geterror());
}

}  // namespace

void write_exr(const std::string &path, const Image &image) {
    check_size(path, image.width, image.height);
    OIIO::ImageSpec spec(image.width, image.height, 4, OIIO::TypeDesc::FLOAT);
    spec.channelnames = {"R", "G", "B", "A"};
    spec.alpha_channel = 3;
    spec.attribute("oiio:UnassociatedAlpha", 0);  // the data is associated (premultiplied)
    spec.attribute("compression", "zip");
    write_image(path, "openexr", spec, OIIO::TypeDesc::FLOAT, image.pixels.data());
}

void write_layer_exr(const std::string &path, const Layer &layer) {
    check_size(path, layer.width, layer.height);
    if (layer.name.empty()) throw_input_error(path, "a layer needs a name");
    OIIO::ImageSpec spec(layer.width, layer.height, 1, OIIO::TypeDesc::FLOAT);
    spec.channelnames = {layer.name};
    spec.alpha_channel = -1;
    spec.attribute("compression", "zip");
    write_image(path, "openexr", spec, OIIO::TypeDesc::FLOAT, layer.values.data());
}

void write_png(const std::string &path, const Image &image) {
    check_size(path, image.width, image.height);
    std::vector<unsigned char> rgb(image.pixels.size() * 3);
    for (std::size_t n = 0; n < image.pixels.size(); ++n) {
        for (int c = 0; c < 3; ++c) rgb[3 * n + c] = to_byte(image.pixels[n][c]);
    }
    write_rgb8_png(path, image.width, image.height, rgb);
}

void write_rgb8_png(const std::string &path, int width, int height, const std::vector<unsigned char> &rgb) {
    check_size(path, width, height);
    if (rgb.size() != static_cast<std::size_t>(width) * height * 3)
        throw_input_error(path, "{} bytes given for a {} x {} RGB image ({} expected)", rgb.size(), width,
                          height, static_cast<std::size_t>(width) * height * 3);
    OIIO::ImageSpec spec(width, height, 3, OIIO::TypeDesc::UINT8);
    write_image(path, "png", spec, OIIO::TypeDesc::UINT8, rgb.data());
}

Image read_exr(const std::string &path) {
    auto in = open_input(path);
    const OIIO::ImageSpec &spec = in->spec();
    if (spec.nchannels != 4)
        throw_input_error(path, "{} channel{}; an RGBA image has 4", spec.nchannels,
                          spec.nchannels == 1 ? "" : "s");
    if (spec.depth > 1 || spec.deep)
        throw_input_error(path, "a volume or deep image; expected a flat 2D image");
    Image image(spec.width, spec.height);
    read_all(path, *in, 4, &image.pixels[0].x);
    return image;
}

Layer read_layer_exr(const std::string &path) {
    auto in = open_input(path);
    const OIIO::ImageSpec &spec = in->spec();
    if (spec.nchannels != 1) throw_input_error(path, "{} channels; a layer has 1", spec.nchannels);
    if (spec.depth > 1 || spec.deep)
        throw_input_error(path, "a volume or deep image; expected a flat 2D image");
    Layer layer(spec.channel_name(0), spec.width, spec.height);
    read_all(path, *in, 1, layer.values.data());
    return layer;
}

}  // namespace dvr
