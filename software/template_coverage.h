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
    std::uint32_t at(const glm::dvec2 &q) const;

  private:
    bool usable_ = false;
    glm::dvec2 origin_{0.0}, step_{1.0};
    int grid_ = 0;
    std::vector<std::uint32_t> masks_;  // grid_ x grid_, x fastest
};

}  // namespace dvr
