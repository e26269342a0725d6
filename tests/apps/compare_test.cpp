// `dvrcompare compare` end to end: two small specs rendered and compared, render directories read
// back, the exit status (identical 0, different 1, --fail/--failpercent), and bad input (status 2,
// one line on stderr, nothing written).
#include "apps/command_runner.h"

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

namespace {

namespace fs = std::filesystem;

using Result = dvr::test::CommandResult;
Result run(const std::string &arguments) { return dvr::test::run_dvrcompare(arguments); }

std::string quoted(const fs::path &p) { return "'" + p.string() + "'"; }

void write_file(const fs::path &path, const std::string &text) {
    std::ofstream out(path);
    out << text;
}

nlohmann::json read_json(const fs::path &path) {
    std::ifstream in(path);
    return nlohmann::json::parse(in);
}

void expect_contains(const std::string &text, const std::string &part) {
    EXPECT_NE(text.find(part), std::string::npos) << "missing \"" << part << "\" in\n" << text;
}

// The paper's Fig. 3 volume (two opaque corners in a 4^3 grid) at 40x30 pixels: a ray caster with
// regular samples and one sampling at cell faces, both with a threshold metric.
class CompareCommand : public ::testing::Test {
  protected:
    void SetUp() override {
        // One directory per test: ctest runs the tests of this fixture in parallel.
        dir_ = fs::path(DVR_BINARY_DIR) / "compare_command_test" /
               ::testing::UnitTest::GetInstance()->current_test_info()->name();
        fs::remove_all(dir_);
        fs::create_directories(dir_);
        const std::string base = std::string(DVR_SOURCE_DIR) + "/examples/specs/paper_fig3.json";
        const std::string common =
            "\"view\": {\"width\": 40, \"height\": 30}, \"metrics\": {\"threshold\": "
            "[{\"condition\": \"a >= 0.11\"}]}";
        write_file(dir_ / "regular.json", "{\"base\": \"" + base + "\", " + common +
                                              ", \"algorithm\": {\"preset\": \"raycast\", \"step\": 0.05}}");
        write_file(dir_ / "cellface.json", "{\"base\": \"" + base + "\", " + common +
                                               ", \"algorithm\": {\"preset\": \"raycast_cellface\"}}");
    }
    void TearDown() override { fs::remove_all(dir_); }
    fs::path dir_;
};

TEST_F(CompareCommand, TwoSpecsGiveAReportAndStatus1) {
    const fs::path out = dir_ / "out";
    const Result r = run("compare " + quoted(dir_ / "regular.json") + " " + quoted(dir_ / "cellface.json") +
                         " -o " + quoted(out) + " -j 1");
    ASSERT_EQ(r.status, 1) << r.output;  // the images differ
    expect_contains(r.output, "the images differ");
    expect_contains(r.output, "RMSE(255)");
    expect_contains(r.output, "layer threshold0_cells");
    for (const char *name : {"report.json", "report.html", "difference.png", "difference_signed.png",
                             "difference.exr", "a/render.json", "b/render.json", "a/image.exr"}) {
        EXPECT_TRUE(fs::exists(out / name)) << name;
    }
    const nlohmann::json report = read_json(out / "report.json");
    EXPECT_EQ(report["a"]["resolved_spec"]["algorithm"]["preset"], "raycast");
    EXPECT_EQ(report["b"]["resolved_spec"]["algorithm"]["preset"], "raycast_cellface");
    EXPECT_EQ(report["image_metrics"]["width"], 40);
    EXPECT_GT(report["image_metrics"]["channels"]["r"]["mse"].get<double>(), 0.0);
    EXPECT_EQ(report["verdict"]["status"], 1);
    ASSERT_FALSE(report["layers"].empty());
    bool found = false;
    for (const auto &layer : report["layers"]) found = found || layer["name"] == "threshold0_cells";
    EXPECT_TRUE(found);
    // No temporary directory is left beside the output.
    for (const auto &entry : fs::directory_iterator(dir_)) {
        EXPECT_EQ(entry.path().filename().string().find(".out.tmp"), std::string::npos) << entry.path();
    }

    // The render directories it wrote compare back: A against itself is identical (status 0),
    // and A against B from directories gives the same figures as from the specs.
    const Result same =
        run("compare " + quoted(out / "a") + " " + quoted(out / "a") + " -o " + quoted(dir_ / "same"));
    EXPECT_EQ(same.status, 0) << same.output;
    expect_contains(same.output, "identical images");
    EXPECT_TRUE(read_json(dir_ / "same" / "report.json")["image_metrics"]["channels"]["g"]["psnr_infinite"]
                    .get<bool>());
    const Result again =
        run("compare " + quoted(out / "a") + " " + quoted(out / "b") + " -o " + quoted(dir_ / "again"));
    EXPECT_EQ(again.status, 1) << again.output;
    EXPECT_EQ(read_json(dir_ / "again" / "report.json")["image_metrics"], report["image_metrics"]);
    EXPECT_FALSE(fs::exists(dir_ / "again" / "a"));  // nothing rendered there

    // --fail with a tolerance above every difference passes; a zero tolerance fails unless
    // --failpercent allows every pixel.
    const std::string dirs = quoted(out / "a") + " " + quoted(out / "b") + " -o " + quoted(dir_ / "tol");
    Result t = run("compare " + dirs + " --fail 1");
    EXPECT_EQ(t.status, 0) << t.output;
    expect_contains(t.output, "PASS: 0 pixels");
    t = run("compare " + dirs + " --fail 0");
    EXPECT_EQ(t.status, 1) << t.output;
    expect_contains(t.output, "FAIL:");
    t = run("compare " + dirs + " --fail 0 --failpercent 100 --warn 0");
    EXPECT_EQ(t.status, 0) << t.output;
    expect_contains(t.output, "WARNING:");
}

TEST_F(CompareCommand, BadInputIsStatus2AndWritesNothing) {
    const fs::path out = dir_ / "out";
    Result r = run("compare " + quoted(dir_ / "missing.json") + " " + quoted(dir_ / "cellface.json") +
                   " -o " + quoted(out));
    EXPECT_EQ(r.status, 2) << r.output;
    expect_contains(r.output, "missing.json");
    EXPECT_FALSE(fs::exists(out));

    // Different image sizes name both.
    const std::string base = std::string(DVR_SOURCE_DIR) + "/examples/specs/paper_fig3.json";
    write_file(dir_ / "small.json",
               "{\"base\": \"" + base + "\", \"view\": {\"width\": 20, \"height\": 10}}");
    r = run("compare " + quoted(dir_ / "regular.json") + " " + quoted(dir_ / "small.json") + " -o " +
            quoted(out));
    EXPECT_EQ(r.status, 2) << r.output;
    expect_contains(r.output, "40x30");
    expect_contains(r.output, "20x10");
    EXPECT_FALSE(fs::exists(out));

    // An output folder that is not a comparison is not replaced.
    fs::create_directories(dir_ / "precious");
    write_file(dir_ / "precious" / "notes.txt", "keep");
    r = run("compare " + quoted(dir_ / "regular.json") + " " + quoted(dir_ / "cellface.json") + " -o " +
            quoted(dir_ / "precious"));
    EXPECT_EQ(r.status, 2) << r.output;
    expect_contains(r.output, "not a comparison directory");
    EXPECT_TRUE(fs::exists(dir_ / "precious" / "notes.txt"));
}

}  // namespace
