// The measured order of convergence of a sweep of the step: error ~ C step^p, p fitted by least
// squares on log(error) against log(step) over the asymptotic range (the finest steps, as far towards
// the coarse end as the fit of the finer ones predicts them), leaving out errors at the reference's own
// floor. Beside it, the order the theory expects for the scene: a left Riemann sum (regular samples,
// texture slices) is first order in general, and second order when the integrand
// vanishes at both ends of every ray (Euler-Maclaurin: the first-order term is half the difference
// of the end values), which holds when rays enter and leave the volume through transparent space.
#pragma once

#include "core/spec.h"
#include "core/volume.h"

#include <string>
#include <vector>

namespace dvr {

struct OrderFit {
    bool defined = false;       // fewer than two usable points: no fit
    double order = 0.0;         // the fitted p
    double constant = 0.0;      // C
    std::size_t first = 0;      // the range used, indices into the series sorted from fine to coarse
    std::size_t count = 0;      // points in the range
    double max_deviation = 1.0; // the largest factor between a point's error and the fit, in the range
    std::vector<double> local_orders;  // between successive steps, fine to coarse (NaN where undefined)
    std::string note;           // why points were left out, or why there is no fit
};

// steps and errors in any order; errors at or below `floor` (the reference's own error, times a
// safety factor) are left out. The coarsest points are left out while each lies off the fit of the
// finer ones by more than the factor `agreement` (2 by default: a point where the error is half or
// twice what the finer steps' order predicts is not yet asymptotic).
OrderFit fit_convergence_order(std::vector<double> steps, std::vector<double> errors, double floor,
                               double agreement = 2.0);

// Whether every ray enters and leaves the volume through transparent space: every cell face on the
// box's surface classifies to opacity 0 over the range of its corner values.
bool transparent_at_boundary(const Volume &volume, const TransferFunction &transfer_function);

struct ExpectedOrder {
    bool applies = false;  // the step is a convergence parameter of this preset
    double order = 0.0;
    std::string reason;
};

// The order a step sweep of this preset under this sampling origin should show on this scene.
ExpectedOrder expected_step_order(Preset preset, SamplingOrigin origin, bool boundary_transparent);

}  // namespace dvr
