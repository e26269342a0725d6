// The one entry point of the dvr_oiio_reader module (looked up by name after dlopen). Only
// io/foreign_image.cpp and io/oiio_reader.cpp include this.
#pragma once

#include <string>
#include <vector>

// An image file's pixels as stored (float, 8- and 16-bit integers scaled to [0, 1], no colour-space
// conversion, alpha not multiplied in) and what the file says about them.
struct DvrStoredImage {
    int width = 0;
    int height = 0;
    int channels = 0;
    int alpha_channel = -1;           // -1: none
    bool unassociated_alpha = false;  // the format declares straight alpha (PNG, TGA, some TIFF)
    std::string format;               // OpenImageIO's format name, e.g. "png"
    std::string stored_type;          // e.g. "uint8", "half"
    std::string channel_names;        // "R, G, B, A"
    std::vector<float> values;        // width * height * channels, row 0 first as stored
};

// Reads `path`. false with a message in `error` when it cannot (not a flat 2D image included).
extern "C" bool dvr_oiio_read_stored(const char *path, DvrStoredImage *image, std::string *error);
