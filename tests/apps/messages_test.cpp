// The natural mistakes get one line that names the file, key, option or value and what was expected,
// exit status 2 and no output: a misspelt command, an image or a volume given as a spec, two images of
// different sizes, a probe pixel outside the image or not written X,Y, a .raw volume without its grid,
// a preset that contradicts its base's data model, and options that do not apply (--failpercent
// without --fail, --channel with --cell, a negative thread count). Also: --help lists defaults, exit
// statuses and output files; render.json records the threads used; no empty layers/ is written.
#include "apps/command_runner.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

namespace {

namespace fs = std::filesystem;

std::string quoted(const fs::path &p) { return "'" + p.string() + "'"; }

class Messages : public ::testing::Test {
  protected:
    void SetUp() override {
        dir_ = fs::path(DVR_BINARY_DIR) / "messages_test" / ::testing::UnitTest::GetInstance()->current_test_info()->name();
        fs::remove_all(dir_);
        fs::create_directories(dir_);
        spec_ = write("spec.json", spec_text(16, 16));
    }
    static std::string spec_text(int width, int height) {
        return R"({"volume": {"generator": "ramp", "size": [4, 4, 4]},
          "transfer_function": {"points": [[0, 1, 1, 1, 0.2], [1, 1, 0.5, 0.2, 0.6]]},
          "view": {"width": )" + std::to_string(width) + R"(, "height": )" + std::to_string(height) + R"(,
                   "eye": [1.5, 1.5, -10], "target": [1.5, 1.5, 1.5]}})";
    }
    fs::path write(const std::string &name, const std::string &text) {
        std::ofstream(dir_ / name, std::ios::binary) << text;
        return dir_ / name;
    }
    // Runs dvrcompare; expects status 2, one line naming every part, and no output directory.
    void expect_refused(const std::string &arguments, const std::vector<std::string> &parts) {
        auto r = dvr::test::run_dvrcompare(arguments);
        EXPECT_EQ(r.status, 2) << r.output;
        std::string line = r.output;
        while (!line.empty() && line.back() == '\n') line.pop_back();
        EXPECT_EQ(line.find('\n'), std::string::npos) << "more than one line: " << r.output;
        for (const std::string &p : parts) EXPECT_NE(r.output.find(p), std::string::npos) << p << " not in: " << r.output;
        EXPECT_FALSE(fs::exists(dir_ / "out"));
    }
    std::string out() const { return quoted(dir_ / "out"); }
    fs::path dir_, spec_;
};

TEST_F(Messages, MisspeltCommandSuggestsTheClosest) {
    expect_refused("rendr " + quoted(spec_) + " -o " + out(), {"\"rendr\"", "did you mean render?"});
    expect_refused("frobnicate", {"\"frobnicate\" is not a command", "render", "compare"});
}

TEST_F(Messages, PngGivenAsASpec) {
    const fs::path png = write("image.png", std::string("\x89PNG\r\n\x1a\n\0\0\0\rIHDR", 16));
    expect_refused("render " + quoted(png) + " -o " + out(), {"image.png", "not a JSON spec", "PNG image"});
}

TEST_F(Messages, NrrdGivenAsASpec) {
    const fs::path nrrd = write("volume.nrrd", "NRRD0004\ntype: float\ndimension: 3\n");
    expect_refused("render " + quoted(nrrd) + " -o " + out(), {"volume.nrrd", "not a JSON spec", "NRRD volume"});
}

TEST_F(Messages, CompareOfDifferentSizesNamesBothFilesAndSizes) {
    const fs::path small = write("small.json", spec_text(8, 8));
    expect_refused("compare " + quoted(spec_) + " " + quoted(small) + " -o " + out(),
                   {"small.json", "8x8", "spec.json", "16x16"});
}

TEST_F(Messages, ProbePixelOutsideTheImageBlamesTheOption) {
    expect_refused("probe " + quoted(spec_) + " --pixel 300,12 -o " + out(), {"--pixel", "300,12", "16 x 16", "0..15"});
    auto r = dvr::test::run_dvrcompare("probe " + quoted(spec_) + " --pixel 300,12 -o " + out());
    EXPECT_EQ(r.output.find("metrics.pixel_probe"), std::string::npos) << r.output;
}

