#include "compare/report.h"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "compare/colormap.h"
#include "compare/base64.h"
#include "compare/contribution_metrics.h"
#include "io/png_file.h"
#include "compare/svg_plot.h"
#include "compare/svg_text.h"
#include "core/error.h"

namespace dvr {
namespace {

const Layer *find_layer(const Frame &frame, const std::string &name) {
    for (const Layer &layer : frame.layers) {
        if (layer.name == name) return &layer;
    }
    return nullptr;
}

const Frame &frame_of(const ReportSide &side, const char *which) {
    if (side.frame == nullptr) throw_input_error("report", "side {} (\"{}\") has no frame", which, side.name);
    return *side.frame;
}

nlohmann::json side_json(const ReportSide &side, const Frame &frame) {
    nlohmann::json layers = nlohmann::json::array();
    for (const Layer &layer : frame.layers) layers.push_back(layer.name);
    return {{"name", side.name},
            {"resolved_spec", side.resolved_spec},
            {"render_stats", frame.stats.to_json()},
            {"backend_info", frame.backend_info},
            {"image_size", {frame.image.width, frame.image.height}},
            {"layers", layers}};
}

// ---- HTML pieces --------------------------------------------------------------------------------

std::string number(double v) {
    if (std::isnan(v)) return "&mdash;";
    if (std::isinf(v)) return v > 0 ? "&infin;" : "&minus;&infin;";
    return fmt::format("{:.6g}", v);
}

// A tolerance as k/255 when it is a whole number of 8-bit steps (the defaults are), else as is.
std::string tolerance_text(double t) {
    const double steps = t * 255.0;
    if (steps >= 1.0 && std::abs(steps - std::round(steps)) < 1e-9)
        return fmt::format("{:g}/255", std::round(steps));
    return number(t);
}

std::string png_img(int width, int height, const std::vector<unsigned char> &rgb, const std::string &alt) {
    // Small renderings are shown enlarged, without smoothing, so single pixels stay visible.
    const int shown_w = width >= 256 ? width : 256;
    const int shown_h = static_cast<int>(std::lround(static_cast<double>(height) * shown_w / width));
    return fmt::format(
        "<img class=\"px\" width=\"{}\" height=\"{}\" alt=\"{}\" src=\"data:image/png;base64,{}\">", shown_w,
        shown_h, xml_escape(alt), base64_encode(encode_png_rgb8(width, height, rgb)));
}

std::string figure(const std::string &body, const std::string &caption) {
    return fmt::format("<figure>{}<figcaption>{}</figcaption></figure>\n", body, caption);
}

std::string image_figure(const Image &image, const std::string &caption) {
    if (image.width <= 0 || image.height <= 0) return figure("<p>(empty image)</p>", xml_escape(caption));
    return figure(png_img(image.width, image.height, rgb8_from_image(image), caption), xml_escape(caption));
}

std::string layer_figure(const Layer &layer, ValueRange range, Colormap map, const std::string &caption,
                         const std::string &bar_label) {
    if (layer.width <= 0 || layer.height <= 0) return figure("<p>(empty layer)</p>", xml_escape(caption));
    const std::string img =
        png_img(layer.width, layer.height, colormap_rgb(layer, range.lo, range.hi, map), caption);
    return figure(img + "<br>" + colorbar_svg(range.lo, range.hi, map, bar_label), xml_escape(caption));
}

std::string metrics_table(const ImageMetrics &m) {
    std::string t = "<table>\n<tr><th></th>";
    for (const char *c : kChannelNames) t += fmt::format("<th>{}</th>", c);
    t += "</tr>\n";
    auto row = [&](const char *label, auto get) {
        t += fmt::format("<tr><th>{}</th>", label);
        for (const ChannelMetrics &c : m.channels) t += fmt::format("<td>{}</td>", get(c));
        t += "</tr>\n";
    };
    row("MSE (0&ndash;1)", [](const ChannelMetrics &c) { return number(c.mse); });
    row("RMSE (0&ndash;1)", [](const ChannelMetrics &c) { return number(c.rmse); });
    row("MSE (0&ndash;255)", [](const ChannelMetrics &c) { return number(c.mse_255); });
    row("RMSE (0&ndash;255)", [](const ChannelMetrics &c) { return number(c.rmse_255); });
    row("max |A&minus;B|", [](const ChannelMetrics &c) { return number(c.max_abs_difference); });
    row("at (x, y)",
        [](const ChannelMetrics &c) { return fmt::format("({}, {})", c.max_location.x, c.max_location.y); });
    row("PSNR (dB, peak 1)", [](const ChannelMetrics &c) { return number(c.psnr_db); });
    row("SSIM", [](const ChannelMetrics &c) { return number(c.ssim); });
    row("mean A&minus;B", [](const ChannelMetrics &c) { return number(c.mean_signed_difference); });
    for (std::size_t i = 0; i < m.tolerances.size(); ++i) {
        t += fmt::format("<tr><th>pixels |A&minus;B| &gt; {}</th>", tolerance_text(m.tolerances[i]));
        for (const ChannelMetrics &c : m.channels)
            t += fmt::format("<td>{}</td>", c.pixels_over_tolerance[i]);
        t += "</tr>\n";
    }
    t += "</table>\n";
    t += fmt::format("<p>Mean SSIM over r, g, b, a: {}.", number(m.ssim_mean));
    for (std::size_t i = 0; i < m.tolerances.size(); ++i) {
        t += fmt::format(" Pixels with any channel over {}: {} of {}.", tolerance_text(m.tolerances[i]),
                         m.pixels_over_tolerance[i], static_cast<long long>(m.width) * m.height);
    }
    t += "</p>\n";
    return t;
}

std::string statistics_table(const LayerComparison &lc, const std::string &name_a,
                             const std::string &name_b) {
    std::string t =
        "<table>\n<tr><th></th><th>count</th><th>average</th><th>min</th><th>max</th>"
        "<th>std. dev.</th></tr>\n";
    auto row = [&](const std::string &label, const LayerStatistics &s) {
        t += fmt::format("<tr><th>{}</th><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
                         xml_escape(label), s.count, number(s.average), number(s.minimum), number(s.maximum),
                         number(s.standard_deviation));
    };
    row(name_a, lc.statistics_a);
    row(name_b, lc.statistics_b);
    row("A \u2212 B (where both are defined)", lc.difference.statistics);
    t += "</table>\n";
    t += fmt::format(
        "<p>Pixels defined in both: {}; only in A: {}; only in B: {}; in neither: {}. Correlation of A and "
        "B: "
        "{}{}.</p>\n",
        lc.difference.count_both, lc.difference.count_only_a, lc.difference.count_only_b,
        lc.difference.count_neither, number(lc.correlation.value),
        lc.correlation.defined() ? "" : " (" + xml_escape(lc.correlation.reason) + ")");
    return t;
}

std::string stats_table(const Frame &a, const Frame &b, const std::string &name_a,
                        const std::string &name_b) {
    std::string t = fmt::format("<table>\n<tr><th></th><th>{}</th><th>{}</th></tr>\n", xml_escape(name_a),
                                xml_escape(name_b));
    const nlohmann::json ja = a.stats.to_json(), jb = b.stats.to_json();
    for (auto it = ja.begin(); it != ja.end(); ++it) {
        t += fmt::format("<tr><th>{}</th><td>{}</td><td>{}</td></tr>\n", xml_escape(it.key()),
                         xml_escape(it.value().dump()), jb.contains(it.key()) ? xml_escape(jb[it.key()].dump()) : "");
    }
    t += "</table>\n";
    return t;
}

constexpr const char *kStyle = R"(body{font-family:sans-serif;margin:1.5em;color:#222}
h1{font-size:1.4em}h2{font-size:1.15em;border-bottom:1px solid #ccc;margin-top:1.6em}
figure{display:inline-block;vertical-align:top;margin:0 1em 1em 0}
figcaption{font-size:.9em;max-width:300px}
img.px{image-rendering:pixelated;image-rendering:crisp-edges;background:#000}
table{border-collapse:collapse;margin:.5em 0}td,th{border:1px solid #ccc;padding:2px 8px;text-align:right}
th{background:#f4f4f4}pre{background:#f8f8f8;padding:.5em;overflow:auto;font-size:.85em}
div.pair table{display:inline-table;vertical-align:top;margin-right:1.5em}caption{font-size:.9em;text-align:left}
p.scale{font-size:.9em;max-width:40em})";

// The pixel probes both frames hold (the same pixel): for each, both sides' contributing cells.
struct ProbePair {
    PixelProbeResult a, b;
};
std::vector<ProbePair> common_pixel_probes(const Frame &fa, const Frame &fb) {
    std::vector<ProbePair> pairs;
    if (!fa.probes.contains("pixel_probe") || !fb.probes.contains("pixel_probe")) return pairs;
    for (const auto &ja : fa.probes["pixel_probe"]) {
        const PixelProbeResult a = PixelProbeResult::from_json(ja);
        for (const auto &jb : fb.probes["pixel_probe"]) {
            PixelProbeResult b = PixelProbeResult::from_json(jb);
            if (b.pixel == a.pixel) {
                pairs.push_back({a, std::move(b)});
                break;
            }
        }
    }
    return pairs;
}

std::string rgba_text(const glm::dvec4 &v) {
    return fmt::format("{:.4f} {:.4f} {:.4f} {:.4f}", v.x, v.y, v.z, v.w);
}

// One side of a pixel probe: its largest contributions (by additive alpha), front to back.
std::string probe_table(const PixelProbeResult &p, const std::string &name) {
    constexpr std::size_t kShown = 12;
    std::vector<std::size_t> order(p.contributions.size());
    for (std::size_t n = 0; n < order.size(); ++n) order[n] = n;
    std::stable_sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) {
        return p.contributions[x].additive().w > p.contributions[y].additive().w;
    });
    if (order.size() > kShown) order.resize(kShown);
    std::sort(order.begin(), order.end());
    std::string t = fmt::format(
        "<table>\n<caption>{}: {} steps in {} cells, {} contributing; the {} largest additive "
        "contributions, front to back</caption>\n<tr><th>#</th><th>cell</th><th>t front .. back</th>"
        "<th>additive r g b a</th></tr>\n",
        xml_escape(name), p.steps, p.cells_with_steps, p.contributions.size(), order.size());
    for (std::size_t n : order) {
        const CellContribution &c = p.contributions[n];
        t += fmt::format("<tr><td>{}</td><td>({}, {}, {})</td><td>{:.3f} .. {:.3f}</td><td>{}</td></tr>\n", n,
                         c.cell.x, c.cell.y, c.cell.z, c.t_front, c.t_back, rgba_text(c.additive()));
    }
    t += fmt::format("<tr><th colspan=\"3\">sum of additive</th><td>{}</td></tr>\n", rgba_text(p.additive_sum()));
    t += fmt::format("<tr><th colspan=\"3\">composited pixel</th><td>{}</td></tr>\n</table>\n",
                     rgba_text(p.composite));
    return t;
}

}  // namespace

nlohmann::json LayerComparison::to_json() const {
    return {{"name", name},
            {"a", statistics_a.to_json()},
            {"b", statistics_b.to_json()},
            {"difference", difference.to_json()},
            {"correlation", correlation.to_json()}};
}

FrameComparison compare_frames(const Frame &a, const Frame &b, const ReportOptions &options) {
    FrameComparison c;
    c.image_metrics = compare_images(a.image, b.image, options.image);
    for (const Layer &la : a.layers) {
        const Layer *lb = find_layer(b, la.name);
        if (lb == nullptr) {
            c.layers_only_in_a.push_back(la.name);
            continue;
        }
        LayerComparison lc;
        lc.name = la.name;
        lc.statistics_a = layer_statistics(la);
        lc.statistics_b = layer_statistics(*lb);
        lc.difference = difference(la, *lb);
        lc.correlation = pearson_correlation(la, *lb);
        c.layers.push_back(std::move(lc));
    }
    for (const Layer &lb : b.layers) {
        if (find_layer(a, lb.name) == nullptr) c.layers_only_in_b.push_back(lb.name);
    }
    return c;
}

nlohmann::json make_report_json(const ReportSide &a, const ReportSide &b, const FrameComparison &comparison,
                                const ReportOptions &options) {
    const Frame &fa = frame_of(a, "A");
    const Frame &fb = frame_of(b, "B");
    nlohmann::json layers = nlohmann::json::array();
    for (const LayerComparison &lc : comparison.layers) layers.push_back(lc.to_json());
    nlohmann::json probes = nlohmann::json::array();
    for (const ProbePair &p : common_pixel_probes(fa, fb)) {
        auto summary = [](const PixelProbeResult &r) {
            return nlohmann::json{{"steps", r.steps},
                                  {"cells_with_steps", r.cells_with_steps},
                                  {"contributing_cells", r.contributions.size()},
                                  {"composite", {r.composite.x, r.composite.y, r.composite.z, r.composite.w}}};
        };
        probes.push_back({{"pixel", {p.a.pixel.x, p.a.pixel.y}}, {"a", summary(p.a)}, {"b", summary(p.b)}});
    }
    return {{"report", "dvrcompare comparison"},
            {"version", 1},
            {"title", options.title},
            {"a", side_json(a, fa)},
            {"b", side_json(b, fb)},
            {"image_metrics", comparison.image_metrics.to_json()},
            {"difference_image",
             {{"magnify", options.magnify}, {"rule", "|A - B| * magnify, clamped to [0, 1]"}}},
            {"layers", layers},
            {"layers_only_in_a", comparison.layers_only_in_a},
            {"layers_only_in_b", comparison.layers_only_in_b},
            {"pixel_probes", probes}};
}

std::string make_report_html(const ReportSide &a, const ReportSide &b, const FrameComparison &comparison,
                             const ReportOptions &options) {
    const Frame &fa = frame_of(a, "A");
    const Frame &fb = frame_of(b, "B");
    const std::string na = "A: " + a.name, nb = "B: " + b.name;
    std::string h = "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
    h += fmt::format("<title>{}</title>\n<style>{}</style>\n</head>\n<body>\n", xml_escape(options.title),
                     kStyle);
    h += fmt::format("<h1>{}</h1>\n<p>{} &nbsp;versus&nbsp; {}</p>\n", xml_escape(options.title),
                     xml_escape(na), xml_escape(nb));

    h += "<h2>Images</h2>\n";
    h += image_figure(fa.image, na);
    h += image_figure(fb.image, nb);
    const std::string mag = fmt::format("{:g}", options.magnify);
    h += image_figure(difference_image(fa.image, fb.image, options.magnify, false),
                      "|A \u2212 B| \u00d7 " + mag);
    h += image_figure(difference_image(fa.image, fb.image, options.magnify, true),
                      "(A \u2212 B) \u00d7 " + mag + " around mid gray");
    h += "<p>Premultiplied RGB shown over black, 8 bits, no transfer curve.</p>\n";

    h += "<h2>Image metrics</h2>\n" + metrics_table(comparison.image_metrics);

    if (!comparison.layers.empty()) h += "<h2>Metric layers</h2>\n";
    for (const LayerComparison &lc : comparison.layers) {
        const Layer *la = find_layer(fa, lc.name);
        const Layer *lb = find_layer(fb, lc.name);
        h += fmt::format("<h3>{}</h3>\n", xml_escape(lc.name));
        // A and B share one range so equal colours mean equal values.
        const ValueRange ra = display_range(*la, Colormap::viridis);
        const ValueRange rb = display_range(*lb, Colormap::viridis);
        ValueRange shared = ra;
        if (lc.statistics_a.count == 0)
            shared = rb;
        else if (lc.statistics_b.count > 0)
            shared = {std::min(ra.lo, rb.lo), std::max(ra.hi, rb.hi)};
        h += layer_figure(*la, shared, Colormap::viridis, na + ": " + lc.name, lc.name);
        h += layer_figure(*lb, shared, Colormap::viridis, nb + ": " + lc.name, lc.name);
        // The difference drawn on the range most pixels hold (the 90th percentile of |A - B|), the
        // extremes stated beside it: the tail (threshold differences run to 100 cells where most are
        // a few) must not wash the picture out.
        const ValueRange rd = robust_display_range(lc.difference.layer, Colormap::diverging, 0.9);
        const LayerExtremes extremes = layer_extremes(lc.difference.layer, rd);
        h += layer_figure(lc.difference.layer, rd, Colormap::diverging, "A \u2212 B: " + lc.name,
                          "A \u2212 B");
        h += fmt::format(
            "<p class=\"scale\">Colour scale &plusmn;{} (90th percentile of |A&minus;B|); extremes {} .. {}; "
            "{} of {} pixels beyond the scale, drawn at its ends.</p>\n",
            number(rd.hi), number(extremes.minimum), number(extremes.maximum), extremes.below + extremes.above,
            extremes.defined);
        const ValueRange full = display_range(lc.difference.layer, Colormap::diverging);
        h += figure(histogram_svg(lc.difference.layer, full.lo, full.hi, options.histogram_bins, "A \u2212 B"),
                    "histogram of A \u2212 B where both are defined, over the full range");
        h += "<p>Black: not defined (for threshold metrics: not reached).</p>\n";
        h += statistics_table(lc, na, nb);
    }
    const std::vector<ProbePair> probes = common_pixel_probes(fa, fb);
    if (!probes.empty()) h += "<h2>Pixel probes</h2>\n";
    for (const ProbePair &p : probes) {
        h += fmt::format("<h3>pixel ({}, {})</h3>\n", p.a.pixel.x, p.a.pixel.y);
        h += "<div class=\"pair\">" + probe_table(p.a, na) + probe_table(p.b, nb) + "</div>\n";
    }
    if (!comparison.layers_only_in_a.empty() || !comparison.layers_only_in_b.empty()) {
        h += "<h2>Layers in one rendering only</h2>\n<ul>\n";
        for (const std::string &n : comparison.layers_only_in_a) h += "<li>A: " + xml_escape(n) + "</li>\n";
        for (const std::string &n : comparison.layers_only_in_b) h += "<li>B: " + xml_escape(n) + "</li>\n";
        h += "</ul>\n";
    }

    h += "<h2>Rendering</h2>\n" + stats_table(fa, fb, na, nb);
    h += "<h2>Specifications</h2>\n";
    h += fmt::format("<details><summary>{}</summary><pre>{}</pre></details>\n", xml_escape(na),
                     xml_escape(a.resolved_spec.dump(2)));
    h += fmt::format("<details><summary>{}</summary><pre>{}</pre></details>\n", xml_escape(nb),
                     xml_escape(b.resolved_spec.dump(2)));
    h += "</body>\n</html>\n";
    return h;
}

void write_text_file_atomic(const std::string &path, const std::string &text) {
    namespace fs = std::filesystem;
    const fs::path target(path);
    fs::path temporary = target;
    temporary += fmt::format(".tmp.{}", static_cast<long>(::getpid()));
    {
        std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
        if (!out) throw_input_error(path, "cannot open {} for writing", temporary.string());
        out.write(text.data(), static_cast<std::streamsize>(text.size()));
        out.flush();
        if (!out) {
            out.close();
            std::error_code ignored;
            fs::remove(temporary, ignored);
            throw_input_error(path, "writing {} bytes failed", text.size());
        }
    }
    std::error_code ec;
    fs::rename(temporary, target, ec);
    if (ec) {
        std::error_code ignored;
        fs::remove(temporary, ignored);
        throw_input_error(path, "cannot rename the temporary file into place: {}", ec.message());
    }
}

void write_report_json(const std::string &path, const nlohmann::json &report) {
    write_text_file_atomic(path, report.dump(2) + "\n");
}

void write_report_html(const std::string &path, const ReportSide &a, const ReportSide &b,
                       const FrameComparison &comparison, const ReportOptions &options) {
    write_text_file_atomic(path, make_report_html(a, b, comparison, options));
}

}  // namespace dvr
