// Extremes on the GL path (docs/reliability.md, "Extremes"): every GL preset on the same extreme
// scenes as tests/software/extremes_test.cpp. No NaN or Inf reaches the image, every channel lies
// in [0, 1], and GL stays within the bound gl/expected_differences.txt states for it against the
// software base with the hardware's rules. Skipped where no GL context can be made.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "core/error.h"
#include "gl/edge_distance.h"
#include "gl/render_gl.h"
#include "gl/texture_slicing.h"
#include "gl_test_support.h"
#include "software/render_software.h"

namespace dvr::gl {
namespace {

using namespace testing;

constexpr Preset kGlPresets[] = {Preset::raycast, Preset::volume_texture, Preset::coherent_projection,
                                 Preset::splatting};

RenderSpec gl_spec(Preset preset, const Volume &volume, const TransferFunction &tf, glm::dvec3 direction,
                   int size = 16) {
    RenderSpec s;
    s.transfer_function = tf;
    s.algorithm = preset_defaults(preset);
    if (preset == Preset::coherent_projection) s.algorithm.polygonalization = Polygonalization::hardware;
    s.volume.data_model = preset_data_model(preset);
    Box box = volume.box(s.volume.data_model);
    glm::dvec3 centre = 0.5 * (box.lower + box.upper);
    double diagonal = glm::length(box.upper - box.lower);
    s.view.projection = Projection::orthographic;
    s.view.target = centre;
    s.view.eye = centre - 2.0 * diagonal * glm::normalize(direction);
    s.view.up = std::abs(glm::normalize(direction).y) > 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
    s.view.width = s.view.height = size;
    s.view.extent = 1.1 * diagonal;
    // Not a divisor of the box's sides (5, 5, 4.8): a sample exactly at a ray's exit along an
    // axis would be a tie that float and double round differently.
    s.algorithm.step = 0.23;
    s.backend.name = BackendName::gl;
    s.view.finalize();
    return s;
}

// GL against the software base with the rules verify uses (top_left for the rasterized presets),
// within the bound of gl/expected_differences.txt: raycast 1e-4; slicing 1e-3 beyond 1/32 pixel
// of every slice polygon edge; coherent projection 0.05; splatting 1e-3.
void expect_within_bounds(const RenderSpec &spec, const Volume &volume, const std::string &what,
                          double float_bound = 0.0) {
    Frame gl = render_gl(spec, volume);
    for (const glm::vec4 &p : gl.image.pixels)
        for (int c = 0; c < 4; ++c)
            ASSERT_TRUE(std::isfinite(p[c]) && p[c] >= 0.0f && p[c] <= 1.0f) << what << " channel " << c << " " << p[c];
    RenderSpec base = spec;
    base.backend.name = BackendName::software;
    const Preset preset = spec.algorithm.preset;
    if (preset == Preset::coherent_projection || preset == Preset::splatting) base.algorithm.fill_rule = FillRule::top_left;
    Frame software = render_software(base, volume);
    double worst = 0.0;
    if (preset == Preset::volume_texture) {
        EdgeBinnedDifference binned = bin_difference_by_edge_distance(
            gl.image, software.image, texture_slicing_edge_distance(spec, volume), {0.0, 1.0 / 32.0, 0.5, 1.0, 2.0, INFINITY});
        worst = binned.max_abs_beyond(1.0 / 32.0);
    } else {
        for (size_t n = 0; n < gl.image.pixels.size(); ++n)
            for (int c = 0; c < 4; ++c)
                worst = std::max(worst, double(std::abs(gl.image.pixels[n][c] - software.image.pixels[n][c])));
    }
    const double bound = std::max(float_bound, preset == Preset::raycast               ? 1e-4
                                               : preset == Preset::coherent_projection ? 0.05
                                                                                       : 1e-3);
    EXPECT_LE(worst, bound) << what;
}

const glm::dvec3 kOblique{0.37, -0.52, 0.77};
const glm::dvec3 kRgb{0.9, 0.6, 0.3};

TEST(GlExtremes, OpacityTinyAndOne) {
    DVR_REQUIRE_SOME_GL_CONTEXT();
    Volume volume = small_volume();
    for (Preset preset : kGlPresets)
        for (double opacity : {1e-8, 1.0}) {
            TransferFunction tf({{0.0, kRgb, opacity}, {1.0, kRgb, opacity}}, 1.0);
            expect_within_bounds(gl_spec(preset, volume, tf, kOblique), volume,
                                 std::string(to_string(preset)) + " opacity " + std::to_string(opacity));
        }
}

TEST(GlExtremes, ScalarRangesTinyAndHuge) {
    DVR_REQUIRE_SOME_GL_CONTEXT();
    for (double a : {1e-30, 1e30}) {
        Volume volume = small_volume();
        for (float &f : volume.values) f = float(a * double(f));
        volume.update_range();
        std::vector<ControlPoint> points = small_transfer_function().points();
        for (ControlPoint &p : points) p.scalar *= a;
        TransferFunction tf(points, small_transfer_function().opacity_unit_length());
        for (Preset preset : kGlPresets)
            expect_within_bounds(gl_spec(preset, volume, tf, kOblique), volume,
                                 std::string(to_string(preset)) + " scale " + std::to_string(a));
    }
}

TEST(GlExtremes, EdgeOnViewsFarEyesAndOnePixel) {
    DVR_REQUIRE_SOME_GL_CONTEXT();
    Volume volume = small_volume();
    for (Preset preset : kGlPresets) {
        for (glm::dvec3 d : {glm::dvec3(0, 0, 1), glm::dvec3(1, 1, 1), glm::dvec3(1, 1e-7, 0), glm::dvec3(0, 1e-7, 1)})
            expect_within_bounds(gl_spec(preset, volume, small_transfer_function(), d), volume,
                                 std::string(to_string(preset)) + " edge-on d " + std::to_string(d.x) + "," +
                                     std::to_string(d.y) + "," + std::to_string(d.z));
        RenderSpec far = gl_spec(preset, volume, small_transfer_function(), kOblique);
        far.view.eye = far.view.target - 1048576.0 * far.view.direction();
        far.view.finalize();
        expect_within_bounds(far, volume, std::string(to_string(preset)) + " eye at 2^20");
        RenderSpec one = gl_spec(preset, volume, small_transfer_function(), kOblique, 1);
        expect_within_bounds(one, volume, std::string(to_string(preset)) + " 1 x 1");
    }
}

TEST(GlExtremes, StepsVolumesLargestImagesAndEarlyTermination) {
    DVR_REQUIRE_SOME_GL_CONTEXT();
    Volume volume = small_volume();
    // Steps of 1e-3 (about 8e3 samples per ray) and of 100: both sides composite in float32, so
    // their roundings may differ by up to n 2^-24 each, 2 n 2^-24 together (n the samples per ray).
    for (Preset preset : {Preset::raycast, Preset::volume_texture})
        for (double step : {1e-3, 100.0}) {
            RenderSpec spec = gl_spec(preset, volume, small_transfer_function(), kOblique);
            spec.algorithm.step = step;
            const double n = 9.0 / step;  // the box diagonal is below 9
            expect_within_bounds(spec, volume, std::string(to_string(preset)) + " step " + std::to_string(step),
                                 2.0 * n * std::ldexp(1.0, -24));
        }
    // One cell (2 x 2 x 2), and the largest width and height a spec accepts.
    Volume cell = small_volume();
    cell.dims = {2, 2, 2};
    cell.values = {0.1f, 0.9f, 0.4f, 0.7f, 0.3f, 0.8f, 0.5f, 0.2f};
    cell.update_range();
    for (Preset preset : kGlPresets) {
        expect_within_bounds(gl_spec(preset, cell, small_transfer_function(), kOblique), cell,
                             std::string(to_string(preset)) + " 2x2x2");
        for (glm::ivec2 size : {glm::ivec2(16384, 1), glm::ivec2(1, 16384)}) {
            RenderSpec spec = gl_spec(preset, volume, small_transfer_function(), kOblique);
            spec.view.width = size.x;
            spec.view.height = size.y;
            // The box across the longer side, so the one row or column crosses it.
            spec.view.extent *= double(size.y) / double(std::max(size.x, size.y));
            spec.view.finalize();
            expect_within_bounds(spec, volume, std::string(to_string(preset)) + " " + std::to_string(size.x) + " x " +
                                                   std::to_string(size.y));
        }
    }
    // Early termination at exactly 1: the ray caster stops only at alpha 1, the same bits as without
    // it; slicing cannot stop a pixel (blending has no exit) and says so.
    for (double opacity : {0.4, 1.0}) {
        TransferFunction tf({{0.0, kRgb, opacity}, {1.0, kRgb, opacity}}, 1.0);
        RenderSpec spec = gl_spec(Preset::raycast, volume, tf, kOblique);
        Frame plain = render_gl(spec, volume);
        spec.algorithm.early_termination = 1.0;
        Frame stopped = render_gl(spec, volume);
        for (size_t n = 0; n < plain.image.pixels.size(); ++n)
            ASSERT_EQ(plain.image.pixels[n], stopped.image.pixels[n]) << "opacity " << opacity;
    }
    RenderSpec slicing = gl_spec(Preset::volume_texture, volume, small_transfer_function(), kOblique);
    slicing.algorithm.early_termination = 1.0;
    EXPECT_THROW(render_gl(slicing, volume), InputError);
}

}  // namespace
}  // namespace dvr::gl
