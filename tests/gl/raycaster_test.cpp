// The GLSL ray caster against the independent CPU evaluation of gl_test_support.h (the same
// sample positions, trilinear, the exact transfer function, in double).
#include <gtest/gtest.h>

#include <iomanip>
#include <sstream>
#include <tuple>

#include "gl/context.h"
#include "gl/render_gl.h"
#include "gl_test_support.h"

namespace dvr::gl {
namespace {

using namespace testing;

// Tolerance 1e-5 per channel: the GPU evaluates in float32 (ray set-up, t_k, trilinear weights
// -- llvmpipe filters R32F/RGBA32F textures with float weights, measured 6e-8 -- and exp2/log2
// for the opacity correction, about 1e-6 relative) against the double oracle; over the at most
// ~40 samples of a ray the largest difference measured is 1.2e-6. A real error (a sample more or
// fewer, a twentieth of a texel of shift, a wrong TF segment) is at least 1e-3 here.
constexpr double kTolerance = 1e-5;

struct Case {
    GlContextKind kind;
    Projection projection;
    Interpolation interpolation;
    ColorInterpolation color_interpolation;
    SamplingOrigin origin;
};
void PrintTo(const Case &c, std::ostream *os) {
    *os << context_kind_name(c.kind) << " " << to_string(c.projection);
}

class RaycasterMatchesCpu : public ::testing::TestWithParam<Case> {};

TEST_P(RaycasterMatchesCpu, PerPixel) {
    DVR_REQUIRE_SOME_GL_CONTEXT();
    const Case &c = GetParam();
    Volume volume = small_volume();
    RenderSpec spec = small_spec(Preset::raycast, c.projection);
    spec.algorithm.interpolation = c.interpolation;
    spec.algorithm.color_interpolation = c.color_interpolation;
    spec.algorithm.sampling_origin = c.origin;
    auto context = GlContext::create(c.kind, spec.view.width, spec.view.height);
    Frame frame = render_gl(spec, volume, *context);
    ASSERT_EQ(frame.image.width, spec.view.width);
    ASSERT_EQ(frame.image.height, spec.view.height);
    double worst = 0;
    int covered = 0;
    for (int y = 0; y < spec.view.height; ++y)
        for (int x = 0; x < spec.view.width; ++x) {
            auto expected = oracle_raycast(spec, volume, x, y);
            double difference = oracle_difference(frame.image.at(x, y), expected);
            worst = std::max(worst, difference);
            EXPECT_LE(difference, kTolerance) << "pixel " << x << ", " << y;
            if (expected.front().a > 0.05) ++covered;
        }
    // The scene covers a good part of the image, so the comparison means something.
    EXPECT_GT(covered, spec.view.width * spec.view.height / 5);
    std::ostringstream worst_text;
    worst_text << std::scientific << std::setprecision(2) << worst;
    RecordProperty("max_difference", worst_text.str());
}

INSTANTIATE_TEST_SUITE_P(
    Gl, RaycasterMatchesCpu,
    ::testing::Values(Case{GlContextKind::egl, Projection::orthographic, Interpolation::data,
                           ColorInterpolation::associated, SamplingOrigin::entry},
                      Case{GlContextKind::osmesa, Projection::orthographic, Interpolation::data,
                           ColorInterpolation::associated, SamplingOrigin::entry},
                      Case{GlContextKind::egl, Projection::perspective, Interpolation::data,
                           ColorInterpolation::associated, SamplingOrigin::entry},
                      Case{GlContextKind::egl, Projection::perspective, Interpolation::color,
                           ColorInterpolation::associated, SamplingOrigin::entry},
                      Case{GlContextKind::egl, Projection::orthographic, Interpolation::color,
                           ColorInterpolation::separate, SamplingOrigin::entry},
                      Case{GlContextKind::egl, Projection::perspective, Interpolation::data,
                           ColorInterpolation::associated, SamplingOrigin::eye},
                      Case{GlContextKind::egl, Projection::orthographic, Interpolation::data,
                           ColorInterpolation::associated, SamplingOrigin::midpoint},
                      Case{GlContextKind::egl, Projection::perspective, Interpolation::color,
                           ColorInterpolation::associated, SamplingOrigin::midpoint}),
    [](const auto &info) {
        const Case &c = info.param;
        return std::string(context_kind_name(c.kind)) + "_" + to_string(c.projection) + "_" +
               (c.interpolation == Interpolation::data                    ? "data"
                : c.color_interpolation == ColorInterpolation::associated ? "associated"
                                                                          : "separate") +
               "_from_" + to_string(c.origin);
    });

TEST(Raycaster, EarlyTerminationOnlyWhenAsked) {
    DVR_REQUIRE_SOME_GL_CONTEXT();
    Volume volume = small_volume();
    RenderSpec spec = small_spec(Preset::raycast, Projection::orthographic);
    auto context = GlContext::create(GlContextKind::egl, spec.view.width, spec.view.height);
    Frame full = render_gl(spec, volume, *context);
    spec.algorithm.early_termination = 0.3;
    Frame early = render_gl(spec, volume, *context);
    int stopped = 0;
    for (int y = 0; y < spec.view.height; ++y)
        for (int x = 0; x < spec.view.width; ++x) {
            EXPECT_LE(oracle_difference(early.image.at(x, y), oracle_raycast(spec, volume, x, y)), kTolerance)
                << "pixel " << x << ", " << y;
            if (early.image.at(x, y).a < full.image.at(x, y).a - 1e-3f) ++stopped;
        }
    EXPECT_GT(stopped, 10);  // termination did change pixels
}

TEST(Raycaster, Rgba8FramebufferQuantizesTheResultOnly) {
    DVR_REQUIRE_SOME_GL_CONTEXT();
    Volume volume = small_volume();
    RenderSpec spec = small_spec(Preset::raycast, Projection::orthographic);
    auto context = GlContext::create(GlContextKind::egl, spec.view.width, spec.view.height);
    Frame exact = render_gl(spec, volume, *context);
    spec.backend.framebuffer = Framebuffer::rgba8;
    Frame quantized = render_gl(spec, volume, *context);
    EXPECT_EQ(quantized.backend_info["framebuffer"], "rgba8");
    // One pass composites in the shader's float registers; only the stored result is rounded to
    // the nearest k/255 (half a step, plus float slack).
    for (std::size_t i = 0; i < exact.image.pixels.size(); ++i)
        for (int c = 0; c < 4; ++c)
            EXPECT_NEAR(quantized.image.pixels[i][c], std::clamp(exact.image.pixels[i][c], 0.0f, 1.0f),
                        0.5 / 255 + 1e-6);
}

}  // namespace
}  // namespace dvr::gl

