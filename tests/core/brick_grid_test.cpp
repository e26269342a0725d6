// BrickGrid: a brick is transparent only when the per-cell test (corner range for data
// interpolation, each corner's classified opacity for colour interpolation) finds every one of its
// cells transparent, and the grid does skip bricks (the test is not vacuous).
#include "core/brick_grid.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

namespace dvr {
namespace {

// 37 x 29 x 21 points (not multiples of 8: partial bricks at the ends), zero except for blobs.
Volume sparse_volume() {
    Volume v;
    v.dims = {37, 29, 21};
    v.values.assign(v.point_count(), 0.0f);
    std::mt19937 rng(3);
    std::uniform_int_distribution<int> x(0, 36), y(0, 28), z(0, 20);
    std::uniform_real_distribution<float> value(0.0f, 1.0f);
    for (int blob = 0; blob < 6; ++blob) {
        const int cx = x(rng), cy = y(rng), cz = z(rng);
        for (int k = std::max(0, cz - 2); k <= std::min(20, cz + 2); ++k)
            for (int j = std::max(0, cy - 2); j <= std::min(28, cy + 2); ++j)
                for (int i = std::max(0, cx - 2); i <= std::min(36, cx + 2); ++i) v.values[v.index(i, j, k)] = value(rng);
    }
    v.values[v.index(30, 3, 17)] = 0.3f;  // one lone point below the opaque range
    return v;
}

// Opacity 0 below 0.4, so 0 and 0.3 are transparent.
TransferFunction transfer_function() {
    return TransferFunction({{0.4, {1.0, 1.0, 1.0}, 0.0}, {0.8, {1.0, 0.5, 0.0}, 0.6}}, 1.0);
}

bool cell_transparent(const Volume &v, const TransferFunction &tf, Interpolation interpolation, int i, int j,
                      int k) {
    float c[8];
    for (int n = 0; n < 8; ++n) c[n] = v.at(i + (n & 1), j + ((n >> 1) & 1), k + ((n >> 2) & 1));
    if (interpolation == Interpolation::data)
        return tf.transparent_over(*std::min_element(c, c + 8), *std::max_element(c, c + 8));
    for (float f : c)
        if (tf.evaluate(f).a > 0.0f) return false;
    return true;
}

TEST(BrickGrid, TransparentBricksHoldOnlyTransparentCells) {
    Volume volume = sparse_volume();
    volume.values[volume.index(2, 27, 2)] = std::numeric_limits<float>::quiet_NaN();
    const TransferFunction tf = transfer_function();
    const glm::ivec3 cells = volume.cell_dims();
    for (Interpolation interpolation : {Interpolation::data, Interpolation::color}) {
        BrickGrid grid(volume);
        for (int bk = 0; bk < grid.slabs(); ++bk) grid.compute_slab(bk, tf, interpolation);
        int skipped = 0, transparent_cells = 0;
        for (int k = 0; k < cells.z; ++k)
            for (int j = 0; j < cells.y; ++j)
                for (int i = 0; i < cells.x; ++i) {
                    const bool cell = cell_transparent(volume, tf, interpolation, i, j, k);
                    transparent_cells += cell;
                    if (grid.transparent_cell(i, j, k)) {
                        ++skipped;
                        EXPECT_TRUE(cell) << i << "," << j << "," << k;
                    }
                }
        // The NaN's brick (cells 0-7, 24-27, 0-7) is left to the per-cell test.
        EXPECT_FALSE(grid.transparent_cell(1, 26, 1));
        EXPECT_GT(skipped, 0);
        EXPECT_LE(skipped, transparent_cells);
        EXPECT_LT(transparent_cells, cells.x * cells.y * cells.z);  // some cells are visible
    }
}

// Opaque bricks (data interpolation: no zero opacity over the brick's range) hold no transparent
// cell, and some bricks are opaque (a block of high values); colour interpolation marks none, and a
// NaN's brick is left to the per-cell test.
TEST(BrickGrid, OpaqueBricksHoldNoTransparentCell) {
    Volume volume = sparse_volume();
    std::mt19937 rng(9);
    std::uniform_real_distribution<float> high(0.45f, 1.0f);
    for (int k = 0; k < 21; ++k)
        for (int j = 0; j < 29; ++j)
            for (int i = 0; i < 37; ++i)
                if (i >= 16 || (j >= 16 && k >= 8)) volume.values[volume.index(i, j, k)] = high(rng);
    volume.values[volume.index(33, 3, 3)] = std::numeric_limits<float>::quiet_NaN();
    const TransferFunction tf = transfer_function();
    const glm::ivec3 cells = volume.cell_dims();
    for (Interpolation interpolation : {Interpolation::data, Interpolation::color}) {
        BrickGrid grid(volume);
        for (int bk = 0; bk < grid.slabs(); ++bk) grid.compute_slab(bk, tf, interpolation);
        int opaque = 0;
        for (int k = 0; k < cells.z; ++k)
            for (int j = 0; j < cells.y; ++j)
                for (int i = 0; i < cells.x; ++i) {
                    if (!grid.opaque_cell(i, j, k)) continue;
                    ++opaque;
                    EXPECT_FALSE(grid.transparent_cell(i, j, k));
                    EXPECT_FALSE(cell_transparent(volume, tf, interpolation, i, j, k)) << i << "," << j << "," << k;
                }
        EXPECT_FALSE(grid.opaque_cell(33, 3, 3));  // the NaN's brick
        if (interpolation == Interpolation::data) {
            EXPECT_GE(opaque, 8 * 8 * 8 * 4);  // bricks of high values only (x from 16)
            EXPECT_TRUE(grid.opaque_cell(20, 20, 10));
            EXPECT_FALSE(grid.opaque_cell(2, 2, 2));  // zeros
        } else {
            EXPECT_EQ(opaque, 0);
        }
    }
}

// With a margin and other brick sizes (the GL ray caster's occupancy grid): the range computed
// axis by axis marks exactly the bricks that compute_slab marks under data interpolation, and
// under colour interpolation a subset of them; every marked brick's grown point box is
// transparent point by point, so a sample whose footprint rounds one point beyond the brick is
// transparent too (a NaN would fail that: the NaN's brick stays unmarked).
TEST(BrickGrid, RangeByAxesMatchesThePerBrickTestWithMargins) {
    Volume volume = sparse_volume();
    volume.values[volume.index(2, 27, 2)] = std::numeric_limits<float>::quiet_NaN();
    const TransferFunction tf = transfer_function();
    for (int shift : {1, 2, 3})
        for (int margin : {0, 1}) {
            const BrickGrid::Margin m{margin, margin ? 1e-5 : 0.0};
            BrickGrid by_range(volume, m, shift);
            by_range.compute_by_range(tf);
            int marked = 0;
            for (Interpolation interpolation : {Interpolation::data, Interpolation::color}) {
                BrickGrid by_slab(volume, m, shift);
                for (int bk = 0; bk < by_slab.slabs(); ++bk) by_slab.compute_slab(bk, tf, interpolation);
                for (std::size_t b = 0; b < by_range.transparent().size(); ++b) {
                    if (interpolation == Interpolation::data) {
                        EXPECT_EQ(by_range.transparent()[b], by_slab.transparent()[b]) << "shift " << shift << " brick " << b;
                    } else if (by_range.transparent()[b]) {
                        EXPECT_TRUE(by_slab.transparent()[b]) << "shift " << shift << " brick " << b;
                    }
                }
            }
            const int B = 1 << shift;
            const glm::ivec3 n = by_range.bricks(), cells = volume.cell_dims();
            for (int bk = 0; bk < n.z; ++bk)
                for (int bj = 0; bj < n.y; ++bj)
                    for (int bi = 0; bi < n.x; ++bi) {
                        if (!by_range.transparent()[(static_cast<std::size_t>(bk) * n.y + bj) * n.x + bi]) continue;
                        ++marked;
                        for (int k = std::max(bk * B - margin, 0); k <= std::min(std::min((bk + 1) * B, cells.z) + margin, cells.z); ++k)
                            for (int j = std::max(bj * B - margin, 0); j <= std::min(std::min((bj + 1) * B, cells.y) + margin, cells.y); ++j)
                                for (int i = std::max(bi * B - margin, 0); i <= std::min(std::min((bi + 1) * B, cells.x) + margin, cells.x); ++i)
                                    ASSERT_EQ(tf.evaluate(volume.at(i, j, k)).a, 0.0f) << i << "," << j << "," << k;
                    }
            EXPECT_FALSE(by_range.transparent_cell(2, 26, 2));
            EXPECT_GT(marked, 0) << "shift " << shift;
        }
}

}  // namespace
}  // namespace dvr
