#include "gl/render_gl.h"

#include "core/backend_capabilities.h"

#include <algorithm>
#include <chrono>
#include <mutex>

#include "core/cancellation.h"
#include "core/error.h"
#include "core/progress.h"
#include "gl/coherent_projection.h"
#include "gl/context.h"
#include "gl/framebuffer.h"
#include "gl/raycaster.h"
#include "gl/splatting.h"
#include "gl/texture_slicing.h"
#include "gl/volume_residency.h"

namespace dvr {

namespace {

// The checks every gl renderer shares.
void check_common(const RenderSpec &spec, const Volume &volume) {
    const View &view = spec.view;
    if (view.width <= 0 || view.height <= 0)
        throw_input_error("view.width", "the image must have at least one pixel, not {} x {}", view.width,
                          view.height);
    if (!(view.view_height() > 0.0))
        throw_input_error("view.extent", "the view height is {}; resolve the spec with the volume first",
                          view.view_height());
    if (volume.point_count() == 0 || volume.values.size() != volume.point_count())
        throw_input_error(volume.source.empty() ? std::string("volume") : volume.source,
                          "the volume holds {} values for a {} x {} x {} grid", volume.values.size(),
                          volume.dims.x, volume.dims.y, volume.dims.z);
    if (spec.algorithm.preset == Preset::raycast || spec.algorithm.preset == Preset::volume_texture) {
        if (!(spec.algorithm.step > 0.0))
            throw_input_error("algorithm.step", "must be > 0, not {}", spec.algorithm.step);
    }
    // What backend gl renders, with which options: the capability table (names the spec file and key).
    // Metrics are left to the caller (verify renders specs that have some on GL, without them).
    RenderSpec without_metrics = spec;
    without_metrics.backend.name = BackendName::gl;
    without_metrics.metrics = MetricsSpec{};
    check_capabilities(without_metrics, volume);
}

// glad's function pointers and the current-context bookkeeping are process-wide: one rendering
// at a time, whichever thread asks.
std::mutex g_gl_mutex;

Frame render_in_context(const RenderSpec &spec, const Volume &volume, gl::GlContext &context) {
    check_common(spec, volume);
    context.make_current();
    auto start = std::chrono::steady_clock::now();
    // The draw calls run inside the GL driver: no share done to report, only the time so far.
    Progress progress(std::string("render ") + to_string(spec.algorithm.preset) + " · gl");
    throw_if_cancelled();
    Frame frame;
    switch (spec.algorithm.preset) {
        case Preset::raycast:
            gl::render_raycast(spec, volume, frame);
            break;
        case Preset::volume_texture:
            gl::render_texture_slicing(spec, volume, frame);
            break;
        case Preset::coherent_projection:
            gl::render_coherent_projection(spec, volume, frame);
            break;
        case Preset::splatting:
            gl::render_splatting(spec, volume, frame);
            break;
        default:
            throw_input_error(
                "algorithm.preset",
                "backend gl supports volume_texture, raycast, coherent_projection and splatting, not {}",
                to_string(spec.algorithm.preset));
    }
    throw_if_cancelled();
    frame.stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const gl::GlContextInfo &info = context.info();
    frame.backend_info["backend"] = "gl";
    frame.backend_info["context"] = gl::context_kind_name(context.kind());
    frame.backend_info["provider"] = info.provider;
    frame.backend_info["renderer"] = info.renderer;
    frame.backend_info["version"] = info.version;
    frame.backend_info["shading_language_version"] = info.shading_language_version;
    frame.backend_info["gallium_driver"] = info.gallium_driver;
    frame.backend_info["framebuffer"] = gl::framebuffer_name(spec.backend.framebuffer);
    frame.backend_info["limits"] = gl::query_limits().to_json();
    return frame;
}

}  // namespace

Frame render_gl(const RenderSpec &spec, const Volume &volume, gl::GlContext &context) {
    std::lock_guard lock(g_gl_mutex);
    return render_in_context(spec, volume, context);
}

Frame render_gl(const RenderSpec &spec, const Volume &volume) {
    check_common(spec, volume);
    std::lock_guard lock(g_gl_mutex);
    // The default framebuffer is never drawn into (every renderer has its own framebuffer object).
    auto context = gl::GlContext::create(spec.backend.context, std::min(spec.view.width, 1024),
                                         std::min(spec.view.height, 1024), spec.backend.gallium_driver);
    context->volumes().set_enabled(false);  // one rendering: nothing to keep the volume for
    return render_in_context(spec, volume, *context);
}

}  // namespace dvr
