// GL coherent projection against the software base with the hardware's fill rule (top_left, 8
// sub-pixel bits) and the triangles GL draws (polygonalization hardware): on a small random volume
// and on a crop of the CT stent, orthographic and perspective. The images agree to float rounding
// away from polygon edges; the pixels that may differ more are those within one pixel of an edge
// (gl/edge_distance.h), and the test asserts that the difference lies there. The vertex records
// GL received (transform feedback) match the software's to 1e-7 relative; RGBA8 stays within the
// rounding bound of its blends.
#include "gl/coherent_projection.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <random>

#include "core/error.h"
#include "core/volume_io.h"
#include "gl/edge_distance.h"
#include "gl/framebuffer.h"
#include "gl/render_gl.h"
#include "gl/vertex_record_check.h"
#include "gl_test_support.h"
#include "software/render_software.h"

namespace dvr::gl {
namespace {

using namespace testing;

// A 7 x 6 x 5 grid of uniform random values in [0, 1) (fixed seed; the mapping from the
// generator's integers is written out so every standard library gives the same volume), unequal
// spacing, off-centre origin.
Volume random_volume() {
    Volume v;
    v.dims = {7, 6, 5};
    v.spacing = {1.0, 0.9, 1.2};
    v.origin = {-3.0, -2.2, -2.5};
    v.source = "random test volume";
    std::mt19937 generator(20240611u);
    for (int n = 0; n < v.dims.x * v.dims.y * v.dims.z; ++n)
        v.values.push_back(float(double(generator() >> 8) / 16777216.0));
    v.update_range();
    return v;
}

// A 14^3 crop of the CT stent around the stent wires (values 0..2000).
Volume stent_crop() {
    VolumeSpec vs;
    vs.path = std::string(DVR_TEST_DATA_DIR) + "/ct_stent.nrrd";
    Volume full = load_volume(vs);
    Volume v;
    v.dims = {14, 14, 14};
    v.spacing = full.spacing;
    v.origin = {0.0, 0.0, 0.0};
    v.source = "ct_stent.nrrd crop [64, 78) x [62, 76) x [202, 216)";
    for (int k = 0; k < 14; ++k)
        for (int j = 0; j < 14; ++j)
            for (int i = 0; i < 14; ++i) v.values.push_back(full.at(64 + i, 62 + j, 202 + k));
    v.update_range();
    return v;
}

TransferFunction stent_transfer_function() {
    return TransferFunction({{0, {0.0, 0.0, 0.0}, 0.0},
                             {300, {0.9, 0.5, 0.3}, 0.0},
                             {800, {0.9, 0.6, 0.4}, 0.05},
                             {1400, {1.0, 1.0, 0.9}, 0.4},
                             {2000, {1.0, 1.0, 1.0}, 0.9}},
                            1.0);
}

RenderSpec coherent_spec(const Volume &volume, const TransferFunction &tf, Projection projection, int width,
                         int height) {
    RenderSpec spec;
    spec.transfer_function = tf;
    spec.volume.data_model = DataModel::cell;
    spec.algorithm = preset_defaults(Preset::coherent_projection);
    spec.algorithm.polygonalization = Polygonalization::hardware;
    spec.algorithm.fill_rule = FillRule::top_left;
    spec.metrics.vertex_records = true;
    Box box = volume.box(DataModel::cell);
    glm::dvec3 centre = 0.5 * (box.lower + box.upper);
    double size = glm::length(box.upper - box.lower);
    spec.view.projection = projection;
    spec.view.target = centre + glm::dvec3(0.1, -0.07, 0.03) * size;
    spec.view.eye = spec.view.target + glm::dvec3(0.55, 0.4, 0.75) * (1.6 * size);
    spec.view.up = {0.0, 1.0, 0.2};
    spec.view.width = width;
    spec.view.height = height;
    spec.view.extent = 1.1 * size;
    spec.view.fov_y_degrees = 38.0;
    spec.backend.name = BackendName::gl;
    resolve_with_volume(spec, volume);
    return spec;
}

struct Renderings {
    Frame gl, software;
    Layer distance;
    EdgeBinnedDifference binned;
};

// GL (the spec as given) and the software base with the hardware's rasterization rules.
Renderings render_both(const RenderSpec &spec, const Volume &volume) {
    Renderings r;
    r.gl = render_gl(spec, volume);
    RenderSpec base = spec;
    base.backend.name = BackendName::software;
    base.algorithm.fill_rule = FillRule::top_left;
    base.algorithm.polygonalization = Polygonalization::hardware;
    r.software = render_software(base, volume, nullptr, 1);
    r.distance = coherent_projection_edge_distance(spec, volume, Polygonalization::hardware);
    r.binned = bin_difference_by_edge_distance(r.gl.image, r.software.image, r.distance);
    return r;
}

double max_difference(const Image &a, const Image &b) {
    double m = 0.0;
    for (std::size_t p = 0; p < a.pixels.size(); ++p)
        for (int c = 0; c < 4; ++c) m = std::max(m, double(std::abs(a.pixels[p][c] - b.pixels[p][c])));
    return m;
}

// Pixels that one image covers (alpha > 0) and the other does not.
int coverage_differences(const Image &a, const Image &b) {
    int n = 0;
    for (std::size_t p = 0; p < a.pixels.size(); ++p) n += (a.pixels[p].a > 0.0f) != (b.pixels[p].a > 0.0f);
    return n;
}

// What the two renderings may differ by, and where (measured figures in docs/gl.md):
// - Pixels at least one pixel from every triangle edge differ only by the attribute set-up:
//   llvmpipe interpolates from the unsnapped float vertex positions, the software base from the
//   positions snapped to 1/256 pixel, so the colour plane tilts by up to 1/512 pixel times its
//   gradient (largest on thin triangles at silhouettes). Measured at most 1.8e-4; tolerance 5e-4.
// - Nearer an edge, sliver triangles (steep gradients) add llvmpipe's float evaluation of the
//   plane equation from the window origin. Measured at most 7.7e-3 (CT crop, perspective);
//   tolerance 0.02 for the whole image.
// - At least 90% of the total absolute difference lies within one pixel of an edge (measured
//   96% to 99.998%).
constexpr double kAwayFromEdges = 5e-4;
constexpr double kAnywhere = 0.02;
constexpr double kShareWithinOnePixel = 0.9;

void expect_hardware_agreement(const Renderings &r, const std::string &what) {
    SCOPED_TRACE(what + ": " + r.binned.to_json().dump());
    EXPECT_GT(r.gl.stats.fragments, 1000);
    EXPECT_GT(r.binned.total_abs, 0.0);  // not trivially equal: both drew something
    EXPECT_LE(r.binned.max_abs_beyond(1.0), kAwayFromEdges);
    EXPECT_LE(r.binned.max_abs(), kAnywhere);
    EXPECT_GE(r.binned.share_within_1px(), kShareWithinOnePixel);
    // Both rasterizers snap to 8 sub-pixel bits with the top-left rule: they cover the same pixels.
    EXPECT_EQ(coverage_differences(r.gl.image, r.software.image), 0);
    // What GL received is the software's vertex data rounded to float (6e-8 relative at most).
    const VertexRecordComparison records =
        compare_vertex_records(r.gl.vertex_records, r.software.vertex_records);
    EXPECT_TRUE(records.passed()) << records.to_json().dump();
    EXPECT_EQ(records.gl_records, records.software_records);
    EXPECT_GT(records.matched, 1000);
    EXPECT_GT(records.max_relative(), 0.0);  // float32 rounding shows: the records are GL's own
}

TEST(GlCoherentProjection, MatchesTheHardwareRulesOfTheSoftwareBaseOnARandomVolume) {
    DVR_REQUIRE_SOME_GL_CONTEXT();
    Volume volume = random_volume();
    for (Projection projection : {Projection::orthographic, Projection::perspective}) {
        RenderSpec spec = coherent_spec(volume, small_transfer_function(), projection, 96, 80);
        expect_hardware_agreement(render_both(spec, volume), to_string(projection));
    }
}

TEST(GlCoherentProjection, MatchesTheHardwareRulesOfTheSoftwareBaseOnACtCrop) {
    DVR_REQUIRE_SOME_GL_CONTEXT();
    Volume volume = stent_crop();
    for (Projection projection : {Projection::orthographic, Projection::perspective}) {
        RenderSpec spec = coherent_spec(volume, stent_transfer_function(), projection, 128, 128);
        expect_hardware_agreement(render_both(spec, volume), to_string(projection));
    }
}

TEST(GlCoherentProjection, QuadIsDrawnAsTheHardwareFanAndOtherPoliciesAsGiven) {
    DVR_REQUIRE_SOME_GL_CONTEXT();
    Volume volume = random_volume();
    RenderSpec spec = coherent_spec(volume, small_transfer_function(), Projection::orthographic, 64, 64);
    spec.metrics.vertex_records = false;
    Frame hardware = render_gl(spec, volume);
    spec.algorithm.polygonalization = Polygonalization::quad;
    Frame quad = render_gl(spec, volume);
    EXPECT_EQ(quad.backend_info["polygonalization_drawn"], "hardware");
    EXPECT_EQ(max_difference(quad.image, hardware.image), 0.0);  // the same triangles in the same order
    spec.algorithm.polygonalization = Polygonalization::tri_diag_13;
    Frame diag_13 = render_gl(spec, volume);
    EXPECT_EQ(diag_13.backend_info["polygonalization_drawn"], "tri_diag_13");
    EXPECT_GT(max_difference(diag_13.image, hardware.image), 1e-3);  // other diagonals, other shading
    // The software's tri_diag_13 is what GL drew: the difference is the boundary's again.
    RenderSpec base = spec;
    base.backend.name = BackendName::software;
    Frame software = render_software(base, volume, nullptr, 1);
    Layer distance = coherent_projection_edge_distance(spec, volume, Polygonalization::tri_diag_13);
    EdgeBinnedDifference binned = bin_difference_by_edge_distance(diag_13.image, software.image, distance);
    EXPECT_LE(binned.max_abs_beyond(1.0), kAwayFromEdges) << binned.to_json().dump();
}

// Counts, per pixel, the steps the software composites and their summed alpha.
class StepCounter : public CompositeObserver {
  public:
    StepCounter(int width, int height)
        : width_(width), steps_(std::size_t(width) * height), alpha_(steps_.size()) {}
    void on_step(const CompositeEvent &e) override {
        std::size_t p = std::size_t(e.y) * width_ + e.x;
        ++steps_[p];
        alpha_[p] += e.absolute.a;
    }
    bool needs_cells_entered() const override { return false; }
    int steps(std::size_t p) const { return steps_[p]; }
    double alpha(std::size_t p) const { return alpha_[p]; }

