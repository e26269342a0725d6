// Image files: OpenEXR for the float images and metric layers (lossless), PNG for viewing. This is
// the only part of core that uses OpenImageIO. Every write goes to a temporary file in the target's
// directory, renamed into place when complete; errors are InputError naming the file.
#pragma once

#include <string>
#include <vector>

#include "core/image.h"

namespace dvr {

// Float32 RGBA, associated (premultiplied) alpha as EXR requires, row 0 at the top, ZIP compression
// (lossless: values, NaN included, read back bit for bit).
void write_exr(const std::string &path, const Image &image);

// 8-bit RGB of the premultiplied colour, i.e. the image composited over black:
// byte = round(255 * clamp(c, 0, 1)), NaN written as 0. Alpha is dropped.
void write_png(const std::string &path, const Image &image);

// One float32 channel named layer.name (NaN preserved), ZIP compression.
void write_layer_exr(const std::string &path, const Layer &layer);

// 8-bit RGB (rgb.size() == 3 * width * height, row 0 at the top), e.g. a colormapped metric.
void write_rgb8_png(const std::string &path, int width, int height, const std::vector<unsigned char> &rgb);

// Reads an RGBA EXR written by write_exr (any 4-channel float or half file); values as stored.
Image read_exr(const std::string &path);

// Reads a one-channel EXR written by write_layer_exr; the layer's name is the channel's name.
Layer read_layer_exr(const std::string &path);

}  // namespace dvr
