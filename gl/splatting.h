// Splatting on the GL path (preset splatting on backend gl): one screen-aligned quad per voxel,
// drawn instanced in the software's splat order (software/splatting.h, splat_order voxel), each
// fragment evaluating the voxel's footprint along its own pixel's ray (the radial table of
// software/splat_kernel.h, or the closed form), alpha = 1 - exp(-tau F), colour premultiplied,
// blended front to back "under" into the RGBA32F or RGBA8 framebuffer.
#pragma once

#include <glm/glm.hpp>
#include <vector>

#include "core/frame.h"
#include "core/image.h"
#include "core/spec.h"
#include "core/volume.h"

namespace dvr::gl {

// One splat as GL draws it: the voxel (linear index) and the screen box its quad covers (pixels,
// row 0 at the top): the bounding box of the projected kernel with one pixel of margin, clamped
// to one pixel around the image.
struct SplatQuad {
    std::uint32_t voxel = 0;
    glm::dvec2 lower{0.0}, upper{0.0};
};

// The splats of a rendering in splat order: every voxel of non-zero opacity whose kernel lies in
// front of the eye plane and whose box meets the image. Throws InputError for a kernel that
// reaches behind the eye plane (GL does not cut the footprint there, the software base does) and
// for splat_order sheet.
std::vector<SplatQuad> splat_quads(const RenderSpec &spec, const Volume &volume);

// Renders spec into frame.image with the current context. Stats: cells_visited = splats drawn,
// cells_skipped = voxels of opacity 0, fragments = steps = fragments blended (rays that meet the
// kernel; GL_SAMPLES_PASSED).
void render_splatting(const RenderSpec &spec, const Volume &volume, Frame &frame);

// The edge distance of splatting: the edges of the quads GL draws (layer "edge_distance").
Layer splatting_edge_distance(const RenderSpec &spec, const Volume &volume, double cap = 3.0);

}  // namespace dvr::gl
