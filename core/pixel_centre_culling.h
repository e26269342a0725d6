// PixelCentreCulling: whether a convex polygon on the screen can cover a pixel centre of a
// rectangle of pixels once a rasterizer has snapped its vertices, so that polygon projection can
// leave out cells, polygons and triangles that would draw nothing. Conservative: it answers "may
// cover" whenever a centre lies within a margin of the closed polygon (the snapping's 1/512 pixel
// per coordinate, float rounding of the vertex positions, and a factor of safety), so a polygon it
// culls covers no centre under any fill rule, and culling it changes no pixel.
#pragma once

#include <glm/glm.hpp>

#include <cstddef>

namespace dvr {

class PixelCentreCulling {
  public:
    // Pixels x in [x0, x1), y in [y0, y1) of the screen, centres at (x + pixel_center, y +
    // pixel_center).
    struct Rect {
        int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    };
    // What the rasterizer receives beyond the positions given, and how much testing pays.
    struct Tolerance {
        // The margin's share of the coordinates' magnitude: 2^-20 where the rasterizer receives
        // float positions through a float window transform (the GL path: each rounding within
        // 2^-24 of the magnitude, 16 times over); 0 where it scan converts the doubles given (the
        // software base).
        double relative = 1.0 / 1048576.0;
        // More candidate centres than this: "may cover" without testing each (a large polygon
        // almost surely covers one, and testing each would cost more than drawing it).
        double max_candidates = 64.0;
    };
    PixelCentreCulling(Rect rect, double pixel_center, Tolerance tolerance)
        : rect_(rect), pixel_center_(pixel_center), tolerance_(tolerance) {}
    // The GL path's tolerance (the defaults above).
    PixelCentreCulling(Rect rect, double pixel_center) : PixelCentreCulling(rect, pixel_center, Tolerance{}) {}

    // The margin, in pixels, by which a vertex at screen coordinates up to `magnitude` (absolute,
    // or the rectangle's size if larger) may move before the rasterizer decides coverage: 1/128
    // pixel (4 times the snapping to 1/256 of llvmpipe and of the software base's scan converter,
    // which moves a vertex by at most 1/512 per coordinate) plus Tolerance::relative of the
    // magnitude.
    double margin(double magnitude) const;

    // Whether the axis-aligned box [xmin, xmax] x [ymin, ymax], grown by margin() of its own
    // coordinates, holds a pixel centre of the rectangle. False only when it provably does not (a
    // NaN coordinate answers true).
    bool box_may_cover(double xmin, double xmax, double ymin, double ymax) const;

    // Whether the convex polygon of `n` vertices (cyclic order, either orientation) may cover a
    // pixel centre of the rectangle: a centre within margin() of the closed polygon in the
    // maximum norm (inside the polygon grown by a square of that half-size, which holds every
    // polygon whose vertices moved by at most that much). Polygons with more candidate centres
    // than the test examines one by one, and polygons too thin for their orientation to be sure,
    // answer true.
    bool polygon_may_cover(const glm::dvec2 *points, std::size_t n) const;

  private:
    Rect rect_;
    double pixel_center_;
    Tolerance tolerance_;
};

}  // namespace dvr
