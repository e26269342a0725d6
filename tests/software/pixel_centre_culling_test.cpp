// PixelCentreCulling (core/pixel_centre_culling.h) against an independent oracle, the software
// base's scan converter with llvmpipe's rules (top-left, vertices snapped to 1/256 pixel): a
// triangle or convex polygon that the scan converter covers with any pixel, after its vertices
// were moved by up to the snapping's 1/512 pixel per coordinate, is never culled; and the test
// does cull most sub-pixel triangles (it is not vacuous).
#include "core/pixel_centre_culling.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "software/scan_converter.h"

namespace dvr {
namespace {

// Pixels the scan converter covers in the rectangle.
std::size_t covered(const ScanConverter &scan, const std::vector<glm::dvec2> &polygon,
                    const PixelCentreCulling::Rect &rect) {
    std::vector<Span> spans;
    scan.spans(polygon, PixelRect{rect.x0, rect.y0, rect.x1, rect.y1}, spans);
    std::size_t n = 0;
    for (const Span &s : spans) n += std::size_t(s.x_end - s.x_begin);
    return n;
}

TEST(PixelCentreCulling, NeverCullsWhatTheSnappedRasterizerCovers) {
    const PixelCentreCulling::Rect rect{-3, 2, 21, 17};
    for (double pixel_center : {0.5, 0.0, 0.25}) {
        PixelCentreCulling culling(rect, pixel_center);
        ScanConverter top_left(FillRule::top_left, pixel_center), exact(FillRule::exact, pixel_center);
        std::mt19937 rng(20261215u);
        std::uniform_real_distribution<double> position(-5.0, 23.0), size(0.0, 1.5), jitter(-1.0 / 512, 1.0 / 512);
        std::uniform_int_distribution<int> vertices(3, 6), kind(0, 3);
        std::size_t culled = 0, drawn = 0, trials = 0;
        for (int trial = 0; trial < 40000; ++trial) {
            // Small random polygons (the sub-pixel cells of an oblique view), slivers, polygons
            // with a vertex exactly on a pixel centre and convex polygons of up to six vertices.
            const glm::dvec2 centre(position(rng), position(rng));
            std::vector<glm::dvec2> p;
            const int n = vertices(rng), k = kind(rng);
            const double r = size(rng);
            for (int v = 0; v < n; ++v) {
                const double angle = 2.0 * M_PI * (v + 0.3 * (rng() % 1000) / 1000.0) / n;
                glm::dvec2 offset(std::cos(angle), std::sin(angle));
                if (k == 1) offset.y *= 1e-3;  // a sliver
                p.push_back(centre + r * offset);
            }
            if (k == 2) {  // moved so that a vertex lies on a centre
                const glm::dvec2 shift = glm::floor(p[0]) + pixel_center - p[0];
                for (glm::dvec2 &v : p) v += shift;
            }
            if (k == 3) p.resize(3);
            ++trials;
            const bool may_cover = culling.polygon_may_cover(p.data(), p.size());
            (may_cover ? drawn : culled)++;
            for (int moved = 0; moved < 4; ++moved) {
                std::vector<glm::dvec2> q = p;
                if (moved > 0)
                    for (glm::dvec2 &v : q) v += glm::dvec2(jitter(rng), jitter(rng));
                for (const ScanConverter *scan : {&top_left, &exact}) {
                    if (covered(*scan, q, rect) == 0) continue;
                    ASSERT_TRUE(may_cover) << "trial " << trial << " pixel_center " << pixel_center << " vertex 0 ("
                                           << p[0].x << ", " << p[0].y << ") size " << r;
                }
            }
        }
        // Most of these polygons are smaller than a pixel and miss every centre.
        EXPECT_GT(culled, trials / 3) << "pixel_center " << pixel_center;
        EXPECT_GT(drawn, trials / 10);
    }
}

TEST(PixelCentreCulling, DecidesClearCasesAndTheRectangle) {
    PixelCentreCulling culling({0, 0, 10, 8}, 0.5);
    // A triangle around the centre (3.5, 2.5), and the same one moved off every centre.
    const glm::dvec2 around[3] = {{3.3, 2.3}, {3.8, 2.4}, {3.5, 2.9}};
    EXPECT_TRUE(culling.polygon_may_cover(around, 3));
    const glm::dvec2 reversed[3] = {around[2], around[1], around[0]};
    EXPECT_TRUE(culling.polygon_may_cover(reversed, 3));  // either orientation
    const glm::dvec2 between[3] = {{3.6, 2.6}, {3.9, 2.6}, {3.7, 2.9}};
    EXPECT_FALSE(culling.polygon_may_cover(between, 3));
    // A box holding a centre, but a triangle inside it that passes beside the centre: only the
    // edge test culls it.
    const glm::dvec2 beside[3] = {{3.0, 2.0}, {3.9, 2.0}, {3.0, 2.9}};
    EXPECT_TRUE(culling.box_may_cover(3.0, 3.9, 2.0, 2.9));
    EXPECT_FALSE(culling.polygon_may_cover(beside, 3));
    // Within the margin of a centre (1/1000 pixel away): kept.
    const glm::dvec2 near[3] = {{3.501, 2.5}, {4.0, 2.0}, {4.0, 3.0}};
    EXPECT_TRUE(culling.polygon_may_cover(near, 3));
    // Outside the rectangle: culled; the box test alone says so.
    const glm::dvec2 outside[3] = {{10.2, 2.2}, {11.0, 2.3}, {10.6, 3.0}};
    EXPECT_FALSE(culling.polygon_may_cover(outside, 3));
    EXPECT_FALSE(culling.box_may_cover(10.2, 11.0, 2.2, 3.0));
    EXPECT_FALSE(culling.box_may_cover(3.6, 3.9, -2.0, -0.6));
    // Degenerate and undefined input is kept.
    const glm::dvec2 segment[3] = {{3.0, 2.0}, {4.0, 3.0}, {5.0, 4.0}};
    EXPECT_TRUE(culling.polygon_may_cover(segment, 3));
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const glm::dvec2 undefined[3] = {{nan, 2.0}, {4.0, 3.0}, {5.0, 4.0}};
    EXPECT_TRUE(culling.polygon_may_cover(undefined, 3));
    EXPECT_TRUE(culling.box_may_cover(nan, 1.0, 2.0, 3.0));
    // A large polygon is kept without its centres being tested one by one.
    const glm::dvec2 large[4] = {{-50.0, -50.0}, {50.0, -50.0}, {50.0, 50.0}, {-50.0, 50.0}};
    EXPECT_TRUE(culling.polygon_may_cover(large, 4));
}

}  // namespace
}  // namespace dvr
