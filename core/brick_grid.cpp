#include "core/brick_grid.h"

#include <algorithm>
#include <cmath>

namespace dvr {

BrickGrid::BrickGrid(const Volume &volume) : BrickGrid(volume, Margin()) {}

BrickGrid::BrickGrid(const Volume &volume, Margin margin, int brick_shift)
    : volume_(&volume), margin_(margin), shift_(brick_shift) {
    const glm::ivec3 cells = volume.cell_dims();
    const int b = brick_cells();
    bricks_ = (cells + (b - 1)) / b;
    const std::size_t n = static_cast<std::size_t>(bricks_.x) * bricks_.y * bricks_.z;
    transparent_.assign(n, 0);
}

void BrickGrid::compute_slab(int bk, const TransferFunction &tf, Interpolation interpolation) {
    const Volume &v = *volume_;
    const glm::ivec3 cells = v.cell_dims();
    // The grid points of a brick's cells: [b * B, min((b + 1) * B, cells)] per axis, grown by the
    // margin's points within the grid.
    const int m = margin_.points, B = brick_cells();
    auto first = [&](int b) { return std::max(b * B - m, 0); };
    auto last = [&](int b, int n) { return std::min(std::min((b + 1) * B, n) + m, n); };
    const int k0 = first(bk), k1 = last(bk, cells.z);
    for (int bj = 0; bj < bricks_.y; ++bj)
        for (int bi = 0; bi < bricks_.x; ++bi) {
            const int j0 = first(bj), j1 = last(bj, cells.y);
            const int i0 = first(bi), i1 = last(bi, cells.x);
            float lo = v.at(i0, j0, k0), hi = lo;
            bool nan = false;
            for (int k = k0; k <= k1; ++k)
                for (int j = j0; j <= j1; ++j)
                    for (int i = i0; i <= i1; ++i) {
                        const float f = v.at(i, j, k);
                        nan = nan || std::isnan(f);
                        lo = std::min(lo, f);
                        hi = std::max(hi, f);
                    }
            bool transparent = false;
            if (nan) {
                transparent = false;  // the per-cell test decides
            } else if (interpolation == Interpolation::data) {
                const double widen =
                    margin_.value * std::max(std::abs(double(lo)), std::abs(double(hi))) + (margin_.value > 0 ? 1e-30 : 0);
                transparent = tf.transparent_over(lo - widen, hi + widen);
            } else {
                // Colour interpolation tests each corner's classified opacity: so does the brick.
                transparent = true;
                for (int k = k0; k <= k1 && transparent; ++k)
                    for (int j = j0; j <= j1 && transparent; ++j)
                        for (int i = i0; i <= i1 && transparent; ++i)
                            transparent = !(tf.evaluate(v.at(i, j, k)).a > 0.0f);
            }
            transparent_[brick_index(bi, bj, bk)] = transparent;
        }
}

}  // namespace dvr
