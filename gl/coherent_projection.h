// Coherent projection on the GL path (preset coherent_projection on backend gl), in the manner of
// Max, Hanrahan and Crawfis: the cells of core/cell_walk.h in exact visibility order, each
// shaded at the vertices of its projected polygons on the CPU (core/cell_shading.h), split into
// triangles by the polygonalization policy and drawn by GL with Gouraud shading and front-to-back
// "under" blending into the RGBA32F or RGBA8 framebuffer, in large batches that keep the order.
#pragma once

#include "core/frame.h"
#include "core/spec.h"
#include "core/volume.h"

namespace dvr::gl {

// The policy whose triangles GL draws for a spec's policy: `quad` becomes `hardware` (the core
// profile has no quad primitive: a polygon goes to GL as a GL_TRIANGLE_FAN), the others are drawn
// as given (tri_diag_02 and hardware are the same triangles).
Polygonalization drawn_polygonalization(Polygonalization policy);

// Renders spec into frame.image with the current context. With metrics.vertex_records, the
// vertex attributes GL received are captured by transform feedback (float32) and kept as
// frame.vertex_records, one per polygon vertex in the software's order (cell, polygon, vertex).
// Stats: cells_visited = cells drawn, fragments = steps = fragments blended (GL_SAMPLES_PASSED);
// backend_info["triangles"] counts the triangles drawn per tile.
void render_coherent_projection(const RenderSpec &spec, const Volume &volume, Frame &frame);

}  // namespace dvr::gl
