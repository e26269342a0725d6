#include "core/pixel_centre_culling.h"

#include <algorithm>
#include <cmath>

namespace dvr {

namespace {

// The candidate centres along one axis: the integers c in [lo, hi) of the rectangle whose centre
// c + pixel_center lies within [min - margin, max + margin]; empty when lo >= hi.
void candidates(double min, double max, double margin, double pixel_center, int r0, int r1, double &lo,
                double &hi) {
    lo = std::max(double(r0), std::ceil(min - margin - pixel_center));
    hi = std::min(double(r1), std::floor(max + margin - pixel_center) + 1.0);
}

}  // namespace

double PixelCentreCulling::margin(double magnitude) const {
    const double rect = std::max({std::abs(double(rect_.x0)), std::abs(double(rect_.x1)), std::abs(double(rect_.y0)),
                                  std::abs(double(rect_.y1))});
    return 1.0 / 128.0 + tolerance_.relative * (magnitude + rect);
}

bool PixelCentreCulling::box_may_cover(double xmin, double xmax, double ymin, double ymax) const {
    if (std::isnan(xmin) || std::isnan(xmax) || std::isnan(ymin) || std::isnan(ymax)) return true;
    const double m = margin(std::max({std::abs(xmin), std::abs(xmax), std::abs(ymin), std::abs(ymax)}));
    double x_lo, x_hi, y_lo, y_hi;
    candidates(xmin, xmax, m, pixel_center_, rect_.x0, rect_.x1, x_lo, x_hi);
    candidates(ymin, ymax, m, pixel_center_, rect_.y0, rect_.y1, y_lo, y_hi);
    return x_lo < x_hi && y_lo < y_hi;
}

bool PixelCentreCulling::polygon_may_cover(const glm::dvec2 *p, std::size_t n) const {
    if (n == 0) return false;
    double xmin = p[0].x, xmax = p[0].x, ymin = p[0].y, ymax = p[0].y;
    for (std::size_t k = 1; k < n; ++k) {
        xmin = std::min(xmin, p[k].x);
        xmax = std::max(xmax, p[k].x);
        ymin = std::min(ymin, p[k].y);
        ymax = std::max(ymax, p[k].y);
    }
    for (std::size_t k = 0; k < n; ++k)
        if (std::isnan(p[k].x) || std::isnan(p[k].y)) return true;
    const double m = margin(std::max({std::abs(xmin), std::abs(xmax), std::abs(ymin), std::abs(ymax)}));
    double x_lo, x_hi, y_lo, y_hi;
    candidates(xmin, xmax, m, pixel_center_, rect_.x0, rect_.x1, x_lo, x_hi);
    candidates(ymin, ymax, m, pixel_center_, rect_.y0, rect_.y1, y_lo, y_hi);
    if (!(x_lo < x_hi && y_lo < y_hi)) return false;
    if (n < 3 || (x_hi - x_lo) * (y_hi - y_lo) > tolerance_.max_candidates) return true;

    // Orientation from twice the signed area, relative to p[0]. Each term's rounding is within a
    // few ulps of extent^2; an area not far above that (a polygon collapsed to a segment) gives
    // no sure orientation, and only the box decides.
    double area2 = 0.0;
    for (std::size_t k = 1; k + 1 < n; ++k) {
        const glm::dvec2 a = p[k] - p[0], b = p[k + 1] - p[0];
        area2 += a.x * b.y - a.y * b.x;
    }
    const double extent = std::max(xmax - xmin, ymax - ymin);
    if (!(std::abs(area2) > 1e-12 * double(n) * extent * extent)) return true;
    const double orientation = area2 > 0.0 ? 1.0 : -1.0;

    // A centre q lies in the polygon grown by the square [-m, m]^2 when, for every edge a -> b
    // with outward normal v, v . (q - a) <= m (|v.x| + |v.y|) (the grown polygon's other sides are
    // the box's, tested above by the candidate ranges).
    for (double y = y_lo; y < y_hi; ++y)
        for (double x = x_lo; x < x_hi; ++x) {
            const glm::dvec2 q(x + pixel_center_, y + pixel_center_);
            bool inside = true;
            for (std::size_t k = 0; k < n && inside; ++k) {
                const glm::dvec2 &a = p[k], &b = p[(k + 1) % n];
                const glm::dvec2 v = orientation * glm::dvec2(b.y - a.y, a.x - b.x);
                inside = glm::dot(v, q - a) <= m * (std::abs(v.x) + std::abs(v.y));
            }
            if (inside) return true;
        }
    return false;
}

}  // namespace dvr
