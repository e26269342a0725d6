// A minimal PNG decoder for the tests, independent of libpng: 8-bit greyscale/RGB/RGBA, not
// interlaced, every filter type. Checks the signature, each chunk's CRC and the chunk order
// (IHDR first, IEND last), and inflates IDAT with zlib. ADD_FAILURE()s on anything unexpected.
#pragma once

#include <gtest/gtest.h>
#include <zlib.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

namespace dvr::test {

struct DecodedPng {
    int width = 0, height = 0, bit_depth = 0, color_type = 0, channels = 0;
    std::vector<unsigned char> pixels;  // row-major from the top, `channels` bytes per pixel
};

inline std::uint32_t png_be32(const unsigned char *p) {
    return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) | p[3];
}

inline DecodedPng decode_png(const std::vector<unsigned char> &file) {
    DecodedPng png;
    const unsigned char signature[8] = {137, 80, 78, 71, 13, 10, 26, 10};
    if (file.size() < 8 || std::memcmp(file.data(), signature, 8) != 0) {
        ADD_FAILURE() << "not a PNG";
        return png;
    }
    std::vector<unsigned char> idat;
    std::vector<std::string> order;
    int interlace = 0;
    std::size_t at = 8;
    for (; at + 12 <= file.size();) {
        const std::uint32_t length = png_be32(&file[at]);
        if (at + 12 + length > file.size()) break;
        const std::string type(file.begin() + at + 4, file.begin() + at + 8);
        const unsigned char *data = &file[at + 8];
        const uLong crc = crc32(crc32(0L, Z_NULL, 0), &file[at + 4], length + 4);
        EXPECT_EQ(png_be32(data + length), static_cast<std::uint32_t>(crc)) << "CRC of " << type;
        order.push_back(type);
        if (type == "IHDR") {
            png.width = static_cast<int>(png_be32(data));
            png.height = static_cast<int>(png_be32(data + 4));
            png.bit_depth = data[8];
            png.color_type = data[9];
            EXPECT_EQ(data[10], 0);  // deflate
            EXPECT_EQ(data[11], 0);  // filter method 0
            interlace = data[12];
        } else if (type == "IDAT") {
            idat.insert(idat.end(), data, data + length);
        }
        at += 12 + length;
    }
    EXPECT_EQ(at, file.size()) << "trailing bytes";
    if (order.empty() || order.front() != "IHDR" || order.back() != "IEND") {
        ADD_FAILURE() << "chunks not IHDR ... IEND";
        return png;
    }
    png.channels = png.color_type == 0 ? 1 : png.color_type == 2 ? 3 : png.color_type == 6 ? 4 : 0;
    if (png.bit_depth != 8 || interlace != 0 || png.channels == 0) {
        ADD_FAILURE() << "unsupported PNG: depth " << png.bit_depth << ", colour type " << png.color_type
                      << ", interlace " << interlace;
        return png;
    }
    const std::size_t row = static_cast<std::size_t>(png.width) * png.channels;
    std::vector<unsigned char> raw((row + 1) * png.height);
    uLongf raw_size = static_cast<uLongf>(raw.size());
    if (uncompress(raw.data(), &raw_size, idat.data(), static_cast<uLong>(idat.size())) != Z_OK ||
        raw_size != raw.size()) {
        ADD_FAILURE() << "IDAT does not inflate to " << raw.size() << " bytes";
        return png;
    }
    png.pixels.assign(row * png.height, 0);
    const std::size_t bpp = static_cast<std::size_t>(png.channels);
    for (int y = 0; y < png.height; ++y) {
        const unsigned char filter = raw[y * (row + 1)];
        const unsigned char *in = &raw[y * (row + 1) + 1];
        unsigned char *out = &png.pixels[y * row];
        const unsigned char *up = y > 0 ? &png.pixels[(y - 1) * row] : nullptr;
        for (std::size_t x = 0; x < row; ++x) {
            const int a = x >= bpp ? out[x - bpp] : 0;
            const int b = up ? up[x] : 0;
            const int c = (up && x >= bpp) ? up[x - bpp] : 0;
            int predictor = 0;
            switch (filter) {
                case 0: predictor = 0; break;
                case 1: predictor = a; break;
                case 2: predictor = b; break;
                case 3: predictor = (a + b) / 2; break;
                case 4: {
                    const int p = a + b - c, pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
                    predictor = (pa <= pb && pa <= pc) ? a : (pb <= pc ? b : c);
                    break;
                }
                default:
                    ADD_FAILURE() << "bad PNG filter " << int{filter} << " in row " << y;
                    return png;
            }
            out[x] = static_cast<unsigned char>(in[x] + predictor);
        }
    }
    return png;
}

}  // namespace dvr::test
