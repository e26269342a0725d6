// Visibility order of the cells of a regular grid (docs/rendering-model.md (14), the paper's procedure project step 1).
// Along each axis the cell indices are sorted by the distance of the cell's slab from the eye
// (orthographic: in the direction of d); nesting the three sequences (k outer, then j, then i)
// gives an exact front-to-back order, because along any ray every index moves away from the eye.
#pragma once

#include "core/view.h"
#include "core/volume.h"

#include <array>
#include <vector>

namespace dvr {

struct VisibilityOrder {
    std::array<std::vector<int>, 3> axis;  // axis[a]: cell indices along axis a, front first
};

// For `count` cells along each axis of the cell model (volume.cell_dims()).
VisibilityOrder cell_visibility_order(const View &view, const Volume &volume);

}  // namespace dvr
