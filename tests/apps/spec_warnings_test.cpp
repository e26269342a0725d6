// A spec key that does not apply (here view.fov_y with an orthographic view) is one warning line on
// stderr from each command that reads the spec, even when both sides of a compare repeat it; the
// resolved spec does not carry it and renders again without it.
#include "apps/command_runner.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace {

namespace fs = std::filesystem;

std::string quoted(const fs::path &p) { return "'" + p.string() + "'"; }

std::size_t count(const std::string &text, const std::string &part) {
    std::size_t n = 0;
    for (std::size_t at = text.find(part); at != std::string::npos; at = text.find(part, at + 1)) ++n;
    return n;
}

TEST(SpecWarningsCommand, RenderAndCompareWarnOnceAndTheResolvedSpecDoesNot) {
    const fs::path dir = fs::path(DVR_BINARY_DIR) / "spec_warnings_test";
    fs::remove_all(dir);
    fs::create_directories(dir);
    std::ofstream(dir / "scene.json") << R"({"volume": {"generator": "ramp", "size": [4, 4, 4]},
      "transfer_function": {"points": [[0, 1, 1, 1, 0.2], [1, 1, 0.5, 0.2, 0.6]]},
      "view": {"width": 8, "height": 8, "eye": [1.5, 1.5, -10], "target": [1.5, 1.5, 1.5], "fov_y": 45}})";
    const std::string warning =
        "scene.json: view.fov_y (45) does not apply with view.projection orthographic";

    auto render = dvr::test::run_dvrcompare("render " + quoted(dir / "scene.json") + " -o " + quoted(dir / "r"));
    EXPECT_EQ(render.status, 0) << render.output;
    EXPECT_EQ(count(render.output, warning), 1u) << render.output;
    std::ifstream resolved(dir / "r" / "spec.resolved.json");
    const std::string text((std::istreambuf_iterator<char>(resolved)), std::istreambuf_iterator<char>());
    EXPECT_EQ(text.find("does not apply"), std::string::npos);

    auto again = dvr::test::run_dvrcompare("render " + quoted(dir / "r" / "spec.resolved.json") + " -o " +
                                           quoted(dir / "again"));
    EXPECT_EQ(again.status, 0) << again.output;
    EXPECT_EQ(again.output.find("dvrcompare: warning"), std::string::npos) << again.output;

    auto compare = dvr::test::run_dvrcompare("compare " + quoted(dir / "scene.json") + " " + quoted(dir / "scene.json") +
                                             " -o " + quoted(dir / "c"));
    EXPECT_EQ(compare.status, 0) << compare.output;
    EXPECT_EQ(count(compare.output, warning), 1u) << compare.output;
    fs::remove_all(dir);
}

}  // namespace
