#include "compare/probe_job.h"

#include <fmt/format.h>

#include "core/error.h"

namespace dvr {

ProbeResult run_probe(RenderSpec spec, const Volume &volume, std::optional<glm::ivec2> pixel,
                      std::optional<glm::ivec3> cell, int threads) {
    if (pixel.has_value() == cell.has_value()) throw_input_error("probe", "give exactly one of a pixel and a cell");
    const std::string name = spec.source_file.empty() ? std::string("the spec") : spec.source_file;
    if (pixel && (pixel->x < 0 || pixel->y < 0 || pixel->x >= spec.view.width || pixel->y >= spec.view.height))
        throw_input_error("--pixel", "{},{} is outside the image of {} ({} x {}): x in 0..{}, y in 0..{}", pixel->x,
                          pixel->y, name, spec.view.width, spec.view.height, spec.view.width - 1,
                          spec.view.height - 1);
    if (cell) {
        const bool voxels = spec.volume.data_model == DataModel::voxel;
        const glm::ivec3 last = voxels ? volume.dims - 1 : volume.dims - 2;
        if (glm::any(glm::lessThan(*cell, glm::ivec3(0))) || glm::any(glm::greaterThan(*cell, last)))
            throw_input_error("--cell", "{},{},{} is outside the {} of {}'s volume: i in 0..{}, j in 0..{}, k in 0..{}",
                              cell->x, cell->y, cell->z, voxels ? "voxels" : "cells", name, last.x, last.y, last.z);
    }
    // The probe is added to whatever the spec already asks for; its results are the last entries.
    const std::size_t pixel_index = spec.metrics.pixel_probe.size();
    const std::size_t cell_index = spec.metrics.cell_probe.size();
    ProbeResult result;
    result.data_probe_index = cell ? static_cast<int>(spec.metrics.data_probe.size()) : -1;
    if (pixel) {
        spec.metrics.pixel_probe.push_back(*pixel);
    } else {
        spec.metrics.cell_probe.push_back(*cell);
        spec.metrics.data_probe.push_back(*cell);
    }
    result.render = render_spec(std::move(spec), volume, threads);
    const nlohmann::json &probes = result.render.frame.probes;
    if (pixel) {
        result.pixel = PixelProbeResult::from_json(probes.at("pixel_probe").at(pixel_index));
        result.warning = probes.at("pixel_probe").at(pixel_index).value("warning", "");
    } else {
        result.cell = CellProbeResult::from_json(probes.at("cell_probe").at(cell_index));
        result.warning = probes.at("cell_probe").at(cell_index).value("warning", "");
    }
    return result;
}

}  // namespace dvr
