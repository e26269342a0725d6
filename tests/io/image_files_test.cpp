// Image files: EXR round trips bit for bit (NaN and Inf included), PNG bytes checked with an
// independent decoder (zlib + the PNG filters), writes that fail leave nothing behind, and images of
// other formats read through OpenImageIO (loaded on first use) give the values written.
#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfOutputFile.h>
#include <Imath/half.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <functional>
#include <limits>

#include "core/error.h"
#include "io/exr_file.h"
#include "io/foreign_image.h"
#include "io/png_file.h"
#include "io_test_util.h"
#include "png_decoder.h"

namespace dvr {
namespace {

using test::Bytes;
using test::TempDir;

test::DecodedPng decode_png(const std::string &path) { return test::decode_png(test::read_bytes(path)); }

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
    const test::DecodedPng png = decode_png(path);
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
    const test::DecodedPng png = decode_png(dir.file("map.png"));
    EXPECT_EQ(png.width, 5);
    EXPECT_EQ(png.height, 4);
    EXPECT_EQ(png.pixels, rgb);
    // A wrong byte count is the caller's fault, not the user's: std::logic_error, not InputError.
    try {
        write_rgb8_png(dir.file("bad.png"), 5, 5, rgb);
        ADD_FAILURE() << "no error";
    } catch (const std::logic_error &e) {
        for (const char *part : {"bad.png", "60 bytes", "75"})
            EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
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

// Writes an EXR with the named channels (half or float), each pixel's channel c = value(x, y, c).
void write_test_exr(const std::string &path, int width, int height, const std::vector<std::string> &names,
                    Imf::PixelType type) {
    Imf::Header header(width, height);
    std::vector<std::vector<float>> planes(names.size(), std::vector<float>(width * height));
    std::vector<std::vector<half>> halves(names.size(), std::vector<half>(width * height));
    Imf::FrameBuffer frame_buffer;
    for (std::size_t c = 0; c < names.size(); ++c) {
        for (int n = 0; n < width * height; ++n) {
            planes[c][n] = 0.25f * static_cast<float>(c) + 0.5f * static_cast<float>(n);
            halves[c][n] = half(planes[c][n]);  // quarters of small integers: exact in half
        }
        header.channels().insert(names[c], Imf::Channel(type));
        char *base = type == Imf::HALF ? reinterpret_cast<char *>(halves[c].data())
                                       : reinterpret_cast<char *>(planes[c].data());
        const std::size_t size = type == Imf::HALF ? sizeof(half) : sizeof(float);
        frame_buffer.insert(names[c], Imf::Slice(type, base, size, size * width));
    }
    Imf::OutputFile file(path.c_str(), header);
    file.setFrameBuffer(frame_buffer);
    file.writePixels(height);
}

TEST(ImageIo, ReadsHalfRgbaByChannelName) {
    TempDir dir;
    // Stored in the file's own (alphabetical) order A, B, G, R; read back as R, G, B, A.
    write_test_exr(dir.file("half.exr"), 3, 2, {"A", "B", "G", "R"}, Imf::HALF);
    const Image image = read_exr(dir.file("half.exr"));
    ASSERT_EQ(image.width, 3);
    ASSERT_EQ(image.height, 2);
    for (int n = 0; n < 6; ++n) {
        const float base = 0.5f * static_cast<float>(n);
        EXPECT_EQ(image.pixels[n], glm::vec4(base + 0.75f, base + 0.5f, base + 0.25f, base)) << n;
    }
    write_test_exr(dir.file("xyzw.exr"), 2, 2, {"X", "Y", "Z", "W"}, Imf::FLOAT);
    expect_input_error([&] { read_exr(dir.file("xyzw.exr")); }, {"xyzw.exr", "R, G, B and A"});
}

TEST(ImageIo, PngInMemoryIsTheFile) {
    TempDir dir;
    const Image image = test_image();
    write_png(dir.file("image.png"), image);
    const std::vector<unsigned char> rgb = rgb8_from_image(image);
    EXPECT_EQ(test::read_bytes(dir.file("image.png")), encode_png_rgb8(image.width, image.height, rgb));
    EXPECT_EQ(decode_png(dir.file("image.png")).pixels, rgb);
}

// The foreign-image reader is OpenImageIO, an implementation independent of the writers: our PNG
// reads back as byte / 255 with alpha 1, our EXR bit for bit (NaN and Inf included).
TEST(ForeignImage, ReadsTheProjectsOwnFilesThroughOpenImageIo) {
    TempDir dir;
    const Image image = test_image();
    write_png(dir.file("image.png"), image);
    ForeignImageConventions over_black;  // our PNG is the colour over black, without alpha
    over_black.background = glm::dvec3(0.0);
    const Image png = read_foreign_image(dir.file("image.png"), over_black).image;
    ASSERT_EQ(png.width, image.width);
    ASSERT_EQ(png.height, image.height);
    const std::vector<unsigned char> rgb = rgb8_from_image(image);
    for (std::size_t n = 0; n < png.pixels.size(); ++n) {
        for (int c = 0; c < 3; ++c)  // 8-bit to float: exact to float rounding of byte / 255
            EXPECT_NEAR(png.pixels[n][c], rgb[3 * n + c] / 255.0f, 1e-7f) << n << " channel " << c;
        EXPECT_EQ(png.pixels[n][3], 1.0f);
    }
    write_exr(dir.file("image.exr"), image);
    const Image exr = read_foreign_image(dir.file("image.exr"), {}).image;
    ASSERT_EQ(exr.width, image.width);
    for (std::size_t n = 0; n < exr.pixels.size(); ++n)
        for (int c = 0; c < 4; ++c) EXPECT_TRUE(same_bits(exr.pixels[n][c], image.pixels[n][c])) << n;
    expect_input_error([&] { read_foreign_image(dir.file("absent.tif"), {}); }, {"absent.tif", "not found"});
    test::write_bytes(dir.file("junk.tif"), Bytes(100, 42));
    expect_input_error([&] { read_foreign_image(dir.file("junk.tif"), {}); }, {"junk.tif", "cannot read"});
}

}  // namespace
}  // namespace dvr
