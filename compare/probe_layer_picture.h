// The picture of a data probe (one cell's contribution on every pixel) as a PNG holds it: the layer
// through a colormap, enlarged when small, framed by a title, a warning when the cell lights few or no
// pixels, a colour bar with its numbers and the viewing direction. The EXR beside it holds the values.
#pragma once

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

#include "compare/colormap.h"
#include "core/image.h"
#include "core/view.h"

namespace dvr {

struct ProbeLayerText {
    std::string title;     // "data probe of cell (11, 21, 23): additive alpha"
    std::string quantity;  // the colour bar's label: "additive alpha"
    std::string warning;   // drawn in red under the title when not empty
};

struct ProbeLayerPicture {
    int width = 0, height = 0;
    int zoom = 1;           // each layer pixel is drawn as zoom x zoom
    int image_x = 0, image_y = 0;  // where the layer's pixel (0, 0) starts
    std::vector<unsigned char> rgb;  // width * height * 3, row 0 at the top
};

// The layer's values map to [lo, hi] through `map`, NaN (the cell does not contribute) black. The
// caption names the view: the viewing direction, from eye to target, points into the page, the view's
// up vector up.
ProbeLayerPicture probe_layer_picture(const Layer &layer, double lo, double hi, Colormap map, const View &view,
                                      const ProbeLayerText &text);

// The text of a data probe's layer, by its name (data_probe<N>_<absolute|additive>[_<r|g|b|a>], see
// compare/contribution_metrics.h) and the frame's probes (its cell and warning); none for other layers.
std::optional<ProbeLayerText> data_probe_layer_text(const std::string &layer_name, const nlohmann::json &probes);

// The viewing direction in words, for captions: "viewing direction (0, 0, 1) into the page (eye (x, y, z),
// target (x, y, z)), up (0, 1, 0) up".
std::string viewing_direction_text(const View &view);

}  // namespace dvr
