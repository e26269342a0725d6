// Volume texture slicing (preset volume_texture on backend gl): view-aligned slice polygons,
// planes perpendicular to d at view depth k*step (the first nearest the screen), each the
// intersection of its plane with the volume box computed on the CPU, drawn front to back into
// the framebuffer with "under" blending, one textured sample per fragment.
#pragma once

#include <glm/glm.hpp>
#include <vector>

#include "core/frame.h"
#include "core/spec.h"
#include "core/view.h"
#include "core/volume.h"
#include "gl/occupancy.h"

namespace dvr::gl {

struct SlicePolygon {
    long long k = 0;                   // the plane's index: view depth k * step
    double depth = 0.0;                // dot(p - eye, d) for every vertex
    std::vector<glm::dvec3> vertices;  // convex, in cyclic order (world units)
};

// The slice polygons of a box, front to back: every plane with depth_min <= k*step < depth_max
// over the box's corners (so a sample at t_exit is never taken, one at t_entry is), k >= 0 for
// orthographic and k >= 1 for perspective views (planes through or behind the eye draw nothing).
// Corners that lie on a plane are polygon vertices; otherwise the vertices are the plane's strict
// crossings of the box edges, each edge taken from its lower to its upper corner, so bricks that
// share a face produce the same vertices on it.
std::vector<SlicePolygon> slice_polygons(const View &view, const Box &box, double step);

// The edge distance of slicing (gl/edge_distance.h): every edge of every slice polygon of the
// volume box, projected. A slice's edges lie on the box's faces, where its sample is the first or
// the last of a ray; a pixel centre within the rasterizer's snapping of such an edge (1/512 pixel
// per coordinate) may take or miss that sample on GL while the software base decides it exactly.
Layer texture_slicing_edge_distance(const RenderSpec &spec, const Volume &volume, double cap = 3.0);

// Pixels [x0, x1) x [y0, y1) of the image (rows from the top); empty when x0 >= x1 or y0 >= y1.
struct PixelBounds {
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    bool empty() const { return x0 >= x1 || y0 >= y1; }
    PixelBounds intersect(const PixelBounds &other) const;
    void add(const PixelBounds &other);  // the bounding rectangle of both
};

// Texture slicing's empty-space skipping: for each slice k, the pixels outside of which every
// sample of the slice lies in a brick the occupancy grid marks transparent (gl/occupancy.h: every
// sample that rounds into such a brick has opacity 0, so it adds exactly 0). It is the union, over
// the bricks that are not transparent and whose depth range reaches the slice (one slice more on
// either side), of the pixels within one pixel of the brick's projected corners' box. Empty for
// a slice that meets no such brick.
// The image is cut into kRegions x kRegions regions, each with its own bounds, so a slice whose
// occupied bricks lie in a few places of the image is drawn in a few scissored pieces (8 x 8
// measured best on stent_bench: 1 x 1 left 82 % of the fragments, 4 x 4 38 %, 8 x 8 28 %, 16 x 16
// 24 % but three times the draws; docs/speed.md).
class OccupiedSliceBounds {
  public:
    static constexpr int kRegions = 8;

    OccupiedSliceBounds(const View &view, const Volume &volume, const Occupancy &occupancy, double step);
    // Slice k's bounds in region r in [0, kRegions^2) (each within its region; empty where no
    // occupied brick reaches).
    PixelBounds bounds(long long k, int region) const;

  private:
    PixelBounds region(int r) const;
    PixelBounds image_;
    long long first_k_ = 0;
    std::vector<PixelBounds> bounds_;  // slice first_k_ + n, region r at n kRegions^2 + r
};

// Renders spec (preset volume_texture, sampling slices from the eye) into frame.image with the
// current context; frame.stats.fragments counts the fragments drawn (one sample each). With
// backend.empty_space_skipping each slice is drawn scissored to its OccupiedSliceBounds: the same
// triangles, so the same bits, and fewer fragments drawn.
void render_texture_slicing(const RenderSpec &spec, const Volume &volume, Frame &frame);

}  // namespace dvr::gl
