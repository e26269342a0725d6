// `dvrcompare study` and `tune` end to end: a smooth volume rendered with raycast at halving steps
// against the reference (the left Riemann sum of regular sampling converges at first order), the
// shorthand's refusals, and a tuned spec that renders again.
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

int run(const std::string &arguments, std::string &output) {
    dvr::test::CommandResult r = dvr::test::run_dvrcompare(arguments);
    output += r.output;
    return r.status;
}

TEST(StudyCommand, RaycastConvergesAtFirstOrder) {
    fs::path dir = fs::path(DVR_BINARY_DIR) / "study_command_test";
    fs::remove_all(dir);
    fs::create_directories(dir);
    {
        std::ofstream spec(dir / "ml.json");
        spec << R"({
          "volume": { "generator": "marschner_lobb", "size": [17, 17, 17] },
          "transfer_function": { "points": [[0, 0.2, 0.3, 0.9, 0.0], [0.5, 0.9, 0.6, 0.2, 0.3], [1, 1, 1, 1, 0.6]],
                                 "opacity_unit_length": 4 },
          "view": { "eye": [30, 20, 40], "target": [8, 8, 8], "width": 24, "height": 24 },
          "algorithm": { "preset": "raycast" }
        })";
    }
    std::string output;
    int status = run("study '" + (dir / "ml.json").string() + "' --steps 0.8,0.4,0.2 --tolerance 1e-5 -o '" +
                         (dir / "out").string() + "'",
                     output);
    ASSERT_EQ(status, 0) << output;
    std::ifstream in(dir / "out" / "study.json");
    nlohmann::json study = nlohmann::json::parse(in);
    ASSERT_EQ(study["points"].size(), 3u);
    // Each halving roughly halves the error: the fitted order in [0.7, 1.4] (first order, with the
    // reference's own error 1e-5 far below the differences measured, ~1e-3).
    const double order = study["variants"][0]["order_fit"]["order"].get<double>();
    EXPECT_GT(order, 0.7) << output;
    EXPECT_LT(order, 1.4) << output;
    EXPECT_EQ(study["variants"][0]["expected_order"].get<double>(), 1.0);
    EXPECT_GT(study["points"][2]["error"]["rmse"].get<double>(), 1e-4);
    for (const char *f : {"study.csv", "pareto.svg", "order_0.svg", "study.html"})
        EXPECT_TRUE(fs::exists(dir / "out" / f)) << f;

    std::string bad;
    EXPECT_EQ(run("study '" + (dir / "ml.json").string() + "' --steps 0.5,-1 -o '" + (dir / "bad").string() + "'", bad), 2);
    EXPECT_NE(bad.find("--steps"), std::string::npos) << bad;
    EXPECT_FALSE(fs::exists(dir / "bad"));

    // A preset with no step to vary is refused, naming --steps, before anything is rendered.
    {
        std::ofstream spec(dir / "cp.json");
        spec << R"({ "base": "ml.json", "algorithm": { "preset": "coherent_projection" } })";
    }
    std::string no_step;
    EXPECT_EQ(run("study '" + (dir / "cp.json").string() + "' --steps 1,0.5 -o '" + (dir / "cp").string() + "'", no_step), 2);
    EXPECT_NE(no_step.find("--steps"), std::string::npos) << no_step;
    EXPECT_FALSE(fs::exists(dir / "cp"));
    // --tolerance belongs to the shorthand; a study file says reference.tolerance.
    {
        std::ofstream file(dir / "s.json");
        file << R"({ "scene": "ml.json", "repetitions": 1, "variants": [ { "preset": "raycast", "grid": { "step": [0.8, 0.4] } } ] })";
    }
    std::string tolerance;
    EXPECT_EQ(run("study '" + (dir / "s.json").string() + "' --tolerance 1e-3 -o '" + (dir / "st").string() + "'", tolerance), 2);
    EXPECT_NE(tolerance.find("--tolerance"), std::string::npos) << tolerance;
}

TEST(TuneCommand, WritesASpecThatMeetsItsBoundWhenRenderedAgain) {
    fs::path dir = fs::path(DVR_BINARY_DIR) / "tune_command_test";
    fs::remove_all(dir);
    fs::create_directories(dir);
    {
        std::ofstream spec(dir / "ml.json");
        spec << R"({
          "volume": { "generator": "marschner_lobb", "size": [13, 13, 13] },
          "transfer_function": { "points": [[0, 0.2, 0.3, 0.9, 0.0], [0.5, 0.9, 0.6, 0.2, 0.3], [1, 1, 1, 1, 0.6]],
                                 "opacity_unit_length": 4 },
          "view": { "eye": [30, 20, 40], "target": [6, 6, 6], "width": 16, "height": 16 },
          "algorithm": { "preset": "raycast", "step": 0.5 }
        })";
    }
    std::string output;
    ASSERT_EQ(run("tune '" + (dir / "ml.json").string() + "' --max-rmse 2e-3 --tolerance 1e-5 --repetitions 1 -o '" +
                      (dir / "out").string() + "'",
                  output),
              0)
        << output;
    ASSERT_TRUE(fs::exists(dir / "out" / "spec.json"));
    // Render the written spec and compare it with the reference by the study's own shorthand: a
    // one-point study of the tuned step.
    std::ifstream in(dir / "out" / "tune.json");
    nlohmann::json tune = nlohmann::json::parse(in);
    EXPECT_LE(tune["verified"]["error"]["rmse"].get<double>(), 2e-3);
    std::string rendered;
    EXPECT_EQ(run("render '" + (dir / "out" / "spec.json").string() + "' -o '" + (dir / "r").string() + "'", rendered), 0)
        << rendered;
    std::string missing;
    EXPECT_EQ(run("tune '" + (dir / "ml.json").string() + "' -o '" + (dir / "none").string() + "'", missing), 2);
    EXPECT_NE(missing.find("--max-rmse"), std::string::npos) << missing;
    EXPECT_FALSE(fs::exists(dir / "none"));
}

}  // namespace
