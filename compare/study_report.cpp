#include "compare/study_report.h"

#include "compare/colormap.h"
#include "compare/output_directory.h"
#include "compare/base64.h"
#include "io/png_file.h"
#include "compare/report.h"
#include "compare/svg_text.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>

namespace dvr {

namespace fs = std::filesystem;

namespace {

// Ten colours that stay apart on white (Tableau 10), one per variant; peers are drawn black.
constexpr const char *kPalette[] = {"#4e79a7", "#f28e2b", "#e15759", "#76b7b2", "#59a14f",
                                    "#edc948", "#b07aa1", "#ff9da7", "#9c755f", "#bab0ac"};
const char *variant_color(int v) { return kPalette[v % 10]; }

std::string number(double v) {
    if (std::isnan(v)) return "n/a";
    if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
    return fmt::format("{:.4g}", v);
}

std::string csv_field(const std::string &text) {
    if (text.find_first_of(",\"\n") == std::string::npos) return text;
    std::string out = "\"";
    for (char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
    return out + "\"";
}

// A log-log plot area: data ranges widened to whole decades (at least one), ticks at the decades.
struct LogAxes {
    double x_lo, x_hi, y_lo, y_hi;  // log10
    double left = 70, right = 200, top = 30, bottom = 50, width = 900, height = 440;
    double px(double x) const { return left + (std::log10(x) - x_lo) / (x_hi - x_lo) * (width - left - right); }
    double py(double y) const { return height - bottom - (std::log10(y) - y_lo) / (y_hi - y_lo) * (height - top - bottom); }
};

LogAxes make_axes(const std::vector<double> &xs, const std::vector<double> &ys) {
    double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
    for (double x : xs)
        if (x > 0 && std::isfinite(x)) x0 = std::min(x0, x), x1 = std::max(x1, x);
    for (double y : ys)
        if (y > 0 && std::isfinite(y)) y0 = std::min(y0, y), y1 = std::max(y1, y);
    if (!std::isfinite(x0)) x0 = 0.1, x1 = 1;
    if (!std::isfinite(y0)) y0 = 1e-4, y1 = 1e-1;
    LogAxes a;
    a.x_lo = std::floor(std::log10(x0));
    a.x_hi = std::max(std::ceil(std::log10(x1)), a.x_lo + 1);
    a.y_lo = std::floor(std::log10(y0));
    a.y_hi = std::max(std::ceil(std::log10(y1)), a.y_lo + 1);
    return a;
}

std::string axes_svg(const LogAxes &a, const std::string &x_label, const std::string &y_label, const std::string &title) {
    std::string s = fmt::format(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{0}\" height=\"{1}\" viewBox=\"0 0 {0} {1}\" "
        "font-family=\"sans-serif\" font-size=\"11\">\n<rect width=\"100%\" height=\"100%\" fill=\"#fff\"/>\n",
        a.width, a.height);
    s += fmt::format("<text x=\"{}\" y=\"18\" text-anchor=\"middle\" font-size=\"13\">{}</text>\n", a.width / 2,
                     xml_escape(title));
    const double x0 = a.left, x1 = a.width - a.right, y0 = a.top, y1 = a.height - a.bottom;
    s += fmt::format("<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"#444\"/>\n", x0, y0,
                     x1 - x0, y1 - y0);
    for (double e = a.x_lo; e <= a.x_hi + 1e-9; e += 1) {
        for (int m = 1; m < 10; ++m) {
            const double v = m * std::pow(10.0, e);
            if (std::log10(v) > a.x_hi + 1e-9) break;
            const double x = a.px(v);
            s += fmt::format("<line x1=\"{0:.1f}\" x2=\"{0:.1f}\" y1=\"{1}\" y2=\"{2}\" stroke=\"{3}\"/>\n", x, y0, y1,
                             m == 1 ? "#ccc" : "#eee");
            if (m == 1)
                s += fmt::format("<text x=\"{:.1f}\" y=\"{}\" text-anchor=\"middle\">{:g}</text>\n", x, y1 + 14, v);
        }
    }
    for (double e = a.y_lo; e <= a.y_hi + 1e-9; e += 1) {
        for (int m = 1; m < 10; ++m) {
            const double v = m * std::pow(10.0, e);
            if (std::log10(v) > a.y_hi + 1e-9) break;
            const double y = a.py(v);
            s += fmt::format("<line x1=\"{0}\" x2=\"{1}\" y1=\"{2:.1f}\" y2=\"{2:.1f}\" stroke=\"{3}\"/>\n", x0, x1, y,
                             m == 1 ? "#ccc" : "#eee");
            if (m == 1)
                s += fmt::format("<text x=\"{}\" y=\"{:.1f}\" text-anchor=\"end\">{:g}</text>\n", x0 - 4, y + 4, v);
        }
    }
    s += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">{}</text>\n", (x0 + x1) / 2, a.height - 12,
                     xml_escape(x_label));
    s += fmt::format("<text transform=\"translate(16 {}) rotate(-90)\" text-anchor=\"middle\">{}</text>\n",
                     (y0 + y1) / 2, xml_escape(y_label));
    return s;
}

// Labels placed to the right of their points, pushed down past the labels already placed so that
// none overlap (11 px sans-serif: about 6 px a character, 13 px a line).
class LabelPlacer {
  public:
    std::string place(double x, double y, const std::string &text, const std::string &color) {
        const double w = 6.0 * text.size(), h = 13.0;
        double ty = y - 4;
        for (bool moved = true; moved;) {
            moved = false;
            for (const Box &b : boxes_)
                if (x + 6 < b.x1 && x + 6 + w > b.x0 && ty - h + 3 < b.y1 && ty + 3 > b.y0) {
                    ty = b.y1 + h - 3;
                    moved = true;
                }
        }
        boxes_.push_back({x + 6, ty - h + 3, x + 6 + w, ty + 3});
        std::string s;
        if (std::fabs(ty - (y - 4)) > 1)
            s += fmt::format("<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"#999\"/>\n", x, y,
                             x + 6, ty - 4);
        s += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" fill=\"{}\">{}</text>\n", x + 6, ty, color, xml_escape(text));
        return s;
    }

