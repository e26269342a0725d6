// `dvrcompare study` end to end: a smooth volume rendered with raycast at halving steps against the
// reference; the left Riemann sum of regular sampling converges at first order.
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
    ASSERT_EQ(study["rows"].size(), 3u);
    // Each halving roughly halves the error: order in [0.7, 1.4] (first order, with the
    // reference's own error 1e-5 far below the differences measured, ~1e-3).
    for (int n = 1; n < 3; ++n) {
        double order = study["rows"][n]["order"].get<double>();
        EXPECT_GT(order, 0.7) << output;
        EXPECT_LT(order, 1.4) << output;
    }
    EXPECT_GT(study["rows"][2]["rmse_max_channel"].get<double>(), 1e-4);

    std::string bad;
    EXPECT_EQ(run("study '" + (dir / "ml.json").string() + "' --steps 0.5,-1 -o '" + (dir / "bad").string() + "'", bad), 2);
    EXPECT_NE(bad.find("--steps"), std::string::npos) << bad;
    EXPECT_FALSE(fs::exists(dir / "bad"));
}

}  // namespace
