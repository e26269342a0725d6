#include "software/integrators.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace dvr {

int ObjectSliceSampling::principal_axis(const glm::dvec3 &direction, const glm::dvec3 &spacing) {
    glm::dvec3 v = glm::abs(direction / spacing);
    int axis = 0;
    if (v.y > v[axis]) axis = 1;
    if (v.z > v[axis]) axis = 2;
    return axis;
}

namespace {

// The state of the emission-absorption ODE along a segment: dC/ds = rgb tau T, dT/ds = -tau T.
using State = std::array<double, 4>;  // C.r, C.g, C.b, T

// Inside an RK step, opacities of exactly 1 (tau infinite) are capped at 1 - 1e-15 (tau = 34.5 /
// unit) so the step stays finite; the step control then shrinks the steps towards the opaque point,
// and a step that starts there ends the segment exactly (see integrate_segment).
constexpr double kMaxReferenceOpacity = 1.0 - 1e-15;

}  // namespace

glm::dvec4 ReferenceIntegration::integrate_segment(const CellCorners &corners, const glm::dvec3 &a,
                                                   const glm::dvec3 &b, double length) const {
    double v[8];
    for (int n = 0; n < 8; ++n) v[n] = corners.values[n];
    const double unit = classifier_.transfer_function().opacity_unit_length();
    auto sample_at = [&](double s) {
        glm::dvec3 p = a + (b - a) * (s / length);
        return classifier_.interpolation() == Interpolation::data ? classifier_.classify(trilinear(v, p))
                                                                  : classifier_.at(corners, p);
    };
    auto derivative = [&](double s, const State &y) {
        Sample<double> smp = sample_at(s);
        double tau = -std::log1p(-std::min(smp.opacity, kMaxReferenceOpacity)) / unit;
        double w = tau * y[3];
        return State{smp.rgb.r * w, smp.rgb.g * w, smp.rgb.b * w, -w};
    };
    auto rk4 = [&](double s, const State &y, double h) {
        State k1 = derivative(s, y), y2, y3, y4;
        for (int n = 0; n < 4; ++n) y2[n] = y[n] + 0.5 * h * k1[n];
        State k2 = derivative(s + 0.5 * h, y2);
        for (int n = 0; n < 4; ++n) y3[n] = y[n] + 0.5 * h * k2[n];
        State k3 = derivative(s + 0.5 * h, y3);
        for (int n = 0; n < 4; ++n) y4[n] = y[n] + h * k3[n];
        State k4 = derivative(s + h, y4);
        State out;
        for (int n = 0; n < 4; ++n) out[n] = y[n] + h / 6.0 * (k1[n] + 2.0 * k2[n] + 2.0 * k3[n] + k4[n]);
        return out;
    };

    State y{0.0, 0.0, 0.0, 1.0};
    double s = 0.0, h = length * 0.25;
    const double min_step = length * 1e-9;
    while (s < length) {
        // Opacity 1 (infinite extinction) where the step starts: everything behind is hidden and
        // the remaining transmittance takes this point's colour, alpha exactly 1 (docs/rendering-model.md (3)).
        Sample<double> here = sample_at(s);
        if (here.opacity >= 1.0) {
            for (int n = 0; n < 3; ++n) y[n] += y[3] * here.rgb[n];
            y[3] = 0.0;
            break;
        }
        h = std::min(h, length - s);
        State full = rk4(s, y, h);
        State half = rk4(s + 0.5 * h, rk4(s, y, 0.5 * h), 0.5 * h);
        double err = 0.0;
        for (int n = 0; n < 4; ++n) err = std::max(err, std::abs(half[n] - full[n]) / 15.0);
        double budget = tolerance_per_length_ * h;
        if (err <= budget || h <= min_step) {
            // Richardson extrapolation of the two estimates (fifth order).
            for (int n = 0; n < 4; ++n) y[n] = half[n] + (half[n] - full[n]) / 15.0;
            s += h;
            if (y[3] < 1e-3 * tolerance_per_length_ * length) {  // nothing behind can matter
                y[3] = 0.0;
                break;
            }
            if (err < 0.1 * budget) h *= 2.0;
        } else {
            h *= 0.5;
        }
    }
    return glm::dvec4(y[0], y[1], y[2], 1.0 - std::clamp(y[3], 0.0, 1.0));
}

}  // namespace dvr
