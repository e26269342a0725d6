#include "compare/convergence_order.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include <fmt/format.h>

namespace dvr {

namespace {

struct LineFit {
    double slope = 0.0, intercept = 0.0;
};

// Least squares y = slope x + intercept, in double (a handful of points).
LineFit fit_line(const std::vector<double> &x, const std::vector<double> &y, std::size_t first, std::size_t count) {
    double mx = 0.0, my = 0.0;
    for (std::size_t i = first; i < first + count; ++i) mx += x[i], my += y[i];
    mx /= count, my /= count;
    double sxy = 0.0, sxx = 0.0;
    for (std::size_t i = first; i < first + count; ++i) sxy += (x[i] - mx) * (y[i] - my), sxx += (x[i] - mx) * (x[i] - mx);
    LineFit f;
    f.slope = sxx > 0.0 ? sxy / sxx : 0.0;
    f.intercept = my - f.slope * mx;
    return f;
}

}  // namespace

OrderFit fit_convergence_order(std::vector<double> steps, std::vector<double> errors, double floor,
                               double agreement) {
    OrderFit fit;
    std::vector<std::size_t> order(steps.size());
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return steps[a] < steps[b]; });
    std::vector<double> x, y;
    std::size_t at_floor = 0;
    for (std::size_t i : order) {
        if (!(errors[i] > floor) || !(steps[i] > 0.0)) {
            ++at_floor;
            continue;
        }
        x.push_back(std::log(steps[i]));
        y.push_back(std::log(errors[i]));
    }
    if (at_floor > 0)
        fit.note = fmt::format("{} point(s) at or below the reference's error floor {:.3g} left out", at_floor, floor);
    for (std::size_t i = 0; i + 1 < x.size(); ++i)
        fit.local_orders.push_back(x[i + 1] != x[i] ? (y[i + 1] - y[i]) / (x[i + 1] - x[i])
                                                    : std::numeric_limits<double>::quiet_NaN());
    if (x.size() < 2) {
        if (!fit.note.empty()) fit.note += "; ";
        fit.note += "fewer than two steps above the floor: no order";
        return fit;
    }
    // The asymptotic range: every point, less the coarsest ones while the coarsest lies off the fit of
    // the finer ones by more than the factor `agreement` allows (a pre-asymptotic step). Fine steps
    // scatter about the line (the sampling phase at the ray ends moves with the step), so the fit is
    // over as many points as the line explains, never fewer than three where three are given.
    std::size_t count = x.size();
    while (count > 3) {
        LineFit finer = fit_line(x, y, 0, count - 1);
        const double residual = y[count - 1] - (finer.slope * x[count - 1] + finer.intercept);
        if (std::fabs(residual) <= std::log(agreement)) break;
        --count;
    }
    LineFit best = fit_line(x, y, 0, count);
    double best_deviation = 0.0;
    for (std::size_t i = 0; i < count; ++i)
        best_deviation = std::max(best_deviation, std::exp(std::fabs(y[i] - (best.slope * x[i] + best.intercept))));
    fit.defined = true;
    fit.order = best.slope;
    fit.constant = std::exp(best.intercept);
    fit.first = 0;
    fit.count = count;
    fit.max_deviation = best_deviation;
    if (count < x.size()) {
        if (!fit.note.empty()) fit.note += "; ";
        fit.note += fmt::format("the {} coarsest step(s) lie outside the asymptotic range", x.size() - count);
    }
    return fit;
}

bool transparent_at_boundary(const Volume &volume, const TransferFunction &tf) {
    const glm::ivec3 n = volume.dims;
    if (n.x < 2 || n.y < 2 || n.z < 2) return false;
    // The faces of the box: for each axis, the planes at index 0 and n-1; every face cell of a plane
    // (its four corners) must classify to opacity 0 over the range of its corner values.
    for (int axis = 0; axis < 3; ++axis) {
        const int u = (axis + 1) % 3, v = (axis + 2) % 3;
        for (int side : {0, n[axis] - 1}) {
            for (int b = 0; b + 1 < n[v]; ++b)
                for (int a = 0; a + 1 < n[u]; ++a) {
                    float lo = std::numeric_limits<float>::infinity(), hi = -lo;
                    for (int corner = 0; corner < 4; ++corner) {
                        glm::ivec3 p;
                        p[axis] = side;
                        p[u] = a + (corner & 1);
                        p[v] = b + (corner >> 1);
                        float value = volume.at(p.x, p.y, p.z);
                        lo = std::min(lo, value), hi = std::max(hi, value);
                    }
                    if (!tf.transparent_over(lo, hi)) return false;
                }
        }
    }
    return true;
}

ExpectedOrder expected_step_order(Preset preset, SamplingOrigin origin, bool boundary_transparent) {
    ExpectedOrder e;
    switch (preset) {
        case Preset::raycast:
        case Preset::volume_texture:
            e.applies = true;
            if (origin == SamplingOrigin::midpoint) {
                e.order = 2.0;
                e.reason = "midpoint rule whose segments tile each ray from its entry to its exit: no first-order "
                           "term at the volume's surface, transparent or not";
            } else if (boundary_transparent) {
                e.order = 2.0;
                e.reason = "left Riemann sum whose integrand vanishes where every ray enters and leaves (the "
                           "volume's surface is transparent): the first-order term cancels (Euler-Maclaurin)";
            } else {
                e.order = 1.0;
                e.reason = "left Riemann sum; the volume's surface is not transparent, so the first-order term "
                           "(half the difference of the integrand's end values) remains";
            }
            break;
        case Preset::shear_warp:
            e.reason = "shear_warp samples on the volume's slices: its convergence parameter is the grid spacing, "
                       "not the step";
            break;
        default:
            e.reason = fmt::format("{} does not sample at a step: the step is not its convergence parameter",
                                   to_string(preset));
    }
    return e;
}

}  // namespace dvr
