// Under LeakSanitizer, keeps every shared library loaded so far mapped until the process ends, so
// that what Mesa's driver leaks is reported against the driver's file and can be suppressed by
// module (tests/sanitizers/lsan.supp). eglTerminate unloads the DRI driver, and a leak whose code is
// no longer mapped shows as "<unknown module>", which no suppression can name. A no-op in builds
// without AddressSanitizer or LeakSanitizer.
#pragma once

namespace dvr::gl {

void pin_loaded_libraries_for_leak_checks();

}  // namespace dvr::gl
