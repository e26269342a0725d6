// The walk over a volume's cells that polygon projection draws, written once for the software base
// and the GL path: every cell that is not fully transparent and lies in front of the eye plane, in
// exact visibility order, with its corners (classified for colour interpolation) and its projected
// polygons; and the per-vertex records of coherent projection gathered along it. The walk comes in
// runs of consecutive cells that may be walked in parallel and put together in order, so the
// cells come out in the same order for any thread count.
#pragma once

#include "core/brick_grid.h"
#include "core/cell_geometry.h"
#include "core/classification.h"
#include "core/frame.h"
#include "core/grid_projection.h"
#include "core/pixel_centre_culling.h"
#include "core/spec.h"
#include "core/visibility_order.h"
#include "core/volume.h"

#include <cstdint>
#include <functional>
#include <vector>

namespace dvr {

// Called per cell the walk keeps, with its corners (classified for colour interpolation) and projection.
using ProjectedCellVisitor = std::function<void(const glm::ivec3 &cell, const CellBox &box,
                                                const CellCorners &corners, const CellProjection &projection)>;

// The walk in visibility order (k outer, then j, then i, each along its axis's order), cut into
// runs of whole rows of cells (fixed by the volume's size alone, never by the thread count).
// The bricks of 8^3 cells that the transfer function makes transparent (core/brick_grid.h) are
// decided slab by slab before walking, so a transparent brick's cells cost one lookup each
// instead of the per-cell test; the cells skipped are exactly those the per-cell test skips (an
// undecided brick is tested cell by cell). Once the bricks are decided the walk is const: runs
// may be walked on several threads at once.
class CellWalk {
  public:
    CellWalk(const RenderSpec &spec, const Volume &volume);

    // Decides the bricks of slab bk in [0, brick_slabs()); slabs are independent (callers may
    // decide them in parallel), and every slab must be decided before any run is walked.
    int brick_slabs() const { return bricks_.slabs(); }
    void decide_bricks(int bk);

    std::size_t runs() const { return runs_; }

    struct RunCounts {
        std::int64_t cells = 0;  // not transparent, in front of the eye plane
        std::int64_t culled = 0; // of those, left out by the culling (not visited)
    };
    // Visits the kept cells of run r in order. With `culling`, a cell that can cover no pixel
    // centre (its corners' bounding box holds none, or none of its front faces' projections may
    // cover one: every projected polygon lies inside both) is counted as culled and not visited.
    RunCounts walk_run(std::size_t r, const ProjectedCellVisitor &visit,
                       const PixelCentreCulling *culling = nullptr) const;

  private:
    const RenderSpec &spec_;
    const Volume &volume_;
    Classifier classifier_;
    GridProjection grid_;
    GridPlanes planes_;  // each cell's box, as cell_box gives it
    VisibilityOrder order_;
    BrickGrid bricks_;
    std::size_t rows_per_run_ = 1, runs_ = 0;
};

// The whole walk on the calling thread, in order (what the runs give one after the other).
void for_each_projected_cell(const RenderSpec &spec, const Volume &volume, const ProjectedCellVisitor &visit);

// The per-vertex records of coherent projection for a whole rendering (one pass, in visibility order).
std::vector<VertexRecord> coherent_projection_vertex_records(const RenderSpec &spec, const Volume &volume);

}  // namespace dvr
