// Images of any format OpenImageIO reads (other renderers' PNG, EXR, TIFF, ...) as float RGBA.
// OpenImageIO is loaded on the first read (the dvr_oiio_reader module, io/oiio_reader.cpp), so a
// program that never reads a foreign image does not load it: Debian's build pulls in about 260 shared
// libraries and 0.4 s of start-up.
#pragma once

#include <string>

#include "core/image.h"

namespace dvr {

// Values as stored (no colour-space conversion), 8- and 16-bit integers scaled to [0, 1], alpha
// associated as OpenImageIO delivers it; grey becomes r = g = b, a missing alpha is 1. InputError
// naming the file when it cannot be read or the reader module cannot be loaded.
Image read_foreign_image(const std::string &path);

}  // namespace dvr
