#include "compare/probe_picture.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>

#include "compare/colormap.h"
#include "compare/picture_text.h"
#include "compare/svg_text.h"

namespace dvr {

ProbeGeometry probe_geometry(const View &view, const Volume &volume, DataModel model) {
    ProbeGeometry g;
    g.view = view;
    g.box = volume.box(model);
    g.cell_size = volume.spacing;
    g.cell_lower = model == DataModel::voxel ? volume.origin - 0.5 * volume.spacing : volume.origin;
    return g;
}

const char *to_string(ContributionKind kind) {
    return kind == ContributionKind::absolute ? "absolute" : "additive";
}

namespace {

using Polygon = std::vector<glm::dvec2>;

// Canvas layout: a title band above the plot, a colour bar and axis note below it.
constexpr double kMargin = 16.0;
constexpr double kTitleBand = 34.0;
constexpr double kBottomBand = 64.0;
const glm::vec3 kBackground(1.0f);
const glm::vec3 kBoxFill(0.945f);
const glm::vec3 kBoxStroke(0.55f);
const glm::vec3 kCellStroke(0.13f);
const glm::vec3 kRayColour(0.2f);
const glm::vec3 kArrowColour(0.902f, 0.333f, 0.051f);  // orange: the paper's arrows are yellow on black

// Cells smaller than this on the canvas (a large volume seen whole) are drawn enlarged about their
// centre to this size, so that every contributing cell stays visible.
constexpr double kMinimumCellPixels = 4.0;

// Andrew's monotone chain; counter-clockwise in a y-up frame, duplicates dropped.
Polygon convex_hull(Polygon points) {
    std::sort(points.begin(), points.end(), [](const glm::dvec2 &a, const glm::dvec2 &b) {
        return a.x < b.x || (a.x == b.x && a.y < b.y);
    });
    if (points.size() < 3) return points;
    auto cross = [](const glm::dvec2 &o, const glm::dvec2 &a, const glm::dvec2 &b) {
        return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
    };
    Polygon hull(2 * points.size());
    std::size_t k = 0;
    for (std::size_t i = 0; i < points.size(); ++i) {
        while (k >= 2 && cross(hull[k - 2], hull[k - 1], points[i]) <= 0) --k;
        hull[k++] = points[i];
    }
    for (std::size_t i = points.size() - 1, t = k + 1; i > 0; --i) {
        while (k >= t && cross(hull[k - 2], hull[k - 1], points[i - 1]) <= 0) --k;
        hull[k++] = points[i - 1];
    }
    hull.resize(k - 1);
    return hull;
}

std::array<glm::dvec3, 8> box_corners(const glm::dvec3 &lower, const glm::dvec3 &upper) {
    std::array<glm::dvec3, 8> c;
    for (int n = 0; n < 8; ++n)
        c[n] = glm::dvec3(n & 1 ? upper.x : lower.x, n & 2 ? upper.y : lower.y, n & 4 ? upper.z : lower.z);
    return c;
}

// The polygon scaled about its vertex mean so that its smaller bounding-box side is at least `size`.
Polygon at_least(Polygon poly, double size) {
    if (poly.empty()) return poly;
    glm::dvec2 lo(poly[0]), hi(poly[0]), centre(0.0);
    for (const glm::dvec2 &p : poly) {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
        centre += p / static_cast<double>(poly.size());
    }
    const double extent = std::min(hi.x - lo.x, hi.y - lo.y);
    if (extent >= size || extent <= 0.0) return poly;
    for (glm::dvec2 &p : poly) p = centre + (size / extent) * (p - centre);
    return poly;
}

struct CellShape {
    glm::ivec3 cell{0};
    double value = 0.0;
    double side_depth = 0.0;  // along r: the side viewer at +r sees larger values nearer
    Polygon hull;             // canvas coordinates
    glm::vec3 colour{0.0f};
};

// Everything both renderers draw, in canvas coordinates (x right, y down).
struct Scene {
    int width = 0, height = 0;
    std::string title;
    std::string caption;  // below the plot, right of the colour bar
    std::string note;     // in the middle of the plot when no cell contributes
    Polygon box;
    std::vector<CellShape> cells;  // far to near
    bool has_ray = false;
    glm::dvec2 ray_from{0.0}, ray_to{0.0};
    glm::dvec2 arrow_from{0.0}, arrow_to{0.0};
    double value_max = 0.0;
    double scale = 1.0;         // canvas pixels per world unit along the viewing direction
    double exaggeration = 1.0;  // heights drawn this many times their scale (a long, thin probe)
    // The plot area: the volume, cells, ray and arrow are clipped to it.
    glm::dvec2 plot_lower{0.0}, plot_upper{0.0};
};

Scene layout(const PixelProbeResult &probe, const ProbeGeometry &g, const ProbePictureOptions &options) {
    const View &view = g.view;
    const glm::dvec3 d = view.direction(), u = view.upward(), r = view.right();
    // Side coordinates: (depth along d, height along u), relative to the eye.
    auto side = [&](const glm::dvec3 &p) {
        return glm::dvec2(glm::dot(p - view.eye, d), glm::dot(p - view.eye, u));
    };

    Scene s;
    s.width = options.width;
    s.height = options.height;
    const int channel = std::clamp(options.channel, 0, 3);
    static const char kChannelNames[4] = {'r', 'g', 'b', 'a'};

    std::vector<glm::dvec2> framed;
    Polygon box_side;
    for (const glm::dvec3 &p : box_corners(g.box.lower, g.box.upper)) box_side.push_back(side(p));
    box_side = convex_hull(box_side);

    std::vector<CellShape> cells;
    std::vector<Polygon> cells_side;
    for (const CellContribution &c : probe.contributions) {
        const glm::dvec3 lower = g.cell_lower + glm::dvec3(c.cell) * g.cell_size;
        Polygon points;
        glm::dvec3 centre(0.0);
        for (const glm::dvec3 &p : box_corners(lower, lower + g.cell_size)) {
            points.push_back(side(p));
            centre += p / 8.0;
        }
        CellShape shape;
        shape.cell = c.cell;
        shape.value =
            options.kind == ContributionKind::absolute ? c.absolute[channel] : c.additive()[channel];
        shape.side_depth = glm::dot(centre - view.eye, r);
        cells.push_back(shape);
        cells_side.push_back(convex_hull(points));
        s.value_max = std::max(s.value_max, shape.value);
    }
    if (options.frame_cells && !cells_side.empty()) {
        for (const Polygon &hull : cells_side) framed.insert(framed.end(), hull.begin(), hull.end());
        // half a cell of room around them
        const double room = 0.5 * std::max({g.cell_size.x, g.cell_size.y, g.cell_size.z});
        glm::dvec2 lo(std::numeric_limits<double>::infinity()), hi(-std::numeric_limits<double>::infinity());
        for (const glm::dvec2 &p : framed) lo = glm::min(lo, p), hi = glm::max(hi, p);
        framed.push_back(lo - room);
        framed.push_back(hi + room);
    } else {
        framed = box_side;
    }

    // The ray within the box (within the frame, when framing the cells).
    const Ray ray = view.pixel_ray(probe.pixel.x, probe.pixel.y);
    glm::dvec2 ray_from_side(0.0), ray_to_side(0.0), ray_dir_side(1.0, 0.0);
    if (const auto hit = intersect_box(ray, g.box)) {
        double t0 = hit->t_entry, t1 = hit->t_exit;
        if (options.frame_cells && !probe.contributions.empty()) {
            const double room = 0.5 * std::max({g.cell_size.x, g.cell_size.y, g.cell_size.z});
            t0 = std::max(t0, probe.contributions.front().t_front - room);
            t1 = std::min(t1, probe.contributions.back().t_back + room);
        }
        s.has_ray = t1 > t0;
        ray_from_side = side(ray.origin + t0 * ray.direction);
        ray_to_side = side(ray.origin + t1 * ray.direction);
        const glm::dvec2 dir = side(ray.origin + ray.direction) - side(ray.origin);
        if (glm::length(dir) > 0.0) ray_dir_side = glm::normalize(dir);
    } else {
        // The ray misses the volume: the arrow still shows the viewing direction, at mid height.
        glm::dvec2 lo(std::numeric_limits<double>::infinity()), hi(-std::numeric_limits<double>::infinity());
        for (const glm::dvec2 &p : framed) lo = glm::min(lo, p), hi = glm::max(hi, p);
        ray_from_side = glm::dvec2(lo.x, 0.5 * (lo.y + hi.y));
    }
    glm::dvec2 lo(std::numeric_limits<double>::infinity()), hi(-std::numeric_limits<double>::infinity());
    for (const glm::dvec2 &p : framed) lo = glm::min(lo, p), hi = glm::max(hi, p);
    const double arrow_length = 0.18 * std::max(hi.x - lo.x, hi.y - lo.y);
    const glm::dvec2 arrow_from_side = ray_from_side - arrow_length * ray_dir_side;
    lo = glm::min(lo, arrow_from_side);
    hi = glm::max(hi, arrow_from_side);
    if (hi.x - lo.x <= 0.0) hi.x = lo.x + 1.0;
    if (hi.y - lo.y <= 0.0) hi.y = lo.y + 1.0;

    // Equal scales, centred in the plot area; canvas y grows downwards.
    const double plot_w = s.width - 2 * kMargin, plot_h = s.height - kTitleBand - kBottomBand;
    s.plot_lower = glm::dvec2(kMargin, kTitleBand);
    s.plot_upper = glm::dvec2(s.width - kMargin, s.height - kBottomBand);
    s.scale = std::min(plot_w / (hi.x - lo.x), plot_h / (hi.y - lo.y));
    // A long probe framed whole at equal scales is a hairline (160 cells along 700 pixels leave 4 pixels
    // of height): when zoomed onto the cells, heights are stretched until the band fills a third of the
    // plot, at most 16 times, and the caption says by how much.
    if (options.frame_cells) {
        const double wanted = plot_h / 3.0 / (s.scale * (hi.y - lo.y));
        s.exaggeration = std::clamp(std::floor(wanted), 1.0, 16.0);
    }
    const double scale_y = s.scale * s.exaggeration;
    const glm::dvec2 offset(kMargin + 0.5 * (plot_w - s.scale * (hi.x - lo.x)),
                            kTitleBand + 0.5 * (plot_h - scale_y * (hi.y - lo.y)));
    auto canvas = [&](const glm::dvec2 &p) {
        return glm::dvec2(offset.x + s.scale * (p.x - lo.x), offset.y + scale_y * (hi.y - p.y));
    };
    auto to_canvas = [&](const Polygon &poly) {
        Polygon out;
        for (const glm::dvec2 &p : poly) out.push_back(canvas(p));
        return out;
    };

    s.box = to_canvas(box_side);
    for (std::size_t n = 0; n < cells.size(); ++n) {
        cells[n].hull = at_least(to_canvas(cells_side[n]), kMinimumCellPixels);
        cells[n].colour =
            colormap_color(s.value_max > 0.0 ? cells[n].value / s.value_max : 0.0, Colormap::viridis);
    }
    // Far to near for the side viewer at +r; ties keep front-to-back order.
    std::stable_sort(cells.begin(), cells.end(),
                     [](const CellShape &a, const CellShape &b) { return a.side_depth < b.side_depth; });
    s.cells = std::move(cells);
    s.ray_from = canvas(ray_from_side);
    s.ray_to = canvas(ray_to_side);
    s.arrow_from = canvas(arrow_from_side);
    s.arrow_to = canvas(ray_from_side);
    s.title = fmt::format(
        "pixel ({}, {}): {} contribution, channel {}; {} contributing cell{} of {} on the ray", probe.pixel.x,
        probe.pixel.y, to_string(options.kind), kChannelNames[channel], probe.contributions.size(),
        probe.contributions.size() == 1 ? "" : "s", probe.cells_with_steps);
    const std::string heights =
        s.exaggeration > 1.0 ? fmt::format(", heights x{:g}", s.exaggeration) : std::string();
    s.caption = fmt::format(
        "side view: viewing direction to the right, the view's up vector up; {:.4g} px per world unit{}", s.scale,
        heights);
    if (probe.contributions.empty())
        s.note = s.has_ray ? "no cell contributes: the ray sees only transparent cells"
                           : "no cell contributes: the ray misses the volume";
    return s;
}

// The arrowhead at `to`, pointing from `from`.
Polygon arrowhead(const glm::dvec2 &from, const glm::dvec2 &to, double size) {
    glm::dvec2 dir = to - from;
    const double length = glm::length(dir);
    dir = length > 0.0 ? dir / length : glm::dvec2(1.0, 0.0);
    const glm::dvec2 normal(-dir.y, dir.x);
    return {to, to - size * dir + 0.5 * size * normal, to - size * dir - 0.5 * size * normal};
}

// A line of given width as a quad.
Polygon thick_line(const glm::dvec2 &a, const glm::dvec2 &b, double width) {
    glm::dvec2 dir = b - a;
    const double length = glm::length(dir);
    dir = length > 0.0 ? dir / length : glm::dvec2(1.0, 0.0);
    const glm::dvec2 n = 0.5 * width * glm::dvec2(-dir.y, dir.x);
    return {a + n, b + n, b - n, a - n};
}

std::string hex(const glm::vec3 &c) {
    auto byte = [](float v) { return static_cast<int>(std::lround(255.0 * std::clamp(v, 0.0f, 1.0f))); };
    return fmt::format("#{:02x}{:02x}{:02x}", byte(c.x), byte(c.y), byte(c.z));
}

std::string points_attribute(const Polygon &poly) {
    std::string out;
    for (const glm::dvec2 &p : poly) out += fmt::format("{}{:.2f},{:.2f}", out.empty() ? "" : " ", p.x, p.y);
    return out;
}

// ---- raster ---------------------------------------------------------------------------------------

struct Canvas {
    int width, height;
    std::vector<unsigned char> rgb;
    glm::ivec2 clip_lower{0}, clip_upper{0};  // pixels drawn: clip_lower <= (x, y) < clip_upper
    Canvas(int w, int h, const glm::vec3 &background)
        : width(w), height(h), rgb(static_cast<std::size_t>(w) * h * 3), clip_upper(w, h) {
        for (int p = 0; p < w * h; ++p) set(p % w, p / w, background);
    }
    void set(int x, int y, const glm::vec3 &c) {
        unsigned char *px = &rgb[(static_cast<std::size_t>(y) * width + x) * 3];
        for (int k = 0; k < 3; ++k)
            px[k] = static_cast<unsigned char>(std::lround(255.0 * std::clamp(c[k], 0.0f, 1.0f)));
    }
    // Fills a convex polygon (either orientation): the pixels whose centres lie inside or on an edge.
    void fill(const Polygon &poly, const glm::vec3 &colour) {
        if (poly.size() < 3) return;
        glm::dvec2 lo(poly[0]), hi(poly[0]);
        double area = 0.0;
        for (std::size_t i = 0; i < poly.size(); ++i) {
            lo = glm::min(lo, poly[i]);
            hi = glm::max(hi, poly[i]);
            const glm::dvec2 &a = poly[i], &b = poly[(i + 1) % poly.size()];
            area += a.x * b.y - a.y * b.x;
        }
        if (area == 0.0) return;
        const double orientation = area > 0.0 ? 1.0 : -1.0;
        const int x0 = std::max(clip_lower.x, static_cast<int>(std::floor(lo.x)));
        const int x1 = std::min(clip_upper.x - 1, static_cast<int>(std::ceil(hi.x)));
        const int y0 = std::max(clip_lower.y, static_cast<int>(std::floor(lo.y)));
        const int y1 = std::min(clip_upper.y - 1, static_cast<int>(std::ceil(hi.y)));
        for (int y = y0; y <= y1; ++y) {
            for (int x = x0; x <= x1; ++x) {
                const glm::dvec2 p(x + 0.5, y + 0.5);
                bool inside = true;
                for (std::size_t i = 0; i < poly.size() && inside; ++i) {
                    const glm::dvec2 &a = poly[i], &b = poly[(i + 1) % poly.size()];
                    inside = orientation * ((b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x)) >= 0.0;
                }
                if (inside) set(x, y, colour);
            }
        }
    }
    void line(const glm::dvec2 &a, const glm::dvec2 &b, double w, const glm::vec3 &colour) {
        fill(thick_line(a, b, w), colour);
    }
    void outline(const Polygon &poly, double w, const glm::vec3 &colour) {
        for (std::size_t i = 0; i < poly.size(); ++i) line(poly[i], poly[(i + 1) % poly.size()], w, colour);
    }
};

double polygon_extent(const Polygon &poly) {
    glm::dvec2 lo(std::numeric_limits<double>::infinity()), hi(-std::numeric_limits<double>::infinity());
    for (const glm::dvec2 &p : poly) lo = glm::min(lo, p), hi = glm::max(hi, p);
    return poly.empty() ? 0.0 : std::min(hi.x - lo.x, hi.y - lo.y);
}

}  // namespace

std::string probe_picture_svg(const PixelProbeResult &probe, const ProbeGeometry &geometry,
                              const ProbePictureOptions &options) {
    const Scene s = layout(probe, geometry, options);
    std::string svg = fmt::format(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{0}\" height=\"{1}\" viewBox=\"0 0 {0} {1}\" "
        "font-family=\"sans-serif\" font-size=\"12\">\n",
        s.width, s.height);
    svg +=
        fmt::format("<rect width=\"{}\" height=\"{}\" fill=\"{}\"/>\n", s.width, s.height, hex(kBackground));
    svg += fmt::format("<text x=\"{}\" y=\"21\">{}</text>\n", kMargin, xml_escape(s.title));
    // Clip ids are global in an HTML page holding several pictures: derive one from the content.
    const std::string clip_id =
        fmt::format("probe_clip_{:016x}", fnv1a_hash(s.title + points_attribute(s.box)));
    svg += fmt::format(
        "<defs><clipPath id=\"{}\"><rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\"/></clipPath></defs>\n",
        clip_id, s.plot_lower.x, s.plot_lower.y, s.plot_upper.x - s.plot_lower.x,
        s.plot_upper.y - s.plot_lower.y);
    svg += fmt::format("<g clip-path=\"url(#{})\">\n", clip_id);
    svg += fmt::format("<polygon points=\"{}\" fill=\"{}\" stroke=\"{}\"/>\n", points_attribute(s.box),
                       hex(kBoxFill), hex(kBoxStroke));
    if (s.has_ray) {
        svg += fmt::format(
            "<line x1=\"{:.2f}\" y1=\"{:.2f}\" x2=\"{:.2f}\" y2=\"{:.2f}\" stroke=\"{}\" stroke-width=\"1\" "
            "stroke-dasharray=\"5 3\"/>\n",
            s.ray_from.x, s.ray_from.y, s.ray_to.x, s.ray_to.y, hex(kRayColour));
    }
    svg += fmt::format("<g stroke=\"{}\" stroke-width=\"0.5\">\n", hex(kCellStroke));
    for (const CellShape &c : s.cells) {
        svg += fmt::format(
            "<polygon points=\"{}\" fill=\"{}\"><title>cell ({}, {}, {}): {:.6g}</title></polygon>\n",
            points_attribute(c.hull), hex(c.colour), c.cell.x, c.cell.y, c.cell.z, c.value);
    }
    svg += "</g>\n";
    const Polygon head = arrowhead(s.arrow_from, s.arrow_to, 12.0);
    const glm::dvec2 shaft_end = 0.5 * (head[1] + head[2]);
    svg += fmt::format(
        "<line x1=\"{:.2f}\" y1=\"{:.2f}\" x2=\"{:.2f}\" y2=\"{:.2f}\" stroke=\"{}\" stroke-width=\"3\"/>\n",
        s.arrow_from.x, s.arrow_from.y, shaft_end.x, shaft_end.y, hex(kArrowColour));
    svg += fmt::format("<polygon points=\"{}\" fill=\"{}\"/>\n", points_attribute(head), hex(kArrowColour));
    svg += "</g>\n";
    if (!s.note.empty())
        svg += fmt::format("<text x=\"{:.2f}\" y=\"{:.2f}\" text-anchor=\"middle\" fill=\"#b00\">{}</text>\n",
                           0.5 * (s.plot_lower.x + s.plot_upper.x), s.plot_upper.y - 12.0, xml_escape(s.note));
    svg +=
        fmt::format("<text x=\"{:.2f}\" y=\"{:.2f}\" font-size=\"11\" fill=\"{}\">viewing direction</text>\n",
                    s.arrow_from.x, s.arrow_from.y - 8.0, hex(kArrowColour));
    const std::string label = fmt::format("{} contribution", to_string(options.kind));
    svg +=
        fmt::format("<g transform=\"translate({}, {})\">\n{}</g>\n", kMargin - 20.0,
                    s.height - kBottomBand + 8.0, colorbar_svg(0.0, s.value_max, Colormap::viridis, label));
    // The caption sits on the colour bar's label line, right-aligned, clear of the bar's tick labels.
    svg += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"end\" font-size=\"11\" fill=\"#555\">{}</text>\n",
                       s.width - kMargin, s.height - kBottomBand + 19.0, xml_escape(s.caption));
    svg += "</svg>\n";
    return svg;
}

