// Image: float RGBA, premultiplied (associated) over a transparent background, row 0 at the top.
// Layer: one named float channel of the same size (a metric map); NaN marks "not defined".
#pragma once

#include <glm/glm.hpp>

#include <string>
#include <vector>

namespace dvr {

struct Image {
    int width = 0;
    int height = 0;
    std::vector<glm::vec4> pixels;  // width * height, row-major from the top row

    Image() = default;
    Image(int w, int h) : width(w), height(h), pixels(static_cast<std::size_t>(w) * h, glm::vec4(0.0f)) {}
    glm::vec4 &at(int x, int y) { return pixels[static_cast<std::size_t>(y) * width + x]; }
    const glm::vec4 &at(int x, int y) const { return pixels[static_cast<std::size_t>(y) * width + x]; }
};

struct Layer {
    std::string name;
    int width = 0;
    int height = 0;
    std::vector<float> values;  // width * height, row-major from the top row

    Layer() = default;
    Layer(std::string n, int w, int h, float fill = 0.0f)
        : name(std::move(n)), width(w), height(h), values(static_cast<std::size_t>(w) * h, fill) {}
    float &at(int x, int y) { return values[static_cast<std::size_t>(y) * width + x]; }
    float at(int x, int y) const { return values[static_cast<std::size_t>(y) * width + x]; }
};

}  // namespace dvr
