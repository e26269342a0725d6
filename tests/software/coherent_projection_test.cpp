// Coherent projection in the base (polygon scan conversion): vertex colours against the analytic
// thickness-based colour, Gouraud interpolation inside the polygons, and the paper's Fig. 3.
#include "core/cell_shading.h"
#include "core/generators.h"
#include "software/project.h"
#include "test_scenes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace dvr {
namespace {

RenderSpec coherent_spec(const Volume &volume, glm::dvec3 eye, Polygonalization policy, int size = 64) {
    RenderSpec s = test::base_spec(volume, Preset::coherent_projection, Projection::orthographic, eye, size);
    s.algorithm.preset = Preset::coherent_projection;
    s.algorithm.scan_conversion = ScanConversion::polygon;
    s.algorithm.sampling = Sampling::cell_face;
    s.algorithm.interpolation = Interpolation::data;
    s.algorithm.cell_face_rule = CellFaceRule::average_data;
    s.algorithm.polygonalization = policy;
    s.algorithm.fill_rule = FillRule::top_left;
    s.metrics.vertex_records = true;
    return s;
}

TEST(CoherentProjection, ConstantCellVertexColoursAreAnalytic) {
    // One cell of constant data: at every projected vertex the colour is rgb * (1 - (1 - o)^(L/unit))
    // with L the ray's length inside the cell there, computed here by an independent slab test.
    Volume volume = test::constant_volume({2, 2, 2}, 0.5f);
    std::mt19937 rng(21);
    for (int n = 0; n < 8; ++n) {
        RenderSpec spec = coherent_spec(volume, 10.0 * test::random_direction(rng), Polygonalization::coherent);
        Frame frame = project_polygon_scan_conversion(spec, volume, {});
        ASSERT_FALSE(frame.vertex_records.empty());
        glm::dvec4 tf = spec.transfer_function.evaluate(0.5);
        for (const VertexRecord &r : frame.vertex_records) {
            Ray ray = spec.view.ray_at(r.screen.x, r.screen.y);
            double t0 = -1e300, t1 = 1e300;
            for (int a = 0; a < 3; ++a) {
                double ta = (0.0 - ray.origin[a]) / ray.direction[a], tb = (1.0 - ray.origin[a]) / ray.direction[a];
                t0 = std::max(t0, std::min(ta, tb));
                t1 = std::min(t1, std::max(ta, tb));
            }
            double length = std::max(0.0, t1 - t0);
            double alpha = 1.0 - std::pow(1.0 - tf.a, length);
            // 1e-9: double-precision plane intersections on both sides; silhouette corners are 0.
            EXPECT_NEAR(r.thickness, length, 1e-9);
            EXPECT_NEAR(r.rgba.a, alpha, 1e-9);
            for (int c = 0; c < 3; ++c) EXPECT_NEAR(r.rgba[c], tf[c] * alpha, 1e-9);
            EXPECT_NEAR(r.data_front, 0.5, 1e-12);
            EXPECT_NEAR(r.data_back, 0.5, 1e-12);
        }
    }
}

TEST(CoherentProjection, PixelsAreTheLinearInterpolationOfTheirTriangle) {
    Volume volume = test::random_volume({2, 2, 2}, {1, 1, 1}, {0, 0, 0}, 4);
    std::mt19937 rng(8);
    RenderSpec spec = coherent_spec(volume, 10.0 * test::random_direction(rng), Polygonalization::tri_diag_02, 48);
    spec.algorithm.fill_rule = FillRule::exact;  // interpolate from the exact vertex positions
    Frame frame = project_polygon_scan_conversion(spec, volume, {});
    // Re-evaluate every pixel from the vertex records: find the triangle holding its centre.
    std::vector<std::vector<const VertexRecord *>> polys;
    for (const VertexRecord &r : frame.vertex_records) {
        if (r.vertex == 0) polys.emplace_back();
        polys.back().push_back(&r);
    }
    int checked = 0;
    for (int y = 0; y < 48; ++y)
        for (int x = 0; x < 48; ++x) {
            glm::dvec2 q(x + 0.5, y + 0.5);
            glm::dvec4 expected(0.0);
            int hits = 0;
            for (const auto &p : polys)
                for (size_t k = 1; k + 1 < p.size(); ++k) {
                    glm::dvec2 a = p[0]->screen, b = p[k]->screen, c = p[k + 1]->screen;
                    double area = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
                    double w1 = ((q.x - a.x) * (c.y - a.y) - (q.y - a.y) * (c.x - a.x)) / area;
                    double w2 = ((b.x - a.x) * (q.y - a.y) - (b.y - a.y) * (q.x - a.x)) / area;
                    double w0 = 1 - w1 - w2;
                    if (w0 > 1e-9 && w1 > 1e-9 && w2 > 1e-9) {
                        expected = w0 * p[0]->rgba + w1 * p[k]->rgba + w2 * p[k + 1]->rgba;
                        ++hits;
                    }
                }
            if (hits != 1) continue;  // on an edge (or outside): the fill rule decides
            glm::vec4 got = frame.image.at(x, y);
            // One polygon per pixel here (one cell): the image is the interpolated colour itself,
            // composited once over nothing. 1e-6: float32 storage of a double interpolation.
            for (int c = 0; c < 4; ++c) EXPECT_NEAR(got[c], expected[c], 1e-6) << x << "," << y;
            ++checked;
        }
    EXPECT_GT(checked, 200);
}

TEST(CoherentProjection, PaperFigure3TriangulationsDifferAsThePaperSays) {
    // The 4^3 corners volume seen orthogonally to its front face: each cell projects to one square.
    // The two hot corners (0,0,0) and (3,3,0) lie on the 0-2 diagonal of their squares, so the 0-2
    // split spreads each over both triangles (integral 1/3 of the hot value per cell), the 1-3
    // split confines it to one (1/6), and the square (scanline Gouraud, bilinear here) gives 1/4.
    VolumeSpec vs;
    vs.generator = "corners";
    vs.size = {4, 4, 4};
    Volume volume = generate_volume(vs);
    RenderSpec base = coherent_spec(volume, {0, 0, -20}, Polygonalization::quad, 96);
    base.view.up = {0, 1, 0};
    base.view.extent = 4.0;
    base.transfer_function = TransferFunction({{0.0, {1, 1, 1}, 0.0}, {1.0, {1, 1, 1}, 0.5}}, 1.0);
    base.view.finalize();
    auto total_alpha = [&](Polygonalization p) {
        RenderSpec s = base;
        s.algorithm.polygonalization = p;
        Frame f = project_polygon_scan_conversion(s, volume, {});
        double sum = 0.0;
        for (const glm::vec4 &px : f.image.pixels) sum += px.a;
        return sum;
    };
    double quad = total_alpha(Polygonalization::quad), d02 = total_alpha(Polygonalization::tri_diag_02),
           d13 = total_alpha(Polygonalization::tri_diag_13);
    EXPECT_GT(d02, quad);
    EXPECT_GT(quad, d13);
    // Ratios of the hat integrals (the vertex alpha 1 - 0.5^3 is shared): 02 : 13 = 2, quad : 13 = 1.5,
    // to 5% (pixel sampling of the triangles' areas at 24 pixels per cell).
    EXPECT_NEAR(d02 / d13, 2.0, 0.1);
    EXPECT_NEAR(quad / d13, 1.5, 0.075);
}

TEST(CoherentProjection, SameBitsForAnyThreadCount) {
    Volume volume = test::random_volume({6, 5, 7}, {1, 1, 1}, {0, 0, 0}, 9);
    std::mt19937 rng(3);
    RenderSpec spec = coherent_spec(volume, 12.0 * test::random_direction(rng), Polygonalization::coherent, 64);
    ProjectOptions one, two;  // other band layouts too: one band, and bands of 7 rows
    one.threads = 1;
    one.band_rows = 64;
    two.threads = 2;
    two.band_rows = 7;
    Frame a = project_polygon_scan_conversion(spec, volume, one), b = project_polygon_scan_conversion(spec, volume, two);
    for (size_t n = 0; n < a.image.pixels.size(); ++n)
        for (int c = 0; c < 4; ++c) ASSERT_EQ(a.image.pixels[n][c], b.image.pixels[n][c]);
}

}  // namespace
}  // namespace dvr
