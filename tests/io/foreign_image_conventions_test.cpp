// Other renderers' images: files written here with OpenImageIO in known bytes, read back under every
// convention (alpha, background, transfer curve, row order) against closed forms.
// clang-format off
#include "core/error.h"
#include "io/foreign_image.h"

#include <OpenImageIO/imageio.h>
// clang-format on

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <unistd.h>
#include <functional>
#include <vector>

#include "io/exr_file.h"

namespace dvr {
namespace {

namespace fs = std::filesystem;

class ForeignImageTest : public ::testing::Test {
  protected:
    void SetUp() override {
        dir_ = fs::temp_directory_path() /
               ("dvr_foreign_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + "_" +
                std::to_string(getpid()));
        fs::create_directories(dir_);
    }
    void TearDown() override { fs::remove_all(dir_); }
    std::string file(const std::string &name) const { return (dir_ / name).string(); }
    fs::path dir_;
};

// Writes 8-bit pixels as stored (no premultiplication by OpenImageIO: the unassociated hint).
void write_bytes_image(const std::string &path, int width, int height, int channels,
                       const std::vector<unsigned char> &bytes) {
    OIIO::ImageSpec spec(width, height, channels, OIIO::TypeDesc::UINT8);
    spec.attribute("oiio:UnassociatedAlpha", 1);
    auto out = OIIO::ImageOutput::create(path);
    ASSERT_TRUE(out);
    ASSERT_TRUE(out->open(path, spec));
    ASSERT_TRUE(out->write_image(OIIO::TypeDesc::UINT8, bytes.data()));
    ASSERT_TRUE(out->close());
}

void expect_input_error(const std::function<void()> &f, const std::vector<std::string> &parts) {
    try {
        f();
        ADD_FAILURE() << "no InputError; expected one mentioning " << parts.front();
    } catch (const InputError &e) {
        const std::string message = e.what();
        for (const std::string &part : parts)
            EXPECT_NE(message.find(part), std::string::npos) << message << " lacks " << part;
        EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    }
}

// The decode of a byte: OpenImageIO multiplies by 1/255 in float, within one ulp (6e-8 below 1) of
// b / 255; the comparisons below allow 1.2e-7.
float unit(int b) { return static_cast<float>(b) / 255.0f; }
constexpr float kByteTolerance = 1.2e-7f;
#define EXPECT_BYTE(value, b) EXPECT_NEAR((value), unit(b), kByteTolerance)
void expect_pixel(const glm::vec4 &p, const glm::vec4 &expected) {
    for (int c = 0; c < 4; ++c) EXPECT_NEAR(p[c], expected[c], kByteTolerance) << "channel " << c;
}

TEST_F(ForeignImageTest, PremultipliedExrIsReadBitForBit) {
    Image image(3, 2);
    for (std::size_t n = 0; n < image.pixels.size(); ++n)
        image.pixels[n] = glm::vec4(0.1f * n, 0.05f * n, 0.01f, 0.2f + 0.1f * n);
    write_exr(file("a.exr"), image);
    const ForeignImage read = read_foreign_image(file("a.exr"), {});
    ASSERT_EQ(read.image.width, 3);
    for (std::size_t n = 0; n < image.pixels.size(); ++n) EXPECT_EQ(read.image.pixels[n], image.pixels[n]) << n;
    EXPECT_EQ(read.description["conventions"]["alpha_applied"], "premultiplied");
}

TEST_F(ForeignImageTest, StraightAlphaPngIsPremultipliedUnlessToldOtherwise) {
    write_bytes_image(file("s.png"), 1, 1, 4, {200, 100, 50, 128});
    const ForeignImage file_rule = read_foreign_image(file("s.png"), {});
    EXPECT_TRUE(file_rule.description["file_declares_straight_alpha"].get<bool>());
    // Products of two 8-bit decodes: within a few ulps of the product of b / 255.
    EXPECT_NEAR(file_rule.image.at(0, 0).r, unit(200) * unit(128), 2e-7);
    EXPECT_NEAR(file_rule.image.at(0, 0).b, unit(50) * unit(128), 2e-7);
    EXPECT_BYTE(file_rule.image.at(0, 0).a, 128);
    ForeignImageConventions premultiplied;
    premultiplied.alpha = AlphaConvention::premultiplied;
    EXPECT_BYTE(read_foreign_image(file("s.png"), premultiplied).image.at(0, 0).r, 200);
}

TEST_F(ForeignImageTest, SrgbTransferCurveDecodesColourNotAlpha) {
    write_bytes_image(file("c.png"), 1, 1, 4, {128, 10, 255, 128});
    ForeignImageConventions c;
    c.alpha = AlphaConvention::premultiplied;
    c.transfer = TransferCurve::srgb;
    const glm::vec4 p = read_foreign_image(file("c.png"), c).image.at(0, 0);
    // IEC 61966-2-1 in double; float pow differs by a few ulps.
    EXPECT_NEAR(p.r, std::pow((128.0 / 255.0 + 0.055) / 1.055, 2.4), 1e-6);
    EXPECT_NEAR(p.g, 10.0 / 255.0 / 12.92, 1e-7);  // the linear toe
    EXPECT_NEAR(p.b, 1.0, 1e-6);
    EXPECT_BYTE(p.a, 128);
    c.transfer = TransferCurve::linear;
    EXPECT_BYTE(read_foreign_image(file("c.png"), c).image.at(0, 0).r, 128);
}

TEST_F(ForeignImageTest, BottomRowOrderFlips) {
    write_bytes_image(file("r.png"), 1, 2, 4, {10, 0, 0, 255, 20, 0, 0, 255});
    ForeignImageConventions c;
    EXPECT_BYTE(read_foreign_image(file("r.png"), c).image.at(0, 0).r, 10);
    c.row_order = RowOrder::bottom;
    EXPECT_BYTE(read_foreign_image(file("r.png"), c).image.at(0, 0).r, 20);
    EXPECT_BYTE(read_foreign_image(file("r.png"), c).image.at(0, 1).r, 10);
}

TEST_F(ForeignImageTest, BackgroundMakesAnImageWithoutAlphaUsableAndOpaque) {
    write_bytes_image(file("rgb.png"), 1, 1, 3, {40, 80, 120});
    expect_input_error([&] { read_foreign_image(file("rgb.png"), {}); }, {"rgb.png", "no alpha channel", "--background"});
    ForeignImageConventions c;
    c.background = glm::dvec3(0.0);
    const glm::vec4 p = read_foreign_image(file("rgb.png"), c).image.at(0, 0);
    expect_pixel(p, glm::vec4(unit(40), unit(80), unit(120), 1.0f));
    // Grey fills r, g and b.
    write_bytes_image(file("grey.png"), 1, 1, 1, {51});
    expect_pixel(read_foreign_image(file("grey.png"), c).image.at(0, 0), glm::vec4(unit(51), unit(51), unit(51), 1.0f));
}

TEST_F(ForeignImageTest, CompositeOverIsTheClosedForm) {
    Image image(1, 1);
    image.at(0, 0) = glm::vec4(0.2f, 0.1f, 0.0f, 0.25f);
    const glm::vec4 p = composite_over(image, glm::dvec3(1.0, 0.5, 0.0)).at(0, 0);
    EXPECT_FLOAT_EQ(p.r, 0.2f + 0.75f);
    EXPECT_FLOAT_EQ(p.g, 0.1f + 0.75f * 0.5f);
    EXPECT_FLOAT_EQ(p.b, 0.0f);
    EXPECT_EQ(p.a, 1.0f);
}

TEST_F(ForeignImageTest, BadInput) {
    expect_input_error([&] { read_foreign_image(file("none.png"), {}); }, {"none.png", "file not found"});
    {
        std::ofstream out(file("junk.png"));
        out << "not an image";
    }
    expect_input_error([&] { read_foreign_image(file("junk.png"), {}); }, {"junk.png", "cannot read the image"});
    OIIO::ImageSpec spec(2, 2, 5, OIIO::TypeDesc::FLOAT);
    auto out = OIIO::ImageOutput::create(file("five.exr"));
    std::vector<float> zeros(20, 0.0f);
    ASSERT_TRUE(out->open(file("five.exr"), spec) && out->write_image(OIIO::TypeDesc::FLOAT, zeros.data()) && out->close());
    expect_input_error([&] { read_foreign_image(file("five.exr"), {}); }, {"five.exr", "5 channels", "expected grey"});
    expect_input_error([] { parse_background("1,2", "--background"); }, {"--background", "R,G,B"});
    expect_input_error([] { parse_background("0,0,1.5", "--background"); }, {"--background", "[0, 1]"});
    expect_input_error([] { parse_alpha_convention("associated", "--alpha"); },
                       {"--alpha", "\"associated\"", "file, premultiplied, straight"});
    expect_input_error([] { parse_transfer_curve("gamma", "--transfer"); }, {"--transfer", "linear, srgb"});
    expect_input_error([] { parse_row_order("up", "--row-order"); }, {"--row-order", "top, bottom"});
}

}  // namespace
}  // namespace dvr
