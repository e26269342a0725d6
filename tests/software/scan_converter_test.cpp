// ScanConverter on its own: the top-left rule at ties (centres exactly on edges and vertices),
// clipping, the float fallback beyond the fixed-point range and its shared edges, the row
// crossings of scanline Gouraud shading, and the barycentric weights of slivers.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "software/barycentric.h"
#include "software/scan_converter.h"

namespace dvr {
namespace {

// Coverage count per pixel of a set of polygons, over the clip rectangle.
std::vector<int> coverage(const ScanConverter &scan, const std::vector<std::vector<glm::dvec2>> &polygons,
                          const PixelRect &clip) {
    const int w = clip.x1 - clip.x0;
    std::vector<int> count(size_t(w) * (clip.y1 - clip.y0), 0);
    for (const auto &polygon : polygons) {
        std::vector<Span> spans;
        scan.spans(polygon, clip, spans);
        for (const Span &s : spans) {
            EXPECT_GE(s.y, clip.y0);
            EXPECT_LT(s.y, clip.y1);
            EXPECT_GE(s.x_begin, clip.x0);
            EXPECT_LE(s.x_end, clip.x1);
            for (int x = s.x_begin; x < s.x_end; ++x) ++count[size_t(s.y - clip.y0) * w + (x - clip.x0)];
        }
    }
    return count;
}

constexpr FillRule kRules[] = {FillRule::top_left, FillRule::exact};

TEST(ScanConverter, SquareOnPixelCentresTakesItsLeftAndTopEdges) {
    // Corners on pixel centres (x + 0.5): the left column and top row are inside, the right column
    // and bottom row outside, under either rule (the snapped corners are the same points).
    const PixelRect clip{0, 0, 10, 10};
    for (FillRule rule : kRules) {
        ScanConverter scan(rule, 0.5);
        std::vector<int> c = coverage(scan, {{{2.5, 2.5}, {6.5, 2.5}, {6.5, 6.5}, {2.5, 6.5}}}, clip);
        for (int y = 0; y < 10; ++y)
            for (int x = 0; x < 10; ++x)
                EXPECT_EQ(c[size_t(y) * 10 + x], (x >= 2 && x < 6 && y >= 2 && y < 6) ? 1 : 0)
                    << to_string(rule) << " pixel " << x << "," << y;
    }
}

TEST(ScanConverter, DiagonalThroughCentresAndFansAroundAVertexCoverOnce) {
    // The square split along a diagonal that runs through pixel centres, and a fan of triangles
    // around a vertex on a pixel centre: every pixel inside exactly once, none outside.
    const PixelRect clip{0, 0, 12, 12};
    for (FillRule rule : kRules) {
        ScanConverter scan(rule, 0.5);
        std::vector<int> c = coverage(
            scan, {{{2.5, 2.5}, {8.5, 2.5}, {8.5, 8.5}}, {{2.5, 2.5}, {8.5, 8.5}, {2.5, 8.5}}}, clip);
        for (int y = 0; y < 12; ++y)
            for (int x = 0; x < 12; ++x)
                EXPECT_EQ(c[size_t(y) * 12 + x], (x >= 2 && x < 8 && y >= 2 && y < 8) ? 1 : 0)
                    << to_string(rule) << " pixel " << x << "," << y;
        // Fan: the centre (5.5, 5.5) and 8 points around it, also on centres.
        glm::dvec2 o(5.5, 5.5);
        std::vector<glm::dvec2> ring{{1.5, 1.5}, {5.5, 0.5}, {10.5, 1.5}, {11.5, 5.5},
                                     {10.5, 10.5}, {5.5, 11.5}, {0.5, 10.5}, {0.5, 5.5}};
        std::vector<std::vector<glm::dvec2>> fan;
        for (size_t k = 0; k < ring.size(); ++k) fan.push_back({o, ring[k], ring[(k + 1) % ring.size()]});
        std::vector<int> f = coverage(scan, fan, clip);
        std::vector<int> whole = coverage(scan, {ring}, clip);
        for (size_t n = 0; n < f.size(); ++n) EXPECT_EQ(f[n], whole[n]) << to_string(rule) << " pixel " << n;
        EXPECT_EQ(f[5 * 12 + 5], 1) << "the fan's centre vertex, on a pixel centre, is covered once";
    }
}

TEST(ScanConverter, RandomMeshesAreWatertightInsideTheClip) {
    // A grid of jittered points triangulated: inside the clip every pixel whose centre is inside
    // the mesh's hull is covered exactly once; a clip smaller than the mesh cuts the spans.
    std::mt19937 rng(8);
    std::uniform_real_distribution<double> jitter(-0.45, 0.45);
    const int n = 7;
    std::vector<glm::dvec2> p;
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) {
            bool border = i == 0 || j == 0 || i == n || j == n;
            p.push_back(glm::dvec2(i * 3.0, j * 3.0) + (border ? glm::dvec2(0.0) : glm::dvec2(jitter(rng), jitter(rng))));
        }
    std::vector<std::vector<glm::dvec2>> triangles;
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            const glm::dvec2 &a = p[j * (n + 1) + i], &b = p[j * (n + 1) + i + 1], &c = p[(j + 1) * (n + 1) + i + 1],
                             &d = p[(j + 1) * (n + 1) + i];
            triangles.push_back({a, b, c});
            triangles.push_back({a, c, d});
        }
    for (FillRule rule : kRules) {
        ScanConverter scan(rule, 0.5);
        for (PixelRect clip : {PixelRect{0, 0, 21, 21}, PixelRect{4, 3, 13, 17}}) {
            std::vector<int> c = coverage(scan, triangles, clip);
            for (int v : c) EXPECT_EQ(v, 1) << to_string(rule);  // the mesh covers [0, 21]^2
        }
    }
}

