#include "compare/report.h"

#include <gtest/gtest.h>
#include <zlib.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "compare/base64.h"
#include "io/png_file.h"
#include "png_decoder.h"
#include "core/error.h"

namespace dvr {
namespace {

namespace fs = std::filesystem;

std::size_t count_of(const std::string &text, const std::string &what) {
    std::size_t n = 0;
    for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
    return n;
}

using test::DecodedPng;
using test::decode_png;

std::vector<unsigned char> base64_decode(const std::string &text) {
    auto value = [](char c) -> int {
        if (c >= 'A' && c <= 'Z') return c - 'A';
        if (c >= 'a' && c <= 'z') return c - 'a' + 26;
        if (c >= '0' && c <= '9') return c - '0' + 52;
        if (c == '+') return 62;
        if (c == '/') return 63;
        return -1;
    };
    std::vector<unsigned char> out;
    std::uint32_t buffer = 0;
    int bits = 0;
    for (char c : text) {
        if (c == '=') break;
        const int v = value(c);
        if (v < 0) {
            ADD_FAILURE() << "not base64: " << c;
            return out;
        }
        buffer = (buffer << 6) | static_cast<std::uint32_t>(v);
        bits += 6;
        if (bits >= 8) {
            bits -= 8;
            out.push_back(static_cast<unsigned char>((buffer >> bits) & 0xff));
        }
    }
    return out;
}

TEST(PngEncoder, OutputDecodesToTheSameBytes) {
    const int w = 5, h = 3;
    std::vector<unsigned char> rgb(w * h * 3);
    for (std::size_t i = 0; i < rgb.size(); ++i) rgb[i] = static_cast<unsigned char>((i * 37 + 11) % 256);
    const DecodedPng png = decode_png(encode_png_rgb8(w, h, rgb));
    EXPECT_EQ(png.width, 5);
    EXPECT_EQ(png.height, 3);
    EXPECT_EQ(png.bit_depth, 8);
    EXPECT_EQ(png.color_type, 2);  // RGB
    EXPECT_EQ(png.pixels, rgb);
}

TEST(PngEncoder, RejectsAWrongByteCount) {
    EXPECT_THROW(encode_png_rgb8(2, 2, std::vector<unsigned char>(11)), std::logic_error);
    EXPECT_THROW(encode_png_rgb8(0, 2, {}), std::logic_error);
}

TEST(PngEncoder, Base64MatchesRfc4648Vectors) {
    auto b64 = [](const std::string &s) {
        return base64_encode(std::vector<unsigned char>(s.begin(), s.end()));
    };
    EXPECT_EQ(b64(""), "");
    EXPECT_EQ(b64("f"), "Zg==");
    EXPECT_EQ(b64("fo"), "Zm8=");
    EXPECT_EQ(b64("foo"), "Zm9v");
    EXPECT_EQ(b64("foob"), "Zm9vYg==");
    EXPECT_EQ(b64("fooba"), "Zm9vYmE=");
    EXPECT_EQ(b64("foobar"), "Zm9vYmFy");
    const std::vector<unsigned char> all = {0x00, 0xff, 0xfe, 0x80, 0x7f};
    EXPECT_EQ(base64_decode(base64_encode(all)), all);
}

TEST(PngEncoder, ImageToRgb8IsOverBlackClampedAndRounded) {
    Image img(2, 1);
    img.at(0, 0) = glm::vec4(0.5f, 1.5f, -0.2f, 0.5f);
    img.at(1, 0) = glm::vec4(1.0f / 255.0f, 0.0f, std::numeric_limits<float>::quiet_NaN(), 1.0f);
    const std::vector<unsigned char> rgb = rgb8_from_image(img);
    const std::vector<unsigned char> expected = {128, 255, 0, 1, 0, 0};  // 127.5 rounds up
    EXPECT_EQ(rgb, expected);
}

// Two small frames: a gradient and a shifted copy, one shared layer with NaN ("not reached")
// pixels, and one layer in each frame only.
struct TwoFrames {
    Frame a, b;
    TwoFrames() {
        a.image = Image(12, 8);
        b.image = Image(12, 8);
        Layer cells_a("threshold.cells", 12, 8), cells_b("threshold.cells", 12, 8);
        for (int y = 0; y < 8; ++y) {
            for (int x = 0; x < 12; ++x) {
                a.image.at(x, y) = glm::vec4(x / 12.0f, y / 8.0f, 0.25f, 0.8f);
                b.image.at(x, y) = glm::vec4(x / 12.0f + 0.01f, y / 8.0f, 0.2f, 0.8f);
                cells_a.at(x, y) =
                    x < 2 ? std::numeric_limits<float>::quiet_NaN() : static_cast<float>(x + y);
                cells_b.at(x, y) =
                    y < 1 ? std::numeric_limits<float>::quiet_NaN() : static_cast<float>(x + 2 * y);
            }
        }
        a.layers = {cells_a, Layer("only_a", 12, 8, 1.0f)};
        b.layers = {Layer("only_b", 12, 8, 2.0f), cells_b};
        a.stats.cells_visited = 77;
        b.stats.cells_visited = 88;
    }
};

TEST(Report, CompareFramesMatchesLayersByName) {
    const TwoFrames f;
    const FrameComparison c = compare_frames(f.a, f.b);
    ASSERT_EQ(c.layers.size(), 1u);
    EXPECT_EQ(c.layers[0].name, "threshold.cells");
    EXPECT_EQ(c.layers_only_in_a, std::vector<std::string>{"only_a"});
    EXPECT_EQ(c.layers_only_in_b, std::vector<std::string>{"only_b"});
    // A undefined in columns 0-1 (16 pixels), B in row 0 (12 pixels), both in 2 of those.
    EXPECT_EQ(c.layers[0].difference.count_neither, 2);
    EXPECT_EQ(c.layers[0].difference.count_only_a, 10);
    EXPECT_EQ(c.layers[0].difference.count_only_b, 14);
    EXPECT_EQ(c.layers[0].difference.count_both, 96 - 26);
    // A - B = -y wherever both are defined: rows 1..7, 10 columns each.
    EXPECT_DOUBLE_EQ(c.layers[0].difference.statistics.average, -4.0);
    EXPECT_EQ(c.layers[0].difference.statistics.minimum, -7.0);
    EXPECT_EQ(c.layers[0].difference.statistics.maximum, -1.0);
    EXPECT_TRUE(c.layers[0].correlation.defined());
}

TEST(Report, JsonGathersSpecsStatsMetricsAndLayers) {
    const TwoFrames f;
    const ReportSide a{"raycast", nlohmann::json{{"algorithm", {{"preset", "raycast"}}}}, &f.a};
    const ReportSide b{"coherent", nlohmann::json{{"algorithm", {{"preset", "coherent_projection"}}}}, &f.b};
    const FrameComparison c = compare_frames(f.a, f.b);
    const nlohmann::json j = make_report_json(a, b, c);
    EXPECT_EQ(j["a"]["name"], "raycast");
    EXPECT_EQ(j["b"]["resolved_spec"]["algorithm"]["preset"], "coherent_projection");
    EXPECT_EQ(j["a"]["render_stats"]["cells_visited"], 77);
    EXPECT_EQ(j["b"]["render_stats"]["cells_visited"], 88);
    EXPECT_DOUBLE_EQ(j["image_metrics"]["channels"]["r"]["mse"].get<double>(),
                     c.image_metrics.channels[0].mse);
    EXPECT_TRUE(j["image_metrics"]["channels"]["a"]["psnr_infinite"].get<bool>());
    EXPECT_EQ(j["layers"][0]["name"], "threshold.cells");
    EXPECT_EQ(j["layers"][0]["difference"]["count_only_a"], 10);
    EXPECT_EQ(j["layers_only_in_a"][0], "only_a");
    EXPECT_EQ(j["layers_only_in_b"][0], "only_b");
    // It parses back from its own text: no NaN or infinity tokens.
    EXPECT_EQ(nlohmann::json::parse(j.dump()), j);
}

TEST(Report, HtmlIsOneSelfContainedDocumentWithEveryImageAsPng) {
    const TwoFrames f;
    const ReportSide a{"ray <cast>", nlohmann::json{{"note", "a&b"}}, &f.a};
    const ReportSide b{"coherent", nullptr, &f.b};
    const std::string html = make_report_html(a, b, compare_frames(f.a, f.b));
    EXPECT_EQ(html.rfind("<!DOCTYPE html>\n<html", 0), 0u);
    EXPECT_EQ(html.substr(html.size() - 8), "</html>\n");
    EXPECT_EQ(count_of(html, "<html"), 1u);
    EXPECT_EQ(count_of(html, "<head>"), 1u);
    EXPECT_EQ(count_of(html, "<body>"), 1u);
    EXPECT_EQ(count_of(html, "</body>"), 1u);
    EXPECT_EQ(count_of(html, "<svg"), count_of(html, "</svg>"));
    EXPECT_EQ(count_of(html, "<table"), count_of(html, "</table>"));
    EXPECT_EQ(count_of(html, "<figure>"), count_of(html, "</figure>"));
    EXPECT_EQ(count_of(html, "<tr>"), count_of(html, "</tr>"));
    // Nothing outside the page is referenced.
    EXPECT_EQ(html.find("src=\"http"), std::string::npos);
    EXPECT_EQ(html.find("href="), std::string::npos);
    // Names and spec text are escaped.
    EXPECT_EQ(html.find("<cast>"), std::string::npos);
    EXPECT_NE(html.find("ray &lt;cast&gt;"), std::string::npos);
    EXPECT_NE(html.find("a&amp;b"), std::string::npos);

    // A, B, |A-B|x10, signed difference, and for the shared layer A, B and A - B.
    const std::string marker = "data:image/png;base64,";
    EXPECT_EQ(count_of(html, marker), 7u);
    std::size_t at = 0, seen = 0;
    while ((at = html.find(marker, at)) != std::string::npos) {
        at += marker.size();
        const std::string payload = html.substr(at, html.find('"', at) - at);
        const DecodedPng png = decode_png(base64_decode(payload));
        EXPECT_EQ(png.width, 12);
        EXPECT_EQ(png.height, 8);
        if (seen == 0) {
            // The first is image A: pixel (6, 4) = (0.5, 0.5, 0.25) over black.
            const std::size_t p = (4 * 12 + 6) * 3;
            EXPECT_EQ(png.pixels[p], 128);
            EXPECT_EQ(png.pixels[p + 1], 128);
            EXPECT_EQ(png.pixels[p + 2], 64);
        }
        ++seen;
    }
    EXPECT_EQ(seen, 7u);
}

TEST(Report, FilesAreWrittenWholeAndNoTemporaryStays) {
    const TwoFrames f;
    const ReportSide a{"A", nullptr, &f.a};
    const ReportSide b{"B", nullptr, &f.b};
    const FrameComparison c = compare_frames(f.a, f.b);
    const fs::path dir = fs::path(DVR_BINARY_DIR) / "report_test_output";
    fs::remove_all(dir);
    fs::create_directories(dir);
    write_report_html((dir / "report.html").string(), a, b, c);
    write_report_json((dir / "report.json").string(), make_report_json(a, b, c));
    std::vector<std::string> names;
    for (const auto &entry : fs::directory_iterator(dir)) names.push_back(entry.path().filename().string());
    std::sort(names.begin(), names.end());
    EXPECT_EQ(names, (std::vector<std::string>{"report.html", "report.json"}));
    std::ifstream in(dir / "report.html", std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    EXPECT_EQ(text.str(), make_report_html(a, b, c));
    std::ifstream json_in(dir / "report.json");
    EXPECT_EQ(nlohmann::json::parse(json_in), make_report_json(a, b, c));
    fs::remove_all(dir);
}

TEST(Report, UnwritablePathIsAnInputErrorNamingThePath) {
    const std::string path = (fs::path(DVR_BINARY_DIR) / "no_such_folder_for_reports" / "r.html").string();
    try {
        write_text_file_atomic(path, "x");
        FAIL() << "expected InputError";
    } catch (const InputError &e) {
        EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
    EXPECT_FALSE(fs::exists(path));
}

TEST(Report, MismatchedImageSizesAreAnInputError) {
    Frame a, b;
    a.image = Image(4, 4);
    b.image = Image(4, 5);
    EXPECT_THROW(compare_frames(a, b), InputError);
    const ReportSide side{"x", nullptr, nullptr};
    EXPECT_THROW(make_report_json(side, side, FrameComparison{}), InputError);
}

}  // namespace
}  // namespace dvr
