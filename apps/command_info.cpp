// `dvrcompare info VOLUME`: loads a volume file (non-finite values are an error) and prints its grid,
// type, spacing, boxes, value statistics and histogram.
#include <cctype>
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
    std::string lower = p;
    for (char &c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    const bool raw = lower.size() >= 4 && lower.compare(lower.size() - 4, 4, ".raw") == 0;
    if (raw) {
        if (options.dims.size() != 3 || options.type.empty())
            throw_input_error(p, "a .raw file has no header: give its grid and value type, e.g. --dims 128,128,256 "
                                 "--type int16 (and --endian, --header-bytes if needed)");
        spec.raw_dims = glm::ivec3(options.dims[0], options.dims[1], options.dims[2]);
        spec.raw_type = options.type;
        spec.raw_endian = options.endian;
        spec.raw_header_bytes = options.header_bytes;
    } else if (!options.dims.empty() || !options.type.empty()) {
        throw_input_error(options.dims.empty() ? "--type" : "--dims",
                          "applies only to .raw files; \"{}\" holds its own grid and type", p);
    }
    const Volume volume = load_volume(spec);
    std::fputs(format_volume_info(volume).c_str(), stdout);
    return 0;
}

}  // namespace dvr::cli