  private:
    struct Box {
        double x0, y0, x1, y1;
    };
    std::vector<Box> boxes_;
};

// Every plotted position of the trade-off plot: own points, then peers.
struct PlotPoint {
    double seconds, seconds_min, seconds_max, error;
    std::string label, color;
    bool pareto, peer;
};

std::vector<PlotPoint> plot_points(const StudyResult &r) {
    std::vector<PlotPoint> out;
    for (const StudyPointResult &p : r.points)
        out.push_back({p.render.median, p.render.minimum, p.render.maximum, p.error.rmse, p.label,
                       variant_color(p.variant), p.pareto, false});
    for (const StudyPeerResult &p : r.peers)
        out.push_back({p.render.median, p.render.minimum, p.render.maximum, p.error.rmse, p.name, "#000", p.pareto, true});
    return out;
}

// An error of exactly 0 cannot be drawn on log axes: it is drawn at the bottom of the plot.
double drawable(double error, double floor) { return error > 0 ? error : floor; }

std::vector<unsigned char> thumbnail_rgb(const Image &image, int max_side, int &w, int &h) {
    const int factor = std::max(1, (std::max(image.width, image.height) + max_side - 1) / max_side);
    w = std::max(1, image.width / factor);
    h = std::max(1, image.height / factor);
    Image small(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            glm::vec4 sum(0.0f);
            for (int dy = 0; dy < factor; ++dy)
                for (int dx = 0; dx < factor; ++dx) sum += image.at(x * factor + dx, y * factor + dy);
            small.at(x, y) = sum / static_cast<float>(factor * factor);
        }
    return rgb8_from_image(small);
}

// Shown at least 96 pixels on its longer side (whole multiples, pixels kept sharp).
std::string img_tag(int w, int h, const std::vector<unsigned char> &rgb, const std::string &alt) {
    const int scale = std::max(1, 96 / std::max(w, h));
    return fmt::format("<img class=\"px\" width=\"{}\" height=\"{}\" alt=\"{}\" src=\"data:image/png;base64,{}\">",
                       w * scale, h * scale, xml_escape(alt), base64_encode(encode_png_rgb8(w, h, rgb)));
}

// |point - reference| (largest channel) on a robust scale: 0 .. the 99th percentile of the pixels
// that differ, the largest difference stated beside it.
std::string difference_thumbnail(const Image &image, const Image &reference, int max_side) {
    Layer d("difference", image.width, image.height);
    std::vector<float> nonzero;
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x) {
            const glm::vec4 diff = glm::abs(image.at(x, y) - reference.at(x, y));
            const float m = std::max({diff.r, diff.g, diff.b, diff.a});
            d.at(x, y) = m;
            if (m > 0) nonzero.push_back(m);
        }
    double hi = 0.0, largest = 0.0;
    if (!nonzero.empty()) {
        std::sort(nonzero.begin(), nonzero.end());
        hi = nonzero[static_cast<std::size_t>(0.99 * (nonzero.size() - 1))];
        largest = nonzero.back();
    }
    const int factor = std::max(1, (std::max(image.width, image.height) + max_side - 1) / max_side);
    Layer small("difference", std::max(1, image.width / factor), std::max(1, image.height / factor));
    for (int y = 0; y < small.height; ++y)
        for (int x = 0; x < small.width; ++x) {
            float m = 0.0f;  // the largest of the block: a thin difference stays visible
            for (int dy = 0; dy < factor; ++dy)
                for (int dx = 0; dx < factor; ++dx) m = std::max(m, d.at(x * factor + dx, y * factor + dy));
            small.at(x, y) = m;
        }
    std::string tag = img_tag(small.width, small.height, colormap_rgb(small, 0.0, hi > 0 ? hi : 1.0, Colormap::viridis),
                              "difference to the reference");
    return tag + fmt::format("<br><small>0 .. {} (99th pct.), max {}</small>", number(hi), number(largest));
}

