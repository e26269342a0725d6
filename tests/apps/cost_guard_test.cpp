// The cost guard on the command line: --budget refuses work over it with one line naming the key,
// --force renders anyway, and a spec whose memory is over what the process may allocate (an
// address-space limit from ulimit -v) is refused before anything is rendered or written.
#include "apps/command_runner.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace {

namespace fs = std::filesystem;

fs::path write_spec(const fs::path &dir, const std::string &name, int size, int thresholds) {
    fs::create_directories(dir);
    std::ofstream out(dir / name);
    out << R"({ "volume": { "generator": "molecule", "size": [16, 16, 16] },
      "transfer_function": { "points": [[-2, 0.1, 0.2, 1, 0.5], [-0.2, 0.1, 0.2, 1, 0], [0.2, 1, 0.2, 0.1, 0],
                                        [2, 1, 0.2, 0.1, 0.5]] },
      "view": { "eye": [40, 30, -25], "target": [7.5, 7.5, 7.5], "width": )"
        << size << R"(, "height": )" << size << R"( }, "algorithm": { "preset": "raycast" })";
    if (thresholds > 0) {
        out << R"(, "metrics": { "threshold": [)";
        for (int n = 0; n < thresholds; ++n) out << (n ? ", " : "") << R"({ "condition": "a >= 0.)" << n + 1 << R"(" })";
        out << "] }";
    }
    out << " }\n";
    return dir / name;
}

TEST(CostGuardCommand, BudgetRefusesAndForceRenders) {
    const fs::path dir = fs::path(DVR_BINARY_DIR) / "cost_guard_test";
    fs::remove_all(dir);
    const fs::path spec = write_spec(dir, "small.json", 32, 0);
    dvr::test::CommandResult r =
        dvr::test::run_dvrcompare("render '" + spec.string() + "' -o '" + (dir / "a").string() + "' --budget 1000");
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_NE(r.output.find("small.json: "), std::string::npos) << r.output;
    EXPECT_NE(r.output.find(" (budget 1000); pass --force to render anyway\n"), std::string::npos) << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
    EXPECT_FALSE(fs::exists(dir / "a"));
    r = dvr::test::run_dvrcompare("render '" + spec.string() + "' -o '" + (dir / "a").string() +
                                  "' --budget 1000 --force");
    EXPECT_EQ(r.status, 0) << r.output;
    EXPECT_TRUE(fs::exists(dir / "a" / "render.json"));
    // The same options on the other commands that render.
    r = dvr::test::run_dvrcompare("compare '" + spec.string() + "' '" + spec.string() + "' -o '" +
                                  (dir / "c").string() + "' --budget 1000");
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_NE(r.output.find("pass --force"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(dir / "c"));
    r = dvr::test::run_dvrcompare("render '" + spec.string() + "' -o '" + (dir / "b").string() + "' --budget -5");
    EXPECT_EQ(r.status, 2) << r.output;
}

// AddressSanitizer reserves terabytes of address space for its shadow memory: a sanitized
// dvrcompare cannot start under an address-space limit at all.
#if defined(__SANITIZE_ADDRESS__)
#define DVR_ADDRESS_SANITIZER 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define DVR_ADDRESS_SANITIZER 1
#endif
#endif

TEST(CostGuardCommand, MemoryOverWhatTheProcessMayAllocateIsRefused) {
#ifdef DVR_ADDRESS_SANITIZER
    GTEST_SKIP() << "an address-space limit and AddressSanitizer's shadow memory do not mix";
#endif
    const fs::path dir = fs::path(DVR_BINARY_DIR) / "cost_guard_memory_test";
    fs::remove_all(dir);
    // 4096 x 4096 with 3 thresholds (9 layers): the guard estimates about 1.9 GiB (measured peak
    // resident 1.4 GiB for the same image on the CT, docs/reliability.md). An address-space limit
    // of 1.5 GiB leaves less than that.
    const fs::path spec = write_spec(dir, "big.json", 4096, 3);
    const std::string command = "ulimit -v 1500000 && exec '" + std::string(DVRCOMPARE_EXE) + "' render '" +
                                spec.string() + "' -o '" + (dir / "out").string() + "' 2>&1";
    FILE *pipe = popen(("/bin/sh -c \"" + command + "\"").c_str(), "r");
    ASSERT_NE(pipe, nullptr);
    std::string output;
    char buffer[4096];
    size_t got;
    while ((got = fread(buffer, 1, sizeof buffer, pipe)) > 0) output.append(buffer, got);
    const int status = pclose(pipe);
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 2) << output;
    EXPECT_NE(output.find("big.json: view.width, view.height: 4096 x 4096 with 9 metric layers needs about "),
              std::string::npos)
        << output;
    EXPECT_NE(output.find(" of memory ("), std::string::npos) << output;
    EXPECT_FALSE(fs::exists(dir / "out"));
}

}  // namespace
