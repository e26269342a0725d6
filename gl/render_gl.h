// render_gl: one rendering on the OpenGL hardware path (offscreen Mesa), dispatched by preset:
// volume_texture (texture slicing), raycast (GLSL ray caster), coherent_projection (cell polygons
// drawn with Gouraud shading) and splatting (footprint quads); other presets are InputErrors.
#pragma once

#include "core/frame.h"
#include "core/spec.h"
#include "core/volume.h"

namespace dvr {

namespace gl {
class GlContext;
}

// Creates a context of spec.backend.context (honouring backend.gallium_driver), renders and
// returns the frame: image (premultiplied, row 0 at the top), stats, and backend_info with the
// renderer, version, context, framebuffer, tiles and bricks. spec must be resolved with the
// volume (resolve_with_volume). Throws InputError for a spec the gl backend cannot render and
// gl::GlUnavailable when no context can be created.
Frame render_gl(const RenderSpec &spec, const Volume &volume);

// The same in an existing context (made current here), e.g. to render many frames in one.
// GL renderings run one at a time in the process (glad's function pointers are process-wide);
// both forms take a process-wide lock.
Frame render_gl(const RenderSpec &spec, const Volume &volume, gl::GlContext &context);

}  // namespace dvr
