// Extremes on every software preset (docs/reliability.md, "Extremes"): each with the property it
// must keep and its bound. Everywhere: no NaN or Inf reaches the image, every channel lies in
// [0, 1] and colours are premultiplied (c <= alpha). Small images keep the suite fast.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <string>
#include <vector>

#include "core/error.h"
#include "software/render_software.h"
#include "test_scenes.h"

namespace dvr {
namespace {

constexpr Preset kPresets[] = {Preset::raycast,    Preset::raycast_cellface,    Preset::volume_texture,
                               Preset::shear_warp, Preset::coherent_projection, Preset::splatting};

// A spec with the preset's own defaults (Table 1), an orthographic view of the volume's box.
RenderSpec preset_spec(Preset preset, const Volume &volume, const TransferFunction &tf, glm::dvec3 direction,
                       int width = 12, int height = 12) {
    RenderSpec s;
    s.transfer_function = tf;
    s.algorithm = preset_defaults(preset);
    s.volume.data_model = preset_data_model(preset);
    Box box = volume.box(s.volume.data_model);
    glm::dvec3 centre = 0.5 * (box.lower + box.upper);
    double diagonal = glm::length(box.upper - box.lower);
    s.view.projection = Projection::orthographic;
    s.view.target = centre;
    s.view.eye = centre - 2.0 * diagonal * glm::normalize(direction);
    s.view.up = std::abs(glm::normalize(direction).y) > 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
    s.view.width = width;
    s.view.height = height;
    // The box fills the image's longer side, so a single row or column still crosses it.
    s.view.extent = 1.1 * diagonal * double(height) / double(std::max(width, height));
    s.algorithm.step = 0.5 * std::min({volume.spacing.x, volume.spacing.y, volume.spacing.z});
    s.view.finalize();
    return s;
}

// The properties every output keeps; returns the largest alpha.
double expect_sane(const Image &image, const std::string &what) {
    double largest = 0.0;
    int reported = 0;
    for (const glm::vec4 &p : image.pixels) {
        bool ok = true;
        for (int c = 0; c < 4; ++c) ok = ok && std::isfinite(p[c]) && p[c] >= 0.0f && p[c] <= 1.0f;
        // Premultiplied: a colour channel is at most alpha (+ float rounding of the products).
        for (int c = 0; c < 3; ++c) ok = ok && p[c] <= p.a * (1.0f + 1e-5f) + 1e-7f;
        if (!ok && reported++ < 3) ADD_FAILURE() << what << ": pixel " << p.r << " " << p.g << " " << p.b << " " << p.a;
        largest = std::max(largest, double(p.a));
    }
    return largest;
}

const glm::dvec3 kOblique{0.37, -0.52, 0.77};
const glm::dvec3 kRgb{0.9, 0.6, 0.3};

TEST(Extremes, OpacityTinyAndExactlyOne) {
    // Opacity 1e-8 per unit: alpha = 1 - (1 - 1e-8)^(L / unit) ~ 1e-8 L, never flushed to 0 and
    // never above 1e-8 times the longest chord (the box diagonal; splatting: its footprint sum,
    // the same to the kernel's ripple, bounded by 2x). Opacity 1: tau is infinite, alpha exactly 1
    // on every pixel a sample, segment or splat of positive length reaches (coherent projection
    // interpolates vertex alphas, 0 at silhouettes, so only alpha <= 1 and its maximum 1).
    Volume volume = test::random_volume({5, 4, 6}, {1.0, 0.8, 1.3}, {-1.0, 0.5, 2.0}, 4);
    for (Preset preset : kPresets) {
        RenderSpec spec = preset_spec(preset, volume, test::constant_tf(kRgb, 1e-8), kOblique);
        Box box = volume.box(spec.volume.data_model);
        double diagonal = glm::length(box.upper - box.lower);
        double largest = expect_sane(render_software(spec, volume).image, to_string(preset));
        EXPECT_GT(largest, 0.0) << to_string(preset);
        EXPECT_LE(largest, 2.0 * 1e-8 * diagonal) << to_string(preset);

        spec.transfer_function = test::constant_tf(kRgb, 1.0);
        Image opaque = render_software(spec, volume).image;
        EXPECT_EQ(expect_sane(opaque, std::string(to_string(preset)) + " opacity 1"), 1.0) << to_string(preset);
        if (preset == Preset::coherent_projection) continue;
        for (const glm::vec4 &p : opaque.pixels)
            if (p.a > 0.0f) { ASSERT_EQ(p.a, 1.0f) << to_string(preset); }
    }
}

TEST(Extremes, ViewsAlongAnAxisADiagonalAndGrazing) {
    // Cells seen edge-on: along an axis (four faces edge-on), along the cube diagonal (three
    // front faces meeting at one projected point) and grazing (d within 1e-7 rad of a face plane).
    // Constant data and opacity: every preset is within its discretisation of Beer-Lambert, so the
    // brightest pixel is bounded by the longest chord, alpha <= 1 - (1 - o)^(diagonal + 2 sqrt 3):
    // a sample stands for at most one step (0.5) or, for shear-warp, one spacing over |d_a| (at
    // most sqrt 3 for unit cells), and a left Riemann sum overshoots by at most one of them.
    Volume volume = test::constant_volume({4, 4, 4}, 0.5f);
    const double o = 0.2;
    for (glm::dvec3 d : {glm::dvec3(0, 0, 1), glm::dvec3(1, 1, 1), glm::dvec3(1, 1e-7, 0), glm::dvec3(1, 0, 1e-7)})
        for (Preset preset : kPresets) {
            RenderSpec spec = preset_spec(preset, volume, test::constant_tf(kRgb, o), d);
            Box box = volume.box(spec.volume.data_model);
            double chord = glm::length(box.upper - box.lower) + 2.0 * std::sqrt(3.0);
            std::string what = std::string(to_string(preset)) + " d " + std::to_string(d.x) + "," +
                               std::to_string(d.y) + "," + std::to_string(d.z);
            double largest = expect_sane(render_software(spec, volume).image, what);
            EXPECT_GT(largest, 0.0) << what;
            // 2x for splatting's kernel sum over a sheet of voxels (ripple and truncation, far below 2).
            EXPECT_LE(largest, (preset == Preset::splatting ? 2.0 : 1.0) * (1.0 - std::pow(1.0 - o, chord)) + 1e-6) << what;
        }
}

TEST(Extremes, StepsOfATenThousandthAndOfAHundredVoxels) {
    // Constant slab seen along z (length 2): regular sampling at step 1e-4 takes 2e4 samples and
    // approaches 1 - (1 - o)^L within dt |ln(1 - o)| (the Riemann sum's last partial step) plus
    // float32 compositing, 2e4 x 2^-24 = 1.2e-3 at worst: bound 2e-3. Step 100 takes one sample
    // per ray (at the entry for raycast), alpha exactly segment_alpha(o, 100): 1 - 0.8^100.
    Volume volume = test::constant_volume({3, 3, 3}, 0.5f);
    const double o = 0.2;
    for (Preset preset : {Preset::raycast, Preset::volume_texture, Preset::shear_warp}) {
        RenderSpec spec = preset_spec(preset, volume, test::constant_tf(kRgb, o), {0, 0, 1}, 4, 4);
        spec.view.extent = 1.5;  // every pixel inside the slab's 2 x 2 face
        spec.view.finalize();
        spec.algorithm.step = 1e-4;
        Image fine = render_software(spec, volume).image;
        expect_sane(fine, to_string(preset));
        const double expected = 1.0 - std::pow(1.0 - o, 2.0);
        for (const glm::vec4 &p : fine.pixels) EXPECT_NEAR(p.a, expected, 2e-3) << to_string(preset);
        if (preset == Preset::shear_warp) continue;  // its samples stand for the grid spacing, not the step
        spec.algorithm.step = 100.0;
        Image coarse = render_software(spec, volume).image;
        expect_sane(coarse, to_string(preset));
        for (const glm::vec4 &p : coarse.pixels)
            if (preset == Preset::raycast) EXPECT_NEAR(p.a, 1.0 - std::pow(0.8, 100.0), 1e-6);
            else EXPECT_TRUE(p.a == 0.0f || std::abs(p.a - (1.0 - std::pow(0.8, 100.0))) < 1e-6) << p.a;
        if (preset != Preset::raycast) continue;
        // The midpoint rule at steps of 100 and 1e308 (whose reciprocal is below the normal range,
        // so the first sample's index is found by a division): one sample at the chord's midpoint
        // standing for the whole chord, alpha 1 - (1 - o)^2 (float rounding: 1e-6).
        spec.algorithm.sampling_origin = SamplingOrigin::midpoint;
        for (double step : {100.0, 1e308}) {
            spec.algorithm.step = step;
            const Image one = render_software(spec, volume).image;
            expect_sane(one, "midpoint");
            for (const glm::vec4 &p : one.pixels) EXPECT_NEAR(p.a, expected, 1e-6) << step;
        }
    }
}

TEST(Extremes, VolumesOf1x1xNAnd2x2x2And2048x2048x2) {
    TransferFunction tf = test::ramp_tf();
    // 1 x 1 x N: the cell model has no cell: a clear input error naming the grid; splatting (the
    // voxel model) renders it.
    Volume line = test::random_volume({1, 1, 9}, {1, 1, 1}, {0, 0, 0}, 1);
    for (Preset preset : kPresets) {
        RenderSpec spec = preset_spec(preset, line, tf, kOblique);
        if (preset == Preset::splatting) {
            EXPECT_GT(expect_sane(render_software(spec, line).image, "splatting 1x1x9"), 0.0);
            continue;
        }
        try {
            render_software(spec, line);
            ADD_FAILURE() << to_string(preset) << " rendered a 1x1x9 cell grid";
        } catch (const InputError &e) {
            EXPECT_NE(std::string(e.what()).find("1x1x9"), std::string::npos) << e.what();
        }
    }
    // 2 x 2 x 2: one cell (eight voxels).
    Volume cell = test::random_volume({2, 2, 2}, {1, 1, 1}, {0, 0, 0}, 2);
    for (Preset preset : kPresets)
        EXPECT_GT(expect_sane(render_software(preset_spec(preset, cell, tf, kOblique), cell).image, to_string(preset)), 0.0)
            << to_string(preset);
    // 2048 x 2048 x 2: four million cells in one sheet, seen obliquely on 8 x 8 pixels.
    Volume sheet = test::random_volume({2048, 2048, 2}, {1, 1, 1}, {0, 0, 0}, 3);
    for (Preset preset : {Preset::raycast, Preset::coherent_projection}) {
        auto start = std::chrono::steady_clock::now();
        RenderSpec spec = preset_spec(preset, sheet, tf, kOblique, 8, 8);
        EXPECT_GT(expect_sane(render_software(spec, sheet).image, to_string(preset)), 0.0) << to_string(preset);
        std::printf("2048x2048x2 %s: %.2f s\n", to_string(preset),
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    }
}

TEST(Extremes, ScalarRangesTinyHugeNegativeAndConstant) {
    // The renderings depend on scalars only through the transfer function: mapping the volume and
    // the TF's control points by the same affine map f -> a f + b (a = 1e-30, 1e30; b = -1000)
    // leaves the image unchanged up to float rounding of the interpolated scalar (relative 2^-24
    // of |f|; with b = -1000 the float scalar near -1000 has a spacing of 2^-14 = 6.1e-5, so the
    // scalar is off by up to 3e-5 at each of the trilinear steps, times TF slopes up to 2.3 per
    // unit: bound 5e-4). Constant data: every preset sane.
    Volume volume = test::random_volume({5, 4, 6}, {1.0, 0.8, 1.3}, {-1.0, 0.5, 2.0}, 6);
    TransferFunction tf = test::ramp_tf();
    struct Map {
        double a, b, tolerance;
    };
    for (Map m : {Map{1e-30, 0.0, 1e-5}, Map{1e30, 0.0, 1e-5}, Map{1.0, -1000.0, 5e-4}}) {
        Volume mapped = volume;
        for (float &f : mapped.values) f = float(m.a * double(f) + m.b);
        mapped.update_range();
        std::vector<ControlPoint> points = tf.points();
        for (ControlPoint &p : points) p.scalar = m.a * p.scalar + m.b;
        TransferFunction mapped_tf(points, tf.opacity_unit_length());
        for (Preset preset : kPresets) {
            Image a = render_software(preset_spec(preset, volume, tf, kOblique), volume).image;
            Image b = render_software(preset_spec(preset, mapped, mapped_tf, kOblique), mapped).image;
            std::string what = std::string(to_string(preset)) + " a " + std::to_string(m.a) + " b " + std::to_string(m.b);
            expect_sane(b, what);
            double worst = 0.0;
            for (size_t n = 0; n < a.pixels.size(); ++n)
                for (int c = 0; c < 4; ++c) worst = std::max(worst, double(std::abs(a.pixels[n][c] - b.pixels[n][c])));
            EXPECT_LE(worst, m.tolerance) << what;
        }
    }
    Volume flat = test::constant_volume({4, 5, 3}, -7.0f);
    for (Preset preset : kPresets)
        expect_sane(render_software(preset_spec(preset, flat, test::constant_tf(kRgb, 0.3), kOblique), flat).image,
                    std::string(to_string(preset)) + " constant");
}

TEST(Extremes, EyeVeryFarAway) {
    // Orthographic images do not depend on the eye's distance; moving it from 20 to 2^20 (a
    // multiple of the step, so slices from the eye plane fall at the same depths) changes t by
    // 2^20 and its rounding to 2^-32: bound 1e-5 (float32 compositing of the same samples).
    Volume volume = test::random_volume({5, 4, 6}, {1.0, 0.8, 1.3}, {-1.0, 0.5, 2.0}, 8);
    for (Preset preset : kPresets) {
        RenderSpec near = preset_spec(preset, volume, test::ramp_tf(), kOblique);
        near.algorithm.step = 0.25;
        near.view.eye = near.view.target - 20.0 * near.view.direction();
        near.view.finalize();
        RenderSpec far = near;
        far.view.eye = far.view.target - 1048576.0 * far.view.direction();
        far.view.finalize();
        Image a = render_software(near, volume).image, b = render_software(far, volume).image;
        expect_sane(b, to_string(preset));
        double worst = 0.0;
        for (size_t n = 0; n < a.pixels.size(); ++n)
            for (int c = 0; c < 4; ++c) worst = std::max(worst, double(std::abs(a.pixels[n][c] - b.pixels[n][c])));
        EXPECT_LE(worst, 1e-5) << to_string(preset);
    }
}

TEST(Extremes, ImagesOneByOneAndTheLargestAllowed) {
    // 1 x 1: its pixel's ray is the centre ray of a 3 x 3 image three times as wide, so the two
    // agree (1e-6: the same samples; the cells' projections differ in size, not the ray).
    // 16384 x 1 and 1 x 16384 (the largest width and height a spec accepts): sane.
    Volume volume = test::random_volume({5, 4, 6}, {1.0, 0.8, 1.3}, {-1.0, 0.5, 2.0}, 9);
    for (Preset preset : kPresets) {
        RenderSpec one = preset_spec(preset, volume, test::ramp_tf(), kOblique, 1, 1);
        one.view.extent = 0.4;
        one.view.finalize();
        RenderSpec three = one;
        three.view.width = three.view.height = 3;
        three.view.extent = 1.2;
        three.view.finalize();
        glm::vec4 a = render_software(one, volume).image.at(0, 0), b = render_software(three, volume).image.at(1, 1);
        expect_sane(render_software(one, volume).image, to_string(preset));
        for (int c = 0; c < 4; ++c) EXPECT_NEAR(a[c], b[c], 1e-6) << to_string(preset);
        for (glm::ivec2 size : {glm::ivec2(16384, 1), glm::ivec2(1, 16384)}) {
            RenderSpec wide = preset_spec(preset, volume, test::ramp_tf(), kOblique, size.x, size.y);
            Image image = render_software(wide, volume).image;
            EXPECT_GT(expect_sane(image, to_string(preset)), 0.0) << to_string(preset);
        }
    }
}

TEST(Extremes, Float32AgainstFloat64AccumulationOver1e5Steps) {
    // A constant slab of length 10 sampled at 1e-4: 1e5 composites. float64 accumulation against
    // the closed form 1 - (1 - o)^(n dt / unit) of its own n samples: the per-sample alpha is the
    // float formula (2e-6 relative), so the optical depth is off by at most 2e-6 of itself (here
    // -10 ln 0.7 = 3.6) and alpha by T * 2e-6 * 3.6: bound 1e-5. float32 against float64: each
    // "over" rounds by 2^-24 relative and the roundings add at worst linearly, n 2^-24 = 6e-3; the
    // test holds the measured difference below that bound and prints it.
    Volume volume = test::constant_volume({2, 2, 11}, 0.5f);
    const double o = 0.3, dt = 1e-4;
    RenderSpec spec = preset_spec(Preset::raycast, volume, test::constant_tf(kRgb, o), {0, 0, 1}, 1, 1);
    spec.view.extent = 0.5;
    spec.view.finalize();
    spec.algorithm.step = dt;
    spec.algorithm.accumulator = Accumulator::float64;
    Frame f64 = render_software(spec, volume);
    spec.algorithm.accumulator = Accumulator::float32;
    Frame f32 = render_software(spec, volume);
    EXPECT_NEAR(double(f64.stats.steps), 1e5, 1.0);  // 10 / 1e-4, give or take the last sample's rounding
    const double n = double(f64.stats.steps);
    const double closed = 1.0 - std::pow(1.0 - o, n * dt);
    const glm::vec4 a64 = f64.image.at(0, 0), a32 = f32.image.at(0, 0);
    EXPECT_NEAR(a64.a, closed, 1e-5);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(a64[c], kRgb[c] * closed, 1e-5);
    double difference = 0.0;
    for (int c = 0; c < 4; ++c) difference = std::max(difference, double(std::abs(a64[c] - a32[c])));
    EXPECT_LE(difference, n * std::ldexp(1.0, -24));
    std::printf("float32 - float64 over %.0f steps: %.3g (bound %.3g)\n", n, difference, n * std::ldexp(1.0, -24));
}

TEST(Extremes, EarlyTerminationStaysWithinOneMinusTheThreshold) {
    // Once a pixel's opacity reaches tau, the rest of its fragments add at most (1 - a_acc) times
    // the largest colour (<= 1: the spec keeps colours in [0, 1]) to a channel, so the image
    // differs from the full composite by at most 1 - tau; 1e-6 covers the float rounding of the
    // remaining sum. Every preset with a per-pixel accumulation; and the bound is not vacuous.
    Volume volume = test::random_volume({9, 8, 10}, {1.0, 0.8, 1.3}, {-1.0, 0.5, 2.0}, 11);
    for (Preset preset : {Preset::raycast, Preset::raycast_cellface, Preset::volume_texture, Preset::shear_warp,
                          Preset::splatting}) {
        RenderSpec spec = preset_spec(preset, volume, test::ramp_tf(), kOblique);
        const Frame plain = render_software(spec, volume);
        for (double tau : {0.3, 0.6}) {
            spec.algorithm.early_termination = tau;
            const Frame stopped = render_software(spec, volume);
            double worst = 0;
            for (size_t n = 0; n < plain.image.pixels.size(); ++n)
                for (int c = 0; c < 4; ++c)
                    worst = std::max(worst, double(std::abs(plain.image.pixels[n][c] - stopped.image.pixels[n][c])));
            EXPECT_LE(worst, 1.0 - tau + 1e-6) << to_string(preset) << " tau " << tau;
            EXPECT_GT(worst, 0.0) << to_string(preset) << " tau " << tau;
        }
    }
}

TEST(Extremes, EarlyTerminationAtExactlyOne) {
    // early_termination 1 stops a pixel only once alpha is exactly 1: with opacities below 1 the
    // image is the same bits as without; with opacity 1 every covered pixel stops after its first
    // step of positive length, alpha exactly 1, and the image is again the same bits.
    Volume volume = test::random_volume({5, 4, 6}, {1.0, 0.8, 1.3}, {-1.0, 0.5, 2.0}, 10);
    for (Preset preset : {Preset::raycast, Preset::raycast_cellface, Preset::volume_texture, Preset::shear_warp,
                          Preset::coherent_projection, Preset::splatting})
        for (double opacity : {0.4, 1.0}) {
            RenderSpec spec = preset_spec(preset, volume, test::constant_tf(kRgb, opacity), kOblique);
            Frame plain = render_software(spec, volume);
            spec.algorithm.early_termination = 1.0;
            Frame stopped = render_software(spec, volume);
            for (size_t n = 0; n < plain.image.pixels.size(); ++n)
                ASSERT_EQ(plain.image.pixels[n], stopped.image.pixels[n]) << to_string(preset) << " " << opacity;
            if (opacity == 1.0 && preset != Preset::coherent_projection) {
                EXPECT_LT(stopped.stats.steps, plain.stats.steps) << to_string(preset);
            }
        }
}

}  // namespace
}  // namespace dvr
