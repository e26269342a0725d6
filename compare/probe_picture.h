// The pixel probe's picture (the paper's Fig. 5 d/e): the cells contributing to one probed pixel seen
// from the side, each filled by its contribution through viridis, inside the volume's outline, with
// the pixel's ray and the viewing direction drawn as an arrow. As SVG and as 8-bit RGB pixels for a
// PNG, the same drawing with the same text: a title, the colour bar with its numbers, the arrow's
// label, the scale, and a note in the plot when no cell contributes.
#pragma once

#include <glm/glm.hpp>
#include <string>
#include <vector>

#include "compare/contribution_metrics.h"
#include "core/view.h"
#include "core/volume.h"

namespace dvr {

// Where cells lie in the world: cell (i, j, k) is the box cell_lower + (i, j, k) * cell_size, size
// cell_size (the cell model: cell_lower = origin; the voxel model: origin - spacing / 2).
struct ProbeGeometry {
    View view;  // finalized
    Box box;    // the volume's box for the data model
    glm::dvec3 cell_lower{0.0};
    glm::dvec3 cell_size{1.0};
};
ProbeGeometry probe_geometry(const View &view, const Volume &volume, DataModel model);

enum class ContributionKind { absolute, additive };
const char *to_string(ContributionKind kind);

struct ProbePictureOptions {
    ContributionKind kind = ContributionKind::additive;
    int channel = 3;  // 0 r, 1 g, 2 b, 3 a
    int width = 720;  // canvas, pixels (SVG user units and PNG pixels alike)
    int height = 420;
    // Frame the whole volume (as the paper does), or zoom onto the contributing cells.
    bool frame_cells = false;
};

// The side view looks along -r (the view's right vector), from the +r side: the viewing direction d
// runs left to right and the view's up vector u points up; equal scales on both axes. Cells are drawn
// far to near from that side viewer, over the ray, and enlarged to 4 canvas pixels where they would
// be smaller (a large volume seen whole); the colour scale runs from 0 to the largest contribution of the
// channel over the probe's cells.
std::string probe_picture_svg(const PixelProbeResult &probe, const ProbeGeometry &geometry,
                              const ProbePictureOptions &options);
// width * height * 3 bytes, row 0 at the top.
std::vector<unsigned char> probe_picture_rgb(const PixelProbeResult &probe, const ProbeGeometry &geometry,
                                             const ProbePictureOptions &options);

}  // namespace dvr
