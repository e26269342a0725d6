// TemplateCoverage: under an orthographic view every cell's projected polygons are its template's
// (the first cell's decomposition) translated, so which of them may cover a pixel centre depends
// only on where that centre falls relative to the cell. A grid over the template's box holds, per
// grid box, the polygons that may cover a centre in it (within `margin` in the maximum norm:
// snapping and rounding); a cell then asks for the one or few centres its box holds, each one
// lookup, instead of testing or scan converting each of its polygons. Conservative: a polygon left
// out covers none of those centres.
#pragma once

#include "core/cell_geometry.h"

#include <glm/glm.hpp>

#include <algorithm>
#include <cstdint>
#include <vector>

namespace dvr {

class TemplateCoverage {
  public:
    // Polygons beyond this many are not told apart (usable() is false).
    static constexpr int kMaxPolygons = 8;

    TemplateCoverage() = default;
    TemplateCoverage(const CellProjection &cell_template, double margin, int grid = 32);

    bool usable() const { return usable_; }
    // The polygons (bit n: cell_template.polygons[n]) that may cover a centre at `q`, given in the
    // template's own screen coordinates (the centre minus the cell's offset from the template).
    // Inline: a cell smaller than a pixel asks once or twice, and that is most of its cost.
    std::uint32_t at(const glm::dvec2 &q) const {
        // The grid coordinates by the reciprocal of the step: a centre within a few ulps of a grid
        // line may fall in the box beside it, whose mask holds every polygon within the margin of
        // that box, so still every polygon near the centre.
        const glm::dvec2 g = (q - origin_) * inverse_step_;
        // Outside the grown box (NaN included: the comparisons fail) no polygon is near.
        if (!(g.x >= -1e-9 && g.y >= -1e-9 && g.x <= grid_ + 1e-9 && g.y <= grid_ + 1e-9)) return 0;
        const int gx = std::clamp(int(g.x), 0, grid_ - 1), gy = std::clamp(int(g.y), 0, grid_ - 1);
        return masks_[std::size_t(gy) * grid_ + gx];
    }

  private:
    bool usable_ = false;
    glm::dvec2 origin_{0.0}, step_{1.0}, inverse_step_{1.0};
    int grid_ = 0;
    std::vector<std::uint32_t> masks_;  // grid_ x grid_, x fastest
};

}  // namespace dvr
