#include "software/render_software.h"

#include "core/error.h"
#include "software/project.h"
#include "software/shear_warp_warp.h"
#include "software/splatting.h"

namespace dvr {

Frame render_software(const RenderSpec &spec, const Volume &volume, CompositeObserver *observer, int threads) {
    ProjectOptions options;
    options.observer = observer;
    options.threads = threads;
    switch (spec.algorithm.preset) {
        case Preset::shear_warp:
            if (spec.algorithm.intermediate_image) {
                if (observer)
                    throw_input_error(spec.source_file + ": algorithm.intermediate_image",
                                      "the data-level metrics are collected on the ideal shear-warp; "
                                      "set intermediate_image to false to collect them");
                return render_shear_warp_intermediate(spec, volume);
            }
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

}  // namespace dvr