TEST(ScanConverter, ClippingKeepsRowsAndColumnsInside) {
    // A triangle far larger than the clip: the clip is covered whole, once, nothing outside it.
    const PixelRect clip{3, 5, 11, 9};
    for (FillRule rule : kRules) {
        ScanConverter scan(rule, 0.5);
        std::vector<int> c = coverage(scan, {{{-100.0, -100.0}, {300.0, -90.0}, {20.0, 400.0}}}, clip);
        for (int v : c) EXPECT_EQ(v, 1) << to_string(rule);
        std::vector<Span> spans;
        scan.spans({{50.0, 50.0}, {60.0, 50.0}, {55.0, 60.0}}, clip, spans);
        EXPECT_TRUE(spans.empty()) << "a polygon outside the clip gives nothing";
    }
}

TEST(ScanConverter, FloatFallbackBeyondTheFixedPointRange) {
    // A vertex beyond 2^22 pixels: the polygon is still clipped correctly, a vertex that is not
    // finite gives nothing.
    const PixelRect clip{0, 0, 8, 8};
    ScanConverter scan(FillRule::top_left, 0.5);
    std::vector<int> c = coverage(scan, {{{-1e7, -1e7}, {3e7, -1e7}, {-1e7, 3e7}}}, clip);
    for (int v : c) EXPECT_EQ(v, 1);
    std::vector<Span> spans;
    scan.spans({{1.0, 1.0}, {INFINITY, 2.0}, {3.0, 6.0}}, clip, spans);
    EXPECT_TRUE(spans.empty());
    scan.spans({{1.0, 1.0}, {NAN, 2.0}, {3.0, 6.0}}, clip, spans);
    EXPECT_TRUE(spans.empty());
}

TEST(ScanConverter, SharedEdgeStaysWatertightWhenOneNeighbourReachesBeyondTheFixedPointRange) {
    // Two triangles share the vertical edge x = 10.501 (snapped: 10.5, on the centres of column
    // 10). The left one lies in the fixed-point range; the right one has a vertex beyond 2^22
    // pixels. The shared edge must be evaluated alike in both, so column 10 is covered once: were
    // the right triangle rasterized unsnapped as a whole, the centres at 10.5 would lie right of
    // the left triangle's snapped edge (a right edge: outside) and left of the right triangle's
    // unsnapped one (outside too), a crack.
    const PixelRect clip{0, 0, 32, 32};
    const glm::dvec2 top(10.501, 0.25), bottom(10.501, 20.25);
    std::vector<glm::dvec2> left{top, bottom, {0.3, 10.0}};
    std::vector<glm::dvec2> right{top, {5.0e6, 10.0}, bottom};
    ScanConverter scan(FillRule::top_left, 0.5);
    std::vector<int> c = coverage(scan, {left, right}, clip);
    for (int y = 1; y < 20; ++y) EXPECT_EQ(c[size_t(y) * 32 + 10], 1) << "row " << y;
    for (int y = 1; y < 20; ++y)
        for (int x = 11; x < 32; ++x) EXPECT_EQ(c[size_t(y) * 32 + x], 1) << "pixel " << x << "," << y;
}

