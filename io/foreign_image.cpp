#include "io/foreign_image.h"

#include <dlfcn.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <mutex>
#include <system_error>
#include <vector>

#include "core/error.h"
#include "io/oiio_reader.h"

namespace dvr {

namespace fs = std::filesystem;

namespace {

using ReadStored = decltype(&dvr_oiio_read_stored);

// The module beside the running program, else where the build put it.
ReadStored load_reader(std::string &failure) {
    std::vector<std::string> candidates;
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    if (!ec) candidates.push_back((exe.parent_path() / DVR_OIIO_READER_NAME).string());
    candidates.push_back(DVR_OIIO_READER_PATH);
    for (const std::string &candidate : candidates) {
        if (!fs::exists(candidate, ec)) continue;
        void *module = dlopen(candidate.c_str(), RTLD_NOW | RTLD_LOCAL);
        if (!module) {
            failure = dlerror();
            return nullptr;
        }
        if (void *symbol = dlsym(module, "dvr_oiio_read_stored")) return reinterpret_cast<ReadStored>(symbol);
        failure = candidate + " has no dvr_oiio_read_stored";
        return nullptr;
    }
    failure = std::string("the image reader module ") + DVR_OIIO_READER_NAME + " is not beside the program nor at " +
              DVR_OIIO_READER_PATH;
    return nullptr;
}

DvrStoredImage read_stored(const std::string &path) {
    static std::once_flag once;
    static ReadStored read = nullptr;
    static std::string failure;
    std::call_once(once, [] { read = load_reader(failure); });
    if (!read) throw_input_error(path, "cannot read images of other formats: {}", failure);
    DvrStoredImage image;
    std::string error;
    if (!read(path.c_str(), &image, &error))
        throw_input_error(path, "cannot read the image: {}", error.empty() ? "unknown error" : error);
    return image;
}

}  // namespace

const char *to_string(AlphaConvention a) {
    switch (a) {
        case AlphaConvention::file:
            return "file";
        case AlphaConvention::premultiplied:
            return "premultiplied";
        case AlphaConvention::straight:
            return "straight";
    }
    return "?";
}
const char *to_string(TransferCurve t) { return t == TransferCurve::srgb ? "srgb" : "linear"; }
const char *to_string(RowOrder r) { return r == RowOrder::bottom ? "bottom" : "top"; }

nlohmann::json ForeignImageConventions::to_json() const {
    nlohmann::json j = {{"alpha", to_string(alpha)}, {"transfer", to_string(transfer)},
                        {"row_order", to_string(row_order)}};
    j["background"] = background ? nlohmann::json{background->x, background->y, background->z} : nlohmann::json();
    return j;
}

AlphaConvention parse_alpha_convention(const std::string &text, const std::string &option) {
    for (AlphaConvention a : {AlphaConvention::file, AlphaConvention::premultiplied, AlphaConvention::straight})
        if (text == to_string(a)) return a;
    throw_input_error(option, "\"{}\" is not one of file, premultiplied, straight", text);
}

TransferCurve parse_transfer_curve(const std::string &text, const std::string &option) {
    if (text == "linear") return TransferCurve::linear;
    if (text == "srgb") return TransferCurve::srgb;
    throw_input_error(option, "\"{}\" is not one of linear, srgb", text);
}

RowOrder parse_row_order(const std::string &text, const std::string &option) {
    if (text == "top") return RowOrder::top;
    if (text == "bottom") return RowOrder::bottom;
    throw_input_error(option, "\"{}\" is not one of top, bottom", text);
}

glm::dvec3 parse_background(const std::string &text, const std::string &option) {
    std::vector<double> values;
    std::stringstream in(text);
    std::string item;
    while (std::getline(in, item, ',')) {
        std::size_t used = 0;
        double v = 0.0;
        try {
            v = std::stod(item, &used);
        } catch (const std::exception &) {
            used = 0;
        }
        if (used == 0 || used != item.size() || !std::isfinite(v))
            throw_input_error(option, "\"{}\": expected R,G,B, three numbers in [0, 1]", text);
        values.push_back(v);
    }
    if (values.size() != 3) throw_input_error(option, "\"{}\": expected R,G,B, three numbers in [0, 1]", text);
    for (double v : values)
        if (v < 0.0 || v > 1.0) throw_input_error(option, "\"{}\": expected R,G,B, three numbers in [0, 1]", text);
    return {values[0], values[1], values[2]};
}

namespace {

// The sRGB curve (IEC 61966-2-1), stored value -> linear intensity.
float srgb_to_linear(float v) {
    return v <= 0.04045f ? v / 12.92f : std::pow((v + 0.055f) / 1.055f, 2.4f);
}

}  // namespace

ForeignImage read_foreign_image(const std::string &path, const ForeignImageConventions &conventions) {
    std::error_code ec;
    if (!fs::exists(path, ec)) throw_input_error(path, "file not found");
    if (!fs::is_regular_file(path, ec)) throw_input_error(path, "not a regular file");
    DvrStoredImage stored = read_stored(path);
    const int width = stored.width, height = stored.height, channels = stored.channels;
    const std::string &names = stored.channel_names;
    if (width <= 0 || height <= 0) throw_input_error(path, "empty image ({} x {})", width, height);
    if (channels < 1 || channels > 4)
        throw_input_error(path, "{} channels ({}); expected grey, grey + alpha, RGB or RGBA", channels, names);
    const int alpha_channel =
        stored.alpha_channel >= 0 ? stored.alpha_channel : (channels == 2 || channels == 4 ? channels - 1 : -1);
    const bool has_alpha = alpha_channel >= 0;
    if (!has_alpha && !conventions.background)
        throw_input_error(path,
                          "has no alpha channel ({} channels: {}); give the background colour it was composited "
                          "over (--background R,G,B)",
                          channels, names);
    const std::vector<float> &data = stored.values;
    const bool file_straight = stored.unassociated_alpha;
    const std::string &format = stored.format;
    const std::string &stored_type = stored.stored_type;

    bool straight = false;
    switch (conventions.alpha) {
        case AlphaConvention::file:
            straight = file_straight;
            break;
        case AlphaConvention::straight:
            straight = true;
            break;
        case AlphaConvention::premultiplied:
            straight = false;
            break;
    }
    ForeignImage result;
    result.image = Image(width, height);
    std::vector<int> colour_channels;
    for (int c = 0; c < channels; ++c)
        if (c != alpha_channel) colour_channels.push_back(c);
    for (int y = 0; y < height; ++y) {
        const int row = conventions.row_order == RowOrder::bottom ? height - 1 - y : y;
        for (int x = 0; x < width; ++x) {
            const float *p = data.data() + (static_cast<std::size_t>(row) * width + x) * channels;
            glm::vec4 rgba;
            for (int c = 0; c < 3; ++c) {
                // Grey fills r, g and b.
                float v = p[colour_channels[std::min<std::size_t>(c, colour_channels.size() - 1)]];
                if (conventions.transfer == TransferCurve::srgb) v = srgb_to_linear(v);
                rgba[c] = v;
            }
            if (conventions.background) {
                rgba.a = 1.0f;  // a composite over an opaque colour
            } else {
                rgba.a = p[alpha_channel];
                if (straight) rgba = glm::vec4(glm::vec3(rgba) * rgba.a, rgba.a);
            }
            result.image.at(x, y) = rgba;
        }
    }
    nlohmann::json conventions_json = conventions.to_json();
    conventions_json["alpha_applied"] =
        conventions.background ? "none (composited over the background)" : (straight ? "straight" : "premultiplied");
    result.description = {{"file", fs::absolute(path).string()},
                          {"format", format},
                          {"width", width},
                          {"height", height},
                          {"channels", names},
                          {"stored_type", stored_type},
                          {"file_declares_straight_alpha", file_straight},
                          {"conventions", conventions_json}};
    return result;
}

Image read_foreign_image(const std::string &path) {
    std::error_code ec;
    if (!fs::exists(path, ec)) throw_input_error(path, "file not found");
    const DvrStoredImage stored = read_stored(path);
    const int channels = stored.channels;
    if (channels < 1 || channels > 4)
        throw_input_error(path, "cannot read the image: {} channels; expected grey, RGB or RGBA", channels);
    const int alpha_channel =
        stored.alpha_channel >= 0 ? stored.alpha_channel : (channels == 2 || channels == 4 ? channels - 1 : -1);
    std::vector<int> colour;
    for (int c = 0; c < channels; ++c)
        if (c != alpha_channel) colour.push_back(c);
    Image image(stored.width, stored.height);
    for (std::size_t n = 0; n < image.pixels.size(); ++n) {
        const float *p = stored.values.data() + n * static_cast<std::size_t>(channels);
        glm::vec4 rgba(1.0f);
        for (int c = 0; c < 3; ++c) rgba[c] = p[colour[std::min<std::size_t>(c, colour.size() - 1)]];
        if (alpha_channel >= 0) rgba.a = p[alpha_channel];
        if (stored.unassociated_alpha && alpha_channel >= 0) rgba = glm::vec4(glm::vec3(rgba) * rgba.a, rgba.a);
        image.pixels[n] = rgba;
    }
    return image;
}

Image composite_over(const Image &image, const glm::dvec3 &background) {
    Image out(image.width, image.height);
    const glm::vec3 bg(background);
    for (std::size_t n = 0; n < image.pixels.size(); ++n) {
        const glm::vec4 &c = image.pixels[n];
        out.pixels[n] = glm::vec4(glm::vec3(c) + (1.0f - c.a) * bg, 1.0f);
    }
    return out;
}

}  // namespace dvr
