#include "compare/svg_plot.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "compare/svg_text.h"

namespace dvr {

std::string histogram_svg(const Layer &layer, double lo, double hi, int bins, const std::string &label) {
    bins = std::max(bins, 1);
    std::vector<std::int64_t> counts(static_cast<std::size_t>(bins), 0);
    std::int64_t total = 0;
    const double span = hi - lo;
    for (float v : layer.values) {
        if (!std::isfinite(v)) continue;
        int bin = span > 0.0 ? static_cast<int>(std::floor((v - lo) / span * bins)) : bins / 2;
        bin = std::clamp(bin, 0, bins - 1);
        ++counts[static_cast<std::size_t>(bin)];
        ++total;
    }
    const std::int64_t fullest = std::max<std::int64_t>(1, *std::max_element(counts.begin(), counts.end()));

    constexpr double kLeft = 40, kTop = 18, kPlotW = 256, kPlotH = 96;
    std::string svg = fmt::format(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{0}\" height=\"{1}\" viewBox=\"0 0 {0} {1}\" "
        "font-family=\"sans-serif\" font-size=\"11\">\n",
        kLeft + kPlotW + 20, kTop + kPlotH + 32);
    svg += fmt::format("<text x=\"{}\" y=\"12\">{} ({} pixels)</text>\n", kLeft, xml_escape(label), total);
    svg += fmt::format("<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"#888\"/>\n",
                       kLeft, kTop, kPlotW, kPlotH);
    const double bar_w = kPlotW / bins;
    for (int i = 0; i < bins; ++i) {
        const double h = kPlotH * static_cast<double>(counts[static_cast<std::size_t>(i)]) / fullest;
        if (h <= 0) continue;
        svg += fmt::format(
            "<rect x=\"{:.2f}\" y=\"{:.2f}\" width=\"{:.2f}\" height=\"{:.2f}\" "
            "fill=\"#3b6ea5\"><title>{}</title></rect>\n",
            kLeft + i * bar_w, kTop + kPlotH - h, bar_w, h, counts[static_cast<std::size_t>(i)]);
    }
    svg +=
        fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"end\">{}</text>\n", kLeft - 4, kTop + 10, fullest);
    svg += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"end\">0</text>\n", kLeft - 4, kTop + kPlotH);
    svg += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"start\">{:.4g}</text>\n", kLeft,
                       kTop + kPlotH + 14, lo);
    svg += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"end\">{:.4g}</text>\n", kLeft + kPlotW,
                       kTop + kPlotH + 14, hi);
    svg += "</svg>\n";
    return svg;
}

}  // namespace dvr
