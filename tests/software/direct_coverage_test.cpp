// ScanConverter::covered_centres, the direct path for small polygons, against ScanConverter::spans
// on many random small polygons: the same pixel set, bit for bit, under both fill rules. Vertices
// on a grid of 1/8 pixel (and 1/256 under snapping) put many pixel centres exactly on edges and
// vertices, where only the same edge functions and the same tie rule agree; the projected cells
// of random views are the polygons the renderer gives it. And TemplateCoverage's answers for
// translated cells against the scan converter: a polygon that covers a centre is among those
// near it, and a polygon said to hold a centre covers it, alone. ScanConverter::covers_centre, the
// test of one centre, against the spans at every pixel of the clip of the same polygons.
#include <gtest/gtest.h>

#include "core/cell_geometry.h"
#include "software/scan_converter.h"
#include "software/template_coverage.h"

#include <tbb/task_arena.h>

#include <cmath>
#include <random>
#include <set>
#include <utility>
#include <vector>

namespace dvr {
namespace {

using PixelSet = std::set<std::pair<int, int>>;  // (y, x)

PixelSet by_spans(const ScanConverter &scan, const std::vector<glm::dvec2> &polygon, const PixelRect &clip) {
    std::vector<Span> spans;
    scan.spans(polygon, clip, spans);
    PixelSet set;
    for (const Span &s : spans)
        for (int x = s.x_begin; x < s.x_end; ++x) EXPECT_TRUE(set.insert({s.y, x}).second) << "a pixel twice";
    return set;
}

PixelSet by_centres(const CentreCoverage &c) {
    PixelSet set;
    for (int r = 0; r < c.rows; ++r)
        for (int x = 0; x < c.columns; ++x)
            if (c.bits >> (r * c.columns + x) & 1u) set.insert({c.y0 + r, c.x0 + x});
    EXPECT_EQ(c.bits >> (c.rows * c.columns), 0u) << "no bits beyond the candidate box";
    return set;
}

struct Tally {
    int direct = 0, covered = 0, fallback = 0;
};

// covers_centre at every pixel of the clip against the spans' pixels (it has no candidate box, so
// it takes the polygons that covered_centres declines for their size too).
void compare_single_centres(const ScanConverter &scan, const std::vector<glm::dvec2> &polygon, const PixelRect &clip,
                            const PixelSet &expected) {
    for (int y = clip.y0; y < clip.y1; ++y)
        for (int x = clip.x0; x < clip.x1; ++x) {
            bool covered = false;
            if (!scan.covers_centre(polygon.data(), polygon.size(), x, y, covered)) {
                EXPECT_GT(polygon.size(), ScanConverter::kMaxDirectVertices) << "declined a small polygon";
                return;
            }
            if (covered != (expected.count({y, x}) > 0))
                ADD_FAILURE() << to_string(scan.rule()) << " centre " << scan.pixel_center() << ": pixel (" << x << ", "
                              << y << ") " << (covered ? "covered" : "not covered") << " alone, not by spans";
        }
}

// Compares the two on one polygon; returns whether the direct path took it.
void compare(const ScanConverter &scan, const std::vector<glm::dvec2> &polygon, const PixelRect &clip, Tally &tally) {
    const PixelSet expected = by_spans(scan, polygon, clip);
    compare_single_centres(scan, polygon, clip, expected);
    CentreCoverage c;
    if (!scan.covered_centres(polygon.data(), polygon.size(), clip, c)) {
        ++tally.fallback;
        return;
    }
    ++tally.direct;
    const PixelSet got = by_centres(c);
    if (!got.empty()) ++tally.covered;
    if (expected == got) return;
    std::string text;
    for (const glm::dvec2 &p : polygon) text += "(" + std::to_string(p.x) + ", " + std::to_string(p.y) + ") ";
    ADD_FAILURE() << to_string(scan.rule()) << " centre " << scan.pixel_center() << ": " << expected.size()
                  << " pixels by spans, " << got.size() << " directly, polygon " << text;
}

constexpr FillRule kRules[] = {FillRule::top_left, FillRule::exact};

TEST(DirectCoverage, RandomSmallPolygonsOnAFineGridCoverWhatSpansCovers) {
    // Convex and non-convex (random order) polygons of 3 to 8 vertices within a box of 4.5 pixels,
    // vertices on multiples of 1/8 pixel (pixel centres, edges through centres, vertices on them);
    // clips that cut some of them.
    std::mt19937 rng(11);
    std::uniform_int_distribution<int> eighth(0, 36), size(3, 8), origin(-2, 6);
    const PixelRect clips[] = {{0, 0, 8, 8}, {2, 1, 5, 4}, {3, 3, 4, 4}};
    for (FillRule rule : kRules)
        for (double centre : {0.5, 0.0}) {
            ScanConverter scan(rule, centre);
            Tally tally;
            for (int trial = 0; trial < 20000; ++trial) {
                const glm::dvec2 o(origin(rng), origin(rng));
                std::vector<glm::dvec2> polygon(size_t(size(rng)));
                for (glm::dvec2 &p : polygon) p = o + glm::dvec2(eighth(rng), eighth(rng)) / 8.0;
                for (const PixelRect &clip : clips) compare(scan, polygon, clip, tally);
            }
            EXPECT_GT(tally.direct, 40000) << "most of them small enough for the direct path";
            EXPECT_GT(tally.covered, 10000);
            EXPECT_GT(tally.fallback, 0) << "some beyond its candidate count";
        }
}

TEST(DirectCoverage, SnappingTiesOnTheSubpixelGrid) {
    // Vertices off the 1/256 grid by less than half a step round onto it, some onto pixel
    // centres: the snapped edges through the centres decide, as in spans.
    std::mt19937 rng(12);
    std::uniform_int_distribution<int> unit(0, 3 * 256);
    std::uniform_real_distribution<double> nudge(-0.49, 0.49);
    std::uniform_int_distribution<int> size(3, 6);
    const PixelRect clip{0, 0, 6, 6};
    ScanConverter scan(FillRule::top_left, 0.5);
    Tally tally;
    for (int trial = 0; trial < 50000; ++trial) {
        std::vector<glm::dvec2> polygon(size_t(size(rng)));
        for (glm::dvec2 &p : polygon) {
            // Half the vertices on a multiple of 1/2 pixel (centres and pixel corners).
            const bool on_half = trial % 2 == 0;
            const int ux = on_half ? unit(rng) / 128 * 128 : unit(rng), uy = on_half ? unit(rng) / 128 * 128 : unit(rng);
            p = glm::dvec2(1.0 + (ux + nudge(rng)) / 256.0, 1.0 + (uy + nudge(rng)) / 256.0);
        }
        compare(scan, polygon, clip, tally);
    }
    EXPECT_GT(tally.direct, 45000);
    EXPECT_GT(tally.covered, 10000);
}

TEST(DirectCoverage, ProjectedCellsOfRandomViewsCoverWhatSpansCovers) {
    // The polygons the renderer gives it: cells of a sixth of a pixel to three pixels across,
    // decomposed for random orthographic views, placed anywhere on the pixel grid (corners on
    // multiples of 1/16 pixel half of the time).
    std::mt19937 rng(13);
    std::uniform_real_distribution<double> unit(-1.0, 1.0), scale(0.15, 3.0), place(0.0, 6.0);
    const PixelRect clip{0, 0, 10, 10};
    for (FillRule rule : kRules) {
        ScanConverter scan(rule, 0.5);
        Tally tally;
        for (int trial = 0; trial < 10000; ++trial) {
            View view;
            view.eye = glm::dvec3(unit(rng), unit(rng), unit(rng));
            if (glm::length(view.eye) < 1e-3) continue;
            view.target = glm::dvec3(0.0);
            view.up = glm::normalize(glm::dvec3(unit(rng), unit(rng), unit(rng)));
            if (std::abs(glm::dot(view.up, glm::normalize(view.eye))) > 0.99) continue;
            view.extent = 1.0;
            view.width = view.height = 10;
            view.finalize();
            const double s = scale(rng);
            const glm::dvec2 o(place(rng), place(rng));
            const bool on_grid = trial % 2 == 0;
            CellBox box;
            for (int a = 0; a < 3; ++a) box.planes[2 * a] = 0.0, box.planes[2 * a + 1] = 1.0;
            std::array<glm::dvec2, kCellCorners> corners;
            for (int c = 0; c < kCellCorners; ++c) {
                const glm::dvec3 p(c & 1, (c >> 1) & 1, (c >> 2) & 1);
                const glm::dvec2 q(glm::dot(p, view.right()), -glm::dot(p, view.upward()));
                corners[c] = o + s * q;
                if (on_grid) corners[c] = glm::round(corners[c] * 16.0) / 16.0;
            }
            const CellProjection projection = decompose_cell(corners, classify_faces(view, box));
            for (const ProjectedPolygon &poly : projection.polygons) {
                std::vector<glm::dvec2> polygon;
                for (int id : poly.vertices) polygon.push_back(projection.vertex(id));
                compare(scan, polygon, clip, tally);
            }
        }
        EXPECT_GT(tally.direct, 10000) << to_string(rule);
        EXPECT_GT(tally.covered, 5000) << to_string(rule);
    }
}

// A cell of a random orthographic view, s pixels across, its corners relative to the origin.
CellProjection random_cell(std::mt19937 &rng, double s) {
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    for (;;) {
        View view;
        view.eye = glm::dvec3(unit(rng), unit(rng), unit(rng));
        view.up = glm::normalize(glm::dvec3(unit(rng), unit(rng), unit(rng)));
        if (glm::length(view.eye) < 1e-3 || std::abs(glm::dot(view.up, glm::normalize(view.eye))) > 0.99) continue;
        view.target = glm::dvec3(0.0);
        view.extent = 1.0;
        view.width = view.height = 10;
        view.finalize();
        CellBox box;
        for (int a = 0; a < 3; ++a) box.planes[2 * a] = 0.0, box.planes[2 * a + 1] = 1.0;
        std::array<glm::dvec2, kCellCorners> corners;
        for (int c = 0; c < kCellCorners; ++c) {
            const glm::dvec3 p(c & 1, (c >> 1) & 1, (c >> 2) & 1);
            corners[c] = s * glm::dvec2(glm::dot(p, view.right()), -glm::dot(p, view.upward()));
        }
        return decompose_cell(corners, classify_faces(view, box));
    }
}

TEST(TemplateCoverage, HeldCentresAreCoveredByThatPolygonAloneAndCoveringPolygonsAreNear) {
    // The renderer's margins: the offset's rounding (1e-6), plus the snapping (1/128 pixel) under
    // top_left; the same for a held box.
    std::mt19937 rng(14);
    std::uniform_real_distribution<double> scale(0.2, 4.0), place(0.0, 1.0);
    for (FillRule rule : kRules) {
        ScanConverter scan(rule, 0.5);
        const double margin = rule == FillRule::top_left ? 1.0 / 128.0 + 1e-6 : 1e-6;
        int held = 0, tested = 0;
        for (int trial = 0; trial < 300; ++trial) {
            const CellProjection t = random_cell(rng, scale(rng));
            const TemplateCoverage coverage(t, margin, margin, 32 + trial % 97);
            ASSERT_TRUE(coverage.usable());
            for (int shift = 0; shift < 40; ++shift) {
                // The cell translated by o; its polygons' vertices are the template's plus o. Half
                // the offsets on a grid of 1/32 pixel, for centres on the template's grid lines.
                glm::dvec2 o(3.0 + place(rng), 3.0 + place(rng));
                if (shift % 2 == 0) o = glm::round(o * 32.0) / 32.0;
                const PixelRect clip{0, 0, 12, 12};
                std::vector<PixelSet> sets;
                for (const ProjectedPolygon &poly : t.polygons) {
                    std::vector<glm::dvec2> polygon;
                    for (int id : poly.vertices) polygon.push_back(t.vertex(id) + o);
                    sets.push_back(by_spans(scan, polygon, clip));
                }
                for (int y = 0; y < 12; ++y)
                    for (int x = 0; x < 12; ++x) {
                        const TemplateCoverage::Centre e = coverage.centre(glm::dvec2(x + 0.5, y + 0.5) - o);
                        int covering = 0;
                        for (std::size_t n = 0; n < t.polygons.size(); ++n) {
                            const bool covers = sets[n].count({y, x}) > 0;
                            covering += covers;
                            ++tested;
                            if (covers) {
                                EXPECT_TRUE(e.near >> n & 1u) << "a covering polygon left out, " << to_string(rule);
                            }
                            if (e.inside == int(n)) {
                                EXPECT_TRUE(covers) << "a held centre not covered, " << to_string(rule);
                            }
                        }
                        if (e.inside >= 0) {
                            ++held;
                            EXPECT_EQ(covering, 1) << "a held centre covered by another polygon too";
                        }
                    }
            }
        }
        EXPECT_GT(held, 20000) << to_string(rule);
        EXPECT_GT(tested, 100000) << to_string(rule);
    }
}

TEST(TemplateCoverage, TheSameGridOnOneThreadAndOnTwo) {
    // Its rows are built in parallel: every answer the same, at centres over the whole grid and
    // beyond it, for grids of 32 to 128 boxes a side.
    std::mt19937 rng(15);
    std::uniform_real_distribution<double> scale(0.3, 7.0), place(-0.5, 1.5);
    for (int trial = 0; trial < 20; ++trial) {
        const CellProjection t = random_cell(rng, scale(rng));
        const int grid = 32 + trial * 5;
        TemplateCoverage one, two;
        tbb::task_arena(1).execute([&] { one = TemplateCoverage(t, 1e-6, 1e-6, grid); });
        tbb::task_arena(2).execute([&] { two = TemplateCoverage(t, 1e-6, 1e-6, grid); });
        ASSERT_TRUE(one.usable() && two.usable());
        glm::dvec2 lo(INFINITY), hi(-INFINITY);
        for (const glm::dvec2 &c : t.corners) lo = glm::min(lo, c), hi = glm::max(hi, c);
        for (int k = 0; k < 4000; ++k) {
            const glm::dvec2 q = lo + glm::dvec2(place(rng), place(rng)) * (hi - lo);
            const TemplateCoverage::Centre a = one.centre(q), b = two.centre(q);
            ASSERT_EQ(a.near, b.near);
            ASSERT_EQ(a.inside, b.inside);
        }
    }
}

TEST(DirectCoverage, DeclinesWhatItDoesNotTake) {
    ScanConverter scan(FillRule::top_left, 0.5);
    const PixelRect clip{0, 0, 64, 64};
    CentreCoverage c;
    // More candidate centres than kMaxDirectCentres, a vertex beyond the fixed-point range, a
    // vertex that is not finite, more vertices than kMaxDirectVertices: spans() decides.
    const std::vector<glm::dvec2> big{{0.0, 0.0}, {10.0, 0.0}, {0.0, 10.0}};
    EXPECT_FALSE(scan.covered_centres(big.data(), big.size(), clip, c));
    const std::vector<glm::dvec2> far{{1.0, 1.0}, {1.5, 1.0}, {5e6, 1.5}};
    EXPECT_FALSE(scan.covered_centres(far.data(), far.size(), clip, c));
    const std::vector<glm::dvec2> nan{{1.0, 1.0}, {NAN, 1.0}, {1.5, 1.5}};
    EXPECT_FALSE(scan.covered_centres(nan.data(), nan.size(), clip, c));
    bool covered = false;
    EXPECT_FALSE(scan.covers_centre(far.data(), far.size(), 1, 1, covered));
    EXPECT_FALSE(scan.covers_centre(nan.data(), nan.size(), 1, 1, covered));
    std::vector<glm::dvec2> many;
    for (int k = 0; k < 9; ++k) many.push_back({2.0 + std::cos(k * 0.7), 2.0 + std::sin(k * 0.7)});
    EXPECT_FALSE(scan.covered_centres(many.data(), many.size(), clip, c));
    // A large polygon whose part inside the clip is small is taken.
    const PixelRect corner{0, 0, 2, 2};
    ASSERT_TRUE(scan.covered_centres(big.data(), big.size(), corner, c));
    EXPECT_EQ(c.bits, 0b1111u);
    // Two vertices or an empty clip: nothing, as spans gives.
    ASSERT_TRUE(scan.covered_centres(big.data(), 2, clip, c));
    EXPECT_EQ(c.bits, 0u);
    ASSERT_TRUE(scan.covered_centres(big.data(), big.size(), PixelRect{3, 3, 3, 9}, c));
    EXPECT_EQ(c.bits, 0u);
}

}  // namespace
}  // namespace dvr