  private:
    int width_;
    std::vector<int> steps_;
    std::vector<double> alpha_;
};

TEST(GlCoherentProjection, Rgba8StaysWithinTheRoundingBoundOfItsBlends) {
    DVR_REQUIRE_SOME_GL_CONTEXT();
    Volume volume = stent_crop();
    RenderSpec spec = coherent_spec(volume, stent_transfer_function(), Projection::orthographic, 96, 96);
    spec.metrics.vertex_records = false;
    Frame full = render_gl(spec, volume);
    spec.backend.framebuffer = Framebuffer::rgba8;
    Frame rgba8 = render_gl(spec, volume);
    RenderSpec base = spec;
    base.backend.name = BackendName::software;
    StepCounter counter(spec.view.width, spec.view.height);
    render_software(base, volume, &counter, 1);
    // Bound: each RGBA8 blend rounds the fragment (1/510) and the result (1/510), and llvmpipe's
    // 8-bit product may be one step off (1/255): at most 2/255 new error per blend. An error e in
    // the stored alpha changes later colour terms (1 - a) C_i by e C_i <= e a_i, so after k blends
    // |error| <= (2/255) k (1 + sum a_i). Two steps are added for edge pixels, where GL and the
    // software base may count one fragment more or less.
    double largest = 0.0;
    int checked = 0;
    for (std::size_t p = 0; p < full.image.pixels.size(); ++p) {
        double bound = 2.0 / 255.0 * (counter.steps(p) + 2) * (1.0 + counter.alpha(p));
        for (int c = 0; c < 4; ++c) {
            double e = std::abs(double(rgba8.image.pixels[p][c]) - double(full.image.pixels[p][c]));
            largest = std::max(largest, e);
            EXPECT_LE(e, bound) << "pixel " << p << " channel " << c;
        }
        checked += counter.steps(p) > 0;
    }
    EXPECT_GT(checked, 1000);
    EXPECT_GT(largest, 0.5 / 255.0);  // RGBA8 does round
}

TEST(GlCoherentProjection, TilesChangeOnlyTheFloatRoundingOfTheSetUp) {
    DVR_REQUIRE_SOME_GL_CONTEXT();
    Volume volume = random_volume();
    RenderSpec spec = coherent_spec(volume, small_transfer_function(), Projection::perspective, 80, 64);
    Frame whole = render_gl(spec, volume);
    Frame tiled;
    {
        GlLimits lower;
        lower.max_texture_size = 32;
        lower.max_3d_texture_size = 0;
        ScopedGlLimits scoped(lower);
        tiled = render_gl(spec, volume);
    }
    EXPECT_EQ(tiled.backend_info["tiles"], 6);  // 3 x 2 tiles of at most 32 x 32
    Layer distance = coherent_projection_edge_distance(spec, volume, Polygonalization::hardware);
    EdgeBinnedDifference binned = bin_difference_by_edge_distance(tiled.image, whole.image, distance);
    // Another tile origin changes the float NDC of every vertex (about 1e-6 pixels) and llvmpipe's
    // plane equations: 1e-5 away from edges (as for texture slicing), kAnywhere near slivers.
    EXPECT_LE(binned.max_abs_beyond(0.5), 1e-5) << binned.to_json().dump();
    EXPECT_LE(binned.max_abs(), kAnywhere) << binned.to_json().dump();
    EXPECT_EQ(coverage_differences(tiled.image, whole.image), 0);
    // The records are captured on the first tile: the same as without tiles.
    ASSERT_EQ(tiled.vertex_records.size(), whole.vertex_records.size());
    EXPECT_TRUE(compare_vertex_records(tiled.vertex_records, whole.vertex_records, 0.0).passed());
}

TEST(GlCoherentProjection, EglAndOsmesaGiveTheSameBits) {
    DVR_REQUIRE_SOME_GL_CONTEXT();
    Volume volume = random_volume();
    RenderSpec spec = coherent_spec(volume, small_transfer_function(), Projection::perspective, 64, 48);
    spec.metrics.vertex_records = false;
    Frame egl, osmesa;
    try {
        spec.backend.context = ::dvr::GlContext::egl;
        egl = render_gl(spec, volume);
        spec.backend.context = ::dvr::GlContext::osmesa;
        osmesa = render_gl(spec, volume);
    } catch (const GlUnavailable &e) {
        GTEST_SKIP() << e.what();
    }
    EXPECT_EQ(max_difference(egl.image, osmesa.image), 0.0);
}

TEST(GlCoherentProjection, RejectsWhatBlendingCannotDo) {
    DVR_REQUIRE_SOME_GL_CONTEXT();
    Volume volume = random_volume();
    RenderSpec spec = coherent_spec(volume, small_transfer_function(), Projection::orthographic, 16, 16);
    spec.algorithm.early_termination = 0.99;
    EXPECT_THROW(render_gl(spec, volume), InputError);
    spec.algorithm.early_termination.reset();
    spec.algorithm.sampling = Sampling::regular;
    EXPECT_THROW(render_gl(spec, volume), InputError);
}

}  // namespace
}  // namespace dvr::gl
