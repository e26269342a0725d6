// The dvr_oiio_reader module: the only translation unit that includes OpenImageIO. It includes no fmt
// (OpenImageIO bundles fmt under the same include guards, docs/dependencies.md).
#include "io/oiio_reader.h"

#include <OpenImageIO/imageio.h>

extern "C" bool dvr_oiio_read_stored(const char *path, DvrStoredImage *image, std::string *error) {
    // Ask for the values as stored: without this hint OpenImageIO premultiplies straight alpha itself.
    OIIO::ImageSpec config;
    config.attribute("oiio:UnassociatedAlpha", 1);
    auto in = OIIO::ImageInput::open(path, &config);
    if (!in) {
        *error = OIIO::geterror();
        return false;
    }
    const OIIO::ImageSpec &spec = in->spec();
    if (spec.depth > 1 || spec.deep) {
        *error = "a volume or deep image; expected a flat 2D image";
        return false;
    }
    image->width = spec.width;
    image->height = spec.height;
    image->channels = spec.nchannels;
    image->alpha_channel = spec.alpha_channel;
    image->unassociated_alpha = spec.get_int_attribute("oiio:UnassociatedAlpha", 0) != 0;
    image->format = in->format_name();
    image->stored_type = spec.format.c_str();
    image->channel_names.clear();
    for (const std::string &n : spec.channelnames) image->channel_names += (image->channel_names.empty() ? "" : ", ") + n;
    if (spec.nchannels < 1) {
        *error = "no channels";
        return false;
    }
    image->values.resize(static_cast<std::size_t>(spec.width) * spec.height * spec.nchannels);
    if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, image->values.data())) {
        *error = in->geterror();
        return false;
    }
    return true;
}
