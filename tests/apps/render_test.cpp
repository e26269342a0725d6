// `dvrcompare render` end to end: the render directory's files, and spec.resolved.json reproducing
// the same bits; any thread count giving the same bits.
#include "io/exr_file.h"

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

void expect_same_bits(const fs::path &a, const fs::path &b) {
    dvr::Image ia = dvr::read_exr(a.string()), ib = dvr::read_exr(b.string());
    ASSERT_EQ(ia.width, ib.width);
    ASSERT_EQ(ia.height, ib.height);
    for (size_t n = 0; n < ia.pixels.size(); ++n)
        for (int c = 0; c < 4; ++c) ASSERT_EQ(ia.pixels[n][c], ib.pixels[n][c]) << "pixel " << n;
}

TEST(RenderCommand, ResolvedSpecReproducesTheImageForAnyThreadCount) {
    fs::path dir = fs::path(DVR_BINARY_DIR) / "render_command_test";
    fs::remove_all(dir);
    fs::create_directories(dir);
    {
        std::ofstream spec(dir / "molecule.json");
        spec << R"({
          "volume": { "generator": "molecule", "size": [20, 20, 20] },
          "transfer_function": { "points": [[-2, 0.1, 0.2, 1, 0.5], [-0.2, 0.1, 0.2, 1, 0], [0.2, 1, 0.2, 0.1, 0],
                                            [2, 1, 0.2, 0.1, 0.5]] },
          "view": { "projection": "perspective", "eye": [40, 30, -25], "target": [9.5, 9.5, 9.5],
                    "width": 40, "height": 32 },
          "algorithm": { "preset": "raycast_cellface" },
          "metrics": { "threshold": [ { "condition": "a >= 0.3" } ] }
        })";
    }
    std::string out;
    ASSERT_EQ(run("render '" + (dir / "molecule.json").string() + "' -o '" + (dir / "a").string() + "' -j 1", out), 0)
        << out;
    for (const char *name : {"image.exr", "image.png", "spec.resolved.json", "render.json",
                             "layers/threshold0_cells.exr", "layers/threshold0_cells.png", "probes.json"})
        EXPECT_TRUE(fs::exists(dir / "a" / name)) << name;
    ASSERT_EQ(run("render '" + (dir / "a" / "spec.resolved.json").string() + "' -o '" + (dir / "b").string() + "' -j 2",
                  out),
              0)
        << out;
    expect_same_bits(dir / "a" / "image.exr", dir / "b" / "image.exr");
    std::ifstream ra(dir / "a" / "spec.resolved.json"), rb(dir / "b" / "spec.resolved.json");
    EXPECT_EQ(nlohmann::json::parse(ra), nlohmann::json::parse(rb));
}

}  // namespace
