#include "gl/context.h"

#include "core/error.h"
#include "gl/gl_api.h"
#include "gl/leak_check_pinning.h"
#include "gl/osmesa_library.h"
#include "gl/program_cache.h"
#include "gl/volume_residency.h"

// After glad (GL/osmesa.h would otherwise pull in the system GL/gl.h).
#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <fmt/format.h>

#include <atomic>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <map>
#include <mutex>
#include <optional>
#include <vector>

namespace dvr::gl {

const char *context_kind_name(GlContextKind kind) { return kind == GlContextKind::egl ? "egl" : "osmesa"; }

namespace {

std::string egl_error_name(EGLint code) {
    switch (code) {
        case EGL_SUCCESS:
            return "EGL_SUCCESS";
        case EGL_NOT_INITIALIZED:
            return "EGL_NOT_INITIALIZED";
        case EGL_BAD_ACCESS:
            return "EGL_BAD_ACCESS";
        case EGL_BAD_ALLOC:
            return "EGL_BAD_ALLOC";
        case EGL_BAD_ATTRIBUTE:
            return "EGL_BAD_ATTRIBUTE";
        case EGL_BAD_CONFIG:
            return "EGL_BAD_CONFIG";
        case EGL_BAD_CONTEXT:
            return "EGL_BAD_CONTEXT";
        case EGL_BAD_CURRENT_SURFACE:
            return "EGL_BAD_CURRENT_SURFACE";
        case EGL_BAD_DISPLAY:
            return "EGL_BAD_DISPLAY";
        case EGL_BAD_MATCH:
            return "EGL_BAD_MATCH";
        case EGL_BAD_NATIVE_PIXMAP:
            return "EGL_BAD_NATIVE_PIXMAP";
        case EGL_BAD_NATIVE_WINDOW:
            return "EGL_BAD_NATIVE_WINDOW";
        case EGL_BAD_PARAMETER:
            return "EGL_BAD_PARAMETER";
        case EGL_BAD_SURFACE:
            return "EGL_BAD_SURFACE";
        case EGL_CONTEXT_LOST:
            return "EGL_CONTEXT_LOST";
        default:
            return "unknown EGL error";
    }
}
std::string egl_error() {
    EGLint code = eglGetError();
    return fmt::format("{} (0x{:04X})", egl_error_name(code), code);
}

bool has_extension(const char *list, const char *name) {
    if (!list) return false;
    std::size_t n = std::strlen(name);
    for (const char *p = list; (p = std::strstr(p, name)) != nullptr; p += n)
        if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
    return false;
}

// Mesa's EGL displays are per platform singletons and eglTerminate invalidates every context on
// one, so displays are reference counted across GlContexts and terminated when the last goes.
// Terminating matters: Mesa reads GALLIUM_DRIVER again at the next eglInitialize.
std::mutex g_display_mutex;
std::map<EGLDisplay, int> g_display_users;
void acquire_display(EGLDisplay display) {
    std::lock_guard lock(g_display_mutex);
    ++g_display_users[display];
}
void release_display(EGLDisplay display) {
    std::lock_guard lock(g_display_mutex);
    auto it = g_display_users.find(display);
    if (it == g_display_users.end()) return;
    if (--it->second == 0) {
        g_display_users.erase(it);
        eglTerminate(display);
    }
}

// glad's function pointers are process-wide; they are reloaded whenever a different context
// becomes current (EGL and OSMesa hand out different entry points).
std::atomic<std::uint64_t> g_next_id{1};
std::uint64_t g_loaded_for = 0;
thread_local GlContext *t_current = nullptr;

// Puts GALLIUM_DRIVER (and EGL_LOG_LEVEL=fatal unless the user set it) into the environment for
// the lifetime of this object and restores the previous value after.
class ScopedDriverEnvironment {
  public:
    explicit ScopedDriverEnvironment(const std::string &driver) : set_(!driver.empty()) {
        setenv("EGL_LOG_LEVEL", "fatal", 0);
        if (!set_) return;
        if (const char *old = std::getenv("GALLIUM_DRIVER")) previous_ = old;
        setenv("GALLIUM_DRIVER", driver.c_str(), 1);
    }
    ~ScopedDriverEnvironment() {
        if (!set_) return;
        if (previous_)
            setenv("GALLIUM_DRIVER", previous_->c_str(), 1);
        else
            unsetenv("GALLIUM_DRIVER");
    }

