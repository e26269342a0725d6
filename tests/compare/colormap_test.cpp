#include "compare/colormap.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace dvr {
namespace {

std::size_t count_of(const std::string &text, const std::string &what) {
    std::size_t n = 0;
    for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
    return n;
}

TEST(Colormap, ViridisEndsAreMatplotlibsFirstAndLastEntries) {
    Layer layer("m", 4, 1);
    layer.values = {0.0f, 10.0f, std::numeric_limits<float>::quiet_NaN(), -5.0f};
    const std::vector<unsigned char> rgb = colormap_rgb(layer, 0.0, 10.0, Colormap::viridis);
    ASSERT_EQ(rgb.size(), 12u);
    // _viridis_data[0] = (0.267004, 0.004874, 0.329415) -> (68, 1, 84); [255] = (0.993248,
    // 0.906157, 0.143936) -> (253, 231, 37): the well-known 8-bit viridis end points.
    EXPECT_EQ(rgb[0], 68);
    EXPECT_EQ(rgb[1], 1);
    EXPECT_EQ(rgb[2], 84);
    EXPECT_EQ(rgb[3], 253);
    EXPECT_EQ(rgb[4], 231);
    EXPECT_EQ(rgb[5], 37);
    // NaN ("not defined") is black.
    EXPECT_EQ(rgb[6], 0);
    EXPECT_EQ(rgb[7], 0);
    EXPECT_EQ(rgb[8], 0);
    // Below the range clamps to the first colour.
    EXPECT_EQ(rgb[9], 68);
    EXPECT_EQ(rgb[11], 84);
}

TEST(Colormap, ViridisMiddleInterpolatesTheTable) {
    // t = 0.5 lies halfway between entries 127 (0.128729, 0.563265, 0.551229) and
    // 128 (0.127568, 0.566949, 0.550556).
    const glm::vec3 c = colormap_color(0.5, Colormap::viridis);
    EXPECT_NEAR(c.x, 0.5 * (0.128729 + 0.127568), 1e-6);  // float table: 1e-6
    EXPECT_NEAR(c.y, 0.5 * (0.563265 + 0.566949), 1e-6);
    EXPECT_NEAR(c.z, 0.5 * (0.551229 + 0.550556), 1e-6);
}

TEST(Colormap, DivergingIsBlueWhiteRed) {
    Layer layer("d", 3, 1);
    layer.values = {-2.0f, 0.0f, 2.0f};
    const std::vector<unsigned char> rgb = colormap_rgb(layer, -2.0, 2.0, Colormap::diverging);
    EXPECT_EQ(rgb[0], 33);  // #2166ac
    EXPECT_EQ(rgb[1], 102);
    EXPECT_EQ(rgb[2], 172);
    EXPECT_EQ(rgb[3], 255);  // white
    EXPECT_EQ(rgb[4], 255);
    EXPECT_EQ(rgb[5], 255);
    EXPECT_EQ(rgb[6], 178);  // #b2182b
    EXPECT_EQ(rgb[7], 24);
    EXPECT_EQ(rgb[8], 43);
}

TEST(Colormap, EmptyRangeUsesTheMiddle) {
    Layer layer("c", 1, 1, 3.0f);
    const std::vector<unsigned char> rgb = colormap_rgb(layer, 3.0, 3.0, Colormap::diverging);
    EXPECT_EQ(rgb[0], 255);
    EXPECT_EQ(rgb[1], 255);
    EXPECT_EQ(rgb[2], 255);
}

TEST(Colormap, DisplayRanges) {
    Layer layer("d", 4, 1);
    layer.values = {-1.0f, 3.0f, std::numeric_limits<float>::quiet_NaN(), 0.5f};
    ValueRange r = display_range(layer, Colormap::viridis);
    EXPECT_EQ(r.lo, -1.0);
    EXPECT_EQ(r.hi, 3.0);
    r = display_range(layer, Colormap::diverging);
    EXPECT_EQ(r.lo, -3.0);
    EXPECT_EQ(r.hi, 3.0);
    Layer undefined("u", 2, 1, std::numeric_limits<float>::quiet_NaN());
    r = display_range(undefined, Colormap::viridis);
    EXPECT_EQ(r.lo, 0.0);
    EXPECT_EQ(r.hi, 1.0);
}

TEST(Colormap, ColorbarSvgIsOneSvgElementWithEscapedLabel) {
    const std::string svg = colorbar_svg(-0.5, 2.0, Colormap::viridis, "cells <to> a>=0.11 & more");
    EXPECT_EQ(svg.rfind("<svg xmlns=\"http://www.w3.org/2000/svg\"", 0), 0u);
    EXPECT_EQ(count_of(svg, "<svg"), 1u);
    EXPECT_EQ(count_of(svg, "</svg>"), 1u);
    EXPECT_EQ(count_of(svg, "<stop "), 17u);
    EXPECT_NE(svg.find("cells &lt;to&gt; a&gt;=0.11 &amp; more"), std::string::npos);
    EXPECT_EQ(svg.find("<to>"), std::string::npos);
    EXPECT_NE(svg.find(">-0.5<"), std::string::npos);
    EXPECT_NE(svg.find(">2<"), std::string::npos);
    EXPECT_NE(svg.find(">0.75<"), std::string::npos);
    // Two bars with different content get different gradient ids (one page holds many).
    const std::string other = colorbar_svg(0.0, 1.0, Colormap::viridis, "x");
    const auto id_of = [](const std::string &s) {
        const std::size_t at = s.find("linearGradient id=\"") + 19;
        return s.substr(at, s.find('"', at) - at);
    };
    EXPECT_NE(id_of(svg), id_of(other));
}

}  // namespace
}  // namespace dvr