namespace dvr::gl {
namespace {

using namespace testing;

TEST(Raycaster, SoftpipeMatchesCpuToo) {
    DVR_REQUIRE_SOME_GL_CONTEXT();
    // EGL reads GALLIUM_DRIVER at each initialisation of its (terminated) display, so softpipe
    // can be had in this process; it is Mesa's reference rasterizer (core 3.3, which the shaders
    // target). Both presets against the oracle, the same tolerance as llvmpipe.
    Volume volume = small_volume();
    for (Preset preset : {Preset::raycast, Preset::volume_texture}) {
        RenderSpec spec = small_spec(preset, Projection::perspective, 16, 14);
        spec.backend.gallium_driver = "softpipe";
        Frame frame = render_gl(spec, volume);
        EXPECT_EQ(frame.backend_info["renderer"], "softpipe");
        for (int y = 0; y < spec.view.height; ++y)
            for (int x = 0; x < spec.view.width; ++x) {
                auto expected = preset == Preset::raycast ? oracle_raycast(spec, volume, x, y)
                                                          : oracle_slicing(spec, volume, x, y);
                EXPECT_LE(oracle_difference(frame.image.at(x, y), expected), kTolerance)
                    << to_string(preset) << " pixel " << x << ", " << y;
            }
    }
}

}  // namespace
}  // namespace dvr::gl
