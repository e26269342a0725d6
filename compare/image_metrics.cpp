#include "compare/image_metrics.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <limits>
#include <nlohmann/json.hpp>

#include "compare/batched_sum.h"
#include "core/error.h"

namespace dvr {
namespace {

void require_same_size(const Image &a, const Image &b, const char *where) {
    if (a.width != b.width || a.height != b.height) {
        throw_input_error(where, "image sizes differ: A is {}x{}, B is {}x{}", a.width, a.height, b.width,
                          b.height);
    }
}

// SSIM constants (Wang, Bovik, Sheikh, Simoncelli 2004, section III.C and ssim_index.m).
constexpr int kSsimWindow = 11;
constexpr double kSsimSigma = 1.5;
constexpr double kSsimK1 = 0.01;
constexpr double kSsimK2 = 0.03;
constexpr double kSsimDynamicRange = 1.0;

// Normalized 1D Gaussian weights for a window of `size` taps (size <= 11), centred on the window.
// The 2D window is the outer product, which equals the normalized 2D Gaussian exactly.
std::vector<double> gaussian_weights(int size) {
    std::vector<double> w(static_cast<std::size_t>(size));
    const double centre = 0.5 * (size - 1);
    double total = 0.0;
    for (int i = 0; i < size; ++i) {
        const double d = i - centre;
        w[static_cast<std::size_t>(i)] = std::exp(-(d * d) / (2.0 * kSsimSigma * kSsimSigma));
        total += w[static_cast<std::size_t>(i)];
    }
    for (double &v : w) v /= total;
    return w;
}

// Mean SSIM of one channel; x and y hold width*height values, row-major.
double ssim_channel(const std::vector<double> &x, const std::vector<double> &y, int width, int height) {
    const int kx = std::min(kSsimWindow, width);
    const int ky = std::min(kSsimWindow, height);
    const std::vector<double> wx = gaussian_weights(kx);
    const std::vector<double> wy = gaussian_weights(ky);
    const int out_w = width - kx + 1;
    const int out_h = height - ky + 1;
    const double c1 = (kSsimK1 * kSsimDynamicRange) * (kSsimK1 * kSsimDynamicRange);
    const double c2 = (kSsimK2 * kSsimDynamicRange) * (kSsimK2 * kSsimDynamicRange);

    // Horizontal pass of the five moments: x, y, x^2, y^2, xy, each out_w x height.
    const std::size_t hsize = static_cast<std::size_t>(out_w) * height;
    std::vector<double> hx(hsize), hy(hsize), hxx(hsize), hyy(hsize), hxy(hsize);
    for (int row = 0; row < height; ++row) {
        const std::size_t in_row = static_cast<std::size_t>(row) * width;
        for (int col = 0; col < out_w; ++col) {
            double sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0;
            for (int k = 0; k < kx; ++k) {
                const double w = wx[static_cast<std::size_t>(k)];
                const double vx = x[in_row + col + k];
                const double vy = y[in_row + col + k];
                sx += w * vx;
                sy += w * vy;
                sxx += w * (vx * vx);
                syy += w * (vy * vy);
                sxy += w * (vx * vy);
            }
            const std::size_t o = static_cast<std::size_t>(row) * out_w + col;
            hx[o] = sx;
            hy[o] = sy;
            hxx[o] = sxx;
            hyy[o] = syy;
            hxy[o] = sxy;
        }
    }

    // Vertical pass and the SSIM map, averaged.
    BatchedSum map_sum;
    for (int row = 0; row < out_h; ++row) {
        for (int col = 0; col < out_w; ++col) {
            double mx = 0, my = 0, exx = 0, eyy = 0, exy = 0;
            for (int k = 0; k < ky; ++k) {
                const double w = wy[static_cast<std::size_t>(k)];
                const std::size_t i = static_cast<std::size_t>(row + k) * out_w + col;
                mx += w * hx[i];
                my += w * hy[i];
                exx += w * hxx[i];
                eyy += w * hyy[i];
                exy += w * hxy[i];
            }
            // The same expression for x and y, so identical inputs give exactly 1.
            const double var_x = exx - mx * mx;
            const double var_y = eyy - my * my;
            const double cov = exy - mx * my;
            const double numerator = (2.0 * mx * my + c1) * (2.0 * cov + c2);
            const double denominator = (mx * mx + my * my + c1) * (var_x + var_y + c2);
            map_sum.add(numerator / denominator);
        }
    }
    return map_sum.total() / (static_cast<double>(out_w) * out_h);
}

nlohmann::json channel_json(const ChannelMetrics &c, const std::vector<double> &tolerances) {
    nlohmann::json j = {{"mse", c.mse},
                        {"rmse", c.rmse},
                        {"mse_255", c.mse_255},
                        {"rmse_255", c.rmse_255},
                        {"max_abs_difference", c.max_abs_difference},
                        {"max_location", {c.max_location.x, c.max_location.y}},
                        {"ssim", c.ssim},
                        {"mean_signed_difference", c.mean_signed_difference}};
    if (std::isinf(c.psnr_db)) {
        j["psnr_db"] = nullptr;
        j["psnr_infinite"] = true;
    } else {
        j["psnr_db"] = c.psnr_db;
        j["psnr_infinite"] = false;
    }
    nlohmann::json over = nlohmann::json::array();
    for (std::size_t i = 0; i < tolerances.size(); ++i) {
        over.push_back({{"tolerance", tolerances[i]}, {"pixels", c.pixels_over_tolerance[i]}});
    }
    j["pixels_over_tolerance"] = over;
    return j;
}

}  // namespace

nlohmann::json ImageMetrics::to_json() const {
    nlohmann::json j = {{"width", width}, {"height", height}, {"ssim_mean", ssim_mean}};
    nlohmann::json ch = nlohmann::json::object();
    for (int c = 0; c < 4; ++c)
        ch[kChannelNames[c]] = channel_json(channels[static_cast<std::size_t>(c)], tolerances);
    j["channels"] = ch;
    nlohmann::json over = nlohmann::json::array();
    for (std::size_t i = 0; i < tolerances.size(); ++i) {
        over.push_back({{"tolerance", tolerances[i]}, {"pixels", pixels_over_tolerance[i]}});
    }
    j["pixels_over_tolerance"] = over;
    j["ssim_rule"] = "Wang et al. 2004: Gaussian window 11x11 sigma 1.5, K1 0.01, K2 0.03, L 1, valid region";
    return j;
}

ImageMetrics compare_images(const Image &a, const Image &b, const ImageCompareOptions &options) {
    require_same_size(a, b, "compare_images");
    ImageMetrics m;
    m.width = a.width;
    m.height = a.height;
    m.tolerances = options.tolerances;
    const std::size_t n_tol = options.tolerances.size();
    m.pixels_over_tolerance.assign(n_tol, 0);
    for (ChannelMetrics &c : m.channels) c.pixels_over_tolerance.assign(n_tol, 0);

    const std::size_t n = a.pixels.size();
    if (n == 0) return m;  // nothing to compare: all figures stay at "identical"

    std::array<BatchedSum, 4> squared, signed_sum;
    std::array<double, 4> max_abs{-1.0, -1.0, -1.0, -1.0};
    for (std::size_t i = 0; i < n; ++i) {
        double pixel_max = 0.0;
        for (int c = 0; c < 4; ++c) {
            const double d = static_cast<double>(a.pixels[i][c]) - static_cast<double>(b.pixels[i][c]);
            const double ad = std::abs(d);
            squared[static_cast<std::size_t>(c)].add(d * d);
            signed_sum[static_cast<std::size_t>(c)].add(d);
            ChannelMetrics &cm = m.channels[static_cast<std::size_t>(c)];
            if (ad > max_abs[static_cast<std::size_t>(c)]) {  // strictly greater: the first maximum wins
                max_abs[static_cast<std::size_t>(c)] = ad;
                cm.max_location = {static_cast<int>(i % static_cast<std::size_t>(a.width)),
                                   static_cast<int>(i / static_cast<std::size_t>(a.width))};
            }
            for (std::size_t t = 0; t < n_tol; ++t) {
                if (ad > options.tolerances[t]) ++cm.pixels_over_tolerance[t];
            }
            pixel_max = std::max(pixel_max, ad);
        }
        for (std::size_t t = 0; t < n_tol; ++t) {
            if (pixel_max > options.tolerances[t]) ++m.pixels_over_tolerance[t];
        }
    }

    const double count = static_cast<double>(n);
    double ssim_total = 0.0;
    std::vector<double> x(n), y(n);
    for (int c = 0; c < 4; ++c) {
        ChannelMetrics &cm = m.channels[static_cast<std::size_t>(c)];
        cm.mse = squared[static_cast<std::size_t>(c)].total() / count;
        cm.rmse = std::sqrt(cm.mse);
        cm.mse_255 = cm.mse * (255.0 * 255.0);
        cm.rmse_255 = cm.rmse * 255.0;
        cm.max_abs_difference = max_abs[static_cast<std::size_t>(c)];
        cm.mean_signed_difference = signed_sum[static_cast<std::size_t>(c)].total() / count;
        cm.psnr_db = cm.mse == 0.0 ? std::numeric_limits<double>::infinity() : -10.0 * std::log10(cm.mse);
        for (std::size_t i = 0; i < n; ++i) {
            x[i] = a.pixels[i][c];
            y[i] = b.pixels[i][c];
        }
        cm.ssim = ssim_channel(x, y, a.width, a.height);
        ssim_total += cm.ssim;
    }
    m.ssim_mean = ssim_total / 4.0;
    return m;
}

Image difference_image(const Image &a, const Image &b, double magnify, bool signed_difference) {
    require_same_size(a, b, "difference_image");
    Image out(a.width, a.height);
    for (std::size_t i = 0; i < a.pixels.size(); ++i) {
        glm::vec4 p(1.0f);
        for (int c = 0; c < 3; ++c) {
            const double d = static_cast<double>(a.pixels[i][c]) - static_cast<double>(b.pixels[i][c]);
            const double v = signed_difference ? 0.5 + d * magnify : std::abs(d) * magnify;
            p[c] = static_cast<float>(std::clamp(v, 0.0, 1.0));
        }
        out.pixels[i] = p;
    }
    return out;
}

double auto_magnify(const Image &a, const Image &b) {
    require_same_size(a, b, "auto_magnify");
    std::vector<double> largest;
    for (std::size_t i = 0; i < a.pixels.size(); ++i) {
        double m = 0.0;
        for (int c = 0; c < 3; ++c)
            m = std::max(m, std::abs(static_cast<double>(a.pixels[i][c]) - static_cast<double>(b.pixels[i][c])));
        if (m > 0.0) largest.push_back(m);
    }
    if (largest.empty()) return 1.0;
    const std::size_t at = std::min(largest.size() - 1, static_cast<std::size_t>(0.99 * double(largest.size())));
    std::nth_element(largest.begin(), largest.begin() + static_cast<std::ptrdiff_t>(at), largest.end());
    const double magnify = 1.0 / largest[at];
    // Two significant digits, rounded down, written as a decimal (2.4, not 2.4000000000000004).
    const int exponent = static_cast<int>(std::floor(std::log10(magnify))) - 1;
    const long long digits = static_cast<long long>(std::floor(magnify / std::pow(10.0, exponent)));
    return std::max(1.0, std::stod(fmt::format("{}e{}", digits, exponent)));
}

}  // namespace dvr
