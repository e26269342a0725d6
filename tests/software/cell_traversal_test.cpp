// CellTraversal::cells_between, the count of cells entered between two cells along a ray (threshold
// metrics' "cells"): closed-form cases (a ray along an axis, a ray through grid vertices), and
// equality with an independent count that lists every plane crossing and sorts them.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

#include "software/cell_traversal.h"

namespace dvr {
namespace {

Volume grid(glm::ivec3 dims, glm::dvec3 spacing, glm::dvec3 origin) {
    Volume v;
    v.dims = dims;
    v.spacing = spacing;
    v.origin = origin;
    v.values.assign(v.point_count(), 0.0f);
    return v;
}

// The oracle: every crossing of a grid plane between the two cells, sorted, counted as distinct
// where consecutive ones are more than 1e-9 of the smallest spacing apart (the documented tolerance
// that makes an edge or vertex crossing one entered cell).
int sorted_crossings(const Volume &v, const Ray &ray, const glm::ivec3 &from, const glm::ivec3 &to) {
    std::vector<double> ts;
    for (int a = 0; a < 3; ++a) {
        int lo = std::min(from[a], to[a]), hi = std::max(from[a], to[a]);
        if (lo == hi || ray.direction[a] == 0.0) continue;
        for (int m = lo + 1; m <= hi; ++m) ts.push_back((v.origin[a] + m * v.spacing[a] - ray.origin[a]) / ray.direction[a]);
    }
    if (ts.empty()) return 0;
    std::sort(ts.begin(), ts.end());
    const double tolerance = 1e-9 * std::min({v.spacing.x, v.spacing.y, v.spacing.z});
    int distinct = 1;
    for (size_t n = 1; n < ts.size(); ++n)
        if (ts[n] - ts[n - 1] > tolerance) ++distinct;
    return distinct;
}

TEST(CellTraversal, AlongAnAxisEachPlaneEntersOneCell) {
    Volume v = grid({11, 4, 4}, {0.5, 1.0, 2.0}, {-1.0, 0.0, 0.0});
    CellTraversal traversal(v);
    Ray ray{{-3.0, 1.5, 3.0}, {1.0, 0.0, 0.0}};
    EXPECT_EQ(traversal.cells_between(ray, {0, 1, 1}, {7, 1, 1}), 7);
    EXPECT_EQ(traversal.cells_between(ray, {4, 1, 1}, {4, 1, 1}), 0);
    Ray back{{10.0, 1.5, 3.0}, {-1.0, 0.0, 0.0}};
    EXPECT_EQ(traversal.cells_between(back, {9, 1, 1}, {2, 1, 1}), 7);
}

TEST(CellTraversal, ThroughGridVerticesEachVertexEntersOneCell) {
    // The main diagonal of a unit grid crosses three planes at every vertex: one cell each.
    Volume v = grid({9, 9, 9}, {1.0, 1.0, 1.0}, {0.0, 0.0, 0.0});
    CellTraversal traversal(v);
    const double s = 1.0 / std::sqrt(3.0);
    Ray ray{{0.0, 0.0, 0.0}, {s, s, s}};
    EXPECT_EQ(traversal.cells_between(ray, {0, 0, 0}, {5, 5, 5}), 5);
    // Through edges (two planes at once) in the xy plane, z constant.
    const double r = 1.0 / std::sqrt(2.0);
    Ray edge{{0.0, 8.0, 0.5}, {r, -r, 0.0}};
    EXPECT_EQ(traversal.cells_between(edge, {0, 7, 0}, {6, 1, 0}), 6);
}

TEST(CellTraversal, FarFromTheOriginRoundingIsLeftToTheFullCount) {
    // At 1e13 with unit spacing the crossings are computed to about 2e-3: the count along one axis
    // no longer follows from the plane indices alone and must still equal the oracle's.
    Volume v = grid({40, 3, 3}, {1.0, 1.0, 1.0}, {1e13, 0.0, 0.0});
    CellTraversal traversal(v);
    Ray ray{{1e13 - 0.3, 1.5, 1.5}, {1.0, 0.0, 0.0}};
    EXPECT_EQ(traversal.cells_between(ray, {0, 1, 1}, {38, 1, 1}), sorted_crossings(v, ray, {0, 1, 1}, {38, 1, 1}));
    Ray slanted{{1e13 - 0.3, 0.2, 1.5}, glm::normalize(glm::dvec3(1.0, 0.05, 0.0))};
    EXPECT_EQ(traversal.cells_between(slanted, {0, 0, 1}, {30, 1, 1}), sorted_crossings(v, slanted, {0, 0, 1}, {30, 1, 1}));
}

TEST(CellTraversal, EqualsTheSortedListOfCrossings) {
    // Random rays and cell pairs on anisotropic grids, in both directions along every axis, with a
    // share of rays aligned to axes or through vertices: the count must equal the oracle's exactly
    // (the same crossings, compared with the same tolerance).
    std::mt19937 rng(20261215);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    std::uniform_int_distribution<int> pick(0, 7);
    int checked = 0;
    for (int trial = 0; trial < 20000; ++trial) {
        Volume v = grid({33, 17, 25}, {0.5 + 0.5 * (1 + unit(rng)), 1.0, 0.25 + (1 + unit(rng))}, {unit(rng), 0.0, -2.0});
        CellTraversal traversal(v);
        glm::dvec3 d(unit(rng), unit(rng), unit(rng));
        const int kind = pick(rng);
        if (kind == 0) d.y = 0.0;
        if (kind == 1) d = {0.0, 0.0, d.z < 0.0 ? -1.0 : 1.0};
        if (kind == 2) d = glm::dvec3(v.spacing.x, v.spacing.y, -v.spacing.z);  // through vertices
        if (glm::length(d) == 0.0) continue;
        d = glm::normalize(d);
        glm::dvec3 o = v.grid_point(pick(rng), pick(rng), pick(rng));
        if (kind != 2) o += glm::dvec3(unit(rng), unit(rng), unit(rng));
        Ray ray{o, d};
        glm::ivec3 cells = v.cell_dims();
        glm::ivec3 from = traversal.cell_at(ray, 0.0);
        glm::ivec3 to = traversal.cell_at(ray, 4.0 + 20.0 * (1.0 + unit(rng)));
        ASSERT_EQ(traversal.cells_between(ray, from, to), sorted_crossings(v, ray, from, to))
            << "trial " << trial << " from " << from.x << "," << from.y << "," << from.z << " to " << to.x << ","
            << to.y << "," << to.z << " of " << cells.x << "x" << cells.y << "x" << cells.z;
        ++checked;
    }
    EXPECT_GT(checked, 19000);
}

}  // namespace
}  // namespace dvr
