// Colormaps for metric layers: viridis for magnitudes, a diverging blue-white-red for signed
// differences. NaN ("not defined", e.g. threshold not reached) is drawn black, as in the paper.
#pragma once

#include <glm/glm.hpp>
#include <string>
#include <vector>

#include "core/image.h"

namespace dvr {

enum class Colormap { viridis, diverging };
const char *to_string(Colormap map);

// The colour at t in [0, 1] (clamped): viridis interpolates its 256 entries linearly; diverging
// goes from blue (t = 0) through white (t = 0.5) to red (t = 1), linearly in sRGB.
glm::vec3 colormap_color(double t, Colormap map);

// 8-bit RGB, 3 bytes per pixel, row 0 at the top. Value v maps to t = (v - lo) / (hi - lo),
// clamped (infinities clamp too); NaN is black. When hi == lo every defined pixel gets t = 0.5.
std::vector<unsigned char> colormap_rgb(const Layer &layer, double lo, double hi, Colormap map);

// The range to draw a layer with: [min, max] over its defined pixels ((0, 1) with none); for the
// diverging map, symmetric about 0: [-m, m] with m = max |v| (1 when all are 0).
struct ValueRange {
    double lo = 0.0;
    double hi = 1.0;
};
ValueRange display_range(const Layer &layer, Colormap map);

// A range that shows what most pixels hold: for the diverging map [-m, m] with m the `quantile` of
// |v| over the defined pixels (the largest |v| when that quantile is 0, 1 when all are 0); for
// viridis [the (1 - quantile), the quantile] of v. Values beyond it are drawn at its ends, so the
// page states the extremes beside the colour bar (LayerExtremes).
ValueRange robust_display_range(const Layer &layer, Colormap map, double quantile = 0.99);

// The smallest and largest defined values and how many defined pixels lie outside `range`.
struct LayerExtremes {
    double minimum = 0.0;
    double maximum = 0.0;
    std::size_t below = 0, above = 0, defined = 0;
};
LayerExtremes layer_extremes(const Layer &layer, ValueRange range);

// A self-contained SVG colour bar (horizontal gradient, ticks at lo, the middle and hi, the label
// above). The label is escaped for XML.
std::string colorbar_svg(double lo, double hi, Colormap map, const std::string &label);

}  // namespace dvr
