// The data probe's framed picture (compare/probe_layer_picture.h): the layer's pixels where the
// picture says they are, in their colormap colours; the text found from the layer's name; the few lit
// pixels of a large image marked.
#include "compare/probe_layer_picture.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace dvr {
namespace {

View test_view() {
    View view;
    view.eye = glm::dvec3(0.0, 0.0, -10.0);
    view.target = glm::dvec3(0.0);
    view.up = glm::dvec3(0.0, 1.0, 0.0);
    view.width = view.height = 4;
    view.extent = 4.0;
    view.finalize();
    return view;
}

glm::ivec3 pixel_at(const ProbeLayerPicture &p, int x, int y) {
    const unsigned char *px = &p.rgb[(static_cast<std::size_t>(y) * p.width + x) * 3];
    return glm::ivec3(px[0], px[1], px[2]);
}

glm::ivec3 bytes(const glm::vec3 &c) {
    return glm::ivec3(std::lround(255.0f * c.x), std::lround(255.0f * c.y), std::lround(255.0f * c.z));
}

TEST(ProbeLayerPicture, LayerPixelsAreZoomedBlocksInTheirColours) {
    Layer layer("data_probe0_additive", 4, 4, std::numeric_limits<float>::quiet_NaN());
    layer.at(1, 2) = 0.5f;
    layer.at(3, 0) = 1.0f;
    const ProbeLayerPicture p =
        probe_layer_picture(layer, 0.0, 1.0, Colormap::viridis, test_view(), ProbeLayerText{"t", "additive alpha", ""});
    EXPECT_EQ(p.zoom, 8);  // 512 / 4 would be 128: at most 8
    ASSERT_EQ(p.rgb.size(), std::size_t(p.width) * p.height * 3);
    // Every pixel of the block of (1, 2), and only there, has the colour of 0.5; NaN is black.
    for (int dy = 0; dy < 8; ++dy)
        for (int dx = 0; dx < 8; ++dx) {
            EXPECT_EQ(pixel_at(p, p.image_x + 8 + dx, p.image_y + 16 + dy), bytes(colormap_color(0.5, Colormap::viridis)));
            EXPECT_EQ(pixel_at(p, p.image_x + 24 + dx, p.image_y + dy), bytes(colormap_color(1.0, Colormap::viridis)));
            EXPECT_EQ(pixel_at(p, p.image_x + dx, p.image_y + dy), glm::ivec3(0));
        }
    // Above the image: the title band; the image does not reach the picture's top.
    EXPECT_GT(p.image_y, 12);
}

TEST(ProbeLayerPicture, FewLitPixelsAreFramedAndEnlarged) {
    Layer layer("data_probe0_additive", 256, 256, std::numeric_limits<float>::quiet_NaN());
    layer.at(100, 120) = 0.25f;  // 1 of 65536 pixels, under a thousandth
    const ProbeLayerPicture p = probe_layer_picture(layer, 0.0, 1.0, Colormap::viridis, test_view(),
                                                    ProbeLayerText{"t", "additive alpha", "lights only 1"});
    EXPECT_EQ(p.zoom, 2);
    int red = 0, enlarged = 0;
    const glm::ivec3 lit = bytes(colormap_color(0.25, Colormap::viridis));
    for (int y = 0; y < p.height; ++y)
        for (int x = 0; x < p.width; ++x) {
            const glm::ivec3 c = pixel_at(p, x, y);
            red += c.r > 200 && c.g < 60 && c.b < 60;
            enlarged += c == lit;
        }
    EXPECT_GT(red, 100);  // the frames around the pixel and its inset, and the warning text
    // The pixel itself (2 x 2) and its inset (5 x 5 pixels of room, 16 times: the pixel 16 x 16).
    EXPECT_EQ(enlarged, 4 + 16 * 16);
}

TEST(ProbeLayerPicture, TextFromTheLayerNameAndTheProbes) {
    const nlohmann::json probes = nlohmann::json::parse(R"({"data_probe": [
        {"index": 0, "cell": [1, 2, 3], "pixel_count": 5},
        {"index": 1, "cell": [4, 5, 6], "pixel_count": 0, "warning": "cell (4, 5, 6) lights no pixel"}]})");
    const auto first = data_probe_layer_text("data_probe0_absolute", probes);
    ASSERT_TRUE(first.has_value());
    EXPECT_EQ(first->quantity, "absolute alpha");
    EXPECT_NE(first->title.find("cell (1, 2, 3)"), std::string::npos) << first->title;
    EXPECT_NE(first->title.find("5 pixels lit"), std::string::npos) << first->title;
    EXPECT_EQ(first->warning, "");
    const auto second = data_probe_layer_text("data_probe1_additive_g", probes);
    ASSERT_TRUE(second.has_value());
    EXPECT_EQ(second->quantity, "additive green");
    EXPECT_EQ(second->warning, "cell (4, 5, 6) lights no pixel");
    EXPECT_FALSE(data_probe_layer_text("threshold0_cells", probes).has_value());
    EXPECT_FALSE(data_probe_layer_text("data_probe2_additive", probes).has_value());  // no such probe
}

TEST(ProbeLayerPicture, ViewingDirectionInWords) {
    EXPECT_EQ(viewing_direction_text(test_view()),
              "orthographic view; viewing direction (0, 0, 1) into the page (eye (0, 0, -10), target (0, 0, 0)); "
              "up (0, 1, 0) up");
}

}  // namespace
}  // namespace dvr
