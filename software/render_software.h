// The software backend: renders any preset in the base algorithm (volume scan conversion for the
// ray casting, texture and shear-warp simulations; polygon scan conversion for coherent projection
// and splatting).
#pragma once

#include "core/frame.h"
#include "core/spec.h"
#include "core/volume.h"
#include "software/composite_event.h"

namespace dvr {

// spec must be resolved against the volume (resolve_with_volume). observer may be nullptr.
Frame render_software(const RenderSpec &spec, const Volume &volume, CompositeObserver *observer = nullptr,
                      int threads = 0);
// The threads a software rendering asked for `threads` runs on: `threads`, or all cores for 0.
int software_threads_used(int threads);

}  // namespace dvr
