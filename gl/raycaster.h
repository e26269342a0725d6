// The GLSL ray caster: the hardware counterpart of preset raycast (shaders/raycast_fragment.glsl),
// one full-screen pass per framebuffer tile and volume brick.
#pragma once

#include "core/frame.h"
#include "core/spec.h"
#include "core/volume.h"

namespace dvr::gl {

// Renders spec (preset raycast, sampling regular) into frame.image with the current context;
// records tiles and bricks in frame.backend_info. Throws InputError for specs it cannot render.
void render_raycast(const RenderSpec &spec, const Volume &volume, Frame &frame);

}  // namespace dvr::gl
