// Polygon scan conversion with an edge table and an active edge table (the paper's procedure
// composite sub-volume, step 2). Pixel (x, y) is covered when its centre (x + c, y + c) is inside;
// a centre exactly on an edge goes by the top-left rule: on a left edge or a top (horizontal, upper)
// edge it is inside, on a right or bottom edge outside, so polygons sharing an edge cover each of
// its pixels exactly once. FillRule::top_left first snaps vertices to the hardware's sub-pixel grid.
#pragma once

#include "core/check.h"
#include "core/spec.h"

#include <glm/glm.hpp>

#include <array>
#include <cstdint>
#include <vector>

namespace dvr {

// Sub-pixel precision of the snapped rule, as in Mesa's llvmpipe (lp_rast.h FIXED_ORDER 8).
// Coordinates are held as int64 in units of 2^-8 pixel; an edge evaluation multiplies two
// coordinate differences, so |coordinate| < 2^30 units (2^22 pixels) keeps products below 2^62.
constexpr int kSubpixelBits = 8;
constexpr std::int64_t kSubpixelScale = std::int64_t(1) << kSubpixelBits;
constexpr double kMaxSnappedCoordinate = double(std::int64_t(1) << 22);  // pixels

struct PixelRect {
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // [x0, x1) x [y0, y1)
};

// A span of covered pixels on one row: x in [x_begin, x_end).
struct Span {
    int y = 0;
    int x_begin = 0;
    int x_end = 0;
};

// Pixels a small polygon covers, among the candidate box [x0, x0 + columns) x [y0, y0 + rows):
// pixel (x, y) is covered when bit (y - y0) * columns + (x - x0) of `bits` is set.
struct CentreCoverage {
    int x0 = 0, y0 = 0, columns = 0, rows = 0;
    std::uint32_t bits = 0;
};

// ceil(v) as an int for |v| < 2^31 (not NaN): truncation and one comparison, where std::ceil is a
// longer emulation on baseline x86-64. Rounds the sides of a box to its first pixel centres.
inline int small_ceil(double v) {
    const int t = int(v);
    return t + int(double(t) < v);
}

// Bit `at` of a candidate box of `columns` columns holding at most 16 centres (as CentreCoverage's
// and volume scan conversion's coverage of a cell): its row, at / columns, and its column, at %
// columns, from a table instead of an integer division, tens of cycles a covered pixel.
struct CentreOffset {
    int row = 0, column = 0;
};
inline CentreOffset centre_offset(int at, int columns) {
    static constexpr auto kRows = [] {
        std::array<std::array<std::uint8_t, 16>, 17> rows{};
        for (int c = 1; c <= 16; ++c)
            for (int a = 0; a < 16; ++a) rows[std::size_t(c)][std::size_t(a)] = std::uint8_t(a / c);
        return rows;
    }();
    DVR_DCHECK(at >= 0 && at < 16 && columns >= 1 && columns <= 16);
    const int row = kRows[std::size_t(columns)][std::size_t(at)];
    return {row, at - row * columns};
}

// Where the horizontal line at height y crosses a convex polygon's outline, for scanline
// interpolation (Gouraud shading of a whole polygon): edge k runs from vertex k to vertex k + 1
// and is crossed at x = p_k.x + weight (p_{k+1}.x - p_k.x). Each edge is taken half-open in y,
// [min y, max y), so a line through a vertex between an upper and a lower edge meets it once, not
// once per edge. A line through the bottom vertex alone (no half-open edge reaches it) takes its
// two edges closed. Returns the number of crossings written (0 or 2; 0 when the line misses).
struct RowCrossing {
    std::size_t edge = 0;
    double weight = 0.0;
    double x = 0.0;
};
int polygon_row_crossings(const std::vector<glm::dvec2> &polygon, double y, RowCrossing (&out)[2]);

class ScanConverter {
  public:
    ScanConverter(FillRule rule, double pixel_center) : rule_(rule), center_(pixel_center) {}

    // Appends the covered spans of a polygon (any simple polygon, even-odd; ours are convex),
    // clipped to `clip`, rows from top to bottom.
    void spans(const std::vector<glm::dvec2> &polygon, const PixelRect &clip, std::vector<Span> &out) const;

    // The pixels of clip that a small polygon covers, the same as spans() gives: the candidate
    // centres of its vertex box (grown by 1/128 pixel, beyond snapping and rounding) are tested one
    // by one with spans()'s own edges, crossings and rule, without its tables and output (a
    // projected cell smaller than a pixel covers one centre or none, and the set-up per polygon
    // would cost more than the pixel). Returns false, writing nothing, when the box holds more
    // than kMaxDirectCentres candidates, the polygon has more than kMaxDirectVertices vertices or a
    // coordinate beyond kMaxDirectCoordinate: the caller then uses spans().
    static constexpr int kMaxDirectCentres = 16;
    static constexpr std::size_t kMaxDirectVertices = 8;
    static constexpr double kMaxDirectCoordinate = double(std::int64_t(1) << 22);  // pixels
    bool covered_centres(const glm::dvec2 *polygon, std::size_t n, const PixelRect &clip, CentreCoverage &out) const;
    // Whether the polygon covers pixel (x, y), as covered_centres() with that pixel for the clip
    // says, by the crossings of the row alone (a polygon near one centre of a cell: the test per
    // centre of cell coverage). False, writing nothing, where covered_centres() would be.
    bool covers_centre(const glm::dvec2 *polygon, std::size_t n, int x, int y, bool &covered) const;

    // The position a vertex is rasterized at under this rule (snapped to 1/256 for top_left).
    glm::dvec2 snap(const glm::dvec2 &p) const;

    FillRule rule() const { return rule_; }
    double pixel_center() const { return center_; }

  private:
    FillRule rule_;
    double center_;
};

}  // namespace dvr
