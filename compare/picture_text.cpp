#include "compare/picture_text.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "compare/picture_font_data.h"

namespace dvr {

namespace {

unsigned char to_byte(float v) { return static_cast<unsigned char>(std::lround(255.0f * std::clamp(v, 0.0f, 1.0f))); }

// The next code point of UTF-8 text at `i` (advanced past it); a malformed byte reads as '?'.
char32_t next_code_point(std::string_view text, std::size_t &i) {
    const unsigned char c = static_cast<unsigned char>(text[i++]);
    if (c < 0x80) return c;
    int extra = (c & 0xE0) == 0xC0 ? 1 : (c & 0xF0) == 0xE0 ? 2 : (c & 0xF8) == 0xF0 ? 3 : -1;
    if (extra < 0) return U'?';
    char32_t cp = c & (0x3F >> extra);
    for (int k = 0; k < extra; ++k) {
        if (i >= text.size() || (static_cast<unsigned char>(text[i]) & 0xC0) != 0x80) return U'?';
        cp = (cp << 6) | (static_cast<unsigned char>(text[i++]) & 0x3F);
    }
    return cp;
}

// The glyph of a code point; '?' for those the font lacks.
int glyph_index(char32_t cp) {
    if (cp >= 32 && cp < 127) return static_cast<int>(cp - 32);
    for (std::size_t k = 0; k < std::size(picture_font::kExtraCodePoints); ++k)
        if (picture_font::kExtraCodePoints[k] == cp) return 95 + static_cast<int>(k);
    return '?' - 32;
}

std::vector<int> glyphs_of(std::string_view text) {
    std::vector<int> glyphs;
    for (std::size_t i = 0; i < text.size();) glyphs.push_back(glyph_index(next_code_point(text, i)));
    return glyphs;
}

}  // namespace

RgbPicture::RgbPicture(int w, int h, const glm::vec3 &background)
    : width(w), height(h), rgb(static_cast<std::size_t>(w) * h * 3) {
    fill_rectangle(0, 0, w, h, background);
}

void RgbPicture::fill_rectangle(int x, int y, int w, int h, const glm::vec3 &colour) {
    const unsigned char c[3] = {to_byte(colour.x), to_byte(colour.y), to_byte(colour.z)};
    for (int py = std::max(0, y); py < std::min(height, y + h); ++py)
        for (int px = std::max(0, x); px < std::min(width, x + w); ++px)
            std::copy(c, c + 3, &rgb[(static_cast<std::size_t>(py) * width + px) * 3]);
}

void RgbPicture::paste(const std::vector<unsigned char> &source, int w, int h, int x, int y, int zoom) {
    for (int py = std::max(0, y); py < std::min(height, y + h * zoom); ++py)
        for (int px = std::max(0, x); px < std::min(width, x + w * zoom); ++px) {
            const std::size_t from = (static_cast<std::size_t>((py - y) / zoom) * w + (px - x) / zoom) * 3;
            std::copy(&source[from], &source[from] + 3, &rgb[(static_cast<std::size_t>(py) * width + px) * 3]);
        }
}

int text_width(std::string_view text) {
    return static_cast<int>(glyphs_of(text).size()) * picture_font::kCellWidth;
}

void draw_text(RgbPicture &picture, int x, int baseline, std::string_view text, const glm::vec3 &colour,
               TextAnchor anchor) {
    const std::vector<int> glyphs = glyphs_of(text);
    const int width = static_cast<int>(glyphs.size()) * picture_font::kCellWidth;
    int left = anchor == TextAnchor::start ? x : anchor == TextAnchor::middle ? x - width / 2 : x - width;
    const int top = baseline - picture_font::kBaseline;
    for (int g : glyphs) {
        const std::uint8_t *cell = picture_font::kCoverage[g];
        for (int gy = 0; gy < picture_font::kCellHeight; ++gy)
            for (int gx = 0; gx < picture_font::kCellWidth; ++gx) {
                const int px = left + gx, py = top + gy;
                const int coverage = cell[gy * picture_font::kCellWidth + gx];
                if (coverage == 0 || px < 0 || py < 0 || px >= picture.width || py >= picture.height) continue;
                unsigned char *p = &picture.rgb[(static_cast<std::size_t>(py) * picture.width + px) * 3];
                const float a = coverage / 255.0f;
                for (int k = 0; k < 3; ++k) p[k] = to_byte((1.0f - a) * (p[k] / 255.0f) + a * colour[k]);
            }
        left += picture_font::kCellWidth;
    }
}

std::vector<std::string> wrap_text(std::string_view text, int width) {
    std::vector<std::string> lines;
    std::string line;
    std::size_t i = 0;
    while (i < text.size()) {
        const std::size_t space = text.find(' ', i);
        const std::string_view word = text.substr(i, space == std::string_view::npos ? std::string_view::npos : space - i);
        const std::string candidate = line.empty() ? std::string(word) : line + " " + std::string(word);
        if (!line.empty() && text_width(candidate) > width) {
            lines.push_back(line);
            line = std::string(word);
        } else {
            line = candidate;
        }
        if (space == std::string_view::npos) break;
        i = space + 1;
    }
    if (!line.empty()) lines.push_back(line);
    return lines;
}

std::string tick_number(double value) {
    if (value == 0.0) return "0";
    return fmt::format("{:.4g}", value);
}

void draw_colour_bar(RgbPicture &picture, int x, int y, int w, int h, double lo, double hi, Colormap map,
                     const std::string &label) {
    const glm::vec3 ink(0.2f);
    draw_text(picture, x, y - 5, label, ink);
    for (int k = 0; k < w; ++k) picture.fill_rectangle(x + k, y, 1, h, colormap_color((k + 0.5) / w, map));
    const glm::vec3 edge(0.27f);
    picture.fill_rectangle(x - 1, y - 1, w + 2, 1, edge);
    picture.fill_rectangle(x - 1, y + h, w + 2, 1, edge);
    picture.fill_rectangle(x - 1, y, 1, h, edge);
    picture.fill_rectangle(x + w, y, 1, h, edge);
    const double ticks[3] = {lo, 0.5 * (lo + hi), hi};
    const int at[3] = {x, x + w / 2, x + w - 1};
    const TextAnchor anchors[3] = {TextAnchor::start, TextAnchor::middle, TextAnchor::end};
    // One number when the range is a single value (nothing to scale: every tick would repeat it).
    for (int t = 0; t < (hi == lo ? 1 : 3); ++t) {
        picture.fill_rectangle(at[t], y + h + 1, 1, 4, edge);
        draw_text(picture, at[t], y + h + 17, tick_number(ticks[t]), ink, anchors[t]);
    }
}

}  // namespace dvr
