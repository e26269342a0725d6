// Base64 (RFC 4648) for the images embedded in HTML pages (data:image/png;base64,...); the PNG
// bytes come from io/png_file.h.
#pragma once

#include <string>
#include <vector>

namespace dvr {

// Standard base64 (RFC 4648, with '=' padding, no line breaks).
std::string base64_encode(const std::vector<unsigned char> &bytes);

}  // namespace dvr
