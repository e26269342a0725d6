// libOSMesa, opened on first use instead of linked: it links LLVM, whose loading and relocation
// otherwise cost every dvrcompare process (even --help) tens of milliseconds and 50 MB.
#pragma once

// After glad (GL/osmesa.h would otherwise pull in the system GL/gl.h).
#include "gl/gl_api.h"

#include <GL/osmesa.h>

namespace dvr::gl {

// The OSMesa entry points the GL path uses.
struct OsMesaLibrary {
    decltype(&OSMesaCreateContextAttribs) create_context_attribs = nullptr;
    decltype(&OSMesaDestroyContext) destroy_context = nullptr;
    decltype(&OSMesaMakeCurrent) make_current = nullptr;
    decltype(&OSMesaGetProcAddress) get_proc_address = nullptr;
};

// Opens libOSMesa once per process; GlUnavailable naming the library when it or an entry point is
// missing.
const OsMesaLibrary &osmesa_library();

}  // namespace dvr::gl
