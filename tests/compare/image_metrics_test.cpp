#include "compare/image_metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <random>

#include "core/error.h"

namespace dvr {
namespace {

Image random_image(int w, int h, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    Image img(w, h);
    for (glm::vec4 &p : img.pixels) p = glm::vec4(u(rng), u(rng), u(rng), u(rng));
    return img;
}

// An independent SSIM: the 2D window built directly (not as a product of 1D windows) and
// normalized by its own total; mean, variances and covariance as central moments
// sum w (x - mu)^2, not as E[x^2] - mu^2. Window sizes shrink to the image as documented.
double direct_ssim(const Image &a, const Image &b, int channel) {
    const int kx = std::min(11, a.width), ky = std::min(11, a.height);
    std::vector<double> w(static_cast<std::size_t>(kx * ky));
    double total = 0;
    for (int j = 0; j < ky; ++j) {
        for (int i = 0; i < kx; ++i) {
            const double dx = i - 0.5 * (kx - 1), dy = j - 0.5 * (ky - 1);
            w[static_cast<std::size_t>(j * kx + i)] = std::exp(-(dx * dx + dy * dy) / (2 * 1.5 * 1.5));
            total += w[static_cast<std::size_t>(j * kx + i)];
        }
    }
    for (double &v : w) v /= total;
    const double c1 = 0.01 * 0.01, c2 = 0.03 * 0.03;
    double sum = 0;
    int count = 0;
    for (int y0 = 0; y0 + ky <= a.height; ++y0) {
        for (int x0 = 0; x0 + kx <= a.width; ++x0) {
            double mx = 0, my = 0;
            for (int j = 0; j < ky; ++j) {
                for (int i = 0; i < kx; ++i) {
                    const double wi = w[static_cast<std::size_t>(j * kx + i)];
                    mx += wi * a.at(x0 + i, y0 + j)[channel];
                    my += wi * b.at(x0 + i, y0 + j)[channel];
                }
            }
            double vx = 0, vy = 0, cxy = 0;
            for (int j = 0; j < ky; ++j) {
                for (int i = 0; i < kx; ++i) {
                    const double wi = w[static_cast<std::size_t>(j * kx + i)];
                    const double dx = a.at(x0 + i, y0 + j)[channel] - mx;
                    const double dy = b.at(x0 + i, y0 + j)[channel] - my;
                    vx += wi * dx * dx;
                    vy += wi * dy * dy;
                    cxy += wi * dx * dy;
                }
            }
            sum += ((2 * mx * my + c1) * (2 * cxy + c2)) / ((mx * mx + my * my + c1) * (vx + vy + c2));
            ++count;
        }
    }
    return sum / count;
}

TEST(ImageMetrics, IdenticalImagesGiveZeroErrorInfinitePsnrAndSsimOne) {
    const Image a = random_image(37, 29, 1);
    const ImageMetrics m = compare_images(a, a);
    EXPECT_EQ(m.width, 37);
    EXPECT_EQ(m.height, 29);
    for (const ChannelMetrics &c : m.channels) {
        EXPECT_EQ(c.mse, 0.0);
        EXPECT_EQ(c.rmse, 0.0);
        EXPECT_EQ(c.mse_255, 0.0);
        EXPECT_EQ(c.max_abs_difference, 0.0);
        EXPECT_EQ(c.max_location, glm::ivec2(0, 0));
        EXPECT_TRUE(std::isinf(c.psnr_db) && c.psnr_db > 0);
        EXPECT_TRUE(c.identical());
        // Identical inputs make the SSIM numerator and denominator the same sums: 1 up to rounding
        // of the final division, far below 1e-12.
        EXPECT_NEAR(c.ssim, 1.0, 1e-12);
        for (std::int64_t n : c.pixels_over_tolerance) EXPECT_EQ(n, 0);
    }
    EXPECT_NEAR(m.ssim_mean, 1.0, 1e-12);
    const nlohmann::json j = m.to_json();
    EXPECT_TRUE(j["channels"]["r"]["psnr_db"].is_null());
    EXPECT_TRUE(j["channels"]["r"]["psnr_infinite"].get<bool>());
    // The JSON round-trips through text (no inf/nan tokens in it).
    EXPECT_EQ(nlohmann::json::parse(j.dump()), j);
}

TEST(ImageMetrics, ConstantOffsetGivesDeltaSquaredOnBothScales) {
    // Values k/256 and the offset 1/64 are exact in float, so every difference is exactly delta.
    const double delta = 1.0 / 64.0;
    Image a(20, 10), b(20, 10);
    for (std::size_t i = 0; i < a.pixels.size(); ++i) {
        const float v = static_cast<float>(i % 200) / 256.0f;
        a.pixels[i] = glm::vec4(v + static_cast<float>(delta), v + static_cast<float>(delta), v, v);
        b.pixels[i] = glm::vec4(v, v, v + static_cast<float>(delta), v + static_cast<float>(delta));
    }
    const ImageMetrics m = compare_images(a, b);
    for (int c = 0; c < 4; ++c) {
        const ChannelMetrics &cm = m.channels[static_cast<std::size_t>(c)];
        // Every term is exactly delta^2 (a power of two): the sums are exact.
        EXPECT_EQ(cm.mse, delta * delta) << kChannelNames[c];
        EXPECT_EQ(cm.rmse, delta);
        EXPECT_DOUBLE_EQ(cm.mse_255, delta * delta * 255.0 * 255.0);
        EXPECT_DOUBLE_EQ(cm.rmse_255, delta * 255.0);
        EXPECT_EQ(cm.max_abs_difference, delta);
        EXPECT_EQ(cm.max_location, glm::ivec2(0, 0));  // all tie: the first pixel
        EXPECT_EQ(cm.mean_signed_difference, c < 2 ? delta : -delta);
        EXPECT_DOUBLE_EQ(cm.psnr_db, -10.0 * std::log10(delta * delta));
        // Tolerances 1/255 < 1/64 < 10/255.
        EXPECT_EQ(cm.pixels_over_tolerance[0], 200);
        EXPECT_EQ(cm.pixels_over_tolerance[1], 0);
    }
    EXPECT_EQ(m.pixels_over_tolerance[0], 200);
    EXPECT_EQ(m.pixels_over_tolerance[1], 0);
}

TEST(ImageMetrics, PsnrOfKnownMse) {
    Image a(4, 4), b(4, 4);
    for (glm::vec4 &p : b.pixels) p = glm::vec4(0.5f);
    for (glm::vec4 &p : a.pixels) p = glm::vec4(0.5f);
    a.at(1, 1).x = 0.5f + 0.4f;  // one of 16 pixels off by 0.4 (in float) -> mse = d^2 / 16
    const ImageMetrics m = compare_images(a, b);
    const double d = static_cast<double>(0.5f + 0.4f) - 0.5;
    EXPECT_DOUBLE_EQ(m.channels[0].mse, d * d / 16.0);
    EXPECT_DOUBLE_EQ(m.channels[0].psnr_db, 10.0 * std::log10(16.0 / (d * d)));
    EXPECT_EQ(m.channels[0].max_location, glm::ivec2(1, 1));
    EXPECT_EQ(m.channels[1].mse, 0.0);
}

TEST(ImageMetrics, MaximumLocationIsTheFirstInRowMajorOrder) {
    Image a(9, 6), b(9, 6);
    a.at(7, 4).y = 0.25f;  // later row
    a.at(5, 2).y = 0.25f;  // same value, earlier row, later column than the next one
    a.at(6, 2).y = 0.25f;
    a.at(2, 4).y = 0.25f;
    a.at(8, 1).y = 0.125f;  // smaller, earliest
    const ImageMetrics m = compare_images(a, b);
    EXPECT_EQ(m.channels[1].max_location, glm::ivec2(5, 2));
    EXPECT_EQ(m.channels[1].max_abs_difference, 0.25);
    // A negative difference of the same size counts by its absolute value.
    Image c = b;
    c.at(1, 1).y = 0.25f;  // a - c = -0.25 at (1, 1), before (5, 2)
    EXPECT_EQ(compare_images(a, c).channels[1].max_location, glm::ivec2(1, 1));
}

TEST(ImageMetrics, SsimMatchesADirectImplementation) {
    // A correlated pair: b = a blurred and offset, so SSIM is well inside (0, 1).
    const Image a = random_image(19, 16, 7);
    Image b = random_image(19, 16, 8);
    for (std::size_t i = 0; i < b.pixels.size(); ++i) b.pixels[i] = 0.7f * a.pixels[i] + 0.3f * b.pixels[i];
    const ImageMetrics m = compare_images(a, b);
    for (int c = 0; c < 4; ++c) {
        const double expected = direct_ssim(a, b, c);
        EXPECT_GT(expected, 0.1);
        EXPECT_LT(expected, 0.99);
        // Same formula, different order of operations (separable vs 2D window, raw vs central
        // moments): they agree to rounding, ~1e-14 here; 1e-9 leaves room and still catches any
        // change of window, constant or border rule.
        EXPECT_NEAR(m.channels[static_cast<std::size_t>(c)].ssim, expected, 1e-9) << kChannelNames[c];
    }
}

TEST(ImageMetrics, SsimOnImagesSmallerThanTheWindow) {
    const Image a = random_image(8, 13, 11);
    Image b = random_image(8, 13, 12);
    for (std::size_t i = 0; i < b.pixels.size(); ++i) b.pixels[i] = 0.5f * a.pixels[i] + 0.5f * b.pixels[i];
    const ImageMetrics m = compare_images(a, b);
    for (int c = 0; c < 4; ++c) {
        // Tolerance as above.
        EXPECT_NEAR(m.channels[static_cast<std::size_t>(c)].ssim, direct_ssim(a, b, c), 1e-9);
    }
}

TEST(ImageMetrics, LargeImageMseKeepsItsDigits) {
    // 512K pixels: a float running sum loses digits once the total is much larger than the terms
    // (each addition rounds at 2^-24 of the total). The double batched sum must match a long
    // double reference.
    const int w = 1024, h = 512;
    Image a(w, h), b(w, h);
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    for (std::size_t i = 0; i < a.pixels.size(); ++i) {
        const float v = 0.25f + 0.5f * u(rng);
        a.pixels[i] = glm::vec4(v, v, v, 1.0f);
        b.pixels[i] = glm::vec4(v + 0.001f * u(rng), v - 0.3f * u(rng), v, 1.0f);
    }
    const ImageMetrics m = compare_images(a, b);
    for (int c = 0; c < 2; ++c) {
        long double reference = 0.0L;
        float float_sum = 0.0f;
        for (std::size_t i = 0; i < a.pixels.size(); ++i) {
            const long double d =
                static_cast<long double>(a.pixels[i][c]) - static_cast<long double>(b.pixels[i][c]);
            reference += d * d;
            const float df = a.pixels[i][c] - b.pixels[i][c];
            float_sum += df * df;
        }
        reference /= static_cast<long double>(a.pixels.size());
        const double float_mse = static_cast<double>(float_sum) / static_cast<double>(a.pixels.size());
        const double ref = static_cast<double>(reference);
        // The case is a real one: a float accumulator is off by far more than 1e-6 relative.
        EXPECT_GT(std::abs(float_mse - ref) / ref, 1e-6) << kChannelNames[c];
        // Batches of 4096 in double: the error bound is ~4200 ulps ~ 1e-12 worst case; the actual
        // error is ~1e-15. 1e-12 relative is the requirement.
        EXPECT_NEAR(m.channels[static_cast<std::size_t>(c)].mse, ref, 1e-12 * ref) << kChannelNames[c];
    }
}

TEST(ImageMetrics, MismatchedSizesNameBothSizes) {
    const Image a(3, 4), b(4, 3);
    try {
        compare_images(a, b);
        FAIL() << "expected InputError";
    } catch (const InputError &e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("3x4"), std::string::npos) << what;
        EXPECT_NE(what.find("4x3"), std::string::npos) << what;
    }
    EXPECT_THROW(difference_image(a, b), InputError);
}

TEST(ImageMetrics, DifferenceImages) {
    Image a(2, 1), b(2, 1);
    a.at(0, 0) = glm::vec4(0.50f, 0.25f, 0.0f, 0.3f);
    b.at(0, 0) = glm::vec4(0.45f, 0.25f, 0.5f, 0.9f);
    a.at(1, 0) = glm::vec4(0.0f);
    b.at(1, 0) = glm::vec4(0.0f, 0.02f, 0.0f, 0.0f);
    const Image abs_diff = difference_image(a, b);
    // (0.50f - 0.45f) * 10 in double, rounded to float: within 1e-6 of 0.5.
    EXPECT_NEAR(abs_diff.at(0, 0).x, 0.5f, 1e-6f);
    EXPECT_EQ(abs_diff.at(0, 0).y, 0.0f);
    EXPECT_EQ(abs_diff.at(0, 0).z, 1.0f);  // 5, clamped
    EXPECT_EQ(abs_diff.at(0, 0).w, 1.0f);  // opaque
    EXPECT_NEAR(abs_diff.at(1, 0).y, 0.2f, 1e-6f);
    const Image signed_diff = difference_image(a, b, 10.0, true);
    EXPECT_NEAR(signed_diff.at(0, 0).x, 1.0f, 1e-6f);  // 0.5 + 0.5
    EXPECT_EQ(signed_diff.at(0, 0).y, 0.5f);           // no difference: mid gray
    EXPECT_EQ(signed_diff.at(0, 0).z, 0.0f);           // 0.5 - 5, clamped
    EXPECT_NEAR(signed_diff.at(1, 0).y, 0.3f, 1e-6f);  // 0.5 - 0.2
}

}  // namespace
}  // namespace dvr
