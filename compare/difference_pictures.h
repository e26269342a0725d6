// Pictures of a difference scaled to what it shows: |A - B| magnified so that the 99th percentile
// of the differing pixels is white (a fixed x10 leaves differences of 1e-4 black), and the differing
// pixels drawn over the polygon edges they lie beside (verify's boundary analysis).
#pragma once

#include <glm/glm.hpp>

#include "core/image.h"

namespace dvr {

struct ScaledDifference {
    Image picture;              // |A - B| * scale per colour channel, clamped to [0, 1], alpha 1
    double scale = 1.0;         // the magnification used
    double shown_max = 0.0;     // the quantile drawn white: 1 / scale (0 when the images are equal)
    double largest = 0.0;       // the largest |A - B| over the channels
    glm::ivec2 largest_at{0};   // where (the first, in row order)
    long long differing = 0;    // pixels with any channel differing
};

// The largest |A - B| over r, g, b, a per pixel; its `quantile` over the differing pixels maps to 1.
// Equal images: a black picture, scale 1. Both images of one size (the caller checks).
ScaledDifference scaled_difference(const Image &a, const Image &b, double quantile = 0.99);

// Black; pixels within half a pixel of a polygon edge (`edge_distance`, pixels) dark grey; every
// differing pixel from dark red (small) to yellow (at or above `shown_max`), so where the differences
// lie against the edges is visible whatever their size.
Image differences_over_edges(const Image &a, const Image &b, const Layer &edge_distance, double shown_max);

}  // namespace dvr
