// `dvrcompare compare SPEC IMAGE` and `dvrcompare match SPEC IMAGE` end to end: an image the base
// rendered is compared to its spec (identical) and matched to the setting it was rendered with; the
// conventions options; bad input (status 2, one line, nothing written).
#include "apps/command_runner.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

namespace {

namespace fs = std::filesystem;

using dvr::test::run_dvrcompare;

void write_file(const fs::path &path, const std::string &text) {
    std::ofstream out(path);
    out << text;
}

nlohmann::json read_json(const fs::path &path) {
    std::ifstream in(path);
    return nlohmann::json::parse(in);
}

std::string quoted(const fs::path &p) { return "'" + p.string() + "'"; }

class ForeignImageCommand : public ::testing::Test {
  protected:
    void SetUp() override {
        dir_ = fs::path(DVR_BINARY_DIR) / "foreign_image_command_test" /
               ::testing::UnitTest::GetInstance()->current_test_info()->name();
        fs::remove_all(dir_);
        fs::create_directories(dir_);
        // The paper's Fig. 3 volume at 40 x 30: the scene, and the same scene rendered with a setting
        // the matcher is not told.
        write_scene("scene.json", "{\"preset\": \"raycast\", \"step\": 0.05}");
        write_scene("hidden.json", "{\"preset\": \"coherent_projection\", \"polygonalization\": \"tri_diag_13\"}");
    }
    void TearDown() override { fs::remove_all(dir_); }
    // The Fig. 3 scene at 40 x 30 with the algorithm `algorithm` (a JSON object), as dir_/name.
    void write_scene(const std::string &name, const std::string &algorithm) const {
        const std::string base = std::string(DVR_SOURCE_DIR) + "/examples/specs/paper_fig3.json";
        write_file(dir_ / name, "{\"base\": \"" + base + "\", \"view\": {\"width\": 40, \"height\": 30}, "
                                "\"algorithm\": " + algorithm + "}");
    }
    // Renders dir_/hidden (a spec) into h/, matches its image against scene.json into m/, and
    // returns match.json; `output` gets the command's output.
    nlohmann::json match_rendering_of(const std::string &hidden, std::string &output) const {
        EXPECT_EQ(run_dvrcompare("render " + quoted(dir_ / hidden) + " -o " + quoted(dir_ / "h")).status, 0);
        const auto found = run_dvrcompare("match " + quoted(dir_ / "scene.json") + " " + quoted(dir_ / "h/image.exr") +
                                          " -o " + quoted(dir_ / "m"));
        output = found.output;
        EXPECT_EQ(found.status, 0) << found.output;
        return found.status == 0 ? read_json(dir_ / "m/match.json") : nlohmann::json();
    }
    fs::path dir_;
};

TEST_F(ForeignImageCommand, CompareSpecWithItsOwnImageIsIdentical) {
    ASSERT_EQ(run_dvrcompare("render " + quoted(dir_ / "scene.json") + " -o " + quoted(dir_ / "r")).status, 0);
    const auto same = run_dvrcompare("compare " + quoted(dir_ / "scene.json") + " " + quoted(dir_ / "r/image.exr") +
                                     " -o " + quoted(dir_ / "c"));
    EXPECT_EQ(same.status, 0) << same.output;
    const nlohmann::json report = read_json(dir_ / "c/report.json");
    EXPECT_EQ(report["b"]["foreign_image"]["conventions"]["alpha_applied"], "premultiplied");
    EXPECT_TRUE(fs::exists(dir_ / "c/report.html"));
    // image.png holds the colour over black in 8 bits without alpha: it needs --background, and then
    // differs from the float rendering by the rounding alone (at most half an 8-bit step).
    const auto no_alpha = run_dvrcompare("compare " + quoted(dir_ / "scene.json") + " " + quoted(dir_ / "r/image.png") +
                                         " -o " + quoted(dir_ / "p"));
    EXPECT_EQ(no_alpha.status, 2);
    EXPECT_NE(no_alpha.output.find("image.png: has no alpha channel"), std::string::npos) << no_alpha.output;
    EXPECT_FALSE(fs::exists(dir_ / "p"));
    const auto over_black = run_dvrcompare("compare " + quoted(dir_ / "scene.json") + " " +
                                           quoted(dir_ / "r/image.png") + " --background 0,0,0 -o " + quoted(dir_ / "p"));
    EXPECT_EQ(over_black.status, 1) << over_black.output;
    const nlohmann::json png = read_json(dir_ / "p/report.json");
    for (const char *c : {"r", "g", "b"})
        EXPECT_LE(png["image_metrics"]["channels"][c]["max_abs_difference"].get<double>(), 0.5 / 255 + 1e-7) << c;
    EXPECT_EQ(png["image_metrics"]["channels"]["a"]["max_abs_difference"].get<double>(), 0.0);  // both opaque
}

TEST_F(ForeignImageCommand, MatchRecoversTheHiddenPolygonalization) {
    std::string output;
    const nlohmann::json match = match_rendering_of("hidden.json", output);
    ASSERT_FALSE(match.is_null()) << output;
    const nlohmann::json &nearest = match["candidates"][0];
    EXPECT_EQ(nearest["label"], "coherent_projection, polygonalization tri_diag_13") << output;
    EXPECT_EQ(nearest["rmse"].get<double>(), 0.0);  // the same rendering, bit for bit
    EXPECT_GT(match["candidates"][1]["rmse"].get<double>(), 0.0);
    EXPECT_EQ(match["nearest_against_runner_up"]["layers"].size(), 3u);  // cells, eye and volume distance
    EXPECT_TRUE(fs::exists(dir_ / "m/report.html"));
    EXPECT_TRUE(fs::exists(dir_ / "m/nearest/render.json"));
}

// Ray casting under the midpoint rule (half a step after the entry) is one of the axes matched.
TEST_F(ForeignImageCommand, MatchRecoversTheMidpointRule) {
    write_scene("midpoint.json", "{\"preset\": \"raycast\", \"step\": 0.05, \"sampling_origin\": \"midpoint\"}");
    std::string output;
    const nlohmann::json match = match_rendering_of("midpoint.json", output);
    ASSERT_FALSE(match.is_null()) << output;
    const nlohmann::json &nearest = match["candidates"][0];
    // (paper_fig3.json interpolates colours, which the raycast preset does not by default.)
    EXPECT_EQ(nearest["label"], "raycast, color interpolation, sampling_origin midpoint") << output;
    EXPECT_EQ(nearest["rmse"].get<double>(), 0.0);  // the same rendering, bit for bit
    EXPECT_GT(match["candidates"][1]["rmse"].get<double>(), 0.0);
}

TEST_F(ForeignImageCommand, BadInput) {
    ASSERT_EQ(run_dvrcompare("render " + quoted(dir_ / "scene.json") + " -o " + quoted(dir_ / "r")).status, 0);
    auto expect_error = [&](const std::string &arguments, const std::string &part) {
        const auto r = run_dvrcompare(arguments);
        EXPECT_EQ(r.status, 2) << arguments << "\n" << r.output;
        EXPECT_NE(r.output.find(part), std::string::npos) << r.output;
        EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
        EXPECT_FALSE(fs::exists(dir_ / "out"));
    };
    const std::string spec = quoted(dir_ / "scene.json"), exr = quoted(dir_ / "r/image.exr");
    const std::string out = " -o " + quoted(dir_ / "out");
    expect_error("compare " + spec + " " + exr + " --alpha associated" + out,
                 "--alpha: \"associated\" is not one of file, premultiplied, straight");
    expect_error("compare " + spec + " " + exr + " --background 0,0" + out, "--background: \"0,0\": expected R,G,B");
    expect_error("compare " + spec + " " + spec + " --transfer srgb" + out, "apply to image files only");
    expect_error("compare " + spec + " " + quoted(dir_ / "absent.png") + out, "absent.png: file not found");
    write_file(dir_ / "small.json", "{\"base\": \"" + std::string(DVR_SOURCE_DIR) +
                                        "/examples/specs/paper_fig3.json\", \"view\": {\"width\": 20, \"height\": 30}}");
    expect_error("match " + quoted(dir_ / "small.json") + " " + exr + out, "the image is 40 x 30 but the view renders 20 x 30");
}

}  // namespace
