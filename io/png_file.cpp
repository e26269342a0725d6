#include "io/png_file.h"

#include <stdexcept>

#include <png.h>

#include <cmath>
#include <csetjmp>
#include <cstdio>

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
    // A caller's fault (images come from resolved specs), not the user's: not an InputError.
    if (width <= 0 || height <= 0)
        throw std::logic_error(fmt::format("{}: cannot write an empty image ({} x {})", where, width, height));
    const std::size_t expected = static_cast<std::size_t>(width) * height * 3;
    if (rgb.size() != expected)
        throw std::logic_error(fmt::format("{}: {} bytes given for a {} x {} RGB image ({} expected)", where,
                                           rgb.size(), width, height, expected));
}

// zlib level 3 with the "up" filter: a 512 x 512 render encodes in about 25 ms where libpng's default
// (level 6, adaptive filters) takes 80 ms, for files about 10 % larger (measured on a stent render).
constexpr int kCompressionLevel = 3;
constexpr int kFilters = PNG_FILTER_UP;

struct Encoding {
    std::vector<unsigned char> bytes;
    char message[256] = "";
};

void append(png_structp png, png_bytep data, png_size_t size) {
    auto *encoding = static_cast<Encoding *>(png_get_io_ptr(png));
    encoding->bytes.insert(encoding->bytes.end(), data, data + size);
}

void flush(png_structp) {}

void fail(png_structp png, png_const_charp message) {
    auto *encoding = static_cast<Encoding *>(png_get_error_ptr(png));
    std::snprintf(encoding->message, sizeof encoding->message, "%s", message);
    png_longjmp(png, 1);
}

void ignore_warning(png_structp, png_const_charp) {}

// libpng reports errors by longjmp: nothing with a destructor lives between setjmp and the calls.
bool encode_rows(Encoding &encoding, int width, int height, const unsigned char *rgb) {
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &encoding, fail, ignore_warning);
    if (!png) return false;
    png_infop info = png_create_info_struct(png);
    if (!info || setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, &info);
        return false;
    }
    png_set_write_fn(png, &encoding, append, flush);
    png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height), 8,
                 PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_set_compression_level(png, kCompressionLevel);
    png_set_filter(png, PNG_FILTER_TYPE_BASE, kFilters);
    png_write_info(png, info);
    const std::size_t row_bytes = static_cast<std::size_t>(width) * 3;
    for (int y = 0; y < height; ++y) png_write_row(png, rgb + row_bytes * y);
    png_write_end(png, nullptr);
    png_destroy_write_struct(&png, &info);
    return true;
}

std::vector<unsigned char> encode(const std::string &where, int width, int height,
                                  const std::vector<unsigned char> &rgb) {
    check_rgb8(where, width, height, rgb);
    Encoding encoding;
    encoding.bytes.reserve(rgb.size() / 4);
    if (!encode_rows(encoding, width, height, rgb.data()))
        throw_input_error(where, "libpng cannot encode the image: {}",
                          encoding.message[0] ? encoding.message : "out of memory");
    return std::move(encoding.bytes);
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
