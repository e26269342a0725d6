// Closed forms for the volume scan conversion presets: a constant slab (Beer-Lambert) for raycast,
// raycast_cellface (every cell-face rule) and reference, and a linear ramp seen through a linear
// transfer function for the preintegrated rule and reference, against the emission-absorption
// integral derived here (optical depth in closed form, emission by long-double quadrature).
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "software/project.h"
#include "test_scenes.h"

namespace dvr {
namespace {

using Real = long double;

// The transfer function evaluated from its control points, written here (piecewise linear,
// constant beyond the ends).
glm::dvec4 tf_at(const TransferFunction &tf, double f) {
    const auto &p = tf.points();
    if (f <= p.front().scalar) return {p.front().rgb, p.front().opacity};
    for (size_t n = 0; n + 1 < p.size(); ++n)
        if (f < p[n + 1].scalar) {
            double w = (f - p[n].scalar) / (p[n + 1].scalar - p[n].scalar);
            return glm::mix(glm::dvec4(p[n].rgb, p[n].opacity), glm::dvec4(p[n + 1].rgb, p[n + 1].opacity),
                            w);
        }
    return {p.back().rgb, p.back().opacity};
}

// The emission-absorption integral along a segment of length L on which the scalar runs linearly
// from f0 to f1, for a continuous piecewise-linear transfer function:
//   T(s) = exp(-∫_0^s tau), tau = -ln(1 - o) / unit, C = ∫_0^L rgb(s) tau(s) T(s) ds, alpha = 1 - T(L).
// On a piece where o is linear in s with slope k, ∫ -ln(1 - o) ds = (G(o(s)) - G(o_a)) / k with
// G(u) = (1 - u)(ln(1 - u) - 1) (G' = -ln(1 - u)), so T is closed form; C is integrated by
// composite Simpson (512 panels per piece, long double) of that closed-form integrand, which is
// smooth within a piece: with h <= 10/512 its error (h^4/180 max|d^4/ds^4|) is below 1e-9.
glm::dvec4 analytic_linear_segment(const TransferFunction &tf, double f0, double f1, double length) {
    const Real unit = tf.opacity_unit_length();
    std::vector<double> w{0.0, 1.0};
    if (f1 != f0)
        for (const ControlPoint &cp : tf.points()) {
            double x = (cp.scalar - f0) / (f1 - f0);
            if (x > 0.0 && x < 1.0) w.push_back(x);
        }
    std::sort(w.begin(), w.end());
    auto G = [](Real u) { return (1 - u) * (std::log1p(-u) - 1); };
    Real T = 1, C[3] = {0, 0, 0};
    for (size_t n = 0; n + 1 < w.size(); ++n) {
        const Real sa = w[n] * length, sb = w[n + 1] * length, span = sb - sa;
        if (!(span > 0)) continue;
        const glm::dvec4 a = tf_at(tf, f0 + (f1 - f0) * w[n]), b = tf_at(tf, f0 + (f1 - f0) * w[n + 1]);
        const Real oa = a.a, k = (Real(b.a) - oa) / span;
        auto opacity = [&](Real s) { return oa + k * s; };  // s from the piece's start
        auto depth = [&](Real s) {
            if (std::abs(k * span) < 1e-12L) return -std::log1p(-oa) * s / unit;
            return (G(opacity(s)) - G(oa)) / k / unit;
        };
        const int panels = 512;
        const Real h = span / panels;
        for (int m = 0; m <= panels; ++m) {
            const Real s = m * h, weight = (m == 0 || m == panels) ? 1 : (m % 2 ? 4 : 2);
            const Real tau = -std::log1p(-opacity(s)) / unit,
                       w = weight * h / 3 * tau * T * std::exp(-depth(s));
            for (int c = 0; c < 3; ++c) C[c] += w * (a[c] + (Real(b[c]) - a[c]) * (s / span));
        }
        T *= std::exp(-depth(span));
    }
    return {double(C[0]), double(C[1]), double(C[2]), double(1 - T)};
}

// A constant volume with unequal spacing: the slab of every closed form below.
Volume slab_volume(float value) {
    Volume v = test::constant_volume({5, 4, 6}, value);
    v.spacing = {1.0, 0.8, 1.3};
    v.origin = {-1.0, 0.5, 2.0};
    return v;
}

// Views: along an axis, oblique orthographic, oblique perspective.
std::vector<RenderSpec> slab_views(const Volume &volume, Preset preset, const TransferFunction &tf,
                                   int size = 40) {
    std::vector<RenderSpec> specs;
    std::mt19937 rng(2024);
    specs.push_back(test::base_spec(volume, preset, Projection::orthographic, {0.0, 0.0, -20.0}, size));
    specs.push_back(test::base_spec(volume, preset, Projection::orthographic, {20.0, 0.0, 0.0}, size));
    for (int n = 0; n < 2; ++n)
        specs.push_back(test::base_spec(volume, preset, Projection::orthographic,
                                        20.0 * test::random_direction(rng), size));
    for (int n = 0; n < 2; ++n)
        specs.push_back(test::base_spec(volume, preset, Projection::perspective,
                                        16.0 * test::random_direction(rng), size));
    for (RenderSpec &s : specs) s.transfer_function = tf;
    return specs;
}

// Views whose eye plane cuts the slab (docs/rendering-model.md (2): the box is cut there, t_entry = max(0, entry)):
// the eye inside the box, orthographic (rays from the eye plane; off-centre ones may start outside
// the box) and perspective.
std::vector<RenderSpec> cut_views(const Volume &volume, Preset preset, const TransferFunction &tf,
                                  Projection projection, int size = 32) {
    std::vector<RenderSpec> specs;
    std::mt19937 rng(99);
    Box box = volume.box(DataModel::cell);
    glm::dvec3 centre = 0.5 * (box.lower + box.upper);
    for (int n = 0; n < 2; ++n) {
        RenderSpec s = test::base_spec(volume, preset, projection, {0.0, 0.0, 1.0}, size);
        s.view.eye = centre + glm::dvec3(0.3, -0.2, 0.4) * double(n);
        s.view.target = s.view.eye + 5.0 * test::random_direction(rng);
        s.view.fov_y_degrees = 70.0;
        s.view.finalize();
        s.transfer_function = tf;
        specs.push_back(s);
    }
    return specs;
}

const glm::dvec3 kSlabRgb{0.9, 0.4, 0.2};
constexpr double kSlabOpacity = 0.3;
constexpr double kSlabUnit = 0.7;

TEST(ClosedForm, RaycastConstantSlabIsBeerLambertOverItsSamples) {
    // alpha = 1 - (1 - o)^(n dt / unit), n the samples t_entry + k dt in [t_entry, t_exit), and the
    // associated colour rgb * alpha.
    Volume volume = slab_volume(0.5f);
    TransferFunction tf = test::constant_tf(kSlabRgb, kSlabOpacity, kSlabUnit);
    for (double dt : {0.37, 0.11}) {  // L / dt is far from an integer along both axes
        for (RenderSpec spec : slab_views(volume, Preset::raycast, tf)) {
            spec.algorithm.step = dt;
            Frame frame = project_volume_scan_conversion(spec, volume, {});
            Box box = volume.box(DataModel::cell);
            int covered = 0, ambiguous = 0;
            for (int y = 0; y < spec.view.height; ++y)
                for (int x = 0; x < spec.view.width; ++x) {
                    Ray ray = spec.view.pixel_ray(x, y);
                    test::RaySegment seg = test::ray_box(ray, box);
                    // 1e-9: far above the rounding of t (1e-15 relative) and far below dt.
                    test::SampleCount n =
                        test::count_regular_samples(seg.t_entry, dt, seg.t_entry, seg.t_exit, 1e-9);
                    if (seg.hit && n.ambiguous) {
                        ++ambiguous;
                        continue;
                    }
                    covered += n.n > 0;
                    double alpha = 1.0 - std::pow(1.0 - kSlabOpacity, n.n * dt / kSlabUnit);
                    glm::vec4 got = frame.image.at(x, y);
                    // 1e-5: float32 compositing of at most ~90 samples, each "over" rounding
                    // about 6e-8 (n * 2^-24 < 6e-6).
                    ASSERT_NEAR(got.a, alpha, 1e-5)
                        << "pixel " << x << "," << y << " n " << n.n << " dt " << dt;
                    for (int c = 0; c < 3; ++c)
                        ASSERT_NEAR(got[c], kSlabRgb[c] * alpha, 1e-5) << "pixel " << x << "," << y;
                }
            EXPECT_GT(covered, 100);   // the slab covers a good part of the 40x40 image
            EXPECT_LT(ambiguous, 10);  // a sample within 1e-9 of an end is rare
        }
    }
}

// The eye inside the slab: only the part in front of the eye plane (orthographic) or of the eye
// (perspective) counts, t_entry = 0: raycast takes the samples k dt in [0, t_exit),
// raycast_cellface and reference integrate the length t_exit.
void expect_eye_plane_cuts_the_slab(Projection projection) {
    Volume volume = slab_volume(0.5f);
    TransferFunction tf = test::constant_tf(kSlabRgb, kSlabOpacity, kSlabUnit);
    Box box = volume.box(DataModel::cell);
    for (Preset preset : {Preset::raycast, Preset::raycast_cellface, Preset::reference})
        for (const RenderSpec &spec : cut_views(volume, preset, tf, projection)) {
            Frame frame = project_volume_scan_conversion(spec, volume, {});
            const double dt = spec.algorithm.step;
            int checked = 0, inside = 0;
            for (int y = 0; y < spec.view.height; ++y)
                for (int x = 0; x < spec.view.width; ++x) {
                    test::RaySegment seg = test::ray_box(spec.view.pixel_ray(x, y), box);
                    double length = seg.length();
                    if (preset == Preset::raycast) {
                        test::SampleCount n =
                            test::count_regular_samples(seg.t_entry, dt, seg.t_entry, seg.t_exit, 1e-9);
                        if (seg.hit && n.ambiguous) continue;
                        length = n.n * dt;
                    }
                    ++checked;
                    inside += seg.hit && seg.t_entry == 0.0;
                    double alpha = 1.0 - std::pow(1.0 - kSlabOpacity, length / kSlabUnit);
                    glm::vec4 got = frame.image.at(x, y);
                    // 1e-5: float32 compositing of at most ~30 steps (30 * 2^-24 < 2e-6); the
                    // reference adds its 1e-6.
                    ASSERT_NEAR(got.a, alpha, 1e-5)
                        << to_string(preset) << " " << to_string(spec.view.projection) << " pixel " << x
                        << "," << y << " t_exit " << seg.t_exit;
                    for (int c = 0; c < 3; ++c)
                        ASSERT_NEAR(got[c], kSlabRgb[c] * alpha, 1e-5) << to_string(preset);
                }
            EXPECT_GT(checked, 1000);
            EXPECT_GT(inside, 100) << "rays starting inside the slab, at the eye (plane)";
        }
}

TEST(ClosedForm, PerspectiveEyeInsideTheSlab) { expect_eye_plane_cuts_the_slab(Projection::perspective); }

TEST(ClosedForm, OrthographicEyePlaneCutsTheSlab) {
    expect_eye_plane_cuts_the_slab(Projection::orthographic);
}

TEST(ClosedForm, RaycastCellFaceConstantSlabIsExactForEveryRule) {
    // Constant data: every cell-face rule gives 1 - (1 - o)^(L/unit) with L the ray's whole length
    // in the box, cell segments composing exactly (transmittances multiply).
    Volume volume = slab_volume(0.5f);
    TransferFunction tf = test::constant_tf(kSlabRgb, kSlabOpacity, kSlabUnit);
    struct Case {
        Interpolation interpolation;
        CellFaceRule rule;
    };
    for (Case c : {Case{Interpolation::data, CellFaceRule::average_data},
                   Case{Interpolation::data, CellFaceRule::average_color},
                   Case{Interpolation::data, CellFaceRule::preintegrated},
                   Case{Interpolation::color, CellFaceRule::average_color},
                   Case{Interpolation::color, CellFaceRule::preintegrated}}) {
        for (RenderSpec spec : slab_views(volume, Preset::raycast_cellface, tf)) {
            spec.algorithm.interpolation = c.interpolation;
            spec.algorithm.cell_face_rule = c.rule;
            Frame frame = project_volume_scan_conversion(spec, volume, {});
            Box box = volume.box(DataModel::cell);
            int covered = 0;
            for (int y = 0; y < spec.view.height; ++y)
                for (int x = 0; x < spec.view.width; ++x) {
                    double length = test::ray_box(spec.view.pixel_ray(x, y), box).length();
                    covered += length > 0.0;
                    double alpha = 1.0 - std::pow(1.0 - kSlabOpacity, length / kSlabUnit);
                    glm::vec4 got = frame.image.at(x, y);
                    // 2e-6: float32 compositing of at most ~15 cell segments (15 * 2^-24 ~ 1e-6),
                    // each segment exact in double.
                    ASSERT_NEAR(got.a, alpha, 2e-6) << to_string(c.rule) << " pixel " << x << "," << y;
                    for (int k = 0; k < 3; ++k)
                        ASSERT_NEAR(got[k], kSlabRgb[k] * alpha, 2e-6) << to_string(c.rule);
                }
            EXPECT_GT(covered, 100);
        }
    }
}

// The limits of docs/rendering-model.md (3): opacity 1 means alpha = 1 for any L > 0 (and colour = rgb), opacity 0
// means nothing at all, for every volume scan conversion preset.
void expect_opacity_limits(Preset preset, Sampling sampling) {
    Volume volume = slab_volume(0.5f);
    Box box = volume.box(DataModel::cell);
    for (double o : {1.0, 0.0})
        for (RenderSpec spec : slab_views(volume, preset, test::constant_tf(kSlabRgb, o, kSlabUnit), 32)) {
            spec.algorithm.sampling = sampling;
            if (sampling == Sampling::slices) spec.algorithm.sampling_origin = SamplingOrigin::eye;
            Frame frame = project_volume_scan_conversion(spec, volume, {});
            int opaque = 0;
            for (int y = 0; y < spec.view.height; ++y)
                for (int x = 0; x < spec.view.width; ++x) {
                    Ray ray = spec.view.pixel_ray(x, y);
                    test::RaySegment seg = test::ray_box(ray, box);
                    glm::vec4 got = frame.image.at(x, y);
                    // Regular and object-slice sampling may take no sample on a short segment:
                    // alpha is then 0. Whenever a pixel has any alpha with o = 1, it is 1 exactly.
                    bool sampled = got.a > 0.0f;
                    if (o == 0.0 || !seg.hit) {
                        ASSERT_EQ(got, glm::vec4(0.0f)) << to_string(preset) << " pixel " << x << "," << y;
                        continue;
                    }
                    if (sampling == Sampling::cell_face) {
                        ASSERT_TRUE(sampled) << "pixel " << x << "," << y << " L " << seg.length();
                    }
                    if (!sampled) continue;
                    ++opaque;
                    // Exact: segment_alpha gives 1 for o = 1, and "over" with alpha 1 gives rgb.
                    ASSERT_EQ(got.a, 1.0f)
                        << to_string(preset) << " pixel " << x << "," << y << " L " << seg.length();
                    for (int c = 0; c < 3; ++c) ASSERT_NEAR(got[c], kSlabRgb[c], 1e-7) << to_string(preset);
                }
            if (o == 1.0) {
                EXPECT_GT(opaque, 80) << to_string(preset);  // the slab covers ~110 to 280 of 1024 pixels
            }
        }
}

TEST(ClosedForm, OpacityLimitsRegularSamples) { expect_opacity_limits(Preset::raycast, Sampling::regular); }
TEST(ClosedForm, OpacityLimitsSlices) { expect_opacity_limits(Preset::volume_texture, Sampling::slices); }
TEST(ClosedForm, OpacityLimitsObjectSlices) {
    expect_opacity_limits(Preset::shear_warp, Sampling::object_slices);
}
TEST(ClosedForm, OpacityLimitsCellFace) {
    expect_opacity_limits(Preset::raycast_cellface, Sampling::cell_face);
}

TEST(ClosedForm, ReferenceOpaqueSlab) {
    // opacity 1: alpha = 1 for every ray with L > 0, within the reference's tolerance.
    Volume volume = slab_volume(0.5f);
    Box box = volume.box(DataModel::cell);
    double worst = 0.0, worst_length = 0.0;
    for (const RenderSpec &spec :
         slab_views(volume, Preset::reference, test::constant_tf(kSlabRgb, 1.0, kSlabUnit), 32)) {
        Frame frame = project_volume_scan_conversion(spec, volume, {});
        for (int y = 0; y < spec.view.height; ++y)
            for (int x = 0; x < spec.view.width; ++x) {
                double length = test::ray_box(spec.view.pixel_ray(x, y), box).length();
                if (!(length > 0.0)) continue;
                double error = std::abs(1.0 - frame.image.at(x, y).a);
                if (error > worst) {
                    worst = error;
                    worst_length = length;
                }
            }
    }
    // The stated bound (1e-6) plus float32 storage.
    EXPECT_LE(worst, 1e-6 + 1e-7) << "at a ray of length " << worst_length;
}

// A ramp along x through five points (values 0, 1/4, ..., 1: exact in float32) on an unequal
// grid: the scalar is linear in world x, hence linear along every ray, and trilinear reproduces it.
Volume ramp_volume() {
    Volume v = test::constant_volume({5, 4, 6}, 0.0f);
    v.spacing = {1.0, 0.8, 1.3};
    v.origin = {-1.0, 0.5, 2.0};
    for (int k = 0; k < v.dims.z; ++k)
        for (int j = 0; j < v.dims.y; ++j)
            for (int i = 0; i < v.dims.x; ++i) v.values[v.index(i, j, k)] = float(i) / 4.0f;
    v.update_range();
    return v;
}
double ramp_value(const Volume &v, const glm::dvec3 &p) { return (p.x - v.origin.x) / (4.0 * v.spacing.x); }

// Linear in every channel over the ramp's range [0, 1].
TransferFunction linear_tf() {
    return TransferFunction({{0.0, {0.1, 0.3, 0.9}, 0.05}, {1.0, {1.0, 0.6, 0.2}, 0.6}}, 0.8);
}
// Piecewise linear with a kink inside the range (split into two linear pieces by both sides).
TransferFunction kinked_tf() {
    return TransferFunction(
        {{0.0, {0.1, 0.3, 0.9}, 0.02}, {0.4, {0.9, 0.2, 0.4}, 0.5}, {1.0, {1.0, 0.9, 0.2}, 0.15}}, 0.8);
}

// Every pixel of the frame against the analytic integral over the ray's whole segment in the box.
double worst_against_analytic_ramp(const RenderSpec &spec, const Volume &volume, const Frame &frame,
                                   int *covered) {
    Box box = volume.box(DataModel::cell);
    double worst = 0.0;
    *covered = 0;
    for (int y = 0; y < spec.view.height; ++y)
        for (int x = 0; x < spec.view.width; ++x) {
            Ray ray = spec.view.pixel_ray(x, y);
            test::RaySegment seg = test::ray_box(ray, box);
            glm::dvec4 expected(0.0);
            if (seg.hit) {
                ++*covered;
                double f0 = ramp_value(volume, ray.origin + seg.t_entry * ray.direction);
                double f1 = ramp_value(volume, ray.origin + seg.t_exit * ray.direction);
                expected = analytic_linear_segment(spec.transfer_function, f0, f1, seg.length());
            }
            glm::vec4 got = frame.image.at(x, y);
            for (int c = 0; c < 4; ++c) worst = std::max(worst, std::abs(double(got[c]) - expected[c]));
        }
    return worst;
}

TEST(ClosedForm, OracleReducesToBeerLambertForConstantData) {
    // The oracle itself: constant scalar gives alpha = 1 - (1 - o)^(L/unit) and C = rgb * alpha.
    TransferFunction tf = linear_tf();
    glm::dvec4 c = analytic_linear_segment(tf, 0.25, 0.25, 2.5);
    glm::dvec4 p = tf_at(tf, 0.25);
    double alpha = 1.0 - std::pow(1.0 - p.a, 2.5 / 0.8);
    EXPECT_NEAR(c.a, alpha, 1e-14);                                      // both closed forms in double
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(c[k], p[k] * alpha, 1e-12);  // Simpson on exp: ~1e-15
}

TEST(ClosedForm, PreintegratedIsExactOnALinearRamp) {
    Volume volume = ramp_volume();
    for (TransferFunction tf : {linear_tf(), kinked_tf()})
        for (RenderSpec spec : slab_views(volume, Preset::raycast_cellface, tf, 24)) {
            spec.algorithm.interpolation = Interpolation::data;
            spec.algorithm.cell_face_rule = CellFaceRule::preintegrated;
            spec.algorithm.accumulator = Accumulator::float64;  // isolate the segment integral
            Frame frame = project_volume_scan_conversion(spec, volume, {});
            int covered = 0;
            double worst = worst_against_analytic_ramp(spec, volume, frame, &covered);
            EXPECT_GT(covered, 50);
            // 1e-6: the preintegrated rule is exact for f linear along a segment (16-point
            // Gauss-Legendre of a smooth transmittance, ~1e-12), cells compose in float64, and the
            // image stores float32 (6e-8).
            EXPECT_LE(worst, 1e-6) << "eye " << spec.view.eye.x << "," << spec.view.eye.y << ","
                                   << spec.view.eye.z;
        }
}

TEST(ClosedForm, AverageRulesAreNotExactOnARamp) {
    // The same scene with average_data: not exact, so the oracle above can tell rules apart.
    Volume volume = ramp_volume();
    RenderSpec spec = slab_views(volume, Preset::raycast_cellface, kinked_tf(), 24)[2];
    spec.algorithm.interpolation = Interpolation::data;
    spec.algorithm.cell_face_rule = CellFaceRule::average_data;
    spec.algorithm.accumulator = Accumulator::float64;
    Frame frame = project_volume_scan_conversion(spec, volume, {});
    int covered = 0;
    EXPECT_GT(worst_against_analytic_ramp(spec, volume, frame, &covered), 1e-4);
}

TEST(ClosedForm, ReferenceMeetsItsToleranceOnASlab) {
    Volume volume = slab_volume(0.5f);
    TransferFunction tf = test::constant_tf(kSlabRgb, kSlabOpacity, kSlabUnit);
    for (double tolerance : {1e-4, 1e-6})
        for (RenderSpec spec : slab_views(volume, Preset::reference, tf)) {
            spec.algorithm.tolerance = tolerance;
            Frame frame = project_volume_scan_conversion(spec, volume, {});
            Box box = volume.box(DataModel::cell);
            double worst = 0.0;
            for (int y = 0; y < spec.view.height; ++y)
                for (int x = 0; x < spec.view.width; ++x) {
                    double length = test::ray_box(spec.view.pixel_ray(x, y), box).length();
                    double alpha = 1.0 - std::pow(1.0 - kSlabOpacity, length / kSlabUnit);
                    glm::vec4 got = frame.image.at(x, y);
                    worst = std::max(worst, std::abs(got.a - alpha));
                    for (int c = 0; c < 3; ++c)
                        worst = std::max(worst, std::abs(got[c] - kSlabRgb[c] * alpha));
                }
            // The reference's stated bound per channel, plus float32 storage of the image (6e-8).
            EXPECT_LE(worst, tolerance + 1e-7) << "tolerance " << tolerance;
        }
}

TEST(ClosedForm, ReferenceMeetsItsToleranceOnARamp) {
    Volume volume = ramp_volume();
    for (TransferFunction tf : {linear_tf(), kinked_tf()})
        for (double tolerance : {1e-4, 1e-6})
            for (RenderSpec spec : slab_views(volume, Preset::reference, tf, 24)) {
                spec.algorithm.tolerance = tolerance;
                Frame frame = project_volume_scan_conversion(spec, volume, {});
                int covered = 0;
                double worst = worst_against_analytic_ramp(spec, volume, frame, &covered);
                EXPECT_GT(covered, 50);
                // The stated bound plus float32 storage of the image (6e-8).
                EXPECT_LE(worst, tolerance + 1e-7) << "tolerance " << tolerance << " eye " << spec.view.eye.x
                                                   << "," << spec.view.eye.y << "," << spec.view.eye.z;
            }
}

}  // namespace
}  // namespace dvr
