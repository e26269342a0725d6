// `dvrcompare info VOLUME`: loads a volume file (non-finite values are an error) and prints its grid,
// type, spacing, boxes, value statistics and histogram.
#include <cstdio>

#include "apps/commands.h"
#include "core/error.h"
#include "core/spec.h"
#include "core/volume_info.h"
#include "core/volume_io.h"

namespace dvr::cli {

int info(const InfoOptions &options) {
    VolumeSpec spec;
    spec.path = options.volume;
    spec.non_finite = NonFinitePolicy::error;
    const std::string &p = spec.path;
    if (p.size() >= 4 && p.compare(p.size() - 4, 4, ".raw") == 0)
        throw_input_error(p,
                          "info reads .nrrd, .nhdr, .nii and .nii.gz; a raw file needs its grid and type "
                          "from a spec");
    const Volume volume = load_volume(spec);
    std::fputs(format_volume_info(volume).c_str(), stdout);
    return 0;
}

}  // namespace dvr::cli
