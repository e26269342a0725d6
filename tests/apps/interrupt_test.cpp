// Ctrl-C and SIGTERM during a render: the render stops promptly, prints one line, exits 128 + the
// signal, and leaves neither the output directory nor its temporary. And the progress line: drawn
// on a terminal (a pseudo-terminal from script(1)), never into a file.
#include "apps/command_runner.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;

std::string read_text(const fs::path &path) {
    std::ifstream in(path);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

// A render of many seconds spent compositing (the imide molecule at step 0.0005: 1.4e8 samples, 8 s
// in a Release build here); the tests stop it early. Its volume is small (23 x 43 x 48), so
// compositing starts within a second even in the sanitizer build, where loading and binning the MRI
// head took over a minute.
fs::path slow_spec(const fs::path &dir) {
    fs::create_directories(dir);
    std::ofstream(dir / "slow.json") << R"({ "base": ")" << DVR_SOURCE_DIR
                                     << R"(/examples/specs/imide_raycast.json", "algorithm": { "step": 0.0005 } })";
    return dir / "slow.json";
}

// Entries of `dir` that are the target `name` or one of its hidden siblings (.NAME.tmp-*, .NAME.lock).
int entries_naming(const fs::path &dir, const std::string &name) {
    int n = 0;
    for (const auto &e : fs::directory_iterator(dir)) {
        const std::string f = e.path().filename().string();
        if (f == name || f.rfind(std::string(".").append(name).append("."), 0) == 0) ++n;
    }
    return n;
}

void interrupt_render(int signal_number, int expected_status, const char *signal_name) {
    const fs::path dir = fs::path(DVR_BINARY_DIR) / (std::string("interrupt_test_") + signal_name);
    fs::remove_all(dir);
    const fs::path spec = slow_spec(dir);
    // The progress line, drawn into the file from the start, says when the render is compositing:
    // the signal then lands mid-render on a machine of any speed.
    const pid_t pid = dvr::test::spawn_dvrcompare("render '" + spec.string() + "' -o '" + (dir / "out").string() + "'",
                                                  (dir / "stdout").string(), (dir / "stderr").string(),
                                                  "DVRCOMPARE_PROGRESS=always DVRCOMPARE_PROGRESS_DELAY=0");
    ASSERT_GT(pid, 0);
    const dvr::test::KillOnExit kill_on_exit(pid);
    ASSERT_TRUE(dvr::test::wait_for_text((dir / "stderr").string(), "compositing", 60.0));
    const auto signalled = std::chrono::steady_clock::now();
    ASSERT_EQ(kill(pid, signal_number), 0);
    dvr::test::Finished f = dvr::test::wait_for(pid, 60.0);
    const double stop_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - signalled).count();
    ASSERT_TRUE(f.exited) << "signal " << f.signal;
    EXPECT_EQ(f.status, expected_status) << read_text(dir / "stderr");
    // "Promptly": bands poll the flag per cell, so the stop takes well under a second; 5 s leaves
    // room for a loaded machine.
    EXPECT_LT(stop_seconds, 5.0);
    // After the progress line is cleared: the one line.
    const std::string err = read_text(dir / "stderr");
    const std::string line = std::string("\r\x1b[Kdvrcompare: interrupted (") + signal_name + "); no output written\n";
    ASSERT_GE(err.size(), line.size()) << err;
    EXPECT_EQ(err.substr(err.size() - line.size()), line) << err;
    EXPECT_FALSE(fs::exists(dir / "out"));
    EXPECT_EQ(entries_naming(dir, "out"), 0) << "a temporary or lock was left";
}

TEST(Interrupt, SigintStopsTheRenderWithStatus130AndNoOutput) { interrupt_render(SIGINT, 130, "SIGINT"); }

TEST(Interrupt, SigtermStopsTheRenderWithStatus143AndNoOutput) { interrupt_render(SIGTERM, 143, "SIGTERM"); }

TEST(Interrupt, AnInterruptedRenderKeepsThePreviousOutput) {
    // A render directory already there is only replaced by a whole new one.
    const fs::path dir = fs::path(DVR_BINARY_DIR) / "interrupt_test_keep";
    fs::remove_all(dir);
    const fs::path spec = slow_spec(dir);
    fs::create_directories(dir / "out");
    std::ofstream(dir / "out" / "render.json") << "{}\n";
    const pid_t pid = dvr::test::spawn_dvrcompare("render '" + spec.string() + "' -o '" + (dir / "out").string() + "'",
                                                  (dir / "stdout").string(), (dir / "stderr").string(),
                                                  "DVRCOMPARE_PROGRESS=always DVRCOMPARE_PROGRESS_DELAY=0");
    ASSERT_GT(pid, 0);
    const dvr::test::KillOnExit kill_on_exit(pid);
    ASSERT_TRUE(dvr::test::wait_for_text((dir / "stderr").string(), "compositing", 60.0));
    kill(pid, SIGINT);
    dvr::test::Finished f = dvr::test::wait_for(pid, 60.0);
    EXPECT_TRUE(f.exited && f.status == 130) << read_text(dir / "stderr");
    EXPECT_EQ(read_text(dir / "out" / "render.json"), "{}\n");
    EXPECT_EQ(entries_naming(dir, "out"), 1);  // the old directory alone
}

TEST(Progress, DrawnOnATerminalAndNotIntoAFile) {
    const fs::path dir = fs::path(DVR_BINARY_DIR) / "progress_test";
    fs::remove_all(dir);
    fs::create_directories(dir);
    // Step 0.1: about 4 s here, most of it compositing, and still several of the line's refreshes
    // (0.25 s) on a machine eight times faster.
    std::ofstream(dir / "spec.json") << R"({ "base": ")" << DVR_SOURCE_DIR
                                     << R"(/examples/specs/mri_head_raycast.json", "algorithm": { "step": 0.1 } })";
    if (std::system("command -v script > /dev/null 2>&1") != 0) GTEST_SKIP() << "script(1) is not installed";
    // script(1) runs the command on a pseudo-terminal; DVRCOMPARE_PROGRESS_DELAY=0 draws at once.
    const std::string render = std::string("DVRCOMPARE_PROGRESS_DELAY=0 '") + DVRCOMPARE_EXE + "' render '" +
                               (dir / "spec.json").string() + "' -o '" + (dir / "a").string() + "'";
    const std::string on_terminal = "script -qec \"" + render + "\" /dev/null > '" + (dir / "terminal.txt").string() + "'";
    ASSERT_EQ(std::system(on_terminal.c_str()), 0);
    const std::string shown = read_text(dir / "terminal.txt");
    EXPECT_NE(shown.find("render raycast"), std::string::npos) << shown;
    EXPECT_NE(shown.find("% "), std::string::npos) << shown;
    EXPECT_NE(shown.find("\r\x1b[K"), std::string::npos) << "the line is cleared at the end: " << shown;
    // The same into a file: no progress line at all.
    dvr::test::CommandResult r = dvr::test::run_dvrcompare("render '" + (dir / "spec.json").string() + "' -o '" +
                                                           (dir / "b").string() + "'");
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_EQ(r.output.find('\r'), std::string::npos) << r.output;
}

}  // namespace
