#include "gl/leak_check_pinning.h"

#if defined(__SANITIZE_ADDRESS__)
#define DVR_LEAK_CHECKS 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(leak_sanitizer)
#define DVR_LEAK_CHECKS 1
#endif
#endif

#ifdef DVR_LEAK_CHECKS
#include <dlfcn.h>
#include <link.h>

#include <string>
#include <vector>
#endif

namespace dvr::gl {

void pin_loaded_libraries_for_leak_checks() {
#ifdef DVR_LEAK_CHECKS
    // The names first: dlopen must not be called from inside dl_iterate_phdr (it holds the
    // loader's lock).
    std::vector<std::string> names;
    dl_iterate_phdr(
        [](dl_phdr_info *info, std::size_t, void *out) {
            if (info->dlpi_name && info->dlpi_name[0] == '/')
                static_cast<std::vector<std::string> *>(out)->push_back(info->dlpi_name);
            return 0;
        },
        &names);
    // RTLD_NOLOAD opens only what is already there; RTLD_NODELETE keeps it mapped after the
    // loader's last dlclose. The handle is deliberately never closed.
    for (const std::string &name : names) (void)dlopen(name.c_str(), RTLD_LAZY | RTLD_NOLOAD | RTLD_NODELETE);
#endif
}

}  // namespace dvr::gl
