#include "core/transfer_function.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace dvr {

TransferFunction::TransferFunction(std::vector<ControlPoint> points, double opacity_unit_length)
    : points_(std::move(points)), unit_(opacity_unit_length) {
    prepare();
}

void TransferFunction::prepare() {
    scalars_f_.clear();
    values_f_.clear();
    for (const ControlPoint &p : points_) {
        scalars_f_.push_back(float(p.scalar));
        values_f_.push_back(glm::vec4(glm::vec3(p.rgb), float(p.opacity)));
    }
    slopes_f_.assign(points_.size(), glm::vec4(0.0f));
    for (size_t n = 0; n + 1 < points_.size(); ++n)
        if (points_[n + 1].scalar > points_[n].scalar)
            slopes_f_[n] = glm::vec4((glm::dvec4(points_[n + 1].rgb, points_[n + 1].opacity) -
                                      glm::dvec4(points_[n].rgb, points_[n].opacity)) /
                                     (points_[n + 1].scalar - points_[n].scalar));
    // Opacity is piecewise linear, so it is 0 on a maximal run of consecutive zero-opacity points
    // [s_a, s_b] and nowhere else (isolated scalars aside). At the run's upper end, a step to a
    // non-zero point at the same scalar makes that scalar non-zero (the later point holds): the
    // interval is open there.
    zero_intervals_.clear();
    const double inf = std::numeric_limits<double>::infinity();
    const size_t n = points_.size();
    for (size_t a = 0; a < n;) {
        if (points_[a].opacity != 0.0) {
            ++a;
            continue;
        }
        size_t b = a;
        while (b + 1 < n && points_[b + 1].opacity == 0.0) ++b;
        ZeroInterval z;
        z.lo = a == 0 ? -inf : points_[a].scalar;
        z.hi = b + 1 == n ? inf : points_[b].scalar;
        z.hi_open = b + 1 < n && points_[b + 1].scalar == points_[b].scalar;
        zero_intervals_.push_back(z);
        a = b + 1;
    }
}

bool TransferFunction::transparent_over(double lo, double hi) const {
    for (const ZeroInterval &z : zero_intervals_)
        if (lo >= z.lo && (z.hi_open ? hi < z.hi : hi <= z.hi)) return true;
    return false;
}

bool TransferFunction::meets_zero_opacity(double lo, double hi) const {
    for (const ZeroInterval &z : zero_intervals_)
        if (hi >= z.lo && (z.hi_open ? lo < z.hi : lo <= z.hi)) return true;
    return false;
}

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
    const int n = static_cast<int>(scalars_f_.size());
    if (n == 0) return glm::vec4(0.0f);
    // Linear scan: transfer functions have a handful of points. i = last point with scalar <= f.
    int i = -1;
    while (i + 1 < n && scalars_f_[i + 1] <= f) ++i;
    if (i < 0) return values_f_.front();
    if (i + 1 >= n) return values_f_.back();
    return values_f_[i] + slopes_f_[i] * (f - scalars_f_[i]);
}

TransferFunction::FloatPieces TransferFunction::float_pieces(float lo, float hi) const {
    const int n = static_cast<int>(scalars_f_.size());
    if (n == 0 || !(lo <= hi)) return {};
    // 2^-18 of the larger magnitude (a product by a power of two: ldexp's value, without its call).
    const float margin = std::max(std::abs(lo), std::abs(hi)) * 0x1p-18f;
    const float a = lo - margin, b = hi + margin;
    if (!std::isfinite(a) || !std::isfinite(b)) return {};
    // As evaluate(float): the piece of f is the last point with scalar <= f (the points are
    // sorted), so the count of points at or below f, less one: for a few points counted without a
    // branch (a search's exit is a mispredicted branch in about every cell), else found for a,
    // then from there for b.
    if (n <= 16) {
        int first = -1, last = -1;
        for (int p = 0; p < n; ++p) {
            first += scalars_f_[p] <= a ? 1 : 0;
            last += scalars_f_[p] <= b ? 1 : 0;
        }
        return {first, last};
    }
    int first = -1;
    while (first + 1 < n && scalars_f_[first + 1] <= a) ++first;
    int last = first;
    while (last + 1 < n && scalars_f_[last + 1] <= b) ++last;
    return {first, last};
}

int TransferFunction::float_piece(float lo, float hi) const {
    // Every f in [a, b] finds the same piece when no point lies in (a, b].
    const FloatPieces p = float_pieces(lo, hi);
    return p.first == p.last ? p.first : kNoPiece;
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
