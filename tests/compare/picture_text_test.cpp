// Text and colour bars on RGB pictures (compare/picture_text.h): glyphs land where they are anchored
// and nowhere else, text wraps at spaces, the colour bar holds its colormap's colours left to right.
#include "compare/picture_text.h"

#include <gtest/gtest.h>

#include <cmath>

namespace dvr {
namespace {

// The bounding box of the pixels that differ from white; {-1, -1, -1, -1} when none do.
glm::ivec4 inked(const RgbPicture &p) {
    glm::ivec4 box(-1);
    for (int y = 0; y < p.height; ++y)
        for (int x = 0; x < p.width; ++x) {
            const unsigned char *px = &p.rgb[(static_cast<std::size_t>(y) * p.width + x) * 3];
            if (px[0] == 255 && px[1] == 255 && px[2] == 255) continue;
            if (box.x < 0) box = glm::ivec4(x, y, x, y);
            box = glm::ivec4(std::min(box.x, x), std::min(box.y, y), std::max(box.z, x), std::max(box.w, y));
        }
    return box;
}

TEST(PictureText, WidthIsEightPixelsPerCodePoint) {
    EXPECT_EQ(text_width(""), 0);
    EXPECT_EQ(text_width("abc"), 24);
    EXPECT_EQ(text_width("x\u2192y"), 24);  // the arrow is one code point of three bytes
    EXPECT_EQ(text_width("\xff"), 8);       // a malformed byte draws as '?'
}

TEST(PictureText, GlyphsStayInTheirCellsAndFollowTheAnchor) {
    for (TextAnchor anchor : {TextAnchor::start, TextAnchor::middle, TextAnchor::end}) {
        RgbPicture p(100, 40, glm::vec3(1.0f));
        draw_text(p, 50, 25, "Hg", glm::vec3(0.0f), anchor);
        const int left = anchor == TextAnchor::start ? 50 : anchor == TextAnchor::middle ? 42 : 34;
        const glm::ivec4 box = inked(p);
        ASSERT_GE(box.x, 0);
        // Inside the two 8 x 16 cells, whose top is 12 rows above the baseline.
        EXPECT_GE(box.x, left);
        EXPECT_LE(box.z, left + 15);
        EXPECT_GE(box.y, 25 - 12);
        EXPECT_LE(box.w, 25 - 12 + 15);
        // H reaches the cap height, g below the baseline.
        EXPECT_LT(box.y, 25 - 6);
        EXPECT_GT(box.w, 25);
    }
}

TEST(PictureText, TextOffThePictureIsClipped) {
    RgbPicture p(10, 10, glm::vec3(1.0f));
    draw_text(p, -4, 5, "WWWW", glm::vec3(0.0f));
    draw_text(p, 8, 30, "W", glm::vec3(0.0f));  // wholly below
    const glm::ivec4 box = inked(p);
    EXPECT_GE(box.x, 0);
    EXPECT_LE(box.w, 9);
}

TEST(PictureText, WrapsAtSpacesWithinTheWidth) {
    const std::vector<std::string> lines = wrap_text("one two three four", 8 * 10);
    ASSERT_EQ(lines.size(), 2u);
    EXPECT_EQ(lines[0], "one two");
    EXPECT_EQ(lines[1], "three four");
    EXPECT_EQ(wrap_text("unbreakable", 16), std::vector<std::string>{"unbreakable"});
}

TEST(PictureText, TickNumbers) {
    EXPECT_EQ(tick_number(0.0), "0");
    EXPECT_EQ(tick_number(0.5), "0.5");
    EXPECT_EQ(tick_number(0.012345), "0.01235");
    EXPECT_EQ(tick_number(1.5e-05), "1.5e-05");
    EXPECT_EQ(tick_number(256.0), "256");
}

TEST(PictureText, ColourBarRunsFromLowToHigh) {
    RgbPicture p(300, 60, glm::vec3(1.0f));
    draw_colour_bar(p, 20, 20, 256, 10, 0.0, 1.0, Colormap::viridis, "alpha");
    for (int k : {0, 128, 255}) {
        const glm::vec3 expected = colormap_color((k + 0.5) / 256.0, Colormap::viridis);
        const unsigned char *px = &p.rgb[(static_cast<std::size_t>(25) * p.width + 20 + k) * 3];
        for (int c = 0; c < 3; ++c) EXPECT_EQ(px[c], std::lround(255.0f * expected[c])) << k;
    }
    // Label above the bar, numbers below it, all inside the picture.
    const glm::ivec4 box = inked(p);
    EXPECT_GE(box.y, 20 - 16);
    EXPECT_LE(box.w, 20 + 10 + 20);
}

}  // namespace
}  // namespace dvr
