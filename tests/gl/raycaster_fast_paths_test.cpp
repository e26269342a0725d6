// The GL ray caster's fast paths against its exact path on the same spec and context:
// empty-space skipping (backend.empty_space_skipping) and the compiled transfer function give the
// same image bit for bit; early termination (algorithm.early_termination = tau) differs from the
// full composite by at most 1 - tau per channel. Texture slicing's empty-space skipping gives the
// same bits with fewer fragments drawn.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>

#include "gl/context.h"
#include "gl/framebuffer.h"
#include "gl/raycaster.h"
#include "gl/render_gl.h"
#include "gl_test_support.h"

namespace dvr::gl {
namespace {

using namespace testing;

// A 37 x 30 x 41 grid, mostly empty: a background the transfer function makes transparent (about
// 0.05-0.15), a plateau at exactly 0.3 (where the transfer function's zero interval ends, so the
// occupancy test's margins are exercised), and two blobs up to 1 with a ripple. Bricks of 4^3
// cells of every kind: wholly transparent, wholly visible and mixed.
Volume sparse_volume() {
    Volume v;
    v.dims = {37, 30, 41};
    v.spacing = {1.0, 1.25, 0.8};
    v.origin = {-18.0, -18.5, -16.0};
    v.source = "sparse test volume";
    for (int k = 0; k < v.dims.z; ++k)
        for (int j = 0; j < v.dims.y; ++j)
            for (int i = 0; i < v.dims.x; ++i) {
                const glm::dvec3 p = v.grid_point(i, j, k);
                const double a = glm::dot(p - glm::dvec3(-6, -4, -3), p - glm::dvec3(-6, -4, -3)) / 60.0;
                const double b = glm::dot(p - glm::dvec3(8, 7, 6), p - glm::dvec3(8, 7, 6)) / 30.0;
                double f = 0.1 + 0.05 * std::sin(12.9898 * i + 78.233 * j + 37.719 * k);
                f += 0.9 * std::exp(-a) * (1.0 + 0.1 * std::sin(1.7 * i + 0.9 * k)) + 0.8 * std::exp(-b);
                if (i >= 24 && j < 8 && k < 10) f = 0.3;
                v.values.push_back(static_cast<float>(f));
            }
    v.update_range();
    return v;
}

// Opacity 0 up to exactly 0.3, a ramp, a step at 0.7; colours in [0, 1].
TransferFunction sparse_transfer_function() {
    return TransferFunction({{0.0, {0.0, 0.0, 0.0}, 0.0},
                             {0.3, {1.0, 0.5, 0.2}, 0.0},
                             {0.5, {0.9, 0.6, 0.3}, 0.3},
                             {0.7, {0.2, 0.8, 1.0}, 0.5},
                             {0.7, {1.0, 1.0, 0.4}, 0.8},
                             {1.1, {1.0, 1.0, 1.0}, 0.95}},
                            1.0);
}

enum class Look { down_an_axis, oblique, perspective };

RenderSpec sparse_spec(Look look) {
    RenderSpec spec;
    spec.transfer_function = sparse_transfer_function();
    spec.volume.data_model = DataModel::cell;
    spec.view.projection = look == Look::perspective ? Projection::perspective : Projection::orthographic;
    // Down the z axis the ray's x and y components are exactly 0 (an axis the ray never leaves a
    // brick by); the others cross bricks on every axis.
    spec.view.eye = look == Look::down_an_axis ? glm::dvec3(0.3, 0.2, 80.0)
                    : look == Look::oblique    ? glm::dvec3(60.0, 45.0, 70.0)
                                               : glm::dvec3(30.0, -25.0, 40.0);
    spec.view.target = {0.3, 0.2, 0.1};
    spec.view.up = {0.0, 1.0, 0.0};
    if (look == Look::perspective) spec.view.up = {0.0, 0.0, 1.0};
    spec.view.width = 48;
    spec.view.height = 40;
    spec.view.extent = 46.0;
    spec.view.fov_y_degrees = 50.0;
    spec.view.finalize();
    spec.algorithm.preset = Preset::raycast;
    spec.algorithm.sampling = Sampling::regular;
    spec.algorithm.interpolation = Interpolation::data;
    spec.algorithm.sampling_origin = SamplingOrigin::entry;
    spec.algorithm.step = 0.45;
    spec.backend.name = BackendName::gl;
    return spec;
}

// How many pixels differ in any bit (so -0 and 0 differ, as NaNs would).
int differing_pixels(const Image &a, const Image &b) {
    EXPECT_EQ(a.pixels.size(), b.pixels.size());
    int n = 0;
    for (std::size_t i = 0; i < std::min(a.pixels.size(), b.pixels.size()); ++i)
        n += std::memcmp(&a.pixels[i], &b.pixels[i], sizeof(a.pixels[i])) != 0;
    return n;
}

int covered_pixels(const Image &image) {
    int n = 0;
    for (const glm::vec4 &p : image.pixels) n += p.a > 0.05f;
    return n;
}

struct SkipCase {
    Look look;
    Interpolation interpolation;
    SamplingOrigin origin;
    std::string name;
};

class EmptySpaceSkipping : public ::testing::TestWithParam<SkipCase> {};

TEST_P(EmptySpaceSkipping, GivesTheSameBits) {
    DVR_REQUIRE_SOME_GL_CONTEXT();
    const SkipCase &c = GetParam();
    Volume volume = sparse_volume();
    RenderSpec spec = sparse_spec(c.look);
    spec.algorithm.interpolation = c.interpolation;
    spec.algorithm.sampling_origin = c.origin;
    auto context = GlContext::create(GlContextKind::egl, spec.view.width, spec.view.height);
    spec.backend.empty_space_skipping = false;
    Frame every_step = render_gl(spec, volume, *context);
    spec.backend.empty_space_skipping = true;
    Frame skipping = render_gl(spec, volume, *context);
    EXPECT_EQ(differing_pixels(skipping.image, every_step.image), 0);
    // Not vacuous: the scene covers part of the image, and the grid has transparent bricks as
    // well as visible ones (4^3 cells: 9 x 8 x 10 bricks).
    EXPECT_GT(covered_pixels(every_step.image), spec.view.width * spec.view.height / 10);
    ASSERT_TRUE(skipping.backend_info.contains("empty_space_skipping"));
    const auto &info = skipping.backend_info["empty_space_skipping"];
    EXPECT_EQ(info["brick_cells"], 4);
    EXPECT_GT(info["transparent"].get<int>(), 200);
    EXPECT_LT(info["transparent"].get<int>(), 9 * 8 * 10 - 50);
    EXPECT_FALSE(every_step.backend_info.contains("empty_space_skipping"));
}

INSTANTIATE_TEST_SUITE_P(
    Gl, EmptySpaceSkipping,
    ::testing::Values(SkipCase{Look::down_an_axis, Interpolation::data, SamplingOrigin::entry, "axis_data_entry"},
                      SkipCase{Look::down_an_axis, Interpolation::data, SamplingOrigin::eye, "axis_data_eye"},
                      SkipCase{Look::oblique, Interpolation::data, SamplingOrigin::entry, "oblique_data_entry"},
                      SkipCase{Look::oblique, Interpolation::color, SamplingOrigin::eye, "oblique_color_eye"},
                      SkipCase{Look::oblique, Interpolation::data, SamplingOrigin::midpoint, "oblique_data_midpoint"},
                      SkipCase{Look::perspective, Interpolation::data, SamplingOrigin::entry,
                               "perspective_data_entry"},
                      SkipCase{Look::perspective, Interpolation::color, SamplingOrigin::entry,
                               "perspective_color_entry"}),
    [](const auto &info) { return info.param.name; });

// Samples that fall on a brick's boundary plane, where a transparent brick meets grid points
// that are not: the points below plane z = 8 hold 0.9, those from it on exactly 0.3, where the
// transfer function's zero interval ends. A sample on the plane reads 0.3 exactly, or, when the
// texture unit's coordinate rounds below the plane, 0.3 plus a sliver of 0.9: opacity above 0.
// The occupancy test's margins (one layer of points, a relative value margin) count such bricks
// as occupied. (On llvmpipe these coordinates happened to round onto the plane: without the
// margins this test passed too, over 80 origins. It guards the rule on other rasterizers.)
TEST(EmptySpaceSkipping, GivesTheSameBitsAtSharpEdgesOnBrickPlanes) {
    DVR_REQUIRE_SOME_GL_CONTEXT();
    auto context = GlContext::create(GlContextKind::egl, 40, 36);
    int samples_on_planes = 0;
    for (double origin_z : {0.0, -3.7, 1.1, -0.45})
        for (double direction : {-1.0, 1.0}) {
            Volume volume;
            volume.dims = {17, 15, 17};
            volume.spacing = {1.0, 1.0, 1.0};
            volume.origin = {-8.0, -7.0, origin_z};
            volume.source = "sharp edge test volume";
            for (int k = 0; k < volume.dims.z; ++k)
                for (int j = 0; j < volume.dims.y; ++j)
                    for (int i = 0; i < volume.dims.x; ++i)
                        volume.values.push_back((direction < 0 ? k < 8 : k > 8) && (i + j) % 3 != 0 ? 0.9f : 0.3f);
            volume.update_range();
            RenderSpec spec = sparse_spec(Look::down_an_axis);
            spec.view.width = 40;
            spec.view.height = 36;
            spec.view.extent = 20.0;
            // On plane z = 8 (the target), the eye 80 steps away: the samples from the eye lie on it.
            spec.view.target = {0.13, -0.21, origin_z + 8.0};
            spec.view.eye = spec.view.target - glm::dvec3(0.0, 0.0, direction * 40.0);
            spec.view.finalize();
            spec.algorithm.step = 0.5;
            spec.algorithm.sampling_origin = SamplingOrigin::eye;
            spec.backend.empty_space_skipping = false;
            Frame every_step = render_gl(spec, volume, *context);
            spec.backend.empty_space_skipping = true;
            Frame skipping = render_gl(spec, volume, *context);
            EXPECT_EQ(differing_pixels(skipping.image, every_step.image), 0)
                << "origin z " << origin_z << ", looking " << (direction < 0 ? "down" : "up");
            EXPECT_GT(covered_pixels(every_step.image), 40 * 36 / 2);
            ++samples_on_planes;
        }
    EXPECT_EQ(samples_on_planes, 8);
}

TEST(EmptySpaceSkipping, GivesTheSameBitsAcrossVolumeBricks) {
    DVR_REQUIRE_SOME_GL_CONTEXT();
    // A volume split into GL bricks of at most 16 points per axis: each pass skips within its
    // brick's interval with the one occupancy grid of the whole volume.
    Volume volume = sparse_volume();
    RenderSpec spec = sparse_spec(Look::oblique);
    auto context = GlContext::create(GlContextKind::egl, spec.view.width, spec.view.height);
    ScopedGlLimits limits(GlLimits{0, 0, 0, 0, 16});
    spec.backend.empty_space_skipping = false;
    Frame every_step = render_gl(spec, volume, *context);
    spec.backend.empty_space_skipping = true;
    Frame skipping = render_gl(spec, volume, *context);
    EXPECT_GT(skipping.backend_info["bricks"].get<int>(), 8);
    EXPECT_EQ(differing_pixels(skipping.image, every_step.image), 0);
    EXPECT_GT(covered_pixels(every_step.image), spec.view.width * spec.view.height / 10);
}

TEST(EmptySpaceSkipping, GivesTheSameBitsOnOsmesa) {
    DVR_REQUIRE_SOME_GL_CONTEXT();
    Volume volume = sparse_volume();
    RenderSpec spec = sparse_spec(Look::perspective);
    auto context = GlContext::create(GlContextKind::osmesa, spec.view.width, spec.view.height);
    spec.backend.empty_space_skipping = false;
    Frame every_step = render_gl(spec, volume, *context);
    spec.backend.empty_space_skipping = true;
    Frame skipping = render_gl(spec, volume, *context);
    EXPECT_EQ(differing_pixels(skipping.image, every_step.image), 0);
}

// Texture slicing with the occupancy grid: each slice drawn scissored to the pixels whose
// samples may lie in occupied bricks (gl/texture_slicing.h); the same bits, fewer fragments.
struct SliceCase {
    Look look;
    Interpolation interpolation;
    ColorInterpolation color;
    std::string name;
};

class SlicingSkipping : public ::testing::TestWithParam<SliceCase> {};

RenderSpec slicing_spec(Look look) {
    RenderSpec spec = sparse_spec(look);
    spec.algorithm.preset = Preset::volume_texture;
    spec.algorithm.sampling = Sampling::slices;
    spec.algorithm.sampling_origin = SamplingOrigin::eye;
    return spec;
}

void expect_slicing_skipping_exact(const RenderSpec &given, const Volume &volume, GlContext &context,
                                   bool expect_transparent = true) {
    RenderSpec spec = given;
    spec.backend.empty_space_skipping = false;
    Frame every_sample = render_gl(spec, volume, context);
    spec.backend.empty_space_skipping = true;
    Frame skipping = render_gl(spec, volume, context);
    EXPECT_EQ(differing_pixels(skipping.image, every_sample.image), 0);
    // The same triangles, scissored: fewer fragments drawn where bricks are transparent, never more.
    EXPECT_LE(skipping.stats.fragments, every_sample.stats.fragments);
    if (expect_transparent) { EXPECT_LT(skipping.stats.fragments, every_sample.stats.fragments * 9 / 10); }
    EXPECT_GT(covered_pixels(every_sample.image), spec.view.width * spec.view.height / 10);
    ASSERT_TRUE(skipping.backend_info.contains("empty_space_skipping"));
    if (expect_transparent) { EXPECT_GT(skipping.backend_info["empty_space_skipping"]["transparent"].get<int>(), 0); }
    EXPECT_FALSE(every_sample.backend_info.contains("empty_space_skipping"));
}

TEST_P(SlicingSkipping, GivesTheSameBitsWithFewerFragments) {
    DVR_REQUIRE_SOME_GL_CONTEXT();
    const SliceCase &c = GetParam();
    Volume volume = sparse_volume();
    RenderSpec spec = slicing_spec(c.look);
    spec.algorithm.interpolation = c.interpolation;
    spec.algorithm.color_interpolation = c.color;
    auto context = GlContext::create(GlContextKind::egl, spec.view.width, spec.view.height);
    expect_slicing_skipping_exact(spec, volume, *context);
}

INSTANTIATE_TEST_SUITE_P(
    Gl, SlicingSkipping,
    ::testing::Values(
        SliceCase{Look::down_an_axis, Interpolation::color, ColorInterpolation::associated, "axis_associated"},
        SliceCase{Look::oblique, Interpolation::color, ColorInterpolation::associated, "oblique_associated"},
        SliceCase{Look::oblique, Interpolation::color, ColorInterpolation::separate, "oblique_separate"},
        SliceCase{Look::oblique, Interpolation::data, ColorInterpolation::associated, "oblique_data"},
        SliceCase{Look::perspective, Interpolation::color, ColorInterpolation::associated, "perspective_associated"},
        SliceCase{Look::perspective, Interpolation::data, ColorInterpolation::associated, "perspective_data"}),
    [](const auto &info) { return info.param.name; });

TEST(SlicingSkipping, GivesTheSameBitsAcrossVolumeBricksOnTilesAndAtSharpEdgesOnBrickPlanes) {
    DVR_REQUIRE_SOME_GL_CONTEXT();
    {
        Volume volume = sparse_volume();
        RenderSpec spec = slicing_spec(Look::oblique);
        auto context = GlContext::create(GlContextKind::egl, spec.view.width, spec.view.height);
        ScopedGlLimits limits(GlLimits{0, 0, 0, 0, 16});
        SCOPED_TRACE("volume bricks");
        expect_slicing_skipping_exact(spec, volume, *context);
    }
    {
        // Tiles of at most 16 x 16 pixels: the scissor rectangles in each tile's window coordinates.
        Volume volume = sparse_volume();
        RenderSpec spec = slicing_spec(Look::perspective);
        auto context = GlContext::create(GlContextKind::egl, spec.view.width, spec.view.height);
        ScopedGlLimits limits(GlLimits{16, 0, 0, 0, 0});
        SCOPED_TRACE("tiles");
        expect_slicing_skipping_exact(spec, volume, *context);
    }
    // Slices on the planes of the occupancy bricks (z = 8, 4 and 12 from the origin, the eye a
    // whole number of steps away), where a transparent brick meets points that are not.
    auto context = GlContext::create(GlContextKind::egl, 40, 36);
    for (double origin_z : {0.0, -3.7})
        for (double direction : {-1.0, 1.0}) {
            SCOPED_TRACE("origin z " + std::to_string(origin_z) + (direction < 0 ? ", down" : ", up"));
            Volume volume;
            volume.dims = {17, 15, 17};
            volume.spacing = {1.0, 1.0, 1.0};
            volume.origin = {-8.0, -7.0, origin_z};
            volume.source = "sharp edge test volume";
            for (int k = 0; k < volume.dims.z; ++k)
                for (int j = 0; j < volume.dims.y; ++j)
                    for (int i = 0; i < volume.dims.x; ++i)
                        volume.values.push_back((direction < 0 ? k < 8 : k > 8) && (i + j) % 3 != 0 ? 0.9f : 0.3f);
            volume.update_range();
            RenderSpec spec = slicing_spec(Look::down_an_axis);
            spec.view.width = 40;
            spec.view.height = 36;
            spec.view.extent = 20.0;
            spec.view.target = {0.13, -0.21, origin_z + 8.0};
            spec.view.eye = spec.view.target - glm::dvec3(0.0, 0.0, direction * 40.0);
            spec.view.finalize();
            spec.algorithm.step = 0.5;
            spec.algorithm.interpolation = Interpolation::data;
            // 0.3 is where the zero interval ends: the value margin keeps those bricks (the test
            // is that no brick next to the plane is skipped wrongly).
            expect_slicing_skipping_exact(spec, volume, *context, false);
        }
}

TEST(CompiledTransferFunction, GivesTheSameBitsAsTheTextureSearch) {
    DVR_REQUIRE_SOME_GL_CONTEXT();
    // The sparse transfer function (a step, values beyond both ends: the background below 0.3
    // starts at the first point, the blobs reach past 1.1) and the small scene's (a step, opacity
    // unit 1.5), each compiled into the shader and searched in its textures.
    auto context = GlContext::create(GlContextKind::egl, 48, 40);
    for (int scene = 0; scene < 2; ++scene) {
        Volume volume = scene == 0 ? sparse_volume() : testing::small_volume();
        RenderSpec spec = scene == 0 ? sparse_spec(Look::oblique) : testing::small_spec(Preset::raycast, Projection::perspective);
        Frame compiled = render_gl(spec, volume, *context);
        EXPECT_EQ(compiled.backend_info["transfer_function"], "compiled");
        Frame searched;
        {
            ScopedCompiledTransferFunctionLimit none(0);
            searched = render_gl(spec, volume, *context);
        }
        EXPECT_EQ(searched.backend_info["transfer_function"], "textures");
        EXPECT_EQ(differing_pixels(compiled.image, searched.image), 0) << "scene " << scene;
        EXPECT_GT(covered_pixels(compiled.image), spec.view.width * spec.view.height / 10);
    }
}

TEST(EarlyTermination, StaysWithinOneMinusTheThreshold) {
    DVR_REQUIRE_SOME_GL_CONTEXT();
    // Once a ray's opacity reaches tau, what the rest of it would add to a channel is at most
    // (1 - a_acc) times the largest colour value (colours here are in [0, 1]) <= 1 - tau. The
    // composite up to the stop is the same float arithmetic in both, so the bound holds up to
    // float rounding of the remaining sum (1e-6 is 100 times the rounding of ~100 float terms).
    Volume volume = sparse_volume();
    RenderSpec spec = sparse_spec(Look::oblique);
    auto context = GlContext::create(GlContextKind::egl, spec.view.width, spec.view.height);
    Frame full = render_gl(spec, volume, *context);
    for (double tau : {0.5, 0.9, 0.99}) {
        spec.algorithm.early_termination = tau;
        Frame early = render_gl(spec, volume, *context);
        double worst = 0;
        int stopped = 0;
        for (std::size_t i = 0; i < full.image.pixels.size(); ++i) {
            for (int c = 0; c < 4; ++c) {
                const double d = std::abs(double(full.image.pixels[i][c]) - early.image.pixels[i][c]);
                worst = std::max(worst, d);
                EXPECT_LE(d, 1.0 - tau + 1e-6) << "tau " << tau << " pixel " << i << " channel " << c;
            }
            stopped += early.image.pixels[i].a < full.image.pixels[i].a;
        }
        // Rays did stop, and the bound is not loose by orders of magnitude.
        EXPECT_GT(stopped, 20) << "tau " << tau;
        EXPECT_GT(worst, (1.0 - tau) / 20) << "tau " << tau;
    }
}

}  // namespace
}  // namespace dvr::gl