std::vector<unsigned char> probe_picture_rgb(const PixelProbeResult &probe, const ProbeGeometry &geometry,
                                             const ProbePictureOptions &options) {
    const Scene s = layout(probe, geometry, options);
    Canvas canvas(s.width, s.height, kBackground);
    canvas.clip_lower = glm::ivec2(glm::floor(s.plot_lower));
    canvas.clip_upper = glm::ivec2(glm::ceil(s.plot_upper));
    canvas.fill(s.box, kBoxFill);
    canvas.outline(s.box, 1.0, kBoxStroke);
    if (s.has_ray) canvas.line(s.ray_from, s.ray_to, 1.0, kRayColour);  // under the cells
    for (const CellShape &c : s.cells) {
        canvas.fill(c.hull, c.colour);
        if (polygon_extent(c.hull) > 6.0)
            canvas.outline(c.hull, 1.0, kCellStroke);  // edges only where cells are large
    }
    const Polygon head = arrowhead(s.arrow_from, s.arrow_to, 12.0);
    canvas.line(s.arrow_from, 0.5 * (head[1] + head[2]), 3.0, kArrowColour);
    canvas.fill(head, kArrowColour);
    // The text of the SVG in the picture's one font: the title (wrapped), the arrow's label, the colour
    // bar with its numbers, and the caption right of the bar.
    RgbPicture picture(s.width, s.height, kBackground);
    picture.rgb = std::move(canvas.rgb);
    const glm::vec3 ink(0.13f), grey(0.33f);
    const int margin = static_cast<int>(kMargin);
    // A title too long for one line breaks after its "; ", between the pixel and its cells.
    std::vector<std::string> title = {s.title};
    const std::size_t semicolon = s.title.find("; ");
    if (text_width(s.title) > s.width - 2 * margin && semicolon != std::string::npos)
        title = {s.title.substr(0, semicolon + 1), s.title.substr(semicolon + 2)};
    for (std::size_t n = 0; n < title.size() && n < 2; ++n)
        draw_text(picture, margin, (title.size() == 1 ? 21 : 15) + 14 * static_cast<int>(n), title[n], ink);
    draw_text(picture, static_cast<int>(std::lround(s.arrow_from.x)), static_cast<int>(std::lround(s.arrow_from.y - 8.0)),
              "viewing direction", kArrowColour);
    if (!s.note.empty())
        draw_text(picture, static_cast<int>(0.5 * (s.plot_lower.x + s.plot_upper.x)),
                  static_cast<int>(s.plot_upper.y) - 12, s.note, glm::vec3(0.7f, 0.0f, 0.0f), TextAnchor::middle);
    const int bar_x = margin, bar_y = s.height - static_cast<int>(kBottomBand) + 24, bar_w = 256, bar_h = 14;
    draw_colour_bar(picture, bar_x, bar_y, bar_w, bar_h, 0.0, s.value_max, Colormap::viridis,
                    fmt::format("{} contribution", to_string(options.kind)));
    const int caption_x = bar_x + bar_w + 24;
    const std::vector<std::string> caption = wrap_text(s.caption, s.width - margin - caption_x);
    for (std::size_t n = 0; n < caption.size() && n < 3; ++n)
        draw_text(picture, s.width - margin, bar_y - 5 + 16 * static_cast<int>(n), caption[n], grey,
                  TextAnchor::end);
    return picture.rgb;
}

}  // namespace dvr
