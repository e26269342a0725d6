// OpenEXR files, written and read through the OpenEXR library: float32 RGBA images and one-channel
// metric layers, ZIP compression (lossless: values, NaN and Inf included, read back bit for bit).
// Writes go through a temporary (io/written_file.h); errors are InputError naming the file.
#pragma once

#include <string>

#include "core/image.h"

namespace dvr {

// Channels R, G, B, A, associated (premultiplied) alpha as EXR requires, row 0 at the top.
void write_exr(const std::string &path, const Image &image);

// One float32 channel named layer.name.
void write_layer_exr(const std::string &path, const Layer &layer);

// Reads an RGBA EXR (channels R, G, B, A, float or half); values as stored.
Image read_exr(const std::string &path);

// Reads a one-channel EXR written by write_layer_exr; the layer's name is the channel's name.
Layer read_layer_exr(const std::string &path);

}  // namespace dvr
