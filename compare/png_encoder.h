// PNG in memory, for images embedded in the HTML report (data:image/png;base64,...): 8-bit RGB,
// no filtering, one zlib stream (compress2), written with zlib's crc32. Plus base64 and the
// conversion of a premultiplied float image to displayable 8-bit RGB.
#pragma once

#include <string>
#include <vector>

#include "core/image.h"

namespace dvr {

// rgb holds width*height*3 bytes, row 0 at the top. InputError when the size does not match.
std::vector<unsigned char> encode_png_rgb8(int width, int height, const std::vector<unsigned char> &rgb);

// Standard base64 (RFC 4648, with '=' padding, no line breaks).
std::string base64_encode(const std::vector<unsigned char> &bytes);

// The image composited over black (premultiplied RGB as it is), clamped to [0, 1], scaled by 255
// and rounded; no transfer curve is applied.
std::vector<unsigned char> rgb8_from_image(const Image &image);

}  // namespace dvr
