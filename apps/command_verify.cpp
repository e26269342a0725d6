// `dvrcompare verify SPEC -o DIR`: the GL hardware path against the software base for one spec.
// It compares the vertex records of coherent projection, which the GL path does not produce yet,
// so for now the command only says so.
#include "apps/commands.h"
#include "core/error.h"

namespace dvr::cli {

int verify(const VerifyOptions &options) {
    throw_input_error(options.spec, "verify is not available yet: it needs the GL coherent projection");
}

}  // namespace dvr::cli
