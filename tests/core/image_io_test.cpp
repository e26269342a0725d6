// Image files: EXR round trips bit for bit (NaN and Inf included), PNG bytes checked with an
// independent decoder (zlib + the PNG filters), and writes that fail leave nothing behind.
#include "core/image_io.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <functional>
#include <limits>

#include "core/error.h"
#include "io_test_util.h"

namespace dvr {
namespace {

using test::Bytes;
using test::TempDir;

// ---- a minimal PNG decoder: 8-bit greyscale/RGB/RGBA, non-interlaced ------------------------------
struct Png {
    int width = 0, height = 0, channels = 0;
    Bytes pixels;  // row-major from the top, `channels` bytes per pixel
};

std::uint32_t be32(const unsigned char *p) {
    return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) | p[3];
}

Png decode_png(const std::string &path) {
    const Bytes file = test::read_bytes(path);
    const unsigned char signature[8] = {137, 80, 78, 71, 13, 10, 26, 10};
    if (file.size() < 8 || std::memcmp(file.data(), signature, 8) != 0) throw std::runtime_error("not a PNG");
    Png png;
    Bytes idat;
    int depth = 0, colour = 0, interlace = 0;
    for (std::size_t at = 8; at + 12 <= file.size();) {
        const std::uint32_t length = be32(&file[at]);
        const std::string type(file.begin() + at + 4, file.begin() + at + 8);
        const unsigned char *data = &file[at + 8];
        if (type == "IHDR") {
            png.width = static_cast<int>(be32(data));
            png.height = static_cast<int>(be32(data + 4));
            depth = data[8];
            colour = data[9];
            interlace = data[12];
        } else if (type == "IDAT") {
            idat.insert(idat.end(), data, data + length);
        }
        at += 12 + length;
    }
    if (depth != 8 || interlace != 0) throw std::runtime_error("unsupported PNG");
    png.channels = colour == 0 ? 1 : colour == 2 ? 3 : colour == 6 ? 4 : 0;
    if (png.channels == 0) throw std::runtime_error("unsupported PNG colour type");
    const Bytes raw = test::gunzip(idat.data(), idat.size());
    const std::size_t row = static_cast<std::size_t>(png.width) * png.channels;
    if (raw.size() != (row + 1) * png.height) throw std::runtime_error("bad PNG data size");
    png.pixels.assign(row * png.height, 0);
    const int bpp = png.channels;
    for (int y = 0; y < png.height; ++y) {
        const unsigned char filter = raw[y * (row + 1)];
        const unsigned char *in = &raw[y * (row + 1) + 1];
        unsigned char *out = &png.pixels[y * row];
        const unsigned char *up = y > 0 ? &png.pixels[(y - 1) * row] : nullptr;
        for (std::size_t x = 0; x < row; ++x) {
            const int a = x >= static_cast<std::size_t>(bpp) ? out[x - bpp] : 0;
            const int b = up ? up[x] : 0;
            const int c = (up && x >= static_cast<std::size_t>(bpp)) ? up[x - bpp] : 0;
            int predictor = 0;
            switch (filter) {
                case 0:
                    predictor = 0;
                    break;
                case 1:
                    predictor = a;
                    break;
                case 2:
                    predictor = b;
                    break;
                case 3:
                    predictor = (a + b) / 2;
                    break;
                case 4: {
                    const int p = a + b - c, pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
                    predictor = (pa <= pb && pa <= pc) ? a : (pb <= pc ? b : c);
                    break;
                }
                default:
                    throw std::runtime_error("bad PNG filter");
            }
            out[x] = static_cast<unsigned char>(in[x] + predictor);
        }
    }
    return png;
}

bool same_bits(float a, float b) { return std::memcmp(&a, &b, sizeof(float)) == 0; }

void expect_input_error(const std::function<void()> &f, const std::vector<std::string> &parts) {
    try {
        f();
        ADD_FAILURE() << "no InputError thrown";
    } catch (const InputError &e) {
        const std::string m = e.what();
        for (const std::string &part : parts)
            EXPECT_NE(m.find(part), std::string::npos) << m << " lacks " << part;
    }
}

// Only the files named remain in the directory (no temporaries).
void expect_only_files(const TempDir &dir, std::vector<std::string> names) {
    std::vector<std::string> found;
    for (const auto &entry : std::filesystem::directory_iterator(dir.path()))
        found.push_back(entry.path().filename().string());
    std::sort(found.begin(), found.end());
    std::sort(names.begin(), names.end());
    EXPECT_EQ(found, names);
}

Image test_image() {
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const float inf = std::numeric_limits<float>::infinity();
    Image image(7, 5);
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x)
            image.at(x, y) =
                glm::vec4(x * 0.1f + 1e-3f * y, y * 0.3f - 0.2f, 1.0f / (1 + x + y), 0.125f * (x % 4));
    image.at(0, 0) = glm::vec4(nan, inf, -inf, 1e-40f);  // 1e-40: a denormal
    image.at(6, 4) = glm::vec4(3.0e38f, -0.0f, 1.0f + 1.2e-7f, 1.0f);
    return image;
}

