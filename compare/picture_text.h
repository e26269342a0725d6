// Text, colour bars and bands for the 8-bit RGB pictures the tool writes as PNG (row 0 at the top,
// 3 bytes per pixel), so that a PNG carries its title and its numbers as its SVG does. One font: 8 x 16
// pixel cells with an advance of 8 pixels (compare/picture_font_data.h).
#pragma once

#include <glm/glm.hpp>

#include <string>
#include <string_view>
#include <vector>

#include "compare/colormap.h"

namespace dvr {

struct RgbPicture {
    int width = 0, height = 0;
    std::vector<unsigned char> rgb;  // width * height * 3

    RgbPicture(int w, int h, const glm::vec3 &background);
    void fill_rectangle(int x, int y, int w, int h, const glm::vec3 &colour);  // clipped to the picture
    // Pastes `source` (width * height * 3 bytes) at (x, y), each pixel drawn as a `zoom` x `zoom` block.
    void paste(const std::vector<unsigned char> &source, int width, int height, int x, int y, int zoom = 1);
};

enum class TextAnchor { start, middle, end };

// The width in pixels of `text` (UTF-8; code points the font lacks count as '?').
int text_width(std::string_view text);
inline constexpr int kTextLineHeight = 16;

// Draws `text` with its baseline at y, starting at, centred on or ending at x; each pixel blends the
// colour over the picture by the glyph's coverage. Clipped to the picture.
void draw_text(RgbPicture &picture, int x, int baseline, std::string_view text, const glm::vec3 &colour,
               TextAnchor anchor = TextAnchor::start);

// `text` cut at spaces into lines of at most `width` pixels (a word longer than a line stands alone).
std::vector<std::string> wrap_text(std::string_view text, int width);

// A horizontal colour bar of `map` from lo (left) to hi (right) at (x, y), w x h, outlined, with tick
// marks and numbers at lo, the middle and hi below it (lo alone when hi == lo) and `label` above it: 16 + h + 20 pixels tall
// in all, from y - 16 to y + h + 20.
void draw_colour_bar(RgbPicture &picture, int x, int y, int w, int h, double lo, double hi, Colormap map,
                     const std::string &label);

// A number as the colour bars print it: 4 significant digits, no trailing zeros ("0.0123", "1.5e-05").
std::string tick_number(double value);

}  // namespace dvr
