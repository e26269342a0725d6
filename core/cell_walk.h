// The walk over a volume's cells that polygon projection draws, written once for the software base
// and the GL path: every cell that is not fully transparent and lies in front of the eye plane, in
// exact visibility order, with its corners (classified for colour interpolation) and its projected
// polygons; and the per-vertex records of coherent projection gathered along it.
#pragma once

#include "core/cell_geometry.h"
#include "core/classification.h"
#include "core/frame.h"
#include "core/spec.h"
#include "core/volume.h"

#include <functional>
#include <vector>

namespace dvr {

// Every cell that is not fully transparent and lies in front of the eye plane, in visibility
// order, with its corners (classified for colour interpolation) and projection: the walk that the
// GL coherent projection draws and the vertex records come from.
using ProjectedCellVisitor = std::function<void(const glm::ivec3 &cell, const CellBox &box,
                                                const CellCorners &corners, const CellProjection &projection)>;
void for_each_projected_cell(const RenderSpec &spec, const Volume &volume, const ProjectedCellVisitor &visit);

// The per-vertex records of coherent projection for a whole rendering (one pass, in visibility order).
std::vector<VertexRecord> coherent_projection_vertex_records(const RenderSpec &spec, const Volume &volume);

}  // namespace dvr
