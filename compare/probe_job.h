// A probe job: a spec rendered with one pixel probe or one cell probe added to whatever metrics it
// asks for, and the probe's typed result. The probe command and the Python module both run it.
#pragma once

#include <optional>
#include <string>

#include <glm/glm.hpp>

#include "compare/contribution_metrics.h"
#include "compare/render_job.h"
#include "core/spec.h"
#include "core/volume.h"

namespace dvr {

struct ProbeResult {
    RenderResult render;
    std::optional<PixelProbeResult> pixel;  // set for a pixel probe
    std::optional<CellProbeResult> cell;    // set for a cell probe
    int data_probe_index = -1;              // a cell probe's layers: data_probe<index>_absolute, _additive
    // Set when the probe shows little: a pixel no cell contributes to, or a cell probe that lights few
    // or no pixels (probably not where the user meant). The command prints it on stderr.
    std::string warning;
};

// Exactly one of pixel and cell; InputError naming --pixel or --cell and the spec (its source_file)
// when the pixel lies outside the image or the cell outside the grid.
ProbeResult run_probe(RenderSpec spec, const Volume &volume, std::optional<glm::ivec2> pixel,
                      std::optional<glm::ivec3> cell, int threads = 0);

}  // namespace dvr
