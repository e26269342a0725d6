// BrickGrid: which bricks of B^3 cells (B = 8 unless asked) are transparent under the transfer
// function, and which hold no transparent cell at all ("opaque"), so the renderers' transparency
// test is made once for a brick's cells instead of once per cell, and the GL ray caster can advance
// its rays across them. Exact: a brick is transparent only when every one of its cells is, opaque
// only when none is; the cells of other bricks are tested one by one.
#pragma once

#include "core/transfer_function.h"
#include "core/spec.h"
#include "core/volume.h"

#include <glm/glm.hpp>

#include <cstdint>
#include <vector>

namespace dvr {

class BrickGrid {
  public:
    static constexpr int kBrickCells = 8;  // per axis, by default

    // What a brick's test covers beyond its own cells. The software base tests exactly the cells
    // it will skip (no margin). A renderer whose sample positions and filtering round differently
    // from the brick's bounds (the GL ray caster: float positions, the texture unit's weights) asks
    // for a margin: the grid points one layer around the brick, and the scalar range widened by a
    // relative value_margin, so that a sample that rounds into a transparent brick is transparent.
    struct Margin {
        int points = 0;
        double value = 0.0;  // relative to the larger of |lo| and |hi| (plus 1e-30 absolute)
    };
    // log2 of the brick's cells per axis (8 = 1 << 3).
    static constexpr int kBrickShift = 3;

    // Sizes the grid for the cells of `volume`, every brick undecided (not transparent).
    explicit BrickGrid(const Volume &volume);
    // Bricks of (1 << brick_shift)^3 cells.
    BrickGrid(const Volume &volume, Margin margin, int brick_shift = kBrickShift);
    int brick_cells() const { return 1 << shift_; }

    // Decides the bricks of slab bk (brick z index); slabs are independent, so callers may decide
    // them in parallel. A brick is transparent when the renderers' per-cell test would find every
    // one of its cells transparent: data interpolation: the transfer function has opacity 0 over
    // the brick's whole range (a cell's corner range lies inside it); colour interpolation: every
    // grid point of the brick classifies to opacity 0. A brick with a NaN is never transparent
    // (the per-cell test decides there). Under data interpolation it also decides which bricks are
    // opaque: the transfer function has no zero opacity anywhere in the brick's range, so no cell's
    // corner range is transparent_over (under colour interpolation no brick is marked opaque).
    void compute_slab(int bk, const TransferFunction &tf, Interpolation interpolation);
    // Decides every brick by its grid points' range alone (with the margin), under either
    // interpolation: the minimum and maximum taken axis by axis (each point read about
    // (B + 1 + 2 margin) / B times instead of that cubed over B^3). Under colour interpolation the
    // range test is the stricter one (points in two separate zero intervals leave the brick
    // undecided), so a brick marked transparent is one compute_slab would mark too. Marks no brick
    // opaque.
    void compute_by_range(const TransferFunction &tf);
    int slabs() const { return bricks_.z; }

    glm::ivec3 bricks() const { return bricks_; }
    // One byte per brick, i fastest: 1 transparent, 0 not (or not decided).
    const std::vector<std::uint8_t> &transparent() const { return transparent_; }

    // Whether the brick holding cell (i, j, k) was marked transparent.
    bool transparent_cell(int i, int j, int k) const {
        return transparent_[brick_index(i >> shift_, j >> shift_, k >> shift_)] != 0;
    }
    // Whether the brick holding cell (i, j, k) was marked opaque: none of its cells is transparent.
    bool opaque_cell(int i, int j, int k) const {
        return opaque_[brick_index(i >> shift_, j >> shift_, k >> shift_)] != 0;
    }
    // The same by brick index (bi, bj, bk).
    bool transparent_brick(int bi, int bj, int bk) const { return transparent_[brick_index(bi, bj, bk)] != 0; }
    bool opaque_brick(int bi, int bj, int bk) const { return opaque_[brick_index(bi, bj, bk)] != 0; }
    // log2 of the brick's cells per axis.
    int shift() const { return shift_; }

  private:
    std::size_t brick_index(int bi, int bj, int bk) const {
        return (static_cast<std::size_t>(bk) * bricks_.y + bj) * bricks_.x + bi;
    }

    const Volume *volume_;
    Margin margin_;
    int shift_ = kBrickShift;
    glm::ivec3 bricks_{0};
    std::vector<std::uint8_t> transparent_;
    std::vector<std::uint8_t> opaque_;  // 1: no cell of the brick is transparent
};

}  // namespace dvr
