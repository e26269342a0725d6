// Splatting in the base algorithm (docs/splatting.md): the voxel model, each voxel a
// truncated Gaussian kernel (software/splat_kernel.h) whose footprint is scan converted as the
// bounding box of its projection (software/scan_converter.h, the spec's fill rule) and composited
// per covered pixel with alpha = 1 - exp(-tau(f_v) F), C = rgb(f_v) alpha (software/compositor.h).
//
// Splat order (`splat_order: voxel`): by the depth of the voxel centre along d, dot(x_v - eye, d), for
// orthographic and perspective views alike (perspective: the view depth, not the distance from the
// eye, so voxels in one plane perpendicular to d tie as in the orthographic case). Depths closer
// than 1e-9 of the smallest spacing are ties (chained: a run of sorted depths whose neighbours are
// that close is one tie group), broken by index k, then j, then i.
// `splat_order: sheet` (Westover's sheet buffer): voxels grouped into the grid planes of the
// principal axis (largest |d| component in voxel units; ties x, y, z), sheets front to back along
// d; inside a sheet the splats add into a sheet buffer (optical depth tau F and emission rgb tau F
// per pixel) that is composited over the image once per sheet. See docs/splatting.md.
//
// The work is split into bands of rows like project.h: each band renders, in the global order, the
// splats whose footprint may overlap it, so each pixel sees the same operations for any number of
// threads or band height.
#pragma once

#include <cstdint>
#include <vector>

#include "core/frame.h"
#include "core/spec.h"
#include "core/view.h"
#include "core/volume.h"
#include "software/project.h"

namespace dvr {

// The order in which splatting composites the given voxels (linear indices, Volume::index), as
// described above. Any permutation of the input gives the same result.
std::vector<std::uint32_t> splat_order(const View &view, const Volume &volume, SplatOrder order,
                                       std::vector<std::uint32_t> voxels);

// The splatting preset in the software base. spec must be resolved against the volume.
// Stats: cells_visited = voxels splatted, cells_skipped = voxels of transfer-function opacity 0,
// fragments = (pixel, splat) pairs scan converted, steps = composites (one per splat whose kernel
// the pixel's ray meets; with sheets, one per sheet and pixel).
Frame render_splatting(const RenderSpec &spec, const Volume &volume, const ProjectOptions &options);

}  // namespace dvr
