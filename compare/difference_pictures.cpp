#include "compare/difference_pictures.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace dvr {

namespace {

double pixel_difference(const glm::vec4 &a, const glm::vec4 &b) {
    double d = 0.0;
    for (int c = 0; c < 4; ++c) d = std::max(d, std::fabs(static_cast<double>(a[c]) - static_cast<double>(b[c])));
    return d;
}

}  // namespace

ScaledDifference scaled_difference(const Image &a, const Image &b, double quantile) {
    ScaledDifference out;
    std::vector<double> differing;
    for (int y = 0; y < a.height; ++y)
        for (int x = 0; x < a.width; ++x) {
            const double d = pixel_difference(a.at(x, y), b.at(x, y));
            if (d > 0.0) differing.push_back(d);
            if (d > out.largest) {
                out.largest = d;
                out.largest_at = glm::ivec2(x, y);
            }
        }
    out.differing = static_cast<long long>(differing.size());
    if (!differing.empty()) {
        const std::size_t n = static_cast<std::size_t>(std::floor(quantile * static_cast<double>(differing.size() - 1)));
        std::nth_element(differing.begin(), differing.begin() + static_cast<std::ptrdiff_t>(n), differing.end());
        out.shown_max = differing[n];
        out.scale = 1.0 / out.shown_max;
    }
    out.picture = Image(a.width, a.height);
    for (std::size_t n = 0; n < a.pixels.size(); ++n) {
        glm::vec4 p(0.0f, 0.0f, 0.0f, 1.0f);
        for (int c = 0; c < 3; ++c)
            p[c] = static_cast<float>(std::min(
                1.0, std::fabs(static_cast<double>(a.pixels[n][c]) - static_cast<double>(b.pixels[n][c])) * out.scale));
        out.picture.pixels[n] = p;
    }
    return out;
}

Image differences_over_edges(const Image &a, const Image &b, const Layer &edge_distance, double shown_max) {
    Image out(a.width, a.height);
    for (int y = 0; y < a.height; ++y)
        for (int x = 0; x < a.width; ++x) {
            glm::vec4 p(0.0f, 0.0f, 0.0f, 1.0f);
            if (edge_distance.at(x, y) < 0.5f) p = glm::vec4(0.3f, 0.3f, 0.3f, 1.0f);
            const double d = pixel_difference(a.at(x, y), b.at(x, y));
            if (d > 0.0) {
                // A floor of 0.3 keeps the smallest differences visible against the black.
                const float t = static_cast<float>(0.3 + 0.7 * std::min(1.0, shown_max > 0.0 ? d / shown_max : 1.0));
                p = glm::vec4(1.0f, t * t, 0.0f, 1.0f);  // dark red .. yellow
                p.r = 0.45f + 0.55f * t;
            }
            out.at(x, y) = p;
        }
    return out;
}

}  // namespace dvr
