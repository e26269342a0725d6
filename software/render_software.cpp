#include "software/render_software.h"

#include <tbb/task_arena.h>

#include "core/backend_capabilities.h"
#include "core/error.h"
#include "software/project.h"
#include "software/shear_warp_warp.h"
#include "software/splatting.h"

namespace dvr {

Frame render_software(const RenderSpec &spec, const Volume &volume, CompositeObserver *observer, int threads) {
    ProjectOptions options;
    options.observer = observer;
    options.threads = threads;
    {
        // What the software base renders (core/backend_capabilities.h; the message names the spec file and
        // key), whatever backend the spec names: verify renders GL specs here too.
        RenderSpec as_software = spec;
        as_software.backend.name = BackendName::software;
        check_capabilities(as_software, volume);
    }
    switch (spec.algorithm.preset) {
        case Preset::shear_warp:
            if (spec.algorithm.intermediate_image) return render_shear_warp_intermediate(spec, volume);
            return project_volume_scan_conversion(spec, volume, options);
        case Preset::raycast:
        case Preset::raycast_cellface:
        case Preset::volume_texture:
        case Preset::reference:
            return project_volume_scan_conversion(spec, volume, options);
        case Preset::coherent_projection:
            return project_polygon_scan_conversion(spec, volume, options);
        case Preset::splatting:
            return render_splatting(spec, volume, options);
    }
    throw_input_error(spec.source_file + ": algorithm.preset", "\"{}\" is not available in the software backend",
                      to_string(spec.algorithm.preset));
}

int software_threads_used(int threads) {
    return threads > 0 ? threads : tbb::this_task_arena::max_concurrency();
}

}  // namespace dvr
