#include "gl/osmesa_library.h"

#include <dlfcn.h>
#include <fmt/format.h>

#include <mutex>
#include <string>

#include "gl/context.h"

namespace dvr::gl {

namespace {

// The soname of Mesa's libOSMesa (libosmesa6), then the development link.
constexpr const char *kLibraryNames[] = {"libOSMesa.so.8", "libOSMesa.so"};

template <typename F>
bool find(void *library, const char *name, F &function, std::string &failure) {
    function = reinterpret_cast<F>(dlsym(library, name));
    if (!function) failure = fmt::format("libOSMesa has no {}", name);
    return function != nullptr;
}

}  // namespace

const OsMesaLibrary &osmesa_library() {
    static std::once_flag once;
    static OsMesaLibrary library;
    static std::string failure;
    std::call_once(once, [] {
        void *handle = nullptr;
        for (const char *name : kLibraryNames) {
            handle = dlopen(name, RTLD_NOW | RTLD_LOCAL);
            if (handle) break;
            failure += fmt::format("{}{}", failure.empty() ? "" : "; ", dlerror());
        }
        if (!handle) return;
        failure.clear();
        OsMesaLibrary found;
        if (find(handle, "OSMesaCreateContextAttribs", found.create_context_attribs, failure) &&
            find(handle, "OSMesaDestroyContext", found.destroy_context, failure) &&
            find(handle, "OSMesaMakeCurrent", found.make_current, failure) &&
            find(handle, "OSMesaGetProcAddress", found.get_proc_address, failure))
            library = found;
    });
    if (!library.make_current) throw GlUnavailable(fmt::format("osmesa: cannot open libOSMesa: {}", failure));
    return library;
}

}  // namespace dvr::gl
