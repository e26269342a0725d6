// The one entry point of the dvr_oiio_reader module (looked up by name after dlopen). Only
// io/foreign_image.cpp and io/oiio_reader.cpp include this.
#pragma once

#include <string>
#include <vector>

// Reads `path` as float RGBA (row 0 at the top). false with a message in `error` when it cannot.
extern "C" bool dvr_oiio_read_rgba(const char *path, int *width, int *height, std::vector<float> *rgba,
                                   std::string *error);
