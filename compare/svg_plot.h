// Small self-contained SVG plots for the report: a histogram of a layer's defined values.
#pragma once

#include <string>

#include "core/image.h"

namespace dvr {

// Histogram of the non-NaN, finite values of `layer` in `bins` equal bins over [lo, hi] (values
// outside are counted in the end bins); bars scaled to the fullest bin. Label escaped for XML.
std::string histogram_svg(const Layer &layer, double lo, double hi, int bins, const std::string &label);

}  // namespace dvr
