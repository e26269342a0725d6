#include "gl/edge_distance.h"

#include <algorithm>
#include <cmath>

#include "core/cell_shading.h"
#include "core/cell_walk.h"
#include "core/error.h"

namespace dvr::gl {

EdgeDistanceMap::EdgeDistanceMap(int width, int height, double pixel_center, double cap)
    : layer_("edge_distance", width, height, float(cap)), center_(pixel_center), cap_(cap) {}

void EdgeDistanceMap::add_segment(const glm::dvec2 &a, const glm::dvec2 &b) {
    if (!std::isfinite(a.x) || !std::isfinite(a.y) || !std::isfinite(b.x) || !std::isfinite(b.y)) return;
    const double c = center_;
    int x0 = int(std::max(0.0, std::floor(std::min(a.x, b.x) - cap_ - c)));
    int x1 = int(std::min(double(layer_.width - 1), std::ceil(std::max(a.x, b.x) + cap_ - c)));
    int y0 = int(std::max(0.0, std::floor(std::min(a.y, b.y) - cap_ - c)));
    int y1 = int(std::min(double(layer_.height - 1), std::ceil(std::max(a.y, b.y) + cap_ - c)));
    const glm::dvec2 ab = b - a;
    const double length2 = glm::dot(ab, ab);
    for (int y = y0; y <= y1; ++y) {
        // Only the pixels within `cap` of the segment's part with |y - row| <= cap can be nearer
        // than cap: a long diagonal edge visits a band, not its bounding box.
        const double yc = y + c;
        double xa = x0, xb = x1;
        if (ab.y != 0.0) {
            double s0 = std::clamp((yc - cap_ - a.y) / ab.y, 0.0, 1.0), s1 = std::clamp((yc + cap_ - a.y) / ab.y, 0.0, 1.0);
            xa = std::min(a.x + s0 * ab.x, a.x + s1 * ab.x);
            xb = std::max(a.x + s0 * ab.x, a.x + s1 * ab.x);
        } else {
            xa = std::min(a.x, b.x);
            xb = std::max(a.x, b.x);
        }
        const int xr0 = std::max(x0, int(std::floor(xa - cap_ - c))), xr1 = std::min(x1, int(std::ceil(xb + cap_ - c)));
        for (int x = xr0; x <= xr1; ++x) {
            glm::dvec2 p(x + c, y + c);
            double s = length2 > 0.0 ? std::clamp(glm::dot(p - a, ab) / length2, 0.0, 1.0) : 0.0;
            double d = glm::length(p - (a + s * ab));
            float &v = layer_.at(x, y);
            if (d < v) v = float(d);
        }
    }
}

void EdgeDistanceMap::add_outline(const std::vector<glm::dvec2> &polygon) {
    for (std::size_t v = 0; v < polygon.size(); ++v)
        add_segment(polygon[v], polygon[(v + 1) % polygon.size()]);
}

Layer coherent_projection_edge_distance(const RenderSpec &spec, const Volume &volume, Polygonalization policy,
                                        double cap) {
    const AlgorithmSpec &algorithm = spec.algorithm;
    EdgeDistanceMap map(spec.view.width, spec.view.height, spec.view.pixel_center, cap);
    Classifier classifier(spec.transfer_function, algorithm.interpolation, algorithm.color_interpolation);
    std::vector<glm::dvec2> outline;
    for_each_projected_cell(
        spec, volume,
        [&](const glm::ivec3 &, const CellBox &box, const CellCorners &corners,
            const CellProjection &projection) {
            // Only `coherent` needs the shading (its fan starts at the thickest vertex).
            std::vector<ShadedPolygon> polygons;
            if (policy == Polygonalization::coherent) {
                polygons =
                    shade_cell(projection, spec.view, box, corners, classifier, algorithm.cell_face_rule);
            } else {
                for (const ProjectedPolygon &p : projection.polygons) {
                    ShadedPolygon sp;
                    for (int id : p.vertices) {
                        ShadedVertex v;
                        v.screen = projection.vertex(id);
                        sp.vertices.push_back(v);
                    }
                    polygons.push_back(std::move(sp));
                }
            }
            for (const ShadedPolygon &polygon : polygons) {
                if (policy == Polygonalization::quad) {
                    outline.clear();
                    for (const ShadedVertex &v : polygon.vertices) outline.push_back(v.screen);
                    map.add_outline(outline);
                    continue;
                }
                for (const std::array<int, 3> &t : triangulate(polygon, policy))
                    map.add_outline({polygon.vertices[t[0]].screen, polygon.vertices[t[1]].screen,
                                     polygon.vertices[t[2]].screen});
            }
        });
    return map.layer();
}

double EdgeBinnedDifference::share_within_1px() const {
    if (!(total_abs > 0.0)) return 1.0;
    double within = 0.0;
    for (const EdgeDistanceBin &b : bins)
        if (b.upper <= 1.0) within += b.sum_abs;
    return within / total_abs;
}

double EdgeBinnedDifference::max_abs() const {
    double m = 0.0;
    for (const EdgeDistanceBin &b : bins) m = std::max(m, b.max_abs);
    return m;
}

double EdgeBinnedDifference::max_abs_beyond(double distance) const {
    double m = 0.0;
    for (const EdgeDistanceBin &b : bins)
        if (b.lower >= distance) m = std::max(m, b.max_abs);
    return m;
}

nlohmann::json EdgeBinnedDifference::to_json() const {
    nlohmann::json out = nlohmann::json::array();
    for (const EdgeDistanceBin &b : bins) {
        nlohmann::json upper = std::isinf(b.upper) ? nlohmann::json(nullptr) : nlohmann::json(b.upper);
        out.push_back({{"lower", b.lower},
                       {"upper", upper},
                       {"pixels", b.pixels},
                       {"pixels_differing", b.pixels_differing},
                       {"sum_abs", b.sum_abs},
                       {"share_of_total_abs", total_abs > 0.0 ? b.sum_abs / total_abs : 0.0},
                       {"max_abs", b.max_abs},
                       {"rmse", b.rmse()}});
    }
    return {{"bins", out},
            {"total_abs", total_abs},
            {"share_within_1px", share_within_1px()},
            {"max_abs", max_abs()},
            {"max_abs_beyond_1px", max_abs_beyond(1.0)},
            {"max_abs_beyond_2px", max_abs_beyond(2.0)}};
}

EdgeBinnedDifference bin_difference_by_edge_distance(const Image &a, const Image &b, const Layer &distance,
                                                     const std::vector<double> &limits) {
    if (a.width != b.width || a.height != b.height || a.width != distance.width ||
        a.height != distance.height)
        throw_input_error("edge distance",
                          "images {} x {} and {} x {} and distance layer {} x {} differ in size", a.width,
                          a.height, b.width, b.height, distance.width, distance.height);
    if (limits.size() < 2 || limits.front() != 0.0 || !std::isinf(limits.back()) ||
        !std::is_sorted(limits.begin(), limits.end()))
        throw_input_error("edge distance", "bin limits must increase from 0 to infinity");
    EdgeBinnedDifference out;
    for (std::size_t i = 0; i + 1 < limits.size(); ++i) out.bins.push_back({limits[i], limits[i + 1]});
    for (std::size_t p = 0; p < a.pixels.size(); ++p) {
        double d = distance.values[p];
        EdgeDistanceBin *bin = &out.bins.back();
        for (EdgeDistanceBin &candidate : out.bins)
            if (d >= candidate.lower && d < candidate.upper) {
                bin = &candidate;
                break;
            }
        ++bin->pixels;
        bool differs = false;
        for (int ch = 0; ch < 4; ++ch) {
            double e = std::abs(double(a.pixels[p][ch]) - double(b.pixels[p][ch]));
            bin->sum_abs += e;
            bin->sum_squared += e * e;
            bin->max_abs = std::max(bin->max_abs, e);
            differs = differs || e > 0.0;
        }
        if (differs) ++bin->pixels_differing;
    }
    for (const EdgeDistanceBin &bin : out.bins) out.total_abs += bin.sum_abs;
    return out;
}

}  // namespace dvr::gl