constexpr const char *kStyle = R"(body{font-family:sans-serif;margin:1.5em;color:#222;max-width:1400px}
h1{font-size:1.4em}h2{font-size:1.15em;border-bottom:1px solid #ccc;margin-top:1.6em}
img.px{image-rendering:pixelated;image-rendering:crisp-edges;background:#000}
table{border-collapse:collapse;margin:.5em 0;font-size:.9em}td,th{border:1px solid #ccc;padding:2px 6px;text-align:right}
th{background:#f4f4f4}td.l{text-align:left}tr.front td{background:#eef6ee}.warn{color:#a40}
figure{display:inline-block;vertical-align:top;margin:0 1em 1em 0}figcaption{font-size:.85em;max-width:300px})";

}  // namespace

std::string study_csv(const StudyResult &r) {
    std::string csv = "kind,variant,label,settings,backend,threads,seconds_median,seconds_min,seconds_max,"
                      "context_seconds,rmse,rmse_255,max_abs,psnr_db,ssim,pareto\n";
    for (const StudyPointResult &p : r.points)
        csv += fmt::format("point,{},{},{},{},{},{:.6g},{:.6g},{:.6g},{},{:.6g},{:.6g},{:.6g},{},{:.6g},{}\n",
                           csv_field(r.variants[p.variant].name), csv_field(p.label), csv_field(p.settings.dump()),
                           p.backend, p.threads, p.render.median, p.render.minimum, p.render.maximum,
                           p.context_seconds >= 0 ? fmt::format("{:.6g}", p.context_seconds) : "", p.error.rmse,
                           p.error.rmse_255, p.error.max_abs,
                           std::isfinite(p.error.psnr_db) ? fmt::format("{:.4f}", p.error.psnr_db) : "inf",
                           p.error.ssim, p.pareto ? "true" : "false");
    for (const StudyPeerResult &p : r.peers)
        csv += fmt::format("peer,,{},,,,{:.6g},{:.6g},{:.6g},,{:.6g},{:.6g},{:.6g},{},{:.6g},{}\n", csv_field(p.name),
                           p.render.median, p.render.minimum, p.render.maximum, p.error.rmse, p.error.rmse_255,
                           p.error.max_abs, std::isfinite(p.error.psnr_db) ? fmt::format("{:.4f}", p.error.psnr_db) : "inf",
                           p.error.ssim, p.pareto ? "true" : "false");
    return csv;
}

std::string pareto_svg(const StudyResult &r) {
    std::vector<PlotPoint> pts = plot_points(r);
    std::vector<double> xs, ys;
    double smallest = std::numeric_limits<double>::infinity();
    for (const PlotPoint &p : pts) {
        xs.push_back(p.seconds_min), xs.push_back(p.seconds_max);
        if (p.error > 0) smallest = std::min(smallest, p.error);
        ys.push_back(p.error);
    }
    const double floor = std::isfinite(smallest) ? smallest / 3 : 1e-6;
    for (double &y : ys) y = drawable(y, floor);
    LogAxes a = make_axes(xs, ys);
    std::string s = axes_svg(a, "median render time (s); bars: min..max of the timed renders",
                             fmt::format("{} against the reference (0-1 scale)", study_error_name(r.error_alpha)),
                             "error against time: the Pareto front");
    // The front as a staircase from the fastest front point.
    std::vector<const PlotPoint *> front;
    for (const PlotPoint &p : pts)
        if (p.pareto) front.push_back(&p);
    std::sort(front.begin(), front.end(), [](const PlotPoint *p, const PlotPoint *q) { return p->seconds < q->seconds; });
    if (!front.empty()) {
        std::string path = fmt::format("M{:.1f},{:.1f}", a.px(front[0]->seconds), a.py(drawable(front[0]->error, floor)));
        for (std::size_t i = 1; i < front.size(); ++i)
            path += fmt::format(" H{:.1f} V{:.1f}", a.px(front[i]->seconds), a.py(drawable(front[i]->error, floor)));
        s += fmt::format("<path d=\"{}\" fill=\"none\" stroke=\"#2a2\" stroke-width=\"2\" opacity=\"0.7\"/>\n", path);
    }
    for (const PlotPoint &p : pts) {
        const double x = a.px(p.seconds), y = a.py(drawable(p.error, floor));
        s += fmt::format("<line x1=\"{0:.1f}\" x2=\"{1:.1f}\" y1=\"{2:.1f}\" y2=\"{2:.1f}\" stroke=\"{3}\" opacity=\"0.6\"/>\n",
                         a.px(p.seconds_min), a.px(p.seconds_max), y, p.color);
        if (p.peer)
            s += fmt::format("<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"9\" height=\"9\" fill=\"{}\"><title>{}</title></rect>\n",
                             x - 4.5, y - 4.5, p.pareto ? "#000" : "#fff\" stroke=\"#000", xml_escape(p.label));
        else
            s += fmt::format("<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"{}\" fill=\"{}\" stroke=\"{}\"><title>{}</title></circle>\n",
                             x, y, p.pareto ? 5 : 3.5, p.color, p.pareto ? "#000" : p.color, xml_escape(p.label));
    }
    LabelPlacer labels;
    for (const PlotPoint *p : front) s += labels.place(a.px(p->seconds), a.py(drawable(p->error, floor)), p->label, "#222");
    for (const PlotPoint &p : pts)
        if (p.peer && !p.pareto) s += labels.place(a.px(p.seconds), a.py(drawable(p.error, floor)), p.label, "#555");
    // Legend: one entry a variant.
    // Legend in the right margin: one entry a variant, then the other renderers and the front.
    const double lx = a.width - a.right + 40;
    double ly = a.top + 14;
    for (std::size_t v = 0; v < r.variants.size(); ++v, ly += 15)
        s += fmt::format("<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"4\" fill=\"{}\"/><text x=\"{:.1f}\" y=\"{:.1f}\">{}</text>\n",
                         lx, ly - 4, variant_color(static_cast<int>(v)), lx + 8, ly, xml_escape(r.variants[v].name));
    if (!r.peers.empty()) {
        s += fmt::format("<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"8\" height=\"8\" fill=\"#000\"/><text x=\"{:.1f}\" y=\"{:.1f}\">other renderers</text>\n",
                         lx - 4, ly - 8, lx + 8, ly);
        ly += 15;
    }
    s += fmt::format("<line x1=\"{:.1f}\" x2=\"{:.1f}\" y1=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"#2a2\" stroke-width=\"2\"/><text x=\"{:.1f}\" y=\"{:.1f}\">Pareto front</text>\n",
                     lx - 5, lx + 5, ly - 4, ly - 4, lx + 8, ly);
    s += "</svg>\n";
    return s;
}

std::string order_svg(const StudyResult &r, std::size_t variant) {
    const StudyVariantResult &v = r.variants[variant];
    if (!v.sweeps_step) return "";
    std::vector<double> steps, errors;
    for (const StudyPointResult &p : r.points)
        if (p.variant == static_cast<int>(variant)) {
            steps.push_back(p.resolved["algorithm"]["step"].get<double>());
            errors.push_back(p.error.rmse);
        }
    double smallest = std::numeric_limits<double>::infinity();
    for (double e : errors)
        if (e > 0) smallest = std::min(smallest, e);
    const double floor = std::isfinite(smallest) ? smallest / 3 : 1e-6;
    std::vector<double> ys;
    for (double e : errors) ys.push_back(drawable(e, floor));
    LogAxes a = make_axes(steps, ys);
    std::string title = v.name + ": error against step";
    if (v.fit.defined) title += fmt::format(" (fitted order {:.2f}", v.fit.order);
    if (v.fit.defined && v.expected.applies) title += fmt::format(", expected {:.0f})", v.expected.order);
    else if (v.fit.defined) title += ")";
    std::string s = axes_svg(a, "step (world units)", fmt::format("{} against the reference", study_error_name(r.error_alpha)), title);
    if (v.fit.defined) {
        // The fitted line over the steps of the fit's range.
        std::vector<double> sorted = steps;
        std::sort(sorted.begin(), sorted.end());
        const double s0 = sorted.front(), s1 = sorted.back();
        s += fmt::format("<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"#2a2\" stroke-dasharray=\"5,3\"/>\n",
                         a.px(s0), a.py(v.fit.constant * std::pow(s0, v.fit.order)), a.px(s1),
                         a.py(v.fit.constant * std::pow(s1, v.fit.order)));
    }
    const double reference_error = r.reference.estimated_error.rmse;
    if (reference_error > 0 && std::log10(reference_error) > a.y_lo)
        s += fmt::format("<line x1=\"{0}\" x2=\"{1}\" y1=\"{2:.1f}\" y2=\"{2:.1f}\" stroke=\"#a40\" stroke-dasharray=\"2,2\"/>"
                         "<text x=\"{0}\" y=\"{3:.1f}\" fill=\"#a40\" dx=\"4\">reference's estimated error</text>\n",
                         a.left, a.width - a.right, a.py(reference_error), a.py(reference_error) - 3);
    for (std::size_t i = 0; i < steps.size(); ++i)
        s += fmt::format("<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"4\" fill=\"{}\"><title>step {} error {}</title></circle>\n",
                         a.px(steps[i]), a.py(ys[i]), variant_color(static_cast<int>(variant)), steps[i], number(errors[i]));
    s += "</svg>\n";
    return s;
}

std::string study_html(const StudyResult &r) {
    std::string h = "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
    h += fmt::format("<title>dvrcompare study: {}</title>\n<style>{}</style>\n</head>\n<body>\n", xml_escape(r.scene), kStyle);
    h += fmt::format("<h1>Speed against accuracy: {}</h1>\n", xml_escape(fs::path(r.study_file).filename().string()));
    h += fmt::format("<p>Scene <code>{}</code>. Error: {} (RMSE over the premultiplied {} on the 0-1 scale) "
                     "against the reference preset at tolerance {:g} (rendered in {:.3g} s). Volume loaded once in "
                     "{:.3g} s; times below are render times only.</p>\n",
                     xml_escape(r.scene), study_error_name(r.error_alpha), r.error_alpha ? "r, g, b, a" : "r, g, b",
                     r.reference.tolerance, r.reference.seconds, r.load_seconds);
    h += fmt::format("<p>Reference check: rendered again at tolerance {:g}, it differs by RMSE {} (max {}): {}.</p>\n",
                     r.reference.check_tolerance, number(r.reference.estimated_error.rmse),
                     number(r.reference.estimated_error.max_abs), xml_escape(r.reference.note));
    h += fmt::format("<p>Rays {} the volume through transparent space (every face of its box classifies to opacity 0), "
                     "so a left Riemann sum is expected to converge at order {}.</p>\n",
                     r.boundary_transparent ? "enter and leave" : "do not all enter and leave",
                     r.boundary_transparent ? 2 : 1);
    for (const std::string &w : r.warnings) h += "<p class=\"warn\">Warning: " + xml_escape(w) + "</p>\n";
    h += "<p>Times vary on a shared machine: a point is faster than another only when its slowest timed render is "
         "faster than the other's fastest; within that spread the smaller error wins.</p>\n";
    h += "<h2>Pareto front</h2>\n" + pareto_svg(r);

    bool any_order = false;
    for (std::size_t v = 0; v < r.variants.size(); ++v)
        if (r.variants[v].sweeps_step) {
            if (!any_order) h += "<h2>Convergence orders</h2>\n";
            any_order = true;
            h += order_svg(r, v);
        }
    if (any_order) {
        h += "<table>\n<tr><th>variant</th><th>fitted order</th><th>points in the asymptotic range</th><th>expected</th>"
             "<th class=\"l\">why</th><th class=\"l\">finding</th></tr>\n";
        for (const StudyVariantResult &v : r.variants) {
            if (!v.sweeps_step) continue;
            h += fmt::format("<tr><td class=\"l\">{}</td><td>{}</td><td>{}</td><td>{}</td><td class=\"l\">{}</td><td class=\"l\">{}</td></tr>\n",
                             xml_escape(v.name), v.fit.defined ? fmt::format("{:.2f}", v.fit.order) : "n/a",
                             v.fit.count, v.expected.applies ? fmt::format("{:.0f}", v.expected.order) : "n/a",
                             xml_escape(v.expected.reason),
                             xml_escape(v.finding.empty() ? v.fit.note : v.finding + (v.fit.note.empty() ? "" : "; " + v.fit.note)));
        }
        h += "</table>\n";
    }

    h += "<h2>Points</h2>\n<table>\n<tr><th class=\"l\">point</th><th>backend</th><th>threads</th><th>median s</th>"
         "<th>min s</th><th>max s</th><th>RMSE</th><th>RMSE/255</th><th>max |diff|</th><th>PSNR dB</th><th>SSIM</th>";
    std::vector<std::string> layer_names;
    if (!r.points.empty())
        for (const LayerErrorSummary &l : r.points.front().layers) layer_names.push_back(l.name);
    for (const std::string &n : layer_names)
        h += fmt::format("<th>{}: mean |diff|</th><th>max</th><th>only point / only ref.</th>", xml_escape(n));
    h += "<th>front</th></tr>\n";
    for (const StudyPointResult &p : r.points) {
        h += fmt::format("<tr{}><td class=\"l\">{}</td><td>{}</td><td>{}</td><td>{:.4g}</td><td>{:.4g}</td><td>{:.4g}</td>"
                         "<td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td>",
                         p.pareto ? " class=\"front\"" : "", xml_escape(p.label), p.backend, p.threads, p.render.median,
                         p.render.minimum, p.render.maximum, number(p.error.rmse), number(p.error.rmse_255),
                         number(p.error.max_abs), number(p.error.psnr_db), number(p.error.ssim));
        for (const std::string &n : layer_names) {
            auto it = std::find_if(p.layers.begin(), p.layers.end(), [&](const LayerErrorSummary &l) { return l.name == n; });
            if (it == p.layers.end()) h += "<td>n/a</td><td>n/a</td><td>n/a</td>";
            else
                h += fmt::format("<td>{}</td><td>{}</td><td>{} / {}</td>", number(it->mean_abs_difference),
                                 number(it->max_abs_difference), it->only_point, it->only_reference);
        }
        h += fmt::format("<td>{}</td></tr>\n", p.pareto ? "yes" : "");
    }
    for (const StudyPeerResult &p : r.peers)
        h += fmt::format("<tr{}><td class=\"l\">{}</td><td>other</td><td></td><td>{:.4g}</td><td>{:.4g}</td><td>{:.4g}</td>"
                         "<td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td>{}<td>{}</td></tr>\n",
                         p.pareto ? " class=\"front\"" : "", xml_escape(p.name), p.render.median, p.render.minimum,
                         p.render.maximum, number(p.error.rmse), number(p.error.rmse_255), number(p.error.max_abs),
                         number(p.error.psnr_db), number(p.error.ssim),
                         [&] {
                             std::string cells;
                             for (std::size_t i = 0; i < layer_names.size(); ++i) cells += "<td>n/a</td><td>n/a</td><td>n/a</td>";
                             return cells;
                         }(),
                         p.pareto ? "yes" : "");
    h += "</table>\n";

    h += "<h2>Images</h2>\n<p>Each point's image (premultiplied colour over black) and its difference to the reference "
         "(largest channel, viridis from 0 to the 99th percentile of the differing pixels, so faint differences show; "
         "the largest is stated).</p>\n";
    int w = 0, ht = 0;
    std::vector<unsigned char> ref_rgb = thumbnail_rgb(r.reference.image, 160, w, ht);
    h += fmt::format("<figure>{}<figcaption>reference (tolerance {:g})</figcaption></figure><br>\n",
                     img_tag(w, ht, ref_rgb, "reference"), r.reference.tolerance);
    auto figure_pair = [&](const Image &image, const std::string &label) {
        int tw = 0, th = 0;
        std::vector<unsigned char> rgb = thumbnail_rgb(image, 128, tw, th);
        return fmt::format("<figure>{}&nbsp;{}<figcaption>{}</figcaption></figure>\n", img_tag(tw, th, rgb, label),
                           difference_thumbnail(image, r.reference.image, 128), xml_escape(label));
    };
    for (const StudyPointResult &p : r.points) h += figure_pair(p.image, p.label);
    for (const StudyPeerResult &p : r.peers) h += figure_pair(p.image, p.name);
    h += "<h2>Files</h2>\n<p><a href=\"study.json\">study.json</a> (every figure, resolved specs), "
         "<a href=\"study.csv\">study.csv</a> (a row a point), <a href=\"pareto.svg\">pareto.svg</a>.</p>\n";
    h += "</body>\n</html>\n";
    return h;
}

void write_study_directory(const std::string &dir, const StudyResult &result) {
    write_directory_atomically(dir, "study.json", "study", [&](const fs::path &tmp) {
        write_text_file_atomic((tmp / "study.json").string(), result.to_json().dump(2) + "\n");
        write_text_file_atomic((tmp / "study.csv").string(), study_csv(result));
        write_text_file_atomic((tmp / "pareto.svg").string(), pareto_svg(result));
        for (std::size_t v = 0; v < result.variants.size(); ++v) {
            std::string svg = order_svg(result, v);
            if (!svg.empty()) write_text_file_atomic((tmp / fmt::format("order_{}.svg", v)).string(), svg);
        }
        write_text_file_atomic((tmp / "study.html").string(), study_html(result));
    });
}

}  // namespace dvr
