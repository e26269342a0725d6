// Texture slicing: the slice polygons' geometry, and the rendered image against the independent
// CPU evaluation of gl_test_support.h (one sample per plane crossing, "under" blending).
#include "gl/texture_slicing.h"

#include <gtest/gtest.h>

#include <iomanip>
#include <sstream>

#include "gl/context.h"
#include "gl/edge_distance.h"
#include "gl/render_gl.h"
#include "gl_test_support.h"
#include "software/render_software.h"

namespace dvr::gl {
namespace {

using namespace testing;

// Tolerance 1e-5 per channel, as for the ray caster (float32 on the GPU; here the sample
// position comes from GL's perspective-correct interpolation of the vertices' world positions,
// about 1e-6 world units off; blending in RGBA32F is float arithmetic). Largest measured: 7.3e-7.
constexpr double kTolerance = 1e-5;

TEST(SlicePolygons, LieOnTheirPlanesInsideTheBoxInOrder) {
    Volume volume = small_volume();
    for (Projection projection : {Projection::orthographic, Projection::perspective}) {
        RenderSpec spec = small_spec(Preset::volume_texture, projection);
        const View &view = spec.view;
        Box box = volume.box(DataModel::cell);
        auto polygons = slice_polygons(view, box, spec.algorithm.step);
        ASSERT_GT(polygons.size(), 20u);
        double previous = -1e300;
        for (const SlicePolygon &polygon : polygons) {
            EXPECT_GT(polygon.depth, previous);  // front to back
            previous = polygon.depth;
            EXPECT_DOUBLE_EQ(polygon.depth, polygon.k * spec.algorithm.step);
            ASSERT_GE(polygon.vertices.size(), 3u);
            ASSERT_LE(polygon.vertices.size(), 6u);  // a plane cuts a box in at most a hexagon
            for (const glm::dvec3 &v : polygon.vertices) {
                EXPECT_NEAR(glm::dot(v - view.eye, view.direction()), polygon.depth, 1e-12 * 100);
                for (int a = 0; a < 3; ++a) {
                    EXPECT_GE(v[a], box.lower[a] - 1e-12);
                    EXPECT_LE(v[a], box.upper[a] + 1e-12);
                }
            }
            // Convex and cyclic: every turn is counter-clockwise in the image plane's (r, u) frame,
            // whose normal r x u is -d.
            std::size_t n = polygon.vertices.size();
            for (std::size_t i = 0; i < n; ++i) {
                glm::dvec3 a = polygon.vertices[i], b = polygon.vertices[(i + 1) % n],
                           c = polygon.vertices[(i + 2) % n];
                EXPECT_LT(glm::dot(glm::cross(b - a, c - b), view.direction()), 0.0);
            }
        }
        // Every plane between the box's nearest and farthest corner is there.
        double near = 1e300, far = -1e300;
        for (int c = 0; c < 8; ++c) {
            glm::dvec3 p(c & 1 ? box.upper.x : box.lower.x, c & 2 ? box.upper.y : box.lower.y,
                         c & 4 ? box.upper.z : box.lower.z);
            near = std::min(near, glm::dot(p - view.eye, view.direction()));
            far = std::max(far, glm::dot(p - view.eye, view.direction()));
        }
        EXPECT_EQ(polygons.front().k, static_cast<long long>(std::ceil(near / spec.algorithm.step)));
        EXPECT_EQ(polygons.back().k, static_cast<long long>(std::ceil(far / spec.algorithm.step)) - 1);
    }
}

TEST(SlicePolygons, APlaneOnAFaceIsTheFaceAndTheBackFaceIsNotSampled) {
    // Looking down -z at a unit box whose faces lie at depths 4 and 5, step 0.5: planes 8, 9 (the
    // front face itself and the middle); plane 10 would be the back face, where t = t_exit.
    RenderSpec spec = small_spec(Preset::volume_texture, Projection::orthographic);
    spec.view.eye = {0.5, 0.5, 5.0};
    spec.view.target = {0.5, 0.5, 0.0};
    spec.view.finalize();
    Box box{{0.0, 0.0, -0.0}, {1.0, 1.0, 1.0}};
    auto polygons = slice_polygons(spec.view, box, 0.5);
    ASSERT_EQ(polygons.size(), 2u);
    EXPECT_EQ(polygons[0].k, 8);
    EXPECT_EQ(polygons[1].k, 9);
    EXPECT_EQ(polygons[0].vertices.size(), 4u);
    for (const glm::dvec3 &v : polygons[0].vertices) EXPECT_EQ(v.z, 1.0);
}

struct Case {
    GlContextKind kind;
    Projection projection;
    Interpolation interpolation;
    OpacityCorrection correction;
};
void PrintTo(const Case &c, std::ostream *os) {
    *os << context_kind_name(c.kind) << " " << to_string(c.projection);
}

class SlicingMatchesCpu : public ::testing::TestWithParam<Case> {};

TEST_P(SlicingMatchesCpu, PerPixel) {
    DVR_REQUIRE_SOME_GL_CONTEXT();
    const Case &c = GetParam();
    Volume volume = small_volume();
    RenderSpec spec = small_spec(Preset::volume_texture, c.projection);
    spec.algorithm.interpolation = c.interpolation;
    spec.algorithm.opacity_correction = c.correction;
    auto context = GlContext::create(c.kind, spec.view.width, spec.view.height);
    Frame frame = render_gl(spec, volume, *context);
    int covered = 0, ambiguous = 0;
    double worst = 0;
    for (int y = 0; y < spec.view.height; ++y)
        for (int x = 0; x < spec.view.width; ++x) {
            auto expected = oracle_slicing(spec, volume, x, y);
            double difference = oracle_difference(frame.image.at(x, y), expected);
            worst = std::max(worst, difference);
            EXPECT_LE(difference, kTolerance) << "pixel " << x << ", " << y;
            if (expected.front().a > 0.05) ++covered;
            if (expected.size() > 1) ++ambiguous;
        }
    std::ostringstream worst_text;
    worst_text << std::scientific << std::setprecision(2) << worst;
    RecordProperty("max_difference", worst_text.str());
    RecordProperty("pixels_with_optional_samples", ambiguous);
    EXPECT_GT(covered, spec.view.width * spec.view.height / 5);
    EXPECT_GT(frame.stats.fragments, covered);  // several slices per covered pixel
}

INSTANTIATE_TEST_SUITE_P(Gl, SlicingMatchesCpu,
                         ::testing::Values(Case{GlContextKind::egl, Projection::orthographic,
                                                Interpolation::color, OpacityCorrection::per_ray},
                                           Case{GlContextKind::osmesa, Projection::orthographic,
                                                Interpolation::data, OpacityCorrection::per_ray},
                                           Case{GlContextKind::egl, Projection::perspective,
                                                Interpolation::color, OpacityCorrection::per_ray},
                                           Case{GlContextKind::egl, Projection::perspective,
                                                Interpolation::data, OpacityCorrection::none}),
                         [](const auto &info) {
                             const Case &c = info.param;
                             return std::string(context_kind_name(c.kind)) + "_" + to_string(c.projection) +
                                    "_" + (c.interpolation == Interpolation::data ? "data" : "color") + "_" +
                                    (c.correction == OpacityCorrection::per_ray ? "per_ray" : "none");
                         });

TEST(TextureSlicing, PerRayCorrectionMattersUnderPerspective) {
    DVR_REQUIRE_SOME_GL_CONTEXT();
    Volume volume = small_volume();
    RenderSpec spec = small_spec(Preset::volume_texture, Projection::perspective);
    auto context = GlContext::create(GlContextKind::egl, spec.view.width, spec.view.height);
    Frame per_ray = render_gl(spec, volume, *context);
    spec.algorithm.opacity_correction = OpacityCorrection::none;
    Frame none = render_gl(spec, volume, *context);
    // Off-axis rays cross the planes step / cos(theta) apart: per_ray gives them more opacity.
    double sum_per_ray = 0, sum_none = 0;
    for (std::size_t i = 0; i < none.image.pixels.size(); ++i) {
        EXPECT_GE(per_ray.image.pixels[i].a, none.image.pixels[i].a - 1e-6f);
        sum_per_ray += per_ray.image.pixels[i].a;
        sum_none += none.image.pixels[i].a;
    }
    EXPECT_GT(sum_per_ray, sum_none + 0.01);
}

TEST(TextureSlicing, ObliqueViewsDifferFromTheSoftwareBaseOnlyAtSliceEdges) {
    // GL decides a slice's coverage on vertices snapped to 1/256 pixel, the software base on the
    // exact ray: a pixel centre within that snapping of a slice polygon's edge (where the plane
    // meets a box face: its sample is the ray's first or last) may take or miss that sample. Away
    // from every edge by 1/32 pixel (the bin verify reports), the two agree to the float bound of
    // gl/expected_differences.txt (1e-3; measured below 1e-5). Oblique views put slice edges a
    // fraction of a pixel apart on faces seen at a slant, and parallel to the rows on faces whose
    // normal is perpendicular to r.
    DVR_REQUIRE_SOME_GL_CONTEXT();
    Volume volume = small_volume();
    int near_edges = 0;
    for (Projection projection : {Projection::orthographic, Projection::perspective})
        for (glm::dvec3 eye : {glm::dvec3(-9.0, 12.0, 7.5), glm::dvec3(11.0, -4.0, 9.0), glm::dvec3(3.0, 13.0, -6.0)}) {
            RenderSpec spec = small_spec(Preset::volume_texture, projection, 48, 40);
            spec.view.eye = eye;
            spec.view.up = {0.0, 0.0, 1.0};
            spec.view.finalize();
            spec.algorithm.step = 0.23;
            Frame gl = render_gl(spec, volume);
            RenderSpec base = spec;
            base.backend.name = BackendName::software;
            Frame software = render_software(base, volume);
            Layer distance = texture_slicing_edge_distance(spec, volume);
            EdgeBinnedDifference binned = bin_difference_by_edge_distance(
                gl.image, software.image, distance, {0.0, 1.0 / 32.0, 0.5, 1.0, 2.0, INFINITY});
            EXPECT_LE(binned.max_abs_beyond(1.0 / 32.0), 1e-3)
                << to_string(projection) << " eye " << eye.x << "," << eye.y << "," << eye.z;
            near_edges += int(binned.bins[0].pixels);
        }
    EXPECT_GT(near_edges, 0) << "some pixel centres lie within 1/32 pixel of a slice edge";
}

}  // namespace
}  // namespace dvr::gl
