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

}  // namespace
}  // namespace dvr
