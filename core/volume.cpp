#include "core/volume.h"

#include <algorithm>

namespace dvr {

const char *to_string(DataModel model) { return model == DataModel::cell ? "cell" : "voxel"; }

Box Volume::box(DataModel model) const {
    Box b{origin, origin + glm::dvec3(dims - 1) * spacing};
    if (model == DataModel::voxel) {
        b.lower -= 0.5 * spacing;
        b.upper += 0.5 * spacing;
    }
    return b;
}

void Volume::update_range() {
    if (values.empty()) {
        min_value = max_value = 0.0f;
        return;
    }
    auto [lo, hi] = std::minmax_element(values.begin(), values.end());
    min_value = *lo;
    max_value = *hi;
}

}  // namespace dvr
