// `dvrcompare probe` end to end: a pixel probe's files, its additive contributions summing to the
// rendered pixel, the --channel option, and bad input (status 2, nothing written).
#include "apps/command_runner.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <iterator>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

namespace {

namespace fs = std::filesystem;

class ProbeCommand : public ::testing::Test {
  protected:
    void SetUp() override {
        dir_ = fs::path(DVR_BINARY_DIR) / "probe_command_test" /
               ::testing::UnitTest::GetInstance()->current_test_info()->name();
        fs::remove_all(dir_);
        fs::create_directories(dir_);
        std::ofstream(dir_ / "spec.json") << R"({
          "volume": { "generator": "marschner_lobb", "size": [12, 12, 12] },
          "transfer_function": { "points": [[0, 0.9, 0.2, 0.1, 0.0], [1, 0.2, 0.4, 1.0, 0.5]] },
          "view": { "eye": [30, 20, 40], "target": [5.5, 5.5, 5.5], "width": 24, "height": 24 },
          "algorithm": { "preset": "raycast_cellface" }
        })";
    }
    fs::path dir_;
};

TEST_F(ProbeCommand, PixelProbeWithChannel) {
    auto r = dvr::test::run_dvrcompare("probe '" + (dir_ / "spec.json").string() + "' --pixel 12,12 --channel r -o '" +
                                       (dir_ / "out").string() + "'");
    ASSERT_EQ(r.status, 0) << r.output;
    for (const char *name : {"probe.json", "probe.csv", "probe_absolute.svg", "probe_additive.png"})
        EXPECT_TRUE(fs::exists(dir_ / "out" / name)) << name;
    std::ifstream in(dir_ / "out" / "probe.json");
    nlohmann::json probe = nlohmann::json::parse(in);
    const auto &cells = probe["pixel_probe"]["cells"];
    ASSERT_GT(cells.size(), 2u);
    // Additive contributions sum to the rendered pixel: float32 compositing over ~20 cells, 1e-5.
    for (int c = 0; c < 4; ++c) {
        double sum = 0.0;
        for (const auto &cell : cells) sum += cell["additive"][c].get<double>();
        EXPECT_NEAR(sum, probe["rendered_pixel"][c].get<double>(), 1e-5) << "channel " << c;
    }
}

std::string read_text(const fs::path &path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// One writer for both files: the probe command's probe.csv holds exactly the rows that render's
// probes.csv holds for the same pixel (the same spec with the pixel probe in its metrics).
TEST_F(ProbeCommand, ProbeCsvEqualsTheRendersProbesCsv) {
    std::ofstream(dir_ / "with_probe.json") << R"({ "base": "spec.json", "metrics": { "pixel_probe": [[12, 12]] } })";
    auto p = dvr::test::run_dvrcompare("probe '" + (dir_ / "spec.json").string() + "' --pixel 12,12 -o '" +
                                       (dir_ / "probe").string() + "'");
    ASSERT_EQ(p.status, 0) << p.output;
    auto r = dvr::test::run_dvrcompare("render '" + (dir_ / "with_probe.json").string() + "' -o '" +
                                       (dir_ / "render").string() + "'");
    ASSERT_EQ(r.status, 0) << r.output;
    const std::string from_probe = read_text(dir_ / "probe" / "probe.csv");
    EXPECT_EQ(from_probe.rfind("pixel_x,pixel_y,order,cell_i,cell_j,cell_k,t_front,t_back,steps,", 0), 0u) << from_probe;
    EXPECT_GT(std::count(from_probe.begin(), from_probe.end(), '\n'), 3);
    EXPECT_EQ(from_probe, read_text(dir_ / "render" / "probes.csv"));
}

// The view looks at a point far from the 12^3 volume: no ray meets it. Both probes say so on stderr
// and in probe.json, and still write their files.
TEST_F(ProbeCommand, ProbesThatLightNothingSaySo) {
    std::ofstream(dir_ / "away.json") << R"({ "base": "spec.json",
      "view": { "eye": [130, 120, 140], "target": [105.5, 105.5, 105.5] } })";
    const std::string spec = "'" + (dir_ / "away.json").string() + "'";
    auto pixel = dvr::test::run_dvrcompare("probe " + spec + " --pixel 12,12 -o '" + (dir_ / "pixel").string() + "'");
    ASSERT_EQ(pixel.status, 0) << pixel.output;
    const std::string pixel_warning =
        "pixel (12, 12) has no contributing cell (its ray misses the volume or sees only transparent cells)";
    EXPECT_NE(pixel.output.find("dvrcompare: warning: " + pixel_warning), std::string::npos) << pixel.output;
    EXPECT_EQ(nlohmann::json::parse(std::ifstream(dir_ / "pixel" / "probe.json"))["warning"], pixel_warning);
    EXPECT_TRUE(fs::exists(dir_ / "pixel" / "probe_additive_cells.png"));

    auto cell = dvr::test::run_dvrcompare("probe " + spec + " --cell 1,1,1 -o '" + (dir_ / "cell").string() + "'");
    ASSERT_EQ(cell.status, 0) << cell.output;
    const std::string cell_warning =
        "cell (1, 1, 1) lights no pixel of the image (it is transparent, hidden or outside the view)";
    EXPECT_NE(cell.output.find("dvrcompare: warning: " + cell_warning), std::string::npos) << cell.output;
    EXPECT_EQ(nlohmann::json::parse(std::ifstream(dir_ / "cell" / "probe.json"))["warning"], cell_warning);
    for (const char *name : {"data_probe_absolute.exr", "data_probe_absolute.png", "data_probe_additive.png"})
        EXPECT_TRUE(fs::exists(dir_ / "cell" / name)) << name;
}

TEST_F(ProbeCommand, BadChannelIsStatus2AndWritesNothing) {
    auto r = dvr::test::run_dvrcompare("probe '" + (dir_ / "spec.json").string() + "' --pixel 12,12 --channel q -o '" +
                                       (dir_ / "out").string() + "'");
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_NE(r.output.find("--channel"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(dir_ / "out"));
}

}  // namespace
