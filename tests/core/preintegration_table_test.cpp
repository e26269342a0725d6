// The pre-integration table (core/preintegration_table.h) against the exact rule it stands in for
// (preintegrated_segment) over random segments, against closed forms where the colour is constant
// per piece, and its convergence in the table's size.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "core/classification.h"
#include "core/preintegration_table.h"

namespace dvr {
namespace {

// The transfer functions of examples/specs/stent_raycast.json and mri_head_top.json, and a harsh
// one: a ramp of 0.5 % of the range from opacity 0.2 to 0.8 with a change of colour, and opacity
// up to 0.999.
TransferFunction stent_tf() {
    return TransferFunction({{0, {0, 0, 0}, 0},
                             {300, {0.9, 0.5, 0.3}, 0},
                             {800, {0.9, 0.6, 0.4}, 0.05},
                             {1400, {1, 1, 0.9}, 0.4},
                             {2000, {1, 1, 1}, 0.9}},
                            1.0);
}
TransferFunction mri_tf() {
    return TransferFunction({{0, {0, 0, 0}, 0},
                             {20, {.9, .7, .6}, 0},
                             {40, {.9, .7, .6}, .004},
                             {60, {.9, .7, .6}, .006},
                             {75, {.8, .5, .45}, .03},
                             {90, {.8, .5, .45}, .03},
                             {105, {1, .9, .8}, .12},
                             {118, {1, .95, .9}, .2},
                             {140, {1, .9, .7}, .01},
                             {255, {1, .9, .7}, .01}},
                            1.0);
}
TransferFunction harsh_tf() {
    return TransferFunction({{0.1, {1.0, 0.0, 0.0}, 0.0},
                             {0.3, {1.0, 0.5, 0.0}, 0.2},
                             {0.5, {0.2, 0.5, 0.9}, 0.2},
                             {0.505, {0.9, 0.9, 0.9}, 0.8},
                             {0.52, {0.1, 0.3, 0.2}, 0.05},
                             {0.9, {0.0, 1.0, 1.0}, 0.999}},
                            1.0);
}

struct Errors {
    double colour = 0.0, alpha = 0.0;
};

// The largest differences from the exact rule over random segments: lengths up to a cell's
// diagonal (sqrt 3), scalar changes up to `spread` of the range [lo, hi].
Errors against_exact(const TransferFunction &tf, double lo, double hi, int size, double spread, int count = 40000) {
    PreintegrationTable table(tf, lo, hi, size);
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    Errors e;
    for (int k = 0; k < count; ++k) {
        const double f0 = lo + (hi - lo) * u(rng);
        const double f1 = std::clamp(f0 + (2.0 * u(rng) - 1.0) * spread * (hi - lo), lo, hi);
        const double length = std::sqrt(3.0) * u(rng);
        const glm::dvec4 exact = preintegrated_segment(tf, f0, f1, length), fast = table.segment(f0, f1, length);
        for (int c = 0; c < 3; ++c) e.colour = std::max(e.colour, std::abs(exact[c] - fast[c]));
        e.alpha = std::max(e.alpha, std::abs(exact.a - fast.a));
    }
    return e;
}

TEST(PreintegrationTable, MatchesTheExactRuleOnTheBundledTransferFunctions) {
    // Measured at the default size 256: colour within 2.0e-5 (stent) and 1.2e-5 (MRI), alpha within
    // 3e-9 (the optical depth is the exact rule's closed form; the two differ by their series and
    // rounding). Bounds: 2.5 times the colour measured, far below 0.1/255 = 3.9e-4; alpha 1e-8.
    for (double spread : {1e-3, 0.05, 1.0}) {
        Errors s = against_exact(stent_tf(), 0.0, 3000.0, 256, spread);
        EXPECT_LT(s.colour, 5e-5) << "stent, spread " << spread;
        EXPECT_LT(s.alpha, 1e-8) << "stent, spread " << spread;
        Errors m = against_exact(mri_tf(), 0.0, 255.0, 256, spread);
        EXPECT_LT(m.colour, 3e-5) << "MRI, spread " << spread;
        EXPECT_LT(m.alpha, 1e-8) << "MRI, spread " << spread;
    }
}

TEST(PreintegrationTable, HarshTransferFunctionWithinItsBound) {
    // Measured at 256: colour within 6.6e-4 (a steep ramp over 0.5 % of the range), alpha 1.2e-9.
    for (double spread : {1e-3, 0.05, 1.0}) {
        Errors h = against_exact(harsh_tf(), 0.0, 1.0, 256, spread);
        EXPECT_LT(h.colour, 1.5e-3) << "spread " << spread;
        EXPECT_LT(h.alpha, 1e-8) << "spread " << spread;
    }
}

TEST(PreintegrationTable, ColourErrorFallsAsTheSquareOfTheSize) {
    // Bilinear interpolation between nodes that hold the moments exactly: second order in the node
    // spacing. Over segments inside about one grid interval (where the interpolation dominates the
    // error) the measured ratios from 64 to 256 nodes are 15 (stent), 16 (MRI) and 15 (harsh);
    // first order would give 4. Bound: 8.
    for (const auto &[tf, hi] : {std::pair{stent_tf(), 3000.0}, std::pair{mri_tf(), 255.0}, std::pair{harsh_tf(), 1.0}}) {
        const double coarse = against_exact(tf, 0.0, hi, 64, 1e-3).colour;
        const double fine = against_exact(tf, 0.0, hi, 256, 1e-3).colour;
        EXPECT_GT(coarse / fine, 8.0) << "range " << hi << ": " << coarse << " -> " << fine;
    }
}

TEST(PreintegrationTable, ConstantColourPiecesAcrossAStepInClosedForm) {
    // Colour and opacity constant on each side of a step at 0.5: a segment from f0 < 0.5 to
    // f1 > 0.5 is two constant parts, C = c1 a1 + (1 - a1) c2 a2 with a_k = 1 - (1 - o_k)^L_k.
    // Each part is exact up to the float entries (constant c(u): the quadratic is exact), so the
    // bound is float rounding: 1e-6.
    const glm::dvec3 c1(0.9, 0.2, 0.1), c2(0.1, 0.7, 1.0);
    const double o1 = 0.3, o2 = 0.6;
    TransferFunction tf({{0.0, c1, o1}, {0.5, c1, o1}, {0.5, c2, o2}, {1.0, c2, o2}}, 2.0);
    PreintegrationTable table(tf, 0.0, 1.0, 64);
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int k = 0; k < 2000; ++k) {
        double f0 = 0.5 * u(rng), f1 = 0.5 + 0.5 * u(rng);
        if (k % 2) std::swap(f0, f1);
        const double length = 3.0 * u(rng);
        const double l_below = length * std::abs(0.5 - std::min(f0, f1)) / std::abs(f1 - f0);
        const double l_above = length - l_below;
        const double a_below = 1.0 - std::pow(1.0 - o1, l_below / 2.0), a_above = 1.0 - std::pow(1.0 - o2, l_above / 2.0);
        glm::dvec3 c;
        double alpha;
        if (f0 < f1) {
            c = c1 * a_below + (1.0 - a_below) * c2 * a_above;
            alpha = a_below + (1.0 - a_below) * a_above;
        } else {
            c = c2 * a_above + (1.0 - a_above) * c1 * a_below;
            alpha = a_above + (1.0 - a_above) * a_below;
        }
        const glm::dvec4 got = table.segment(f0, f1, length);
        for (int ch = 0; ch < 3; ++ch) ASSERT_NEAR(got[ch], c[ch], 1e-6) << f0 << " -> " << f1 << ", L " << length;
        ASSERT_NEAR(got.a, alpha, 1e-12) << f0 << " -> " << f1 << ", L " << length;
    }
}

TEST(PreintegrationTable, EmptyTransparentAndOpaqueSegments) {
    const TransferFunction tf = harsh_tf();
    PreintegrationTable table(tf, 0.0, 1.0, 64);
    EXPECT_EQ(table.segment(0.4, 0.6, 0.0), glm::dvec4(0.0));
    EXPECT_EQ(table.segment(0.0, 0.05, 1.0), glm::dvec4(0.0));  // opacity 0 below 0.1
    TransferFunction opaque({{0.0, {0.5, 0.25, 1.0}, 1.0}}, 1.0);
    PreintegrationTable full(opaque, 0.0, 1.0, 16);
    const glm::dvec4 s = full.segment(0.2, 0.7, 0.5);
    EXPECT_EQ(s.a, 1.0);
    EXPECT_NEAR(s.r, 0.5, 1e-7);
    EXPECT_NEAR(s.g, 0.25, 1e-7);
    EXPECT_NEAR(s.b, 1.0, 1e-7);
}

// The largest differences of the float path (segment_float) from the double one (segment) on the
// same segments (their ends and length rounded to float first, as the renderer passes them):
// lengths up to a cell's diagonal, scalar changes up to `spread` of the range; every 4th segment
// up to 40 cells long, for optical depths far beyond the series' range.
Errors float_against_double(const TransferFunction &tf, double lo, double hi, double spread, int count = 40000) {
    PreintegrationTable table(tf, lo, hi, 256);
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    Errors e;
    for (int k = 0; k < count; ++k) {
        const float f0 = float(lo + (hi - lo) * u(rng));
        const float f1 = float(std::clamp(f0 + (2.0 * u(rng) - 1.0) * spread * (hi - lo), lo, hi));
        const float length = float((k % 4 == 3 ? 40.0 : std::sqrt(3.0)) * u(rng));
        const glm::dvec4 exact = table.segment(f0, f1, length);
        const glm::vec4 fast = table.segment_float(f0, f1, length);
        for (int c = 0; c < 3; ++c) e.colour = std::max(e.colour, std::abs(exact[c] - double(fast[c])));
        e.alpha = std::max(e.alpha, std::abs(exact.a - double(fast.a)));
    }
    return e;
}

TEST(PreintegrationTable, FloatPathWithinItsBoundOfTheDoublePath) {
    // The float path's errors: its opacity line, logarithm, series and lookup in float (a few
    // ulps of float, 6e-8 each, on results below 1; above a mean opacity of 1/4, where log2 takes
    // over from the series, the rounding of 1 - m moves the optical depth by up to 6e-8 L / unit,
    // L up to 40 here) and the cancellation of its closed forms above an optical depth of 1/2 (up
    // to 1e-6 of the weights). Measured: at most 1.2e-6 (harsh, whose mean opacities pass 1/4),
    // 1.9e-7 (MRI), 2.0e-7 (stent). Bound 3e-6 per channel, a tenth of the table's own error against the
    // exact rule on the bundled transfer functions (MatchesTheExactRule...) and under 1 % of 0.1/255.
    for (double spread : {1e-3, 0.05, 1.0}) {
        for (const auto &[tf, hi] : {std::pair{stent_tf(), 3000.0}, std::pair{mri_tf(), 255.0}, std::pair{harsh_tf(), 1.0}}) {
            Errors e = float_against_double(tf, 0.0, hi, spread);
            EXPECT_LT(e.colour, 3e-6) << "range " << hi << ", spread " << spread;
            EXPECT_LT(e.alpha, 3e-6) << "range " << hi << ", spread " << spread;
        }
    }
}

TEST(PreintegrationTable, FloatPathEmptyTransparentAndOpaqueSegments) {
    const TransferFunction tf = harsh_tf();
    PreintegrationTable table(tf, 0.0, 1.0, 64);
    EXPECT_EQ(table.segment_float(0.4f, 0.6f, 0.0f), glm::vec4(0.0f));
    EXPECT_EQ(table.segment_float(0.0f, 0.05f, 1.0f), glm::vec4(0.0f));  // opacity 0 below 0.1
    TransferFunction opaque({{0.0, {0.5, 0.25, 1.0}, 1.0}}, 1.0);
    PreintegrationTable full(opaque, 0.0, 1.0, 16);
    const glm::vec4 s = full.segment_float(0.2f, 0.7f, 0.5f);
    EXPECT_EQ(s.a, 1.0f);
    EXPECT_NEAR(s.r, 0.5f, 1e-6f);
    EXPECT_NEAR(s.g, 0.25f, 1e-6f);
    EXPECT_NEAR(s.b, 1.0f, 1e-6f);
}

}  // namespace
}  // namespace dvr
