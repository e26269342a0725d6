#include "core/transfer_function.h"

#include <algorithm>
#include <cmath>

namespace dvr {

TransferFunction::TransferFunction(std::vector<ControlPoint> points, double opacity_unit_length)
    : points_(std::move(points)), unit_(opacity_unit_length) {}

namespace {

// Index of the last control point with scalar <= f (-1 when f is below the first).
template <typename Real>
int segment_index(const std::vector<ControlPoint> &points, Real f) {
    auto it = std::upper_bound(points.begin(), points.end(), f,
                               [](Real value, const ControlPoint &p) { return value < p.scalar; });
    return static_cast<int>(it - points.begin()) - 1;
}

}  // namespace

glm::dvec4 TransferFunction::evaluate(double f) const {
    if (points_.empty()) return glm::dvec4(0.0);
    int i = segment_index(points_, f);
    if (i < 0) return glm::dvec4(points_.front().rgb, points_.front().opacity);
    if (i + 1 >= static_cast<int>(points_.size()))
        return glm::dvec4(points_.back().rgb, points_.back().opacity);
    const ControlPoint &a = points_[i], &b = points_[i + 1];
    double w = (f - a.scalar) / (b.scalar - a.scalar);  // b.scalar > a.scalar: i is the last <= f
    return glm::mix(glm::dvec4(a.rgb, a.opacity), glm::dvec4(b.rgb, b.opacity), w);
}

glm::vec4 TransferFunction::evaluate(float f) const {
    if (points_.empty()) return glm::vec4(0.0f);
    int i = segment_index(points_, f);
    if (i < 0) return glm::vec4(glm::vec3(points_.front().rgb), float(points_.front().opacity));
    if (i + 1 >= static_cast<int>(points_.size()))
        return glm::vec4(glm::vec3(points_.back().rgb), float(points_.back().opacity));
    const ControlPoint &a = points_[i], &b = points_[i + 1];
    float w = float((f - a.scalar) / (b.scalar - a.scalar));
    glm::vec4 va(glm::vec3(a.rgb), float(a.opacity)), vb(glm::vec3(b.rgb), float(b.opacity));
    return va + (vb - va) * w;
}

double TransferFunction::extinction_of_opacity(double o) const {
    if (o >= 1.0) return std::numeric_limits<double>::infinity();
    return -std::log1p(-o) / unit_;
}

double TransferFunction::segment_alpha(double o, double length) const {
    if (length <= 0.0 || o <= 0.0) return 0.0;
    if (o >= 1.0) return 1.0;
    return -std::expm1(std::log1p(-o) * (length / unit_));
}

double TransferFunction::max_opacity(double lo, double hi) const {
    if (points_.empty()) return 0.0;
    // Piecewise linear: the maximum over [lo, hi] is at lo, hi or a control point inside.
    double m = std::max(evaluate(lo).a, evaluate(hi).a);
    for (const ControlPoint &p : points_)
        if (p.scalar >= lo && p.scalar <= hi) m = std::max(m, p.opacity);
    return m;
}

}  // namespace dvr
