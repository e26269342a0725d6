#include "io/png_file.h"

#include <png.h>

#include <cmath>
#include <cstring>

#include "core/error.h"
#include "io/written_file.h"

namespace dvr {

namespace {

unsigned char to_byte(float c) {
    if (!(c > 0.0f)) return 0;  // also NaN
    if (c >= 1.0f) return 255;
    return static_cast<unsigned char>(std::lround(c * 255.0f));
}

void check_rgb8(const std::string &where, int width, int height, const std::vector<unsigned char> &rgb) {
    if (width <= 0 || height <= 0)
        throw_input_error(where, "cannot write an empty image ({} x {})", width, height);
    const std::size_t expected = static_cast<std::size_t>(width) * height * 3;
    if (rgb.size() != expected)
        throw_input_error(where, "{} bytes given for a {} x {} RGB image ({} expected)", rgb.size(), width,
                          height, expected);
}

// libpng's simplified API: one call sizes the stream, a second writes it (no setjmp error handling).
std::vector<unsigned char> encode(const std::string &where, int width, int height,
                                  const std::vector<unsigned char> &rgb) {
    check_rgb8(where, width, height, rgb);
    png_image image;
    std::memset(&image, 0, sizeof image);
    image.version = PNG_IMAGE_VERSION;
    image.width = static_cast<png_uint_32>(width);
    image.height = static_cast<png_uint_32>(height);
    image.format = PNG_FORMAT_RGB;
    const png_int_32 stride = width * 3;
    png_alloc_size_t size = 0;
    if (!png_image_write_to_memory(&image, nullptr, &size, 0, rgb.data(), stride, nullptr))
        throw_input_error(where, "libpng cannot encode the image: {}", image.message);
    std::vector<unsigned char> png(size);
    if (!png_image_write_to_memory(&image, png.data(), &size, 0, rgb.data(), stride, nullptr))
        throw_input_error(where, "libpng cannot encode the image: {}", image.message);
    png.resize(size);
    png_image_free(&image);
    return png;
}

}  // namespace

std::vector<unsigned char> rgb8_from_image(const Image &image) {
    std::vector<unsigned char> rgb(image.pixels.size() * 3);
    for (std::size_t n = 0; n < image.pixels.size(); ++n)
        for (int c = 0; c < 3; ++c) rgb[3 * n + c] = to_byte(image.pixels[n][c]);
    return rgb;
}

std::vector<unsigned char> encode_png_rgb8(int width, int height, const std::vector<unsigned char> &rgb) {
    return encode("encode_png_rgb8", width, height, rgb);
}

void write_png(const std::string &path, const Image &image) {
    if (image.width <= 0 || image.height <= 0)
        throw_input_error(path, "cannot write an empty image ({} x {})", image.width, image.height);
    write_rgb8_png(path, image.width, image.height, rgb8_from_image(image));
}

void write_rgb8_png(const std::string &path, int width, int height, const std::vector<unsigned char> &rgb) {
    const std::vector<unsigned char> png = encode(path, width, height, rgb);
    write_whole_file(path, png.data(), png.size());
}

}  // namespace dvr
