#include "compare/probe_layer_picture.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <limits>

#include "compare/picture_text.h"

namespace dvr {

namespace {

// 4 significant digits; rounding residues (|v| < 1e-12, and -0) print as 0.
std::string vector_text(const glm::dvec3 &v) {
    auto clean = [](double x) { return std::abs(x) < 1e-12 ? 0.0 : x; };
    return fmt::format("({:.4g}, {:.4g}, {:.4g})", clean(v.x), clean(v.y), clean(v.z));
}

constexpr int kMargin = 12;
constexpr int kBarWidth = 256, kBarHeight = 12;

}  // namespace

std::optional<ProbeLayerText> data_probe_layer_text(const std::string &layer_name, const nlohmann::json &probes) {
    const std::string prefix = "data_probe";
    if (layer_name.rfind(prefix, 0) != 0 || !probes.contains("data_probe")) return std::nullopt;
    std::size_t end = prefix.size();
    while (end < layer_name.size() && std::isdigit(static_cast<unsigned char>(layer_name[end]))) ++end;
    if (end == prefix.size() || end >= layer_name.size() || layer_name[end] != '_') return std::nullopt;
    const std::size_t index = std::stoul(layer_name.substr(prefix.size(), end - prefix.size()));
    const nlohmann::json &list = probes["data_probe"];
    if (index >= list.size()) return std::nullopt;
    const nlohmann::json &entry = list[index];
    std::string quantity = layer_name.substr(end + 1);  // "additive" or "additive_r"
    const std::size_t underscore = quantity.find('_');
    static const std::pair<char, const char *> kChannels[] = {{'r', "red"}, {'g', "green"}, {'b', "blue"}, {'a', "alpha"}};
    std::string channel = "alpha";
    if (underscore != std::string::npos) {
        for (const auto &[c, name] : kChannels)
            if (quantity.substr(underscore + 1) == std::string(1, c)) channel = name;
        quantity = quantity.substr(0, underscore);
    }
    ProbeLayerText text;
    const nlohmann::json &cell = entry["cell"];
    text.quantity = quantity + " " + channel;
    text.title = fmt::format("data probe {} of cell ({}, {}, {}): {} contribution on each pixel ({} pixels lit)",
                             index, cell[0].get<int>(), cell[1].get<int>(), cell[2].get<int>(), text.quantity,
                             entry.value("pixel_count", std::int64_t(0)));
    text.warning = entry.value("warning", std::string());
    return text;
}

std::string viewing_direction_text(const View &view) {
    return fmt::format("{} view; viewing direction {} into the page (eye {}, target {}); up {} up",
                       to_string(view.projection), vector_text(view.direction()), vector_text(view.eye),
                       vector_text(view.target), vector_text(view.upward()));
}

ProbeLayerPicture probe_layer_picture(const Layer &layer, double lo, double hi, Colormap map, const View &view,
                                      const ProbeLayerText &text) {
    ProbeLayerPicture p;
    // Small layers are enlarged (pixel blocks, no smoothing) so that a few lit pixels can be seen.
    const int longest = std::max(layer.width, layer.height);
    p.zoom = std::clamp(512 / std::max(longest, 1), 1, 8);
    const int image_w = layer.width * p.zoom, image_h = layer.height * p.zoom;
    p.width = std::max(image_w, 560) + 2 * kMargin;
    const int text_w = p.width - 2 * kMargin;
    const std::vector<std::string> title = wrap_text(text.title, text_w);
    const std::vector<std::string> warning =
        text.warning.empty() ? std::vector<std::string>{} : wrap_text("warning: " + text.warning, text_w);
    const std::vector<std::string> caption = wrap_text(viewing_direction_text(view), text_w);
    const int top = kMargin + kTextLineHeight * static_cast<int>(title.size() + warning.size()) + 6;
    const int bar_y = top + image_h + 10 + 16;  // below the image: the bar's label, then the bar
    const int caption_y = bar_y + kBarHeight + 20 + 14;
    p.height = caption_y + kTextLineHeight * static_cast<int>(caption.size()) + kMargin - 12;
    p.image_x = kMargin + (text_w - image_w) / 2;
    p.image_y = top;

    RgbPicture picture(p.width, p.height, glm::vec3(1.0f));
    const glm::vec3 ink(0.13f);
    int baseline = kMargin + 12;
    for (const std::string &line : title) draw_text(picture, kMargin, baseline, line, ink), baseline += kTextLineHeight;
    for (const std::string &line : warning)
        draw_text(picture, kMargin, baseline, line, glm::vec3(0.7f, 0.0f, 0.0f)), baseline += kTextLineHeight;
    picture.paste(colormap_rgb(layer, lo, hi, map), layer.width, layer.height, p.image_x, p.image_y, p.zoom);
    // A handful of lit pixels in a large image is easy to miss: a red frame marks where they are.
    glm::ivec2 lower(layer.width, layer.height), upper(-1);
    std::int64_t lit = 0;
    for (int y = 0; y < layer.height; ++y)
        for (int x = 0; x < layer.width; ++x)
            if (!std::isnan(layer.at(x, y))) {
                ++lit;
                lower = glm::min(lower, glm::ivec2(x, y));
                upper = glm::max(upper, glm::ivec2(x, y));
            }
    if (lit > 0 && lit * 1000 < std::int64_t(layer.width) * layer.height) {
        const int x0 = p.image_x + lower.x * p.zoom - 6, y0 = p.image_y + lower.y * p.zoom - 6;
        const int x1 = p.image_x + (upper.x + 1) * p.zoom + 6, y1 = p.image_y + (upper.y + 1) * p.zoom + 6;
        const glm::vec3 red(0.9f, 0.1f, 0.1f);
        picture.fill_rectangle(x0, y0, x1 - x0, 2, red);
        picture.fill_rectangle(x0, y1 - 2, x1 - x0, 2, red);
        picture.fill_rectangle(x0, y0, 2, y1 - y0, red);
        picture.fill_rectangle(x1 - 2, y0, 2, y1 - y0, red);
        // And an enlarged copy of that neighbourhood in the image's top right corner, so that the
        // values can be told apart.
        const glm::ivec2 size = upper - lower + 1 + 4;  // two pixels of room on each side
        const int inset_zoom = std::clamp(160 / std::max(size.x, size.y), 1, 16);
        if (inset_zoom > p.zoom) {
            Layer inset(layer.name, size.x, size.y, std::numeric_limits<float>::quiet_NaN());
            for (int y = 0; y < size.y; ++y)
                for (int x = 0; x < size.x; ++x) {
                    const glm::ivec2 at = lower - 2 + glm::ivec2(x, y);
                    if (at.x >= 0 && at.y >= 0 && at.x < layer.width && at.y < layer.height)
                        inset.at(x, y) = layer.at(at.x, at.y);
                }
            const int w = size.x * inset_zoom, h = size.y * inset_zoom;
            // Top right, or top left when the lit pixels lie under the top right corner.
            const bool right_free = (upper.x + 1) * p.zoom < image_w - w - 16 || lower.y * p.zoom > h + 16;
            const int ix = right_free ? p.image_x + image_w - w - 8 : p.image_x + 8, iy = p.image_y + 8;
            picture.fill_rectangle(ix - 2, iy - 2, w + 4, h + 4, red);
            picture.paste(colormap_rgb(inset, lo, hi, map), size.x, size.y, ix, iy, inset_zoom);
            draw_text(picture, ix + w, iy + h + 16, fmt::format("the lit pixels x{}", inset_zoom), red,
                      TextAnchor::end);
        }
    }
    draw_colour_bar(picture, kMargin, bar_y, kBarWidth, kBarHeight, lo, hi, map,
                    text.quantity + " (black: the cell does not contribute)");
    baseline = caption_y;
    for (const std::string &line : caption)
        draw_text(picture, kMargin, baseline, line, glm::vec3(0.33f)), baseline += kTextLineHeight;
    p.rgb = std::move(picture.rgb);
    return p;
}

}  // namespace dvr
