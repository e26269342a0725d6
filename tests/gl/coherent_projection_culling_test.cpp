// GL coherent projection's fast paths keep the image's bits: culling (backend.culling: cells,
// polygons and triangles that cover no pixel centre are not sent) against sending every triangle,
// and the cell walk on 1, 2 or 3 threads, on views where most cells are smaller than a pixel and
// where they cover several, orthographic and perspective, with every polygonalization, RGBA8, a
// pixel centre at 0 and tiles. Culling must also remove triangles (the test is not vacuous).
#include "gl/coherent_projection.h"

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <random>

#include "gl/framebuffer.h"
#include "gl/render_gl.h"
#include "gl_test_support.h"

namespace dvr::gl {
namespace {

using namespace testing;

// An 18 x 16 x 14 grid of uniform random values in [0, 1) (fixed seed, the mapping written out),
// unequal spacing, with a block of zeros that the transfer function makes transparent.
Volume random_volume() {
    Volume v;
    v.dims = {18, 16, 14};
    v.spacing = {1.0, 0.9, 1.2};
    v.origin = {-9.0, -7.0, -8.0};
    v.source = "random test volume";
    std::mt19937 generator(20261215u);
    for (int k = 0; k < v.dims.z; ++k)
        for (int j = 0; j < v.dims.y; ++j)
            for (int i = 0; i < v.dims.x; ++i) {
                const float f = float(double(generator() >> 8) / 16777216.0);
                v.values.push_back(i < 6 && j < 6 ? 0.0f : f);
            }
    v.update_range();
    return v;
}

RenderSpec culling_spec(const Volume &volume, Projection projection, int width, int height) {
    RenderSpec spec;
    spec.transfer_function = small_transfer_function();
    spec.volume.data_model = DataModel::cell;
    spec.algorithm = preset_defaults(Preset::coherent_projection);
    Box box = volume.box(DataModel::cell);
    glm::dvec3 centre = 0.5 * (box.lower + box.upper);
    double size = glm::length(box.upper - box.lower);
    spec.view.projection = projection;
    spec.view.target = centre + glm::dvec3(0.1, -0.07, 0.03) * size;
    spec.view.eye = spec.view.target + glm::dvec3(-0.45, 0.6, 0.7) * (1.4 * size);
    spec.view.up = {0.0, 0.2, 1.0};
    spec.view.width = width;
    spec.view.height = height;
    spec.view.extent = 1.05 * size;
    spec.view.fov_y_degrees = 40.0;
    spec.backend.name = BackendName::gl;
    resolve_with_volume(spec, volume);
    return spec;
}

Frame render_on(int threads, const RenderSpec &spec, const Volume &volume) {
    tbb::task_arena arena(threads);
    return arena.execute([&] { return render_gl(spec, volume); });
}

// Renders spec with culling and without and checks that nothing but the triangle count moved.
void expect_culling_exact(RenderSpec spec, const Volume &volume, const std::string &what, bool expect_culled) {
    SCOPED_TRACE(what);
    spec.backend.culling = false;
    Frame every = render_on(2, spec, volume);
    spec.backend.culling = true;
    Frame culled = render_on(2, spec, volume);
    EXPECT_TRUE(same_bits(every.image, culled.image));
    EXPECT_GT(every.stats.fragments, 100);
    EXPECT_EQ(culled.stats.fragments, every.stats.fragments);
    EXPECT_EQ(culled.stats.cells_visited, every.stats.cells_visited);
    EXPECT_EQ(every.backend_info["culling"], false);
    ASSERT_TRUE(culled.backend_info["culling"].is_object());
    const auto &counts = culled.backend_info["culling"];
    const std::int64_t left_out = counts["cells"].get<std::int64_t>() + counts["polygons"].get<std::int64_t>() +
                                  counts["triangles"].get<std::int64_t>();
    if (expect_culled) {
        EXPECT_GT(left_out, 0) << counts.dump();
        EXPECT_LT(culled.backend_info["triangles"].get<std::int64_t>(),
                  every.backend_info["triangles"].get<std::int64_t>());
    }
}

TEST(GlCoherentProjectionCulling, LeavesTheImageBitsOnSubPixelAndLargerCells) {
    DVR_REQUIRE_SOME_GL_CONTEXT();
    const Volume volume = random_volume();
    for (Projection projection : {Projection::orthographic, Projection::perspective})
        for (auto [width, height] : {std::pair{18, 15}, std::pair{72, 60}}) {
            RenderSpec spec = culling_spec(volume, projection, width, height);
            expect_culling_exact(spec, volume, std::string(to_string(projection)) + " " + std::to_string(width), true);
        }
}

TEST(GlCoherentProjectionCulling, LeavesTheImageBitsForEveryPolicyFramebufferAndPixelCentre) {
    DVR_REQUIRE_SOME_GL_CONTEXT();
    const Volume volume = random_volume();
    for (Polygonalization policy : {Polygonalization::coherent, Polygonalization::hardware,
                                    Polygonalization::tri_diag_13, Polygonalization::quad}) {
        RenderSpec spec = culling_spec(volume, Projection::orthographic, 24, 20);
        spec.algorithm.polygonalization = policy;
        expect_culling_exact(spec, volume, to_string(policy), true);
    }
    RenderSpec rgba8 = culling_spec(volume, Projection::perspective, 24, 20);
    rgba8.backend.framebuffer = Framebuffer::rgba8;
    expect_culling_exact(rgba8, volume, "rgba8", true);
    for (double pixel_center : {0.0, 0.25}) {
        RenderSpec corner = culling_spec(volume, Projection::orthographic, 24, 20);
        corner.view.pixel_center = pixel_center;
        expect_culling_exact(corner, volume, "pixel_center " + std::to_string(pixel_center), true);
    }
}

TEST(GlCoherentProjectionCulling, LeavesTheImageBitsOnTiles) {
    DVR_REQUIRE_SOME_GL_CONTEXT();
    const Volume volume = random_volume();
    RenderSpec spec = culling_spec(volume, Projection::orthographic, 40, 33);
    GlLimits lower;
    lower.max_texture_size = 16;  // 3 x 3 tiles, culled against each tile
    ScopedGlLimits limits(lower);
    spec.backend.culling = false;
    Frame every = render_on(2, spec, volume);
    EXPECT_EQ(every.backend_info["tiles"], 9);
    expect_culling_exact(spec, volume, "tiles", true);
}

TEST(GlCoherentProjectionCulling, TheWalkGivesTheSameBitsOnAnyThreadCount) {
    DVR_REQUIRE_SOME_GL_CONTEXT();
    const Volume volume = random_volume();
    for (bool culling : {true, false})
        for (Projection projection : {Projection::orthographic, Projection::perspective}) {
            SCOPED_TRACE(std::string(to_string(projection)) + (culling ? " culled" : " every triangle"));
            RenderSpec spec = culling_spec(volume, projection, 48, 40);
            spec.backend.culling = culling;
            Frame one = render_on(1, spec, volume);
            for (int threads : {2, 3}) {
                Frame more = render_on(threads, spec, volume);
                EXPECT_TRUE(same_bits(one.image, more.image)) << threads << " threads";
                EXPECT_EQ(more.stats.fragments, one.stats.fragments);
                EXPECT_EQ(more.backend_info["triangles"], one.backend_info["triangles"]);
            }
        }
}

TEST(GlCoherentProjectionCulling, IsOffWhileVertexRecordsAreKept) {
    DVR_REQUIRE_SOME_GL_CONTEXT();
    const Volume volume = random_volume();
    RenderSpec spec = culling_spec(volume, Projection::orthographic, 18, 15);
    spec.metrics.vertex_records = true;
    Frame frame = render_on(2, spec, volume);
    // The records are what GL received of every polygon vertex: nothing may be left out.
    EXPECT_EQ(frame.backend_info["culling"], false);
    EXPECT_FALSE(frame.vertex_records.empty());
}

}  // namespace
}  // namespace dvr::gl
