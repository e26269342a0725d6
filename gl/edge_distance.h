// Boundary analysis of the GL path ("error against distance to the nearest projected
// polygon edge"): per pixel, the distance from its centre to the nearest edge of the polygons a
// rendering draws (the triangle edges of the drawn polygonalization for coherent projection, the
// footprint squares for splatting), and an image difference split into bins of that distance.
// Rasterization (fill rule, sub-pixel snapping, attribute set-up) changes pixels near edges only,
// so a difference that is all within one pixel of an edge is a boundary difference.
#pragma once

#include <cmath>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <vector>

#include "core/image.h"
#include "core/spec.h"
#include "core/volume.h"

namespace dvr::gl {

// The nearest-segment distance of every pixel centre, capped at `cap` pixels: a pixel farther
// than cap from every segment added (or with none near) holds cap.
class EdgeDistanceMap {
  public:
    EdgeDistanceMap(int width, int height, double pixel_center, double cap = 3.0);
    void add_segment(const glm::dvec2 &a, const glm::dvec2 &b);
    // The closed outline of a polygon (vertices in order).
    void add_outline(const std::vector<glm::dvec2> &polygon);
    // Layer "edge_distance" (pixels).
    const Layer &layer() const { return layer_; }
    double cap() const { return cap_; }

  private:
    Layer layer_;
    double center_, cap_;
};

// The edge distance of coherent projection: every edge of every triangle that `policy` makes of
// each projected polygon of the cells core/cell_walk.h visits (the polygon's own edges for
// `quad`). Pixels near a polygon but not covered by any count too, so a pixel that one rasterizer
// covers and the other does not is binned by its distance to the edge it lies beside.
Layer coherent_projection_edge_distance(const RenderSpec &spec, const Volume &volume, Polygonalization policy,
                                        double cap = 3.0);

struct EdgeDistanceBin {
    double lower = 0.0, upper = 0.0;  // [lower, upper) pixels
    std::int64_t pixels = 0;
    std::int64_t pixels_differing = 0;  // some channel differs
    double sum_abs = 0.0;               // sum over pixels and channels of |a - b|
    double sum_squared = 0.0;           // sum over pixels and channels of (a - b)^2
    double max_abs = 0.0;               // largest channel difference
    double rmse() const { return pixels ? std::sqrt(sum_squared / (4.0 * double(pixels))) : 0.0; }
};

struct EdgeBinnedDifference {
    std::vector<EdgeDistanceBin> bins;
    double total_abs = 0.0;
    // The share of total_abs on pixels within one pixel of an edge (1 when nothing differs).
    double share_within_1px() const;
    double max_abs() const;
    // The largest channel difference on pixels at least `distance` from every edge (distance must
    // be a bin boundary).
    double max_abs_beyond(double distance) const;
    nlohmann::json to_json() const;
};

// |a - b| per pixel binned by distance.layer: bins between consecutive `limits` (pixels; from 0,
// increasing, the last infinite; by default [0, 0.5), [0.5, 1), [1, 2), [2, inf)); the last bin
// holds the pixels at or beyond the map's cap too. The images and the layer must have one size
// (InputError otherwise).
inline const std::vector<double> kDefaultEdgeDistanceLimits{0.0, 0.5, 1.0, 2.0, INFINITY};
EdgeBinnedDifference bin_difference_by_edge_distance(const Image &a, const Image &b, const Layer &distance,
                                                     const std::vector<double> &limits = kDefaultEdgeDistanceLimits);

}  // namespace dvr::gl
