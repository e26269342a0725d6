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

// Renders spec (preset volume_texture, sampling slices from the eye) into frame.image with the
// current context; frame.stats.fragments counts the fragments drawn (one sample each).
void render_texture_slicing(const RenderSpec &spec, const Volume &volume, Frame &frame);

}  // namespace dvr::gl
