// `dvrcompare verify` end to end on a small coherent-projection spec (a 9 x 8 x 7 Marschner-Lobb
// grid, 64 x 64, polygonalization quad): exit status 0 with every part of the report, the
// directory written whole; bad input (status 2, nothing written). Skipped where no OpenGL context
// can be created or the build has no GL path.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "apps/command_runner.h"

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

const char *kSpec = R"({
  "volume": { "generator": "marschner_lobb", "size": [9, 8, 7], "data_model": "cell" },
  "transfer_function": { "points": [[0.0, 0.0, 0.0, 0.0, 0.0], [0.4, 1.0, 0.5, 0.2, 0.2],
                                    [0.7, 0.2, 0.8, 1.0, 0.6], [1.0, 1.0, 1.0, 1.0, 0.9]],
                         "opacity_unit_length": 1.0 },
  "view": { "projection": "orthographic", "eye": [14, 10, 18], "target": [4, 3.5, 3], "up": [0, 1, 0],
            "width": 64, "height": 64 },
  "algorithm": { "preset": "coherent_projection", "polygonalization": "quad" },
  "backend": { "name": "gl", "context": "egl" }
})";

class VerifyCommand : public ::testing::Test {
  protected:
    void SetUp() override {
        // One directory per test: ctest runs the tests of this fixture in parallel.
        dir_ = fs::path(DVR_BINARY_DIR) / "verify_command_test" /
               ::testing::UnitTest::GetInstance()->current_test_info()->name();
        fs::remove_all(dir_);
        fs::create_directories(dir_);
        write_file(dir_ / "spec.json", kSpec);
    }
    void TearDown() override { fs::remove_all(dir_); }
    // GTEST_SKIP when the command reports that no GL context exists here.
    bool no_gl(const Result &r) {
        return r.status == 2 && (r.output.find("OpenGL context could be created") != std::string::npos ||
                                 r.output.find("has no OpenGL path") != std::string::npos);
    }
    fs::path dir_;
};

TEST_F(VerifyCommand, ReportsEveryPartAndPasses) {
    const fs::path out = dir_ / "out";
    const Result r = run("verify " + quoted(dir_ / "spec.json") + " -o " + quoted(out));
    if (no_gl(r)) GTEST_SKIP() << r.output;
    ASSERT_EQ(r.status, 0) << r.output;
    expect_contains(r.output, "(a) vertex records:");
    expect_contains(r.output, ": pass");
    expect_contains(r.output, "no quad primitive");
    for (const char *name : {"verify.json", "verify.html", "gl.png", "software.png", "difference.png"})
        EXPECT_TRUE(fs::exists(out / name)) << name;
    for (const auto &entry : fs::directory_iterator(dir_))
        EXPECT_EQ(entry.path().filename().string().find(".tmp-"), std::string::npos) << entry.path();

    const nlohmann::json report = read_json(out / "verify.json");
    EXPECT_EQ(report["status"], 0);
    EXPECT_TRUE(report["passed"].get<bool>());
    // (a) every record GL received matches the software's to float rounding.
    const nlohmann::json &records = report["vertex_records"];
    EXPECT_TRUE(records["passed"].get<bool>());
    EXPECT_GT(records["matched"].get<int>(), 1000);
    EXPECT_EQ(records["matched"], records["software_records"]);
    for (const char *field : {"screen", "t", "data", "thickness", "rgba"}) {
        EXPECT_EQ(records["fields"][field]["over_tolerance"], 0) << field;
        EXPECT_LE(records["fields"][field]["max_relative"].get<double>(), 1e-7) << field;
    }
    // (b) four distance bins; the difference lies near edges.
    const nlohmann::json &edges = report["image"]["edge_distance"];
    ASSERT_EQ(edges["bins"].size(), 4u);
    EXPECT_GE(edges["share_within_1px"].get<double>(), 0.9);
    EXPECT_LE(report["image"]["max_abs"].get<double>(), 0.02);
    // (c) the quad went to GL as a fan: tri_diag_02 and hardware (the same triangles) match best.
    EXPECT_EQ(report["software"]["polygonalization"], "hardware");
    EXPECT_EQ(report["triangulation"]["drawn"], "hardware");
    EXPECT_EQ(report["triangulation"]["policies"].size(), 4u);
    const nlohmann::json &best = report["triangulation"]["best"];
    EXPECT_NE(std::find(best.begin(), best.end(), "hardware"), best.end()) << best.dump();
    EXPECT_EQ(std::find(best.begin(), best.end(), "tri_diag_13"), best.end()) << best.dump();
    // (d) RGBA8 rounds; (e) softpipe was rendered (EGL, in one process) or says why not.
    EXPECT_GT(report["framebuffer"]["max_abs"].get<double>(), 0.5 / 255.0);
    EXPECT_TRUE(report["gallium_driver"].contains("max_abs") || report["gallium_driver"].contains("reason"));
    // Every comparison was checked against gl/expected_differences.txt.
    EXPECT_GE(report["expected_differences"].size(), 4u);
    EXPECT_TRUE(report["unexpected"].empty()) << report["unexpected"].dump();
    std::ifstream html(out / "verify.html");
    std::string page((std::istreambuf_iterator<char>(html)), std::istreambuf_iterator<char>());
    expect_contains(page, "data:image/png;base64,");
    expect_contains(page, "expected_differences.txt");

    // Running again replaces the verify directory.
    const Result again = run("verify " + quoted(dir_ / "spec.json") + " -o " + quoted(out));
    EXPECT_EQ(again.status, 0) << again.output;
}

