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

// Test hook: while alive, the ray caster compiles into its shader only transfer functions of at
// most `points` control points (gl/compiled_transfer_function.h; 0: none, every one is searched
// in its textures), so the two evaluations can be compared on the same spec.
class ScopedCompiledTransferFunctionLimit {
  public:
    explicit ScopedCompiledTransferFunctionLimit(int points);
    ~ScopedCompiledTransferFunctionLimit();
    ScopedCompiledTransferFunctionLimit(const ScopedCompiledTransferFunctionLimit &) = delete;
    ScopedCompiledTransferFunctionLimit &operator=(const ScopedCompiledTransferFunctionLimit &) = delete;

  private:
    int previous_;
};

}  // namespace dvr::gl
