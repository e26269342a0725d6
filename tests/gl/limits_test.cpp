// GL limits: an image beyond GL_MAX_VIEWPORT_DIMS / GL_MAX_TEXTURE_SIZE is rendered in tiles, a
// volume beyond GL_MAX_3D_TEXTURE_SIZE in bricks (lowered through the ScopedGlLimits test hook);
// the results equal the unrestricted rendering. What cannot be split is a clear InputError.
#include <gtest/gtest.h>

#include <set>

#include "core/error.h"
#include "gl/context.h"
#include "gl/framebuffer.h"
#include "gl/render_gl.h"
#include "gl/volume_textures.h"
#include "gl_test_support.h"

namespace dvr::gl {
namespace {

using namespace testing;

TEST(Tiles, CoverTheImageOnceWithinTheLimits) {
    GlLimits limits{16, 32, 12, 20, 8};  // tiles of at most 12 x 16
    auto tiles = plan_tiles(40, 33, limits);
    ASSERT_EQ(tiles.size(), 4u * 3u);
    std::vector<int> covered(40 * 33, 0);
    for (const Tile &t : tiles) {
        EXPECT_LE(t.width, 12);
        EXPECT_LE(t.height, 16);
        for (int y = t.y0; y < t.y0 + t.height; ++y)
            for (int x = t.x0; x < t.x0 + t.width; ++x) ++covered[y * 40 + x];
    }
    for (int c : covered) EXPECT_EQ(c, 1);
}

TEST(Bricks, ShareBoundaryPointsAndComeInVisibilityOrder) {
    Volume volume = small_volume();  // 6 x 5 x 7 points
    RenderSpec spec = small_spec(Preset::raycast, Projection::orthographic);
    auto bricks = plan_bricks(volume, spec.view, 3);  // 3 points: 2 cells per brick and axis
    // Axis x: 5 cells -> 3 bricks; y: 4 cells -> 2; z: 6 cells -> 3.
    ASSERT_EQ(bricks.size(), 3u * 2u * 3u);
    std::set<std::tuple<int, int, int>> cells;
    for (const Brick &b : bricks) {
        for (int a = 0; a < 3; ++a) {
            EXPECT_LE(b.dims[a], 3);
            EXPECT_GE(b.dims[a], 2);
            EXPECT_EQ(b.box.lower[a], volume.origin[a] + b.first[a] * volume.spacing[a]);
            EXPECT_EQ(b.box.upper[a], volume.origin[a] + (b.first[a] + b.dims[a] - 1) * volume.spacing[a]);
        }
        for (int k = b.first.z; k < b.first.z + b.dims.z - 1; ++k)
            for (int j = b.first.y; j < b.first.y + b.dims.y - 1; ++j)
                for (int i = b.first.x; i < b.first.x + b.dims.x - 1; ++i)
                    EXPECT_TRUE(cells.insert({i, j, k}).second) << "cell in two bricks";
    }
    EXPECT_EQ(cells.size(), 5u * 4u * 6u);  // every cell in exactly one brick
    // d points to -x, -y, -z: a brick comes after every brick with larger indices in front of it.
    glm::dvec3 d = spec.view.direction();
    ASSERT_TRUE(d.x < 0 && d.y < 0 && d.z < 0);
    for (std::size_t a = 0; a < bricks.size(); ++a)
        for (std::size_t b = a + 1; b < bricks.size(); ++b) {
            glm::ivec3 ia = bricks[a].index, ib = bricks[b].index;
            EXPECT_FALSE(ib.x >= ia.x && ib.y >= ia.y && ib.z >= ia.z)
                << "brick " << b << " is in front of " << a;
        }
}

TEST(Bricks, ATooSmallLimitIsAnInputError) {
    Volume volume = small_volume();
    RenderSpec spec = small_spec(Preset::raycast, Projection::orthographic);
    EXPECT_THROW(plan_bricks(volume, spec.view, 1), InputError);
}

// Renders with and without lowered limits; both must agree.
void expect_split_rendering_matches(Preset preset, Projection projection, const GlLimits &lower,
                                    std::size_t tiles, std::size_t bricks, double tolerance) {
    Volume volume = small_volume();
    RenderSpec spec = small_spec(preset, projection, 40, 27);
    auto context = GlContext::create(GlContextKind::egl, 8, 8);
    Frame whole = render_gl(spec, volume, *context);
    EXPECT_EQ(whole.backend_info["tiles"], 1);
    EXPECT_EQ(whole.backend_info["bricks"], 1);
    Frame split;
    {
        ScopedGlLimits limits(lower);
        split = render_gl(spec, volume, *context);
    }
    EXPECT_EQ(split.backend_info["tiles"], tiles);
    EXPECT_EQ(split.backend_info["bricks"], bricks);
    ASSERT_EQ(split.image.width, 40);
    ASSERT_EQ(split.image.height, 27);
    double alpha = 0;
    for (std::size_t i = 0; i < whole.image.pixels.size(); ++i) {
        alpha += whole.image.pixels[i].a;
        for (int c = 0; c < 4; ++c)
            EXPECT_NEAR(split.image.pixels[i][c], whole.image.pixels[i][c], tolerance)
                << "pixel " << i % 40 << ", " << i / 40;
    }
    EXPECT_GT(alpha, 50.0);
}

TEST(Limits, RaycastImageWiderThanTheViewportIsTiled) {
    DVR_REQUIRE_SOME_GL_CONTEXT();
    // Tiles of 16 x 10 (the viewport's limits): 3 x 3 tiles. Each pixel's ray is computed
    // from its screen position alone, so tiling changes no bit.
    expect_split_rendering_matches(Preset::raycast, Projection::perspective, GlLimits{0, 0, 16, 10, 0}, 9, 1,
                                   0.0);
}

TEST(Limits, RaycastVolumeBeyondThe3dLimitIsBricked) {
    DVR_REQUIRE_SOME_GL_CONTEXT();
    // Bricks of 3 points: 3 x 2 x 3 passes, each continuing the previous one's accumulation with
    // its own samples; the sample positions are the same, the texture coordinates are rounded
    // differently (another brick origin): 1e-5.
    expect_split_rendering_matches(Preset::raycast, Projection::orthographic, GlLimits{0, 0, 0, 0, 3}, 1, 18,
                                   1e-5);
}

TEST(Limits, SlicingTiledAndBricked) {
    DVR_REQUIRE_SOME_GL_CONTEXT();
    // Tiles 16 x 16 (3 x 2) and bricks of 4 points (2 x 2 x 2). Each slice polygon splits at brick
    // faces into polygons that share the split edges' vertices exactly, so every pixel is covered
    // once; GL interpolates the world position over other triangles: 1e-5.
    expect_split_rendering_matches(Preset::volume_texture, Projection::perspective, GlLimits{16, 0, 0, 0, 4},
                                   6, 8, 1e-5);
}

TEST(Limits, MoreTransferFunctionPointsThanATextureHoldsIsAnInputError) {
    DVR_REQUIRE_SOME_GL_CONTEXT();
    Volume volume = small_volume();
    RenderSpec spec = small_spec(Preset::raycast, Projection::orthographic);
    auto context = GlContext::create(GlContextKind::egl, 8, 8);
    ScopedGlLimits limits(GlLimits{4, 0, 0, 0, 0});  // the TF has 5 points
    try {
        render_gl(spec, volume, *context);
        FAIL() << "no error";
    } catch (const InputError &e) {
        EXPECT_NE(std::string(e.what()).find("transfer_function.points"), std::string::npos) << e.what();
    }
}

TEST(RenderGl, OtherPresetsAreInputErrors) {
    Volume volume = small_volume();
    RenderSpec spec = small_spec(Preset::shear_warp, Projection::orthographic);
    try {
        render_gl(spec, volume);
        FAIL() << "no error";
    } catch (const InputError &e) {
        EXPECT_NE(std::string(e.what()).find("not shear_warp"), std::string::npos) << e.what();
    } catch (const GlUnavailable &e) {
        GTEST_SKIP() << e.what();
    }
}

}  // namespace
}  // namespace dvr::gl
