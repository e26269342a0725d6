// PNG for viewing, written through libpng: 8-bit RGB, row 0 at the top. In memory (for the images
// embedded in HTML pages) or as a file, written whole or not at all (io/written_file.h).
#pragma once

#include <string>
#include <vector>

#include "core/image.h"

namespace dvr {

// The image composited over black (its premultiplied RGB as it is): byte = round(255 * clamp(c, 0, 1)),
// NaN as 0, no transfer curve. Alpha is dropped.
std::vector<unsigned char> rgb8_from_image(const Image &image);

// rgb holds width*height*3 bytes, row 0 at the top. InputError when the size does not match.
std::vector<unsigned char> encode_png_rgb8(int width, int height, const std::vector<unsigned char> &rgb);

// The file of rgb8_from_image(image).
void write_png(const std::string &path, const Image &image);

// 8-bit RGB (rgb.size() == 3 * width * height, row 0 at the top), e.g. a colormapped metric.
void write_rgb8_png(const std::string &path, int width, int height, const std::vector<unsigned char> &rgb);

}  // namespace dvr
