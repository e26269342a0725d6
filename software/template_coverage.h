// TemplateCoverage: under an orthographic view every cell's projected polygons are its template's
// (the first cell's decomposition) translated, so which of them may cover a pixel centre depends
// only on where that centre falls relative to the cell. A grid over the template's box holds, per
// grid box, the polygons that may cover a centre in it (within `margin` in the maximum norm:
// snapping and rounding), and the polygon, if any, that holds the whole box grown by
// `inside_margin` (so that the rasterizer covers each centre there by it, whatever its rounding);
// a cell then asks for the one or few centres its box holds, each one lookup, instead of testing
// or scan converting each of its polygons. Conservative: a polygon left out covers none of those
// centres, and a polygon said to hold a centre covers it.
#pragma once

#include "core/cell_geometry.h"

#include <glm/glm.hpp>

#include <algorithm>
#include <cstdint>
#include <vector>

namespace dvr {

class TemplateCoverage {
  public:
    // Polygons beyond this many are not told apart (usable() is false); a cell has at most 7.
    static constexpr int kMaxPolygons = 7;

    // What the grid says of one centre.
    struct Centre {
        std::uint32_t near = 0;  // bit n: polygon n may cover the centre
        int inside = -1;         // the polygon that surely covers it, or -1 (then test those near)
    };

    TemplateCoverage() = default;
    // inside_margin < 0: no polygon is said to hold a centre.
    TemplateCoverage(const CellProjection &cell_template, double margin, double inside_margin, int grid = 32);

    bool usable() const { return usable_; }
    int grid() const { return grid_; }
    // The polygons (bit n: cell_template.polygons[n]) that may cover a centre at `q`, given in the
    // template's own screen coordinates (the centre minus the cell's offset from the template).
    std::uint32_t at(const glm::dvec2 &q) const { return centre(q).near; }
    // Inline (forced: the compiler left it out of line): a cell smaller than a pixel asks once or
    // twice, and that is much of its cost.
    [[gnu::always_inline]] Centre centre(const glm::dvec2 &q) const {
        // The grid coordinates by the reciprocal of the step: a centre within a few ulps of a grid
        // line may fall in the box beside it, whose entries allow for the margins around that box,
        // far more than those ulps.
        const glm::dvec2 g = (q - origin_) * inverse_step_;
        // Outside the grown box (NaN included: the comparisons fail) no polygon is near.
        if (!(g.x >= -1e-9 && g.y >= -1e-9 && g.x <= grid_ + 1e-9 && g.y <= grid_ + 1e-9)) return {};
        const int gx = std::clamp(int(g.x), 0, grid_ - 1), gy = std::clamp(int(g.y), 0, grid_ - 1);
        const std::uint8_t e = entries_[std::size_t(gy) * grid_ + gx];
        if (e & kHeld) return {std::uint32_t(1) << (e & 7u), int(e & 7u)};
        return {e, -1};
    }

  private:
    bool usable_ = false;
    glm::dvec2 origin_{0.0}, step_{1.0}, inverse_step_{1.0};
    int grid_ = 0;
    // grid_ x grid_, x fastest: kHeld | n where polygon n holds the box (and is the only one near
    // it), else the mask of the polygons near it. A byte, so that a fine grid stays in the cache.
    static constexpr std::uint8_t kHeld = 0x80;
    std::vector<std::uint8_t> entries_;
};

}  // namespace dvr
