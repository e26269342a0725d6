// BrickGrid: which bricks of kBrickCells^3 cells are transparent under the transfer function, so
// the renderers' transparency test is made once for a brick's 512 cells instead of once per cell.
// Exact: a brick is transparent only when every one of its cells is.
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
    static constexpr int kBrickCells = 8;  // per axis

    // Sizes the grid for the cells of `volume`, every brick undecided (not transparent).
    explicit BrickGrid(const Volume &volume);

    // Decides the bricks of slab bk (brick z index); slabs are independent, so callers may decide
    // them in parallel. A brick is transparent when the renderers' per-cell test would find every
    // one of its cells transparent: data interpolation: the transfer function has opacity 0 over
    // the brick's whole range (a cell's corner range lies inside it); colour interpolation: every
    // grid point of the brick classifies to opacity 0. A brick with a NaN is never transparent
    // (the per-cell test decides there).
    void compute_slab(int bk, const TransferFunction &tf, Interpolation interpolation);
    int slabs() const { return bricks_.z; }

    // Whether the brick holding cell (i, j, k) was marked transparent.
    bool transparent_cell(int i, int j, int k) const {
        return transparent_[brick_index(i / kBrickCells, j / kBrickCells, k / kBrickCells)] != 0;
    }

  private:
    std::size_t brick_index(int bi, int bj, int bk) const {
        return (static_cast<std::size_t>(bk) * bricks_.y + bj) * bricks_.x + bi;
    }

    const Volume *volume_;
    glm::ivec3 bricks_{0};
    std::vector<std::uint8_t> transparent_;
};

}  // namespace dvr