TEST_F(Messages, ProbePixelNotWrittenXY) {
    expect_refused("probe " + quoted(spec_) + " --pixel 128x128 -o " + out(), {"--pixel", "\"128x128\"", "X,Y"});
    expect_refused("probe " + quoted(spec_) + " --cell 1,2 -o " + out(), {"--cell", "I,J,K"});
}

TEST_F(Messages, ProbeCellOutsideTheGrid) {
    expect_refused("probe " + quoted(spec_) + " --cell 3,0,0 -o " + out(), {"--cell", "3,0,0", "0..2"});
}

TEST_F(Messages, InfoOfARawFileAsksForItsGrid) {
    write("grid.raw", std::string(64, '\1'));
    expect_refused("info " + quoted(dir_ / "grid.raw"), {"grid.raw", "--dims", "--type"});
    auto r = dvr::test::run_dvrcompare("info " + quoted(dir_ / "grid.raw") + " --dims 4,4,4 --type uint8");
    EXPECT_EQ(r.status, 0) << r.output;
    EXPECT_NE(r.output.find("4"), std::string::npos) << r.output;
}

TEST_F(Messages, PresetContradictingTheBaseSaysHowToOverride) {
    write("base.json", R"({"volume": {"generator": "ramp", "size": [4, 4, 4], "data_model": "cell"},
          "transfer_function": {"points": [[0, 1, 1, 1, 0.2]]},
          "view": {"width": 8, "height": 8, "eye": [1.5, 1.5, -10], "target": [1.5, 1.5, 1.5]}})");
    const fs::path derived = write("derived.json", R"({"base": "base.json", "algorithm": {"preset": "splatting"}})");
    expect_refused("render " + quoted(derived) + " -o " + out(),
                   {"base.json: volume.data_model", "splatting", "\"data_model\": null", "derived.json"});
}

TEST_F(Messages, OptionsThatDoNotApply) {
    expect_refused("compare " + quoted(spec_) + " " + quoted(spec_) + " --failpercent 5 -o " + out(),
                   {"--failpercent", "--fail"});
    expect_refused("probe " + quoted(spec_) + " --cell 1,1,1 --channel r -o " + out(), {"--channel", "--cell"});
    expect_refused("render " + quoted(spec_) + " -j -1 -o " + out(), {"-1"});
    expect_refused("probe " + quoted(spec_) + " --pixel 1,1 -j -2 -o " + out(), {"-2"});
}

TEST_F(Messages, HelpListsDefaultsExitStatusesAndFiles) {
    auto compare = dvr::test::run_dvrcompare("compare --help");
    EXPECT_EQ(compare.status, 0);
    for (const char *part : {"Exit status", "report.html", "difference.png", "--failpercent", "=0"})
        EXPECT_NE(compare.output.find(part), std::string::npos) << part << " not in: " << compare.output;
    auto verify = dvr::test::run_dvrcompare("verify --help");
    for (const char *part : {"Exit status", "verify.json", "gl.png"})
        EXPECT_NE(verify.output.find(part), std::string::npos) << part << " not in: " << verify.output;
    auto render = dvr::test::run_dvrcompare("render --help");
    for (const char *part : {"spec.resolved.json", "render.json", "Exit status", "all cores"})
        EXPECT_NE(render.output.find(part), std::string::npos) << part << " not in: " << render.output;
    auto probe = dvr::test::run_dvrcompare("probe --help");
    for (const char *part : {"probe.json", "r, g, b or a", "=a"})
        EXPECT_NE(probe.output.find(part), std::string::npos) << part << " not in: " << probe.output;
}

TEST_F(Messages, RenderRecordsThreadsUsedAndWritesNoEmptyLayers) {
    auto r = dvr::test::run_dvrcompare("render " + quoted(spec_) + " -j 2 -o " + out());
    ASSERT_EQ(r.status, 0) << r.output;
    std::ifstream in(dir_ / "out" / "render.json");
    EXPECT_EQ(nlohmann::json::parse(in)["threads"], 2);
    EXPECT_FALSE(fs::exists(dir_ / "out" / "layers"));
    fs::remove_all(dir_ / "out");
    r = dvr::test::run_dvrcompare("render " + quoted(spec_) + " -j 0 -o " + out());
    ASSERT_EQ(r.status, 0) << r.output;
    std::ifstream in0(dir_ / "out" / "render.json");
    EXPECT_GE(nlohmann::json::parse(in0)["threads"].get<int>(), 1);  // all cores: what ran, not 0
}

}  // namespace
