// Small text helpers for the SVG and HTML writers: XML/HTML escaping and a stable 64-bit hash
// (FNV-1a) for element ids that must be unique within one page.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace dvr {

// Escapes &, <, >, " and ' for use in XML/HTML text and attribute values.
inline std::string xml_escape(std::string_view text) {
    std::string out;
    out.reserve(text.size());
    for (char c : text) {
        switch (c) {
            case '&':
                out += "&amp;";
                break;
            case '<':
                out += "&lt;";
                break;
            case '>':
                out += "&gt;";
                break;
            case '"':
                out += "&quot;";
                break;
            case '\'':
                out += "&#39;";
                break;
            default:
                out += c;
        }
    }
    return out;
}

inline std::uint64_t fnv1a_hash(std::string_view text) {
    std::uint64_t h = 14695981039346656037ull;
    for (unsigned char c : text) {
        h ^= c;
        h *= 1099511628211ull;
    }
    return h;
}

}  // namespace dvr
