#include "io/exr_file.h"

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfOutputFile.h>

#include <exception>
#include <filesystem>
#include <optional>
#include <system_error>
#include <vector>

#include "core/error.h"
#include "io/written_file.h"

namespace dvr {

namespace {

struct Channel {
    std::string name;
    float *first;         // the channel's value of pixel (0, 0)
    std::size_t x_stride;  // bytes from one pixel to the next
};

void check_size(const std::string &path, int width, int height) {
    if (width <= 0 || height <= 0)
        throw_input_error(path, "cannot write an empty image ({} x {})", width, height);
}

// Writes float32 channels of a width x height image, row 0 at the top, through a temporary.
void write_channels(const std::string &path, int width, int height, const std::vector<Channel> &channels) {
    const std::string temporary = temporary_path(path);
    try {
        Imf::Header header(width, height);
        header.compression() = Imf::ZIP_COMPRESSION;
        Imf::FrameBuffer frame_buffer;
        for (const Channel &c : channels) {
            header.channels().insert(c.name, Imf::Channel(Imf::FLOAT));
            frame_buffer.insert(c.name, Imf::Slice(Imf::FLOAT, reinterpret_cast<char *>(c.first), c.x_stride,
                                                   c.x_stride * static_cast<std::size_t>(width)));
        }
        Imf::OutputFile file(temporary.c_str(), header);
        file.setFrameBuffer(frame_buffer);
        file.writePixels(height);
    } catch (const std::exception &e) {
        discard(temporary);
        throw_input_error(path, "cannot write EXR: {}", e.what());
    }
    publish(temporary, path);
}

void check_exists(const std::string &path) {
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) throw_input_error(path, "file not found");
}

std::vector<std::string> channel_names(const Imf::Header &header) {
    std::vector<std::string> names;
    for (auto c = header.channels().begin(); c != header.channels().end(); ++c) names.emplace_back(c.name());
    return names;
}

// Reads the named channels as float into width x height planes interleaved by `count`.
void read_channels(Imf::InputFile &file, const std::vector<std::string> &names, float *data) {
    const Imath::Box2i window = file.header().dataWindow();
    const std::size_t count = names.size();
    const std::size_t x_stride = sizeof(float) * count;
    const std::size_t width = static_cast<std::size_t>(window.max.x - window.min.x + 1);
    Imf::FrameBuffer frame_buffer;
    for (std::size_t c = 0; c < count; ++c)
        frame_buffer.insert(names[c],
                            Imf::Slice::Make(Imf::FLOAT, data + c, window, x_stride, x_stride * width));
    file.setFrameBuffer(frame_buffer);
    file.readPixels(window.min.y, window.max.y);
}

}  // namespace

void write_exr(const std::string &path, const Image &image) {
    check_size(path, image.width, image.height);
    float *first = const_cast<float *>(&image.pixels[0].x);
    const std::size_t stride = sizeof(image.pixels[0]);
    write_channels(path, image.width, image.height,
                   {{"R", first, stride}, {"G", first + 1, stride}, {"B", first + 2, stride},
                    {"A", first + 3, stride}});
}

void write_layer_exr(const std::string &path, const Layer &layer) {
    check_size(path, layer.width, layer.height);
    if (layer.name.empty()) throw_input_error(path, "a layer needs a name");
    write_channels(path, layer.width, layer.height,
                   {{layer.name, const_cast<float *>(layer.values.data()), sizeof(float)}});
}

Image read_exr(const std::string &path) {
    check_exists(path);
    try {
        Imf::InputFile file(path.c_str());
        const std::vector<std::string> names = channel_names(file.header());
        if (names.size() != 4)
            throw_input_error(path, "{} channel{}; an RGBA image has 4", names.size(), names.size() == 1 ? "" : "s");
        for (const char *rgba : {"R", "G", "B", "A"})
            if (!file.header().channels().findChannel(rgba))
                throw_input_error(path, "channels {}; an RGBA image has R, G, B and A", fmt::join(names, ", "));
        const Imath::Box2i window = file.header().dataWindow();
        Image image(window.max.x - window.min.x + 1, window.max.y - window.min.y + 1);
        read_channels(file, {"R", "G", "B", "A"}, &image.pixels[0].x);
        return image;
    } catch (const InputError &) {
        throw;
    } catch (const std::exception &e) {
        throw_input_error(path, "cannot read the image: {}", e.what());
    }
}

Layer read_layer_exr(const std::string &path) {
    check_exists(path);
    try {
        Imf::InputFile file(path.c_str());
        const std::vector<std::string> names = channel_names(file.header());
        if (names.size() != 1) throw_input_error(path, "{} channels; a layer has 1", names.size());
        const Imath::Box2i window = file.header().dataWindow();
        Layer layer(names[0], window.max.x - window.min.x + 1, window.max.y - window.min.y + 1);
        read_channels(file, names, layer.values.data());
        return layer;
    } catch (const InputError &) {
        throw;
    } catch (const std::exception &e) {
        throw_input_error(path, "cannot read the image: {}", e.what());
    }
}

}  // namespace dvr
