// Volume statistics for `dvrcompare info` and for reports: grid, type, spacing, origin, boxes, value
// range, mean, standard deviation, zero count and a 16-bin histogram.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "core/volume.h"

namespace dvr {

// Keys: source, dims, points, cells, source_type, spacing, origin, box_cell, box_voxel ({lower, upper}),
// min, max, mean, std (population), zeros, histogram ({edges: 17 values, counts: 16}). The histogram's
// bins split [min, max] evenly: v goes to bin floor(16 (v - min) / (max - min)), max into the last
// one (all into bin 0 when min == max).
// Sums are in double, in batches, so the mean of millions of points keeps its digits.
nlohmann::json volume_info(const Volume &volume);

// The same as aligned text lines, the histogram with a bar per bin.
std::string format_volume_info(const Volume &volume);

}  // namespace dvr
