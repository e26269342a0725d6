// Image-level comparison of two renderings (paper Fig. 4): per channel MSE and RMSE on the 0-1 and
// the 0-255 scale, maximum absolute difference and where it is, PSNR, SSIM, mean signed difference,
// and counts of pixels over tolerances; plus the magnified difference images the paper shows.
#pragma once

#include <array>
#include <cstdint>
#include <glm/glm.hpp>
#include <nlohmann/json_fwd.hpp>
#include <vector>

#include "core/image.h"

namespace dvr {

struct ImageCompareOptions {
    // A pixel (or a channel of it) "differs" when |a - b| > tolerance, on the 0-1 scale.
    // Defaults: one and ten steps of an 8-bit framebuffer.
    std::vector<double> tolerances = {1.0 / 255.0, 10.0 / 255.0};
};

// The figures for one channel. Differences are a - b in double, on the 0-1 scale; the `_255`
// figures scale the values by 255 without quantizing (as the paper's Fig. 4 reports them).
struct ChannelMetrics {
    double mse = 0.0;
    double rmse = 0.0;
    double mse_255 = 0.0;   // mse * 255^2
    double rmse_255 = 0.0;  // rmse * 255
    double max_abs_difference = 0.0;
    glm::ivec2 max_location{0};                       // (x, y) of the first maximum in row-major order
    double psnr_db = 0.0;                             // 10 log10(1 / mse), peak 1; +infinity when mse == 0
    double ssim = 1.0;                                // Wang et al. 2004, see compare_images
    double mean_signed_difference = 0.0;              // mean of a - b
    std::vector<std::int64_t> pixels_over_tolerance;  // one per ImageCompareOptions::tolerances
    bool identical() const { return mse == 0.0; }
};

struct ImageMetrics {
    int width = 0;
    int height = 0;
    std::array<ChannelMetrics, 4> channels;  // r, g, b, a
    double ssim_mean = 1.0;                  // mean of the four channels' SSIM
    std::vector<double> tolerances;
    // Pixels where any channel differs by more than tolerances[i].
    std::vector<std::int64_t> pixels_over_tolerance;

    // PSNR is written as null with "psnr_infinite": true when a channel is identical
    // (JSON has no infinity).
    nlohmann::json to_json() const;
};

inline constexpr const char *kChannelNames[4] = {"r", "g", "b", "a"};

// Compares the premultiplied RGBA of two images of the same size (InputError naming both sizes
// otherwise). Sums are in double, in batches of 4096 (BatchedSum).
// SSIM: Gaussian window 11x11, sigma 1.5, normalized to sum 1; K1 = 0.01, K2 = 0.03, L = 1;
// the window is applied only where it fits inside the image ('valid', as in Wang's ssim_index.m,
// without the later version's downsampling) and the SSIM map is averaged. An image narrower or
// lower than 11 pixels uses the central part of the window that fits, renormalized.
ImageMetrics compare_images(const Image &a, const Image &b, const ImageCompareOptions &options = {});

// A picture of the difference, opaque (alpha 1): |a - b| * magnify per colour channel (paper
// Fig. 4c, magnify 10), or with signed_difference 0.5 + (a - b) * magnify around mid gray;
// clamped to [0, 1].
Image difference_image(const Image &a, const Image &b, double magnify = 10.0, bool signed_difference = false);

// A magnification that shows the differences of a and b: 1 / (the 99th percentile of the nonzero
// per-pixel largest RGB |A - B|), to two significant digits, so that one pixel in a hundred of those
// that differ saturates and the rest spread over the grey levels; 1 when the images are equal.
double auto_magnify(const Image &a, const Image &b);

}  // namespace dvr
