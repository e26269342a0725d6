#include "core/visibility_order.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace dvr {

VisibilityOrder cell_visibility_order(const View &view, const Volume &volume) {
    VisibilityOrder order;
    glm::ivec3 cells = volume.cell_dims();
    for (int a = 0; a < 3; ++a) {
        std::vector<int> &seq = order.axis[a];
        seq.resize(cells[a]);
        std::iota(seq.begin(), seq.end(), 0);
        if (view.projection == Projection::orthographic) {
            if (view.direction()[a] < 0.0) std::reverse(seq.begin(), seq.end());
            continue;
        }
        // Perspective: distance of the eye from the slab [x_m, x_m+1] (0 inside it); the sort is
        // stable, so cells at equal distance on opposite sides keep index order (no ray sees both).
        const double e = view.eye[a];
        auto key = [&](int m) {
            double lo = volume.origin[a] + m * volume.spacing[a];
            double hi = volume.origin[a] + (m + 1) * volume.spacing[a];
            return std::max({lo - e, e - hi, 0.0});
        };
        std::stable_sort(seq.begin(), seq.end(), [&](int l, int r) { return key(l) < key(r); });
    }
    return order;
}

}  // namespace dvr