  private:
    bool set_;
    std::optional<std::string> previous_;
};

struct Version {
    int major, minor;
};
constexpr Version kVersions[] = {{4, 5}, {3, 3}};  // softpipe offers 3.3 core only

std::string gl_string(GLenum name) {
    const GLubyte *s = glGetString(name);
    return s ? reinterpret_cast<const char *>(s) : "";
}

}  // namespace

struct GlContext::Impl {
    std::uint64_t id = 0;
    // EGL
    EGLDisplay display = EGL_NO_DISPLAY;
    EGLContext egl_context = EGL_NO_CONTEXT;
    // OSMesa
    OSMesaContext osmesa = nullptr;
    std::vector<unsigned char> buffer;  // the default framebuffer, w*h*4 bytes
    int width = 1, height = 1;
    ProgramCache programs;     // goes before the context is destroyed, deleting nothing
    VolumeResidency volumes;   // the same

    ~Impl() {
        if (egl_context != EGL_NO_CONTEXT) {
            eglDestroyContext(display, egl_context);
            release_display(display);
        }
        if (osmesa) osmesa_library().destroy_context(osmesa);
    }
};

namespace {

// Tries one EGL display: initialize, then a core context of each version. On success the context
// is stored in impl (not yet current); every failure is appended to failures.
bool try_egl_display(EGLDisplay display, const std::string &name, GlContext::Impl &impl, Version &created,
                     std::vector<std::string> &failures) {
    if (display == EGL_NO_DISPLAY) {
        failures.push_back(fmt::format("{}: eglGetPlatformDisplay gave no display: {}", name, egl_error()));
        return false;
    }
    EGLint major = 0, minor = 0;
    if (!eglInitialize(display, &major, &minor)) {
        failures.push_back(fmt::format("{}: eglInitialize failed: {}", name, egl_error()));
        return false;
    }
    pin_loaded_libraries_for_leak_checks();  // eglInitialize has loaded the DRI driver
    acquire_display(display);
    const char *extensions = eglQueryString(display, EGL_EXTENSIONS);
    if (!has_extension(extensions, "EGL_KHR_surfaceless_context")) {
        failures.push_back(fmt::format("{}: EGL_KHR_surfaceless_context is missing", name));
        release_display(display);
        return false;
    }
    if (!eglBindAPI(EGL_OPENGL_API)) {
        failures.push_back(fmt::format("{}: eglBindAPI(EGL_OPENGL_API) failed: {}", name, egl_error()));
        release_display(display);
        return false;
    }
    EGLConfig config = EGL_NO_CONFIG_KHR;
    if (!has_extension(extensions, "EGL_KHR_no_config_context")) {
        const EGLint config_attributes[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE,
                                            EGL_OPENGL_BIT, EGL_NONE};
        EGLint count = 0;
        if (!eglChooseConfig(display, config_attributes, &config, 1, &count) || count < 1) {
            failures.push_back(
                fmt::format("{}: eglChooseConfig found no OpenGL config: {}", name, egl_error()));
            release_display(display);
            return false;
        }
    }
    for (const Version &v : kVersions) {
        const EGLint attributes[] = {EGL_CONTEXT_MAJOR_VERSION,
                                     v.major,
                                     EGL_CONTEXT_MINOR_VERSION,
                                     v.minor,
                                     EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                     EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                     EGL_NONE};
        EGLContext context = eglCreateContext(display, config, EGL_NO_CONTEXT, attributes);
        if (context != EGL_NO_CONTEXT) {
            impl.display = display;
            impl.egl_context = context;
            created = v;
            return true;
        }
        failures.push_back(
            fmt::format("{}: eglCreateContext(core {}.{}) failed: {}", name, v.major, v.minor, egl_error()));
    }
    release_display(display);
    return false;
}

}  // namespace

std::unique_ptr<GlContext> GlContext::create(GlContextKind kind, int width, int height,
                                             const std::string &gallium_driver) {
    std::unique_ptr<GlContext> result(new GlContext());
    result->kind_ = kind;
    result->impl_ = std::make_unique<Impl>();
    Impl &impl = *result->impl_;
    impl.id = g_next_id++;
    impl.width = std::max(width, 1);
    impl.height = std::max(height, 1);
    GlContextInfo &info = result->info_;
    info.gallium_driver = gallium_driver;

    std::vector<std::string> failures;
    Version created{0, 0};
    {
        ScopedDriverEnvironment environment(gallium_driver);
        if (kind == GlContextKind::egl) {
            const char *client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
            bool done = false;
            if (has_extension(client, "EGL_MESA_platform_surfaceless")) {
                EGLDisplay display =
                    eglGetPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
                done = try_egl_display(display, "egl surfaceless", impl, created, failures);
                if (done) info.provider = "egl surfaceless";
            } else {
                failures.push_back(
                    "egl surfaceless: client extension EGL_MESA_platform_surfaceless is missing");
            }
            if (!done) {
                auto query_devices =
                    reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
                if (!has_extension(client, "EGL_EXT_platform_device") || !query_devices) {
                    failures.push_back(
                        "egl device: EGL_EXT_device_base / EGL_EXT_platform_device is missing");
                } else {
                    EGLDeviceEXT devices[16];
                    EGLint count = 0;
                    if (!query_devices(16, devices, &count) || count == 0)
                        failures.push_back(
                            fmt::format("egl device: eglQueryDevicesEXT found no device: {}", egl_error()));
                    for (EGLint i = 0; i < count && !done; ++i) {
                        std::string name = fmt::format("egl device {}", i);
                        EGLDisplay display =
                            eglGetPlatformDisplay(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr);
                        done = try_egl_display(display, name, impl, created, failures);
                        if (done) info.provider = name;
                    }
                }
            }
        } else {
            for (const Version &v : kVersions) {
                const int attributes[] = {OSMESA_FORMAT,
                                          OSMESA_RGBA,
                                          OSMESA_DEPTH_BITS,
                                          0,
                                          OSMESA_STENCIL_BITS,
                                          0,
                                          OSMESA_ACCUM_BITS,
                                          0,
                                          OSMESA_PROFILE,
                                          OSMESA_CORE_PROFILE,
                                          OSMESA_CONTEXT_MAJOR_VERSION,
                                          v.major,
                                          OSMESA_CONTEXT_MINOR_VERSION,
                                          v.minor,
                                          0};
                impl.osmesa = osmesa_library().create_context_attribs(attributes, nullptr);
                if (impl.osmesa) {
                    created = v;
                    info.provider = "osmesa";
                    impl.buffer.assign(static_cast<std::size_t>(impl.width) * impl.height * 4, 0);
                    break;
                }
                failures.push_back(fmt::format("osmesa: OSMesaCreateContextAttribs(core {}.{}) returned NULL",
                                               v.major, v.minor));
            }
        }
        std::string attempts;
        for (const std::string &f : failures) attempts += (attempts.empty() ? "" : "; ") + f;
        info.attempts = attempts;
        if (info.provider.empty())
            throw GlUnavailable(
                fmt::format("no {} OpenGL context could be created: {}", context_kind_name(kind), attempts));
        info.major = created.major;
        info.minor = created.minor;
        result->make_current();  // inside the scope: OSMesa loads the driver at its first MakeCurrent
        pin_loaded_libraries_for_leak_checks();
    }
    info.renderer = gl_string(GL_RENDERER);
    info.version = gl_string(GL_VERSION);
    info.shading_language_version = gl_string(GL_SHADING_LANGUAGE_VERSION);
    if (!gallium_driver.empty() && info.renderer.rfind(gallium_driver, 0) != 0)
        throw_input_error(
            "backend.gallium_driver",
            "\"{}\" was requested but the {} context runs \"{}\" (Mesa loads the driver once per "
            "process for OSMesa and per display initialisation for EGL; render in a new process)",
            gallium_driver, info.provider, info.renderer);
    return result;
}

GlContext::~GlContext() {
    if (is_current()) release();
    if (impl_ && g_loaded_for == impl_->id) g_loaded_for = 0;
}

bool GlContext::is_current() const { return t_current == this; }

ProgramCache &GlContext::programs() { return impl_->programs; }

VolumeResidency &GlContext::volumes() { return impl_->volumes; }

GlContext *GlContext::current() { return t_current; }

void GlContext::make_current() {
    if (t_current != this) {
        if (t_current) t_current->release();
        if (kind_ == GlContextKind::egl) {
            if (!eglMakeCurrent(impl_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, impl_->egl_context))
                throw GlUnavailable(
                    fmt::format("{}: eglMakeCurrent failed: {}", info_.provider, egl_error()));
        } else {
            if (!osmesa_library().make_current(impl_->osmesa, impl_->buffer.data(), GL_UNSIGNED_BYTE, impl_->width,
                                   impl_->height))
                throw GlUnavailable(
                    fmt::format("osmesa: OSMesaMakeCurrent({} x {}) failed", impl_->width, impl_->height));
        }
        t_current = this;
    }
    if (g_loaded_for != impl_->id) {
        int version = kind_ == GlContextKind::egl
                          ? gladLoadGL(reinterpret_cast<GLADloadfunc>(eglGetProcAddress))
                          : gladLoadGL(reinterpret_cast<GLADloadfunc>(osmesa_library().get_proc_address));
        if (version == 0)
            throw GlUnavailable(fmt::format("{}: glad could not load the GL functions", info_.provider));
        g_loaded_for = impl_->id;
    }
}

void GlContext::release() {
    if (t_current != this) return;
    if (kind_ == GlContextKind::egl)
        eglMakeCurrent(impl_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    else
        osmesa_library().make_current(nullptr, nullptr, 0, 0, 0);
    t_current = nullptr;
}

}  // namespace dvr::gl
