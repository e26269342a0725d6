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
    opaque_.assign(n, 0);
}

namespace {
// A scalar range with NaN kept apart (a brick with a NaN is never transparent).
struct Range {
    float lo = INFINITY, hi = -INFINITY;
    bool nan = false;
    void add(float f) {
        if (std::isnan(f)) {
            nan = true;
            return;
        }
        lo = std::min(lo, f);
        hi = std::max(hi, f);
    }
    void add(const Range &r) {
        lo = std::min(lo, r.lo);
        hi = std::max(hi, r.hi);
        nan = nan || r.nan;
    }
};
}  // namespace

void BrickGrid::compute_by_range(const TransferFunction &tf) {
    const Volume &v = *volume_;
    const glm::ivec3 cells = v.cell_dims(), points = v.dims;
    const int m = margin_.points, B = brick_cells();
    auto first = [&](int b) { return std::max(b * B - m, 0); };
    auto last = [&](int b, int n) { return std::min(std::min((b + 1) * B, n) + m, n); };
    const glm::ivec3 n = bricks_;
    // Along x, then y, per plane of points: the range of each (brick column, point plane).
    std::vector<Range> by_plane(static_cast<std::size_t>(points.z) * n.y * n.x);
    std::vector<Range> row(static_cast<std::size_t>(points.y) * n.x);
    for (int k = 0; k < points.z; ++k) {
        for (int j = 0; j < points.y; ++j)
            for (int bi = 0; bi < n.x; ++bi) {
                Range r;
                for (int i = first(bi), i1 = last(bi, cells.x); i <= i1; ++i) r.add(v.at(i, j, k));
                row[static_cast<std::size_t>(j) * n.x + bi] = r;
            }
        for (int bj = 0; bj < n.y; ++bj)
            for (int bi = 0; bi < n.x; ++bi) {
                Range r;
                for (int j = first(bj), j1 = last(bj, cells.y); j <= j1; ++j)
                    r.add(row[static_cast<std::size_t>(j) * n.x + bi]);
                by_plane[(static_cast<std::size_t>(k) * n.y + bj) * n.x + bi] = r;
            }
    }
    for (int bk = 0; bk < n.z; ++bk)
        for (int bj = 0; bj < n.y; ++bj)
            for (int bi = 0; bi < n.x; ++bi) {
                Range r;
                for (int k = first(bk), k1 = last(bk, cells.z); k <= k1; ++k)
                    r.add(by_plane[(static_cast<std::size_t>(k) * n.y + bj) * n.x + bi]);
                bool transparent = false;
                if (!r.nan && r.lo <= r.hi) {
                    const double widen = margin_.value * std::max(std::abs(double(r.lo)), std::abs(double(r.hi))) +
                                         (margin_.value > 0 ? 1e-30 : 0);
                    transparent = tf.transparent_over(r.lo - widen, r.hi + widen);
                }
                transparent_[brick_index(bi, bj, bk)] = transparent;
            }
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
            bool transparent = false, opaque = false;
            if (nan) {
                transparent = false;  // the per-cell test decides
            } else if (interpolation == Interpolation::data) {
                const double widen =
                    margin_.value * std::max(std::abs(double(lo)), std::abs(double(hi))) + (margin_.value > 0 ? 1e-30 : 0);
                transparent = tf.transparent_over(lo - widen, hi + widen);
                // A cell's corner range [l, h] lies in [lo, hi]; were it transparent_over, the
                // zero-opacity interval holding it would meet [lo, hi].
                opaque = !tf.meets_zero_opacity(lo - widen, hi + widen);
            } else {
                // Colour interpolation tests each corner's classified opacity: so does the brick.
                transparent = true;
                for (int k = k0; k <= k1 && transparent; ++k)
                    for (int j = j0; j <= j1 && transparent; ++j)
                        for (int i = i0; i <= i1 && transparent; ++i)
                            transparent = !(tf.evaluate(v.at(i, j, k)).a > 0.0f);
            }
            transparent_[brick_index(bi, bj, bk)] = transparent;
            opaque_[brick_index(bi, bj, bk)] = opaque;
        }
}

}  // namespace dvr
