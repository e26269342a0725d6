// Regular sampling under `sampling_origin: midpoint` (docs/rendering-model.md (6)): samples at
// t_entry + (k + 1/2) dt, each standing for the step around it and the last one for the rest of the
// ray to its exit. Checked against a closed form (a constant slab is exact at any step, since the
// segments tile the chord), against the reference for its order (second, where the left sum of
// `entry` is first on the same scene), and for the same bits at any thread count.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "bench/convergence_scene.h"
#include "software/project.h"
#include "software/render_software.h"
#include "test_scenes.h"
#include "thread_counts.h"

namespace dvr {
namespace {

TEST(MidpointSampling, ConstantSlabIsBeerLambertOverTheWholeChord) {
    // alpha = 1 - (1 - o)^(L / unit) with L the ray's chord through the box, for any step: the
    // samples' segments tile [t_entry, t_exit]. The left sum of `entry` takes n dt instead, n the
    // samples in the chord, which differs from L by up to dt (checked below to be far off).
    Volume volume = test::constant_volume({5, 4, 6}, 0.5f);
    volume.spacing = {1.0, 0.8, 1.3};
    volume.origin = {-1.0, 0.5, 2.0};
    const glm::dvec3 rgb{0.9, 0.4, 0.2};
    const double opacity = 0.3, unit = 0.7;
    const Box box = volume.box(DataModel::cell);
    std::mt19937 rng(31);
    std::vector<RenderSpec> views;
    views.push_back(test::base_spec(volume, Preset::raycast, Projection::orthographic, {0.0, 0.0, -20.0}, 40));
    for (int n = 0; n < 2; ++n)
        views.push_back(test::base_spec(volume, Preset::raycast, Projection::orthographic,
                                        20.0 * test::random_direction(rng), 40));
    views.push_back(test::base_spec(volume, Preset::raycast, Projection::perspective,
                                    16.0 * test::random_direction(rng), 40));
    for (double dt : {0.37, 0.11, 3.0}) {  // 3.0: longer than many chords (one sample at their middle)
        double worst_entry = 0.0;
        for (RenderSpec spec : views) {
            spec.transfer_function = test::constant_tf(rgb, opacity, unit);
            spec.algorithm.step = dt;
            spec.algorithm.sampling_origin = SamplingOrigin::midpoint;
            const Frame frame = project_volume_scan_conversion(spec, volume, {});
            spec.algorithm.sampling_origin = SamplingOrigin::entry;
            const Frame left = project_volume_scan_conversion(spec, volume, {});
            int covered = 0;
            for (int y = 0; y < spec.view.height; ++y)
                for (int x = 0; x < spec.view.width; ++x) {
                    const test::RaySegment seg = test::ray_box(spec.view.pixel_ray(x, y), box);
                    // A chord within 1e-9 of zero may be missed or met by the renderer's rounding.
                    if (seg.hit && seg.length() < 1e-9) continue;
                    const double alpha = 1.0 - std::pow(1.0 - opacity, seg.length() / unit);
                    const glm::vec4 got = frame.image.at(x, y);
                    covered += seg.hit;
                    // 1e-5: float32 compositing of at most ~100 samples, each "over" rounding about
                    // 6e-8, and each sample's length in float (2^-24 relative).
                    ASSERT_NEAR(got.a, alpha, 1e-5) << "pixel " << x << "," << y << " L " << seg.length() << " dt " << dt;
                    for (int c = 0; c < 3; ++c)
                        ASSERT_NEAR(got[c], rgb[c] * alpha, 1e-5) << "pixel " << x << "," << y << " dt " << dt;
                    worst_entry = std::max(worst_entry, double(std::abs(left.image.at(x, y).a - alpha)));
                }
            EXPECT_GT(covered, 100);  // the slab covers a good part of the 40x40 image
        }
        // The test tells the rules apart: the left sum is off by up to 1 - (1 - o)^(dt / unit).
        EXPECT_GT(worst_entry, 0.02) << "dt " << dt;
    }
}

// RMS over every pixel and channel.
double rms_error(const Image &a, const Image &b) {
    double sum = 0.0;
    for (size_t n = 0; n < a.pixels.size(); ++n)
        for (int c = 0; c < 4; ++c) {
            const double d = double(a.pixels[n][c]) - double(b.pixels[n][c]);
            sum += d * d;
        }
    return std::sqrt(sum / (4.0 * a.pixels.size()));
}

// Least-squares slope of log(error) on log(step).
double fitted_order(const std::vector<double> &steps, const std::vector<double> &errors) {
    double sx = 0, sy = 0, sxx = 0, sxy = 0, n = double(steps.size());
    for (size_t k = 0; k < steps.size(); ++k) {
        const double x = std::log(steps[k]), y = std::log(errors[k]);
        sx += x;
        sy += y;
        sxx += x * x;
        sxy += x * y;
    }
    return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

TEST(MidpointSampling, SecondOrderWhereTheLeftSumIsFirst) {
    // The convergence scene (bench/convergence_scene.h): its box's faces are not transparent, so
    // the left sum's error is first order (tests/software/convergence_test.cpp); the midpoint
    // rule's is second. Measured 2.00 and 0.98 (RMSE 1.7e-3 to 2.6e-5 against 2.5e-2 to 3.3e-3 at
    // steps 0.4 to 0.05); bands [1.7, 2.4] and [0.8, 1.3].
    using namespace convergence;
    const Volume volume = smooth_field(21);
    const Image reference = render_software(scene(Preset::reference), volume, nullptr, 2).image;
    std::vector<double> steps, midpoint, left;
    for (double dt : {0.4, 0.2, 0.1, 0.05}) {
        RenderSpec s = scene(Preset::raycast);
        s.algorithm.step = dt;
        steps.push_back(dt);
        left.push_back(rms_error(render_software(s, volume, nullptr, 2).image, reference));
        s.algorithm.sampling_origin = SamplingOrigin::midpoint;
        midpoint.push_back(rms_error(render_software(s, volume, nullptr, 2).image, reference));
    }
    for (size_t k = 1; k < steps.size(); ++k) EXPECT_LT(midpoint[k], midpoint[k - 1]) << "level " << k;
    const double order = fitted_order(steps, midpoint), left_order = fitted_order(steps, left);
    EXPECT_GE(order, 1.7);
    EXPECT_LE(order, 2.4);
    EXPECT_GE(left_order, 0.8);
    EXPECT_LE(left_order, 1.3);
    // At the finest step the midpoint rule is far closer to the reference than the left sum.
    EXPECT_LT(midpoint.back(), 0.2 * left.back());
}

TEST(MidpointSampling, SameBitsForAnyThreadCount) {
    std::mt19937 rng(79);
    Volume volume = test::random_volume({9, 8, 7}, {1, 1, 1}, {0, 0, 0}, 7);
    for (Projection projection : {Projection::orthographic, Projection::perspective}) {
        RenderSpec spec = test::base_spec(volume, Preset::raycast, projection, 18.0 * test::random_direction(rng), 64);
        spec.algorithm.sampling_origin = SamplingOrigin::midpoint;
        const test::ThreadCounts threads = test::thread_counts(spec.view.height);
        const Frame a = project_volume_scan_conversion(spec, volume, threads.one);
        const Frame b = project_volume_scan_conversion(spec, volume, threads.two);
        test::expect_same_bits(a.image, b.image, to_string(projection));
    }
}

}  // namespace
}  // namespace dvr
