// GlContext: one offscreen OpenGL context on Mesa (EGL surfaceless or device platform, or OSMesa),
// RAII, with the GL function pointers (glad) loaded for whichever context is current.
#pragma once

#include <memory>
#include <stdexcept>
#include <string>

#include "core/spec.h"

namespace dvr::gl {

class ProgramCache;
class VolumeResidency;

// The provider of the context (spec key backend.context).
using GlContextKind = ::dvr::GlContext;
const char *context_kind_name(GlContextKind kind);

// No context of the requested kind could be created on this machine. The message names every
// attempt (platform, GL version) and its EGL error code or cause.
class GlUnavailable : public std::runtime_error {
  public:
    explicit GlUnavailable(const std::string &message) : std::runtime_error(message) {}
};

struct GlContextInfo {
    std::string provider;  // "egl surfaceless", "egl device 0", "osmesa"
    std::string renderer;  // GL_RENDERER, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"
    std::string version;   // GL_VERSION, e.g. "4.5 (Core Profile) Mesa 22.3.6"
    std::string shading_language_version;
    int major = 0, minor = 0;    // the core profile version that was created
    std::string gallium_driver;  // requested driver ("" = Mesa's default)
    std::string attempts;        // the attempts that failed before this one ("" if none)
};

// One context. Not copyable or movable (the current-context bookkeeping holds its address).
// OSMesa and EGL share one current context per thread: make_current() first releases whatever
// other GlContext is current on this thread, and reloads glad when the context changed.
class GlContext {
  public:
    // Creates a core-profile context (4.5, else 3.3: softpipe offers only 3.3) and makes it
    // current. width x height is the size of the default framebuffer (OSMesa needs a w*h*4 byte
    // buffer even though every renderer draws into its own framebuffer object).
    // gallium_driver ("", "llvmpipe", "softpipe") is put into GALLIUM_DRIVER for the creation only;
    // Mesa reads it when it loads the driver (see docs/gl.md): for OSMesa once per process, for EGL
    // at each eglInitialize of a display that was terminated. If the context that comes back runs
    // another driver, create throws InputError naming backend.gallium_driver.
    // Throws GlUnavailable when no context can be created.
    static std::unique_ptr<GlContext> create(GlContextKind kind, int width, int height,
                                             const std::string &gallium_driver = "");
    ~GlContext();
    GlContext(const GlContext &) = delete;
    GlContext &operator=(const GlContext &) = delete;

    void make_current();
    void release();
    bool is_current() const;

    GlContextKind kind() const { return kind_; }
    const GlContextInfo &info() const { return info_; }
    // The programs built in this context, kept for its later renderings (gl/program_cache.h).
    ProgramCache &programs();
    // The volume textures and occupancy grids made in this context, kept for its later renderings
    // of the same volume (gl/volume_residency.h).
    VolumeResidency &volumes();
    // The GlContext current on this thread, or nullptr.
    static GlContext *current();

    struct Impl;

  private:
    GlContext() = default;
    GlContextKind kind_ = GlContextKind::egl;
    GlContextInfo info_;
    std::unique_ptr<Impl> impl_;
};

}  // namespace dvr::gl
