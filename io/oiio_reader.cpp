// The dvr_oiio_reader module: the only translation unit that includes OpenImageIO. It includes no fmt
// (OpenImageIO bundles fmt under the same include guards, docs/dependencies.md).
#include "io/oiio_reader.h"

#include <OpenImageIO/imageio.h>

extern "C" bool dvr_oiio_read_rgba(const char *path, int *width, int *height, std::vector<float> *rgba,
                                   std::string *error) {
    auto in = OIIO::ImageInput::open(path);
    if (!in) {
        *error = OIIO::geterror();
        return false;
    }
    const OIIO::ImageSpec &spec = in->spec();
    if (spec.depth > 1 || spec.deep) {
        *error = "a volume or deep image; expected a flat 2D image";
        return false;
    }
    const int channels = spec.nchannels;
    if (channels < 1 || channels > 4 || channels == 2) {
        *error = std::to_string(channels) + " channels; expected grey, RGB or RGBA";
        return false;
    }
    const std::size_t n = static_cast<std::size_t>(spec.width) * spec.height;
    std::vector<float> stored(n * channels);
    if (!in->read_image(0, 0, 0, channels, OIIO::TypeDesc::FLOAT, stored.data())) {
        *error = in->geterror();
        return false;
    }
    rgba->assign(n * 4, 1.0f);
    for (std::size_t p = 0; p < n; ++p) {
        const float *s = &stored[p * channels];
        float *d = &(*rgba)[p * 4];
        for (int c = 0; c < 3; ++c) d[c] = channels < 3 ? s[0] : s[c];
        if (channels == 4) d[3] = s[3];
    }
    *width = spec.width;
    *height = spec.height;
    return true;
}