TEST(ImageIo, ExrRoundTripIsBitExact) {
    TempDir dir;
    const Image image = test_image();
    const std::string path = dir.file("image.exr");
    write_exr(path, image);
    expect_only_files(dir, {"image.exr"});
    const Image back = read_exr(path);
    ASSERT_EQ(back.width, image.width);
    ASSERT_EQ(back.height, image.height);
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x)
            for (int c = 0; c < 4; ++c)
                EXPECT_TRUE(same_bits(back.at(x, y)[c], image.at(x, y)[c]))
                    << x << "," << y << " channel " << c;
    // Overwriting an existing file replaces it.
    Image other(2, 3);
    other.at(1, 2) = glm::vec4(0.25f);
    write_exr(path, other);
    const Image again = read_exr(path);
    EXPECT_EQ(again.width, 2);
    EXPECT_EQ(again.at(1, 2), glm::vec4(0.25f));
    expect_only_files(dir, {"image.exr"});
}

TEST(ImageIo, LayerRoundTripKeepsNameAndNaN) {
    TempDir dir;
    Layer layer("eye_distance", 4, 3, std::numeric_limits<float>::quiet_NaN());
    layer.at(1, 0) = 2.5f;
    layer.at(3, 2) = -1e-30f;
    layer.at(0, 2) = 65504.5f;  // beyond half precision: must stay float
    const std::string path = dir.file("eye_distance.exr");
    write_layer_exr(path, layer);
    const Layer back = read_layer_exr(path);
    EXPECT_EQ(back.name, "eye_distance");
    ASSERT_EQ(back.width, 4);
    ASSERT_EQ(back.height, 3);
    for (std::size_t n = 0; n < layer.values.size(); ++n)
        EXPECT_TRUE(same_bits(back.values[n], layer.values[n])) << n;
    EXPECT_TRUE(std::isnan(back.at(0, 0)));
    // A layer is not an RGBA image and the other way round.
    expect_input_error([&] { read_exr(path); }, {"eye_distance.exr", "1 channel;"});
    write_exr(dir.file("rgba.exr"), test_image());
    expect_input_error([&] { read_layer_exr(dir.file("rgba.exr")); }, {"rgba.exr", "4 channels"});
}

TEST(ImageIo, PngIsPremultipliedColourOverBlack) {
    TempDir dir;
    Image image(3, 2);
    const float nan = std::numeric_limits<float>::quiet_NaN();
    image.at(0, 0) = glm::vec4(0.0f, 1.0f, 0.5f, 1.0f);        // 0.5 * 255 = 127.5 rounds to 128
    image.at(1, 0) = glm::vec4(0.2f, 0.4f, 0.05f, 0.2f);       // premultiplied: written as is, 51 102 13
    image.at(2, 0) = glm::vec4(-0.1f, 1.5f, nan, 0.0f);        // clamped; NaN as 0
    image.at(0, 1) = glm::vec4(0.998f, 0.003f, 0.999f, 0.5f);  // 254.49 -> 254, 0.765 -> 1, 254.7 -> 255
    image.at(1, 1) = glm::vec4(1.0f / 255, 2.0f / 255, 254.0f / 255, 0.0f);
    const std::string path = dir.file("image.png");
    write_png(path, image);
    expect_only_files(dir, {"image.png"});
    const Png png = decode_png(path);
    ASSERT_EQ(png.width, 3);
    ASSERT_EQ(png.height, 2);
    ASSERT_EQ(png.channels, 3);  // alpha dropped
    const Bytes expected = {0, 255, 128, 51, 102, 13, 0, 255, 0, 254, 1, 255, 1, 2, 254, 0, 0, 0};
    EXPECT_EQ(png.pixels, expected);
}

TEST(ImageIo, Rgb8Png) {
    TempDir dir;
    Bytes rgb(5 * 4 * 3);
    for (std::size_t n = 0; n < rgb.size(); ++n) rgb[n] = static_cast<unsigned char>(n * 37 % 256);
    write_rgb8_png(dir.file("map.png"), 5, 4, rgb);
    const Png png = decode_png(dir.file("map.png"));
    EXPECT_EQ(png.width, 5);
    EXPECT_EQ(png.height, 4);
    EXPECT_EQ(png.pixels, rgb);
    expect_input_error([&] { write_rgb8_png(dir.file("bad.png"), 5, 5, rgb); },
                       {"bad.png", "60 bytes", "75"});
    expect_only_files(dir, {"map.png"});
}

TEST(ImageIo, FailedWritesLeaveNothing) {
    TempDir dir;
    const std::string missing = dir.file("no_such_dir/image.exr");
    expect_input_error([&] { write_exr(missing, test_image()); }, {"no_such_dir/image.exr"});
    expect_input_error([&] { write_png(dir.file("no_such_dir/image.png"), test_image()); }, {"image.png"});
    expect_input_error([&] { write_layer_exr(dir.file("unnamed.exr"), Layer("", 2, 2)); },
                       {"unnamed.exr", "name"});
    expect_input_error([&] { write_exr(dir.file("empty.exr"), Image()); }, {"empty.exr", "empty"});
    // The target is a directory: the temporary is written, the rename fails, the temporary goes.
    std::filesystem::create_directory(dir.file("taken.exr"));
    std::filesystem::create_directory(dir.file("taken.exr/inside"));
    expect_input_error([&] { write_exr(dir.file("taken.exr"), test_image()); }, {"taken.exr", "directory"});
    expect_only_files(dir, {"taken.exr"});
    expect_input_error([&] { read_exr(dir.file("absent.exr")); }, {"absent.exr", "not found"});
    test::write_bytes(dir.file("junk.exr"), Bytes(100, 42));
    expect_input_error([&] { read_exr(dir.file("junk.exr")); }, {"junk.exr"});
}

}  // namespace
}  // namespace dvr