TEST(PolygonRowCrossings, ARowThroughASideVertexMeetsItOnce) {
    // The quad (1, .5), (6, 2.5), (3, 5.5), (-1, 3.5) and the row y = 2.5 through its right-hand
    // vertex: one crossing there (edge 1 at weight 0, or edge 0 at weight 1), the other on the
    // left edge (-1, 3.5) -> (1, .5) at x = -1/3.
    std::vector<glm::dvec2> quad{{1.0, 0.5}, {6.0, 2.5}, {3.0, 5.5}, {-1.0, 3.5}};
    RowCrossing c[2];
    ASSERT_EQ(polygon_row_crossings(quad, 2.5, c), 2);
    double xs[2] = {std::min(c[0].x, c[1].x), std::max(c[0].x, c[1].x)};
    EXPECT_NEAR(xs[0], -1.0 / 3.0, 1e-15);
    EXPECT_EQ(xs[1], 6.0);
    EXPECT_NE(c[0].edge, c[1].edge);
    // Through the top vertex (both edges start there) and the bottom vertex (both end there):
    // two crossings at the vertex; above and below the quad: none.
    ASSERT_EQ(polygon_row_crossings(quad, 0.5, c), 2);
    EXPECT_EQ(c[0].x, 1.0);
    EXPECT_EQ(c[1].x, 1.0);
    ASSERT_EQ(polygon_row_crossings(quad, 5.5, c), 2);
    EXPECT_EQ(c[0].x, 3.0);
    EXPECT_EQ(c[1].x, 3.0);
    EXPECT_EQ(polygon_row_crossings(quad, 0.4, c), 0);
    EXPECT_EQ(polygon_row_crossings(quad, 5.6, c), 0);
    // A horizontal edge on the row: the two side edges, at its ends.
    std::vector<glm::dvec2> box{{0.0, 0.0}, {4.0, 0.0}, {4.0, 2.0}, {0.0, 2.0}};
    for (double y : {0.0, 2.0}) {
        ASSERT_EQ(polygon_row_crossings(box, y, c), 2) << y;
        EXPECT_EQ(std::min(c[0].x, c[1].x), 0.0);
        EXPECT_EQ(std::max(c[0].x, c[1].x), 4.0);
    }
}

TEST(Barycentric, SliversInterpolateAlongTheirLongestEdge) {
    // A proper triangle: weights reproduce the vertices and sum to 1.
    Barycentric t({0.0, 0.0}, {4.0, 0.0}, {0.0, 3.0});
    EXPECT_FALSE(t.degenerate());
    glm::dvec3 w = t.weights({1.0, 1.0});
    EXPECT_NEAR(w[0] + w[1] + w[2], 1.0, 1e-15);
    EXPECT_NEAR(w[1], 0.25, 1e-15);
    EXPECT_NEAR(w[2], 1.0 / 3.0, 1e-15);
    // Collinear and almost collinear (area 1e-300, far below the rounding of its computation):
    // finite weights in [0, 1] along the longest edge, never a division by a noise-sized area.
    for (double lift : {0.0, 1e-300, 1e-12}) {
        Barycentric s({100.0, 100.0}, {104.0, 100.0 + lift}, {108.0, 100.0});
        EXPECT_TRUE(s.degenerate()) << lift;
        glm::dvec3 v = s.weights({106.0, 100.5});
        for (int k = 0; k < 3; ++k) {
            EXPECT_TRUE(std::isfinite(v[k]));
            EXPECT_GE(v[k], 0.0);
            EXPECT_LE(v[k], 1.0);
        }
        EXPECT_NEAR(v[0] + v[1] + v[2], 1.0, 1e-15);
        EXPECT_NEAR(v[2], 0.75, 1e-12) << "3/4 of the way from (100,100) to (108,100)";
    }
    // All three points equal: the first vertex's weight.
    Barycentric p({5.0, 5.0}, {5.0, 5.0}, {5.0, 5.0});
    EXPECT_EQ(p.weights({6.0, 7.0}), glm::dvec3(1.0, 0.0, 0.0));
}

}  // namespace
}  // namespace dvr