TEST_F(VerifyCommand, BadInputIsStatus2AndWritesNothing) {
    const fs::path out = dir_ / "out";
    Result r = run("verify " + quoted(dir_ / "missing.json") + " -o " + quoted(out));
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_FALSE(fs::exists(out));
    // A preset the GL path does not render.
    write_file(dir_ / "shear.json",
               std::string(kSpec).replace(std::string(kSpec).find("coherent_projection"),
                                          std::string("coherent_projection").size(), "shear_warp"));
    r = run("verify " + quoted(dir_ / "shear.json") + " -o " + quoted(out));
    EXPECT_EQ(r.status, 2) << r.output;
    expect_contains(r.output, "algorithm.preset");
    EXPECT_FALSE(fs::exists(out));
    // A directory that is not a verify directory is not replaced.
    fs::create_directories(out);
    write_file(out / "keep.txt", "mine");
    r = run("verify " + quoted(dir_ / "spec.json") + " -o " + quoted(out));
    EXPECT_EQ(r.status, 2) << r.output;
    expect_contains(r.output, "not a verify directory");
    EXPECT_TRUE(fs::exists(out / "keep.txt"));
}

TEST_F(VerifyCommand, AnUnexpectedDifferenceFails) {
    // Checked against a list that lacks the coherent projection image's lines: the image
    // difference is unexpected, so verify fails (status 1) though the vertex records pass.
    const fs::path out = dir_ / "out", list = dir_ / "expected.txt";
    write_file(list,
               "vertex_records gl vs software | records | float32 attributes | bound: max_relative <= 1e-7\n"
               "triangulation, coherent_projection | fan | GL_TRIANGLE_FAN | bound: rmse_drawn_minus_best <= 0\n"
               "rgba8 vs rgba32f, coherent_projection | all | rounding | bound: max_abs <= 0.5\n"
               "softpipe vs llvmpipe, coherent_projection | all | set-up | bound: max_abs <= 0.01\n");
    const Result r = run("verify " + quoted(dir_ / "spec.json") + " -o " + quoted(out) + " --expected " + quoted(list));
    if (no_gl(r)) GTEST_SKIP() << r.output;
    EXPECT_EQ(r.status, 1) << r.output;
    expect_contains(r.output, "UNEXPECTED coherent_projection gl vs software");
    expect_contains(r.output, "verify: FAIL");
    const nlohmann::json report = read_json(out / "verify.json");
    EXPECT_EQ(report["status"], 1);
    EXPECT_FALSE(report["passed"].get<bool>());
    EXPECT_TRUE(report["vertex_records_passed"].get<bool>());
    EXPECT_EQ(report["expected_differences_list"], list.string());
    ASSERT_EQ(report["unexpected"].size(), 1u) << report["unexpected"].dump();
    EXPECT_EQ(report["unexpected"][0], "coherent_projection gl vs software");
    // A list that does not parse, or cannot be read, is bad input.
    write_file(list, "only one field\n");
    const fs::path other = dir_ / "other";
    Result bad = run("verify " + quoted(dir_ / "spec.json") + " -o " + quoted(other) + " --expected " + quoted(list));
    EXPECT_EQ(bad.status, 2) << bad.output;
    expect_contains(bad.output, "expected.txt:1");
    bad = run("verify " + quoted(dir_ / "spec.json") + " -o " + quoted(other) + " --expected " +
              quoted(dir_ / "missing.txt"));
    EXPECT_EQ(bad.status, 2) << bad.output;
    EXPECT_FALSE(fs::exists(other));
}

TEST_F(VerifyCommand, ObliqueTextureSlicingIsExpectedAndBinnedBySliceEdges) {
    // Slicing seen obliquely: the differences at slice polygon edges (samples GL's snapped coverage
    // takes or misses) are expected; away from them by 1/32 pixel the bound is 1e-3.
    const fs::path out = dir_ / "out";
    write_file(dir_ / "slicing.json", R"({
  "volume": { "generator": "marschner_lobb", "size": [9, 8, 7], "data_model": "cell" },
  "transfer_function": { "points": [[0.0, 0.0, 0.0, 0.0, 0.0], [0.4, 1.0, 0.5, 0.2, 0.2],
                                    [0.7, 0.2, 0.8, 1.0, 0.6], [1.0, 1.0, 1.0, 1.0, 0.9]],
                         "opacity_unit_length": 1.0 },
  "view": { "projection": "orthographic", "eye": [-12, 16, 14], "target": [4, 3.5, 3], "up": [0, 0, 1],
            "width": 64, "height": 64 },
  "algorithm": { "preset": "volume_texture", "step": 0.13 },
  "backend": { "name": "gl", "context": "egl" }
})");
    const Result r = run("verify " + quoted(dir_ / "slicing.json") + " -o " + quoted(out));
    if (no_gl(r)) GTEST_SKIP() << r.output;
    EXPECT_EQ(r.status, 0) << r.output;
    expect_contains(r.output, "beyond 1/32 pixel from every slice polygon edge");
    const nlohmann::json report = read_json(out / "verify.json");
    const nlohmann::json &edges = report["image"]["edge_distance"];
    ASSERT_EQ(edges["bins"].size(), 5u);
    EXPECT_EQ(edges["bins"][0]["upper"].get<double>(), 1.0 / 32.0);
    EXPECT_LE(edges["max_abs_beyond_1/32px"].get<double>(), 1e-3);
    EXPECT_TRUE(report["unexpected"].empty()) << report["unexpected"].dump();
}

}  // namespace
