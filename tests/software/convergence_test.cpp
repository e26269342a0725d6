// Convergence to `reference`: each algorithm's error as its step, slice spacing or cell size is
// halved, with the measured order checked against what theory gives (docs/convergence.md has the
// full table from bench/convergence_bench.cpp, which uses this scene). Every algorithm uses data
// interpolation, so against the reference on the same grid its error is that of its integration.
//
// Scene: Marschner-Lobb (f_M = 2, alpha = 0.25) on [0, 4]^3, a transfer function linear in every
// channel, an oblique orthographic view, 24 x 24 pixels; the reference at tolerance 1e-8 with a
// float64 accumulator, far below every error measured here (the smallest is ~3e-5).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "bench/convergence_scene.h"
#include "core/generators.h"
#include "software/render_software.h"

namespace dvr {
namespace {

using namespace convergence;

// RMS over every pixel and channel.
double rms_error(const Image &a, const Image &b) {
    double sum = 0.0;
    for (size_t n = 0; n < a.pixels.size(); ++n)
        for (int c = 0; c < 4; ++c) {
            double d = double(a.pixels[n][c]) - double(b.pixels[n][c]);
            sum += d * d;
        }
    return std::sqrt(sum / (4.0 * a.pixels.size()));
}

struct Level {
    double h, error;
};

// Least-squares slope of log(error) on log(h) over all levels: one ratio alone depends on where
// the samples happen to fall at each level (the phase of the last partial step), the fit averages it.
double fitted_order(const std::vector<Level> &levels) {
    double sx = 0, sy = 0, sxx = 0, sxy = 0, n = double(levels.size());
    for (const Level &l : levels) {
        double x = std::log(l.h), y = std::log(l.error);
        sx += x;
        sy += y;
        sxx += x * x;
        sxy += x * y;
    }
    return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}
double order_between(const Level &coarse, const Level &fine) {
    return std::log(coarse.error / fine.error) / std::log(coarse.h / fine.h);
}

Image render(const RenderSpec &spec, const Volume &volume) {
    return render_software(spec, volume, nullptr, 2).image;
}

TEST(Convergence, ReferenceIsFarBelowTheErrorsMeasured) {
    // The oracle: at tolerance 1e-6 and 1e-8 the reference agrees within the looser bound.
    Volume volume = smooth_field(21);
    RenderSpec loose = scene(Preset::reference);
    loose.algorithm.tolerance = 1e-6;
    EXPECT_LE(rms_error(render(loose, volume), render(scene(Preset::reference), volume)), 1e-6);
}

std::vector<Level> step_series(Preset preset) {
    Volume volume = smooth_field(21);
    Image ref = render(scene(Preset::reference), volume);
    std::vector<Level> levels;
    for (double dt : {0.4, 0.2, 0.1, 0.05, 0.025}) {
        RenderSpec s = scene(preset);
        s.algorithm.step = dt;
        levels.push_back({dt, rms_error(render(s, volume), ref)});
    }
    return levels;
}

void expect_decreasing(const std::vector<Level> &levels) {
    for (size_t n = 1; n < levels.size(); ++n)
        EXPECT_LT(levels[n].error, levels[n - 1].error) << "level " << n;
}

TEST(Convergence, RaycastIsFirstOrderInTheStep) {
    // Left Riemann sum (docs/rendering-model.md (6)): each sample stands for [t_k, t_k + dt), so the error is O(dt),
    // from the integrand's variation over a step and from the last step overrunning t_exit.
    // Measured 1.02 (docs/convergence.md); band [0.8, 1.3].
    std::vector<Level> levels = step_series(Preset::raycast);
    expect_decreasing(levels);
    double order = fitted_order(levels);
    EXPECT_GE(order, 0.8);
    EXPECT_LE(order, 1.3);
}

TEST(Convergence, VolumeTextureIsFirstOrderInTheSliceSpacing) {
    // The same sum with samples on planes k dt from the eye (orthographic: t_0 = 0). Measured 0.97.
    std::vector<Level> levels = step_series(Preset::volume_texture);
    expect_decreasing(levels);
    double order = fitted_order(levels);
    EXPECT_GE(order, 0.8);
    EXPECT_LE(order, 1.3);
}

// The grid refined on the same field and world box: 11, 21, 41, 81 points per axis (cell size 0.4
// to 0.05), each algorithm against the reference on its own grid.
std::vector<Level> grid_series(Preset preset, CellFaceRule rule, FillRule fill = FillRule::exact) {
    std::vector<Level> levels;
    for (int n : {11, 21, 41, 81}) {
        Volume volume = smooth_field(n);
        RenderSpec s = scene(preset);
        s.algorithm.cell_face_rule = rule;
        s.algorithm.fill_rule = fill;
        levels.push_back(
            {kBoxSize / (n - 1), rms_error(render(s, volume), render(scene(Preset::reference), volume))});
    }
    return levels;
}

TEST(Convergence, CellFaceRulesAreSecondOrderInTheCellSize) {
    // One segment per cell, the rule seeing only the front and back points: per cell the error is
    // O(h^3) (average_data and average_color are midpoint / trapezoid rules on the optical depth and
    // emission; preintegrated is exact for f linear, and the trilinear f departs from linear by
    // O(h^2) over a length h), so over the O(1/h) cells of a ray O(h^2). Measured: 1.53, 1.74, 1.94
    // between successive levels; the coarse levels are not yet asymptotic, so the band is for the
    // two finest levels, [1.7, 2.3], and the fit over all levels must exceed 1.5.
    for (CellFaceRule rule :
         {CellFaceRule::average_data, CellFaceRule::average_color, CellFaceRule::preintegrated}) {
        std::vector<Level> levels = grid_series(Preset::raycast_cellface, rule);
        expect_decreasing(levels);
        double last = order_between(levels[2], levels[3]);
        EXPECT_GE(last, 1.7) << to_string(rule);
        EXPECT_LE(last, 2.3) << to_string(rule);
        EXPECT_GE(fitted_order(levels), 1.5) << to_string(rule);
    }
}

TEST(Convergence, ShearWarpIsFirstOrderInTheSliceSpacing) {
    // Samples on the principal axis' grid planes, each standing for s_a / |d_a| (a left Riemann sum
    // whose step is the slice spacing, with side entries and exits uncovered or overrun): O(h).
    // Measured 1.13.
    std::vector<Level> levels = grid_series(Preset::shear_warp, CellFaceRule::average_data);
    expect_decreasing(levels);
    double order = fitted_order(levels);
    EXPECT_GE(order, 0.8);
    EXPECT_LE(order, 1.3);
}

TEST(Convergence, CoherentProjectionIsFirstOrderInTheCellSize) {
    // Vertex colours interpolated linearly across each projected polygon while the thickness L is
    // linear there: alpha = 1 - exp(-tau L) is not, and its linear interpolation errs by O(tau^2 h^2)
    // per cell (the curvature of the exponential over a thickness range O(h)), so O(h) over the O(1/h)
    // cells of a ray; the bilinear face data adds only O(h^2). Measured 1.03 with the hardware's
    // fill rule (top_left) and the coherent polygonalization.
    std::vector<Level> levels =
        grid_series(Preset::coherent_projection, CellFaceRule::average_data, FillRule::top_left);
    expect_decreasing(levels);
    double order = fitted_order(levels);
    EXPECT_GE(order, 0.8);
    EXPECT_LE(order, 1.3);
}

TEST(Convergence, CoherentProjectionDoesNotConvergeWithImageResolution) {
    // Against raycast_cellface with the same rule, at 24, 48, 96 and 192 pixels: the difference is
    // the vertex interpolation inside each polygon, a function of the screen position alone, so
    // finer pixels only sample it more densely. Measured RMS 6.1e-3, 5.8e-3, 5.9e-3, 5.9e-3 (order
    // 0.02): the fitted order must stay within 0.3 of zero and the error above 1e-3.
    Volume volume = smooth_field(11);
    std::vector<Level> levels;
    for (int px : {24, 48, 96, 192}) {
        RenderSpec cp = scene(Preset::coherent_projection, px);
        cp.algorithm.fill_rule = FillRule::top_left;
        levels.push_back(
            {24.0 / px, rms_error(render(cp, volume), render(scene(Preset::raycast_cellface, px), volume))});
        EXPECT_GT(levels.back().error, 1e-3) << px << " pixels";
    }
    EXPECT_LT(std::abs(fitted_order(levels)), 0.3);
}

}  // namespace
}  // namespace dvr
