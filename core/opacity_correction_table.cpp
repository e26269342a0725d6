#include "core/opacity_correction_table.h"

#include <algorithm>
#include <cmath>

namespace dvr {

OpacityCorrectionTable::OpacityCorrectionTable(float length, float unit) : length_(length), unit_(unit) {
    // p as segment_alpha<float> forms it, in float.
    const double p = double(length / unit);
    const double lo = kLowest, hi = kHighest;
    auto alpha = [&](double o) { return -std::expm1(std::log1p(-o) * p); };
    // |alpha''(o)| = |p (p - 1)| (1 - o)^(p - 2): largest at hi for p < 2, at lo from 2 on.
    const double curvature = std::abs(p * (p - 1.0)) * std::pow(1.0 - (p < 2.0 ? hi : lo), p - 2.0);
    // h^2 / 8 * curvature <= 2^-24 * alpha(lo).
    const double bound = std::ldexp(alpha(lo), -24);
    const double h = curvature > 0.0 ? std::sqrt(8.0 * bound / curvature) : hi - lo;
    const int intervals = int(std::clamp(std::ceil((hi - lo) / h), 64.0, 65536.0));
    const double spacing = (hi - lo) / intervals;
    alpha_.resize(std::size_t(intervals) + 1);
    for (int k = 0; k <= intervals; ++k) alpha_[std::size_t(k)] = float(alpha(lo + k * spacing));
    inverse_spacing_ = float(intervals / (hi - lo));
    last_ = intervals - 1;
}

}  // namespace dvr
