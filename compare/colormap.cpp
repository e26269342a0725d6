#include "compare/colormap.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "compare/svg_text.h"
#include "compare/viridis_data.h"

namespace dvr {
namespace {

// ColorBrewer RdBu end points (#2166ac, #b2182b); white in the middle.
constexpr glm::vec3 kDivergingLow(33.0f / 255.0f, 102.0f / 255.0f, 172.0f / 255.0f);
constexpr glm::vec3 kDivergingHigh(178.0f / 255.0f, 24.0f / 255.0f, 43.0f / 255.0f);
constexpr glm::vec3 kWhite(1.0f);

unsigned char to_byte(float v) {
    return static_cast<unsigned char>(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f));
}

std::string hex_color(glm::vec3 c) {
    return fmt::format("#{:02x}{:02x}{:02x}", to_byte(c.x), to_byte(c.y), to_byte(c.z));
}

}  // namespace

const char *to_string(Colormap map) {
    switch (map) {
        case Colormap::viridis:
            return "viridis";
        case Colormap::diverging:
            return "diverging";
    }
    return "?";
}

glm::vec3 colormap_color(double t, Colormap map) {
    t = std::isnan(t) ? 0.5 : std::clamp(t, 0.0, 1.0);
    if (map == Colormap::viridis) {
        const double x = t * (kViridisSize - 1);
        const int i = std::min(static_cast<int>(x), kViridisSize - 2);
        const float f = static_cast<float>(x - i);
        const glm::vec3 c0(kViridisData[i][0], kViridisData[i][1], kViridisData[i][2]);
        const glm::vec3 c1(kViridisData[i + 1][0], kViridisData[i + 1][1], kViridisData[i + 1][2]);
        return c0 + (c1 - c0) * f;
    }
    if (t < 0.5) return kDivergingLow + (kWhite - kDivergingLow) * static_cast<float>(2.0 * t);
    return kWhite + (kDivergingHigh - kWhite) * static_cast<float>(2.0 * t - 1.0);
}

std::vector<unsigned char> colormap_rgb(const Layer &layer, double lo, double hi, Colormap map) {
    std::vector<unsigned char> rgb(layer.values.size() * 3, 0);
    const double span = hi - lo;
    for (std::size_t i = 0; i < layer.values.size(); ++i) {
        const double v = layer.values[i];
        if (std::isnan(v)) continue;  // not defined: black
        double t = 0.5;
        if (span != 0.0) t = std::isinf(v) ? (v > 0 ? 1.0 : 0.0) : (v - lo) / span;
        const glm::vec3 c = colormap_color(t, map);
        rgb[3 * i + 0] = to_byte(c.x);
        rgb[3 * i + 1] = to_byte(c.y);
        rgb[3 * i + 2] = to_byte(c.z);
    }
    return rgb;
}

ValueRange display_range(const Layer &layer, Colormap map) {
    double lo = std::numeric_limits<double>::infinity();
    double hi = -std::numeric_limits<double>::infinity();
    for (float v : layer.values) {
        if (!std::isfinite(v)) continue;
        lo = std::min(lo, static_cast<double>(v));
        hi = std::max(hi, static_cast<double>(v));
    }
    if (lo > hi) return map == Colormap::diverging ? ValueRange{-1.0, 1.0} : ValueRange{0.0, 1.0};
    if (map == Colormap::diverging) {
        const double m = std::max(std::abs(lo), std::abs(hi));
        return m == 0.0 ? ValueRange{-1.0, 1.0} : ValueRange{-m, m};
    }
    return {lo, hi};
}

ValueRange robust_display_range(const Layer &layer, Colormap map, double quantile) {
    std::vector<double> values;
    values.reserve(layer.values.size());
    for (float v : layer.values)
        if (std::isfinite(v)) values.push_back(map == Colormap::diverging ? std::abs(static_cast<double>(v)) : v);
    if (values.empty()) return display_range(layer, map);
    auto at = [&](double q) {
        const std::size_t n = static_cast<std::size_t>(std::floor(q * static_cast<double>(values.size() - 1)));
        std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(n), values.end());
        return values[n];
    };
    if (map == Colormap::diverging) {
        const double m = at(quantile);
        return m > 0.0 ? ValueRange{-m, m} : display_range(layer, map);
    }
    const double lo = at(1.0 - quantile), hi = at(quantile);
    return hi > lo ? ValueRange{lo, hi} : display_range(layer, map);
}

LayerExtremes layer_extremes(const Layer &layer, ValueRange range) {
    LayerExtremes e;
    e.minimum = std::numeric_limits<double>::infinity();
    e.maximum = -std::numeric_limits<double>::infinity();
    for (float v : layer.values) {
        if (!std::isfinite(v)) continue;
        ++e.defined;
        e.minimum = std::min(e.minimum, static_cast<double>(v));
        e.maximum = std::max(e.maximum, static_cast<double>(v));
        if (v < range.lo) ++e.below;
        if (v > range.hi) ++e.above;
    }
    if (e.defined == 0) e.minimum = e.maximum = std::numeric_limits<double>::quiet_NaN();
    return e;
}

std::string colorbar_svg(double lo, double hi, Colormap map, const std::string &label) {
    constexpr int kWidth = 256, kBarHeight = 14, kStops = 17;
    std::string svg = fmt::format(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{}\" height=\"52\" viewBox=\"0 0 {} 52\" "
        "font-family=\"sans-serif\" font-size=\"11\">\n",
        kWidth + 40, kWidth + 40);
    // Gradient ids are global in an HTML page holding several bars: derive one from the content.
    const std::string id = fmt::format("colorbar_{}_{:016x}", to_string(map),
                                       fnv1a_hash(fmt::format("{}|{}|{}", label, lo, hi)));
    svg += fmt::format("<defs><linearGradient id=\"{}\" x1=\"0\" x2=\"1\" y1=\"0\" y2=\"0\">\n", id);
    for (int s = 0; s < kStops; ++s) {
        const double t = static_cast<double>(s) / (kStops - 1);
        svg += fmt::format("<stop offset=\"{:.4f}\" stop-color=\"{}\"/>\n", t,
                           hex_color(colormap_color(t, map)));
    }
    svg += "</linearGradient></defs>\n";
    svg += fmt::format("<text x=\"20\" y=\"11\">{}</text>\n", xml_escape(label));
    svg += fmt::format(
        "<rect x=\"20\" y=\"16\" width=\"{}\" height=\"{}\" fill=\"url(#{})\" stroke=\"#444\"/>\n", kWidth,
        kBarHeight, id);
    const double values[3] = {lo, 0.5 * (lo + hi), hi};
    const char *anchors[3] = {"start", "middle", "end"};
    for (int k = 0; k < 3; ++k) {
        const double x = 20.0 + kWidth * 0.5 * k;
        svg += fmt::format("<line x1=\"{0}\" x2=\"{0}\" y1=\"{1}\" y2=\"{2}\" stroke=\"#444\"/>\n", x,
                           16 + kBarHeight, 20 + kBarHeight);
        svg += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"{}\">{:.4g}</text>\n", x, 32 + kBarHeight,
                           anchors[k], values[k]);
    }
    svg += "</svg>\n";
    return svg;
}

}  // namespace dvr
