// GL splatting against the software base (software/splatting.h): the same voxels in the same
// order, each fragment evaluating the footprint along its own pixel's ray in float. Both footprint
// rules, orthographic and perspective, equal and unequal spacing.
#include "gl/splatting.h"

#include <gtest/gtest.h>

#include <random>

#include "core/error.h"
#include "gl/edge_distance.h"
#include "gl/framebuffer.h"
#include "gl/render_gl.h"
#include "gl_test_support.h"
#include "software/render_software.h"

namespace dvr::gl {
namespace {

using namespace testing;

Volume random_voxels(glm::dvec3 spacing) {
    Volume v;
    v.dims = {7, 6, 5};
    v.spacing = spacing;
    v.origin = {-3.0, -2.2, -2.5};
    v.source = "random test voxels";
    std::mt19937 generator(77u);
    for (int n = 0; n < v.dims.x * v.dims.y * v.dims.z; ++n)
        v.values.push_back(float(double(generator() >> 8) / 16777216.0));
    v.update_range();
    return v;
}

RenderSpec splat_spec(const Volume &volume, Projection projection, Footprint footprint) {
    RenderSpec spec;
    spec.transfer_function = small_transfer_function();
    spec.volume.data_model = DataModel::voxel;
    spec.algorithm = preset_defaults(Preset::splatting);
    spec.algorithm.footprint = footprint;
    Box box = volume.box(DataModel::voxel);
    glm::dvec3 centre = 0.5 * (box.lower + box.upper);
    double size = glm::length(box.upper - box.lower);
    spec.view.projection = projection;
    spec.view.target = centre;
    spec.view.eye = centre + glm::dvec3(0.5, 0.45, 0.8) * (1.5 * size);
    spec.view.up = {0.0, 1.0, 0.0};
    spec.view.width = 96;
    spec.view.height = 80;
    spec.view.extent = 1.2 * size;
    spec.view.fov_y_degrees = 40.0;
    spec.backend.name = BackendName::gl;
    resolve_with_volume(spec, volume);
    return spec;
}

double max_difference(const Image &a, const Image &b) {
    double m = 0.0;
    for (std::size_t p = 0; p < a.pixels.size(); ++p)
        for (int c = 0; c < 4; ++c) m = std::max(m, double(std::abs(a.pixels[p][c] - b.pixels[p][c])));
    return m;
}

// Tolerances: the fragment computes rho in float (about 1e-6 voxel units off the software's
// double) and blends in float: 1e-6 measured for most scenes. Near rho = R the footprint has a
// square-root edge, F ~ 2 h(R) sqrt(2 R (R - rho)), so a ray grazing a kernel within that rounding
// may be taken by one side only: the largest measured difference, 1.1e-4 (perspective, unequal
// spacing, exact footprint; one step of 118 069 differs). Max 3e-4, RMSE 1e-5.
constexpr double kMaxDifference = 3e-4;
constexpr double kRmse = 1e-5;

TEST(GlSplatting, MatchesTheSoftwareBase) {
    DVR_REQUIRE_SOME_GL_CONTEXT();
    for (glm::dvec3 spacing : {glm::dvec3(1.0), glm::dvec3(1.0, 0.8, 1.3)}) {
        Volume volume = random_voxels(spacing);
        for (Projection projection : {Projection::orthographic, Projection::perspective})
            for (Footprint footprint : {Footprint::table, Footprint::exact}) {
                SCOPED_TRACE(std::string(to_string(projection)) + " " + to_string(footprint) +
                             (spacing.y == 1.0 ? " equal spacing" : " unequal spacing"));
                RenderSpec spec = splat_spec(volume, projection, footprint);
                Frame gl = render_gl(spec, volume);
                RenderSpec base = spec;
                base.backend.name = BackendName::software;
                Frame software = render_software(base, volume, nullptr, 1);
                EXPECT_EQ(gl.stats.cells_visited, software.stats.cells_visited);  // the same splats
                EXPECT_GT(software.stats.steps, 50000);
                EXPECT_NEAR(double(gl.stats.steps), double(software.stats.steps),
                            1e-4 * software.stats.steps);
                Layer distance = splatting_edge_distance(spec, volume);
                EdgeBinnedDifference binned =
                    bin_difference_by_edge_distance(gl.image, software.image, distance);
                EXPECT_LE(binned.max_abs(), kMaxDifference) << binned.to_json().dump();
                double sum_squared = 0.0;
                std::int64_t pixels = 0;
                for (const EdgeDistanceBin &b : binned.bins) {
                    sum_squared += b.sum_squared;
                    pixels += b.pixels;
                }
                EXPECT_LE(std::sqrt(sum_squared / (4.0 * pixels)), kRmse);
            }
    }
}

TEST(GlSplatting, TheTableAndTheClosedFormDifferByTheTableError) {
    DVR_REQUIRE_SOME_GL_CONTEXT();
    Volume volume = random_voxels(glm::dvec3(1.0));
    Frame table = render_gl(splat_spec(volume, Projection::orthographic, Footprint::table), volume);
    Frame exact = render_gl(splat_spec(volume, Projection::orthographic, Footprint::exact), volume);
    double d = max_difference(table.image, exact.image);
    EXPECT_GT(d, 1e-6);  // the key changes what is drawn
    EXPECT_LT(d, 0.02);  // 256 samples: F within 3.1e-4 per splat (FootprintTable::error_bound)
}

TEST(GlSplatting, TilesChangeNoBit) {
    DVR_REQUIRE_SOME_GL_CONTEXT();
    Volume volume = random_voxels(glm::dvec3(1.0, 0.8, 1.3));
    RenderSpec spec = splat_spec(volume, Projection::perspective, Footprint::table);
    Frame whole = render_gl(spec, volume);
    GlLimits lower;
    lower.max_renderbuffer_size = 40;  // the table texture still fits
    ScopedGlLimits scoped(lower);
    Frame tiled = render_gl(spec, volume);
    EXPECT_EQ(tiled.backend_info["tiles"], 6);
    // Each fragment's ray comes from its screen position alone (as in the ray caster).
    EXPECT_EQ(max_difference(whole.image, tiled.image), 0.0);
}

TEST(GlSplatting, RejectsWhatTheGlPathDoesNotDraw) {
    DVR_REQUIRE_SOME_GL_CONTEXT();
    Volume volume = random_voxels(glm::dvec3(1.0));
    RenderSpec spec = splat_spec(volume, Projection::perspective, Footprint::table);
    RenderSpec sheets = spec;
    sheets.algorithm.splat_order = SplatOrder::sheet;
    EXPECT_THROW(render_gl(sheets, volume), InputError);
    RenderSpec inside = spec;  // the eye among the voxels: kernels cut by the eye plane
    inside.view.eye = volume.grid_point(3, 3, 2) + glm::dvec3(0.1, 0.2, 0.3);
    inside.view.finalize();
    EXPECT_THROW(render_gl(inside, volume), InputError);
    RenderSpec cells = spec;
    cells.volume.data_model = DataModel::cell;
    EXPECT_THROW(render_gl(cells, volume), InputError);
}

}  // namespace
}  // namespace dvr::gl
