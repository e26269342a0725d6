// Concurrency and faults around output directories: two renders into one directory (one wins
// whole, the other fails at once), renders killed with SIGKILL at many points (the target is always
// a whole directory, the old or the new; what is left beside it has a recognisable name and the next
// write removes it), a full disk and a read-only directory (one clear line, no partial output).
#include "apps/command_runner.h"
#include "io/exr_file.h"

#include <gtest/gtest.h>
#include <unistd.h>
#include <sys/file.h>
#include <fcntl.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

std::string read_text(const fs::path &path) {
    std::ifstream in(path);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

// A molecule render of `size` x `size` pixels with one threshold (three layers to write).
fs::path molecule_spec(const fs::path &dir, const std::string &name, int size, int grid = 16) {
    fs::create_directories(dir);
    std::ofstream out(dir / name);
    out << R"({ "volume": { "generator": "molecule", "size": [)" << grid << ", " << grid << ", " << grid << R"(] },
      "transfer_function": { "points": [[-2, 0.1, 0.2, 1, 0.5], [-0.2, 0.1, 0.2, 1, 0], [0.2, 1, 0.2, 0.1, 0],
                                        [2, 1, 0.2, 0.1, 0.5]] },
      "view": { "eye": [40, 30, -25], "target": [)"
        << (grid - 1) / 2.0 << ", " << (grid - 1) / 2.0 << ", " << (grid - 1) / 2.0 << R"(], "width": )" << size
        << R"(, "height": )" << size << R"( },
      "algorithm": { "preset": "raycast_cellface" },
      "metrics": { "threshold": [ { "condition": "a >= 0.3" } ] } })";
    return dir / name;
}

// The width of a whole render directory, or -1 when any part is missing or unreadable, or when its
// parts disagree (files from two renders).
int whole_render_width(const fs::path &dir) {
    for (const char *name : {"image.exr", "image.png", "spec.resolved.json", "render.json",
                             "layers/threshold0_cells.exr", "layers/threshold0_eye_distance.exr",
                             "layers/threshold0_volume_distance.exr"})
        if (!fs::exists(dir / name)) return -1;
    try {
        const nlohmann::json render = nlohmann::json::parse(read_text(dir / "render.json"));
        const nlohmann::json resolved = nlohmann::json::parse(read_text(dir / "spec.resolved.json"));
        const dvr::Image image = dvr::read_exr((dir / "image.exr").string());
        const int width = render.at("width").get<int>();
        if (image.width != width || resolved.at("view").at("width").get<int>() != width) return -1;
        if (dvr::read_layer_exr((dir / "layers/threshold0_cells.exr").string()).width != width) return -1;
        return width;
    } catch (...) {
        return -1;
    }
}

// Names in `dir` other than `keep`: what a render left beside its target.
std::vector<std::string> others(const fs::path &dir, const std::vector<std::string> &keep) {
    std::vector<std::string> names;
    for (const auto &e : fs::directory_iterator(dir)) {
        const std::string n = e.path().filename().string();
        if (std::find(keep.begin(), keep.end(), n) == keep.end()) names.push_back(n);
    }
    return names;
}

std::string args(const fs::path &spec, const fs::path &out) {
    return "render '" + spec.string() + "' -o '" + out.string() + "'";
}

TEST(Faults, TwoRendersIntoOneDirectoryOneWinsWholeTheOtherFails) {
    const fs::path dir = fs::path(DVR_BINARY_DIR) / "faults_two_renders";
    fs::remove_all(dir);
    const fs::path first = molecule_spec(dir / "specs", "first.json", 320, 24);
    const fs::path fast = molecule_spec(dir / "specs", "fast.json", 48);
    const fs::path out = dir / "out";
    // The first render is frozen (SIGSTOP) while it holds the directory's lock, so the second one
    // certainly runs while the first is under way, on a machine of any speed.
    pid_t a = -1;
    for (int attempt = 0; attempt < 20 && a < 0; ++attempt) {
        fs::remove(dir / ".out.lock");  // an earlier attempt's (no render runs now)
        const pid_t p = dvr::test::spawn_dvrcompare(args(first, out), (dir / "a.log").string(), (dir / "a.err").string());
        const auto start = std::chrono::steady_clock::now();
        while (!fs::exists(dir / ".out.lock") && std::chrono::steady_clock::now() - start < std::chrono::seconds(20))
            std::this_thread::sleep_for(std::chrono::microseconds(200));
        kill(p, SIGSTOP);
        // The lock file may outlive its holder: the frozen render holds the lock only if the test
        // cannot take it now (it may have finished between the check above and SIGSTOP).
        bool held = false;
        if (fs::exists(dir / ".out.lock")) {
            const int fd = open((dir / ".out.lock").c_str(), O_RDONLY);
            if (fd >= 0) {
                held = flock(fd, LOCK_EX | LOCK_NB) != 0;
                if (!held) flock(fd, LOCK_UN);
                close(fd);
            }
        }
        if (held) {
            a = p;
        } else {  // it finished (or released the lock) before it was frozen: try again
            kill(p, SIGCONT);
            dvr::test::wait_for(p, 60.0);
        }
    }
    ASSERT_GT(a, 0) << "never caught the first render holding its lock";
    dvr::test::CommandResult b = dvr::test::run_dvrcompare(args(fast, out));
    kill(a, SIGCONT);
    dvr::test::Finished fa = dvr::test::wait_for(a, 120.0);
    ASSERT_TRUE(fa.exited);
    EXPECT_EQ(fa.status, 0) << read_text(dir / "a.err");
    EXPECT_EQ(b.status, 2) << b.output;
    EXPECT_NE(b.output.find(out.string() + ": another process is writing this directory (lock .out.lock held); "
                                           "not replacing it\n"),
              std::string::npos)
        << b.output;
    EXPECT_EQ(whole_render_width(out), 320);
    EXPECT_EQ(others(dir, {"specs", "out", "a.log", "a.err"}), std::vector<std::string>{});

    // Started at the same instant, again and again: whichever order they take, the directory is
    // always one render whole, and a render that fails says why.
    for (int round = 0; round < 6; ++round) {
        const fs::path s1 = molecule_spec(dir / "specs", "r1.json", 40), s2 = molecule_spec(dir / "specs", "r2.json", 56);
        const pid_t p1 = dvr::test::spawn_dvrcompare(args(s1, out), (dir / "1.log").string(), (dir / "1.err").string());
        const pid_t p2 = dvr::test::spawn_dvrcompare(args(s2, out), (dir / "2.log").string(), (dir / "2.err").string());
        dvr::test::Finished f1 = dvr::test::wait_for(p1, 60.0), f2 = dvr::test::wait_for(p2, 60.0);
        ASSERT_TRUE(f1.exited && f2.exited);
        EXPECT_TRUE(f1.status == 0 || f2.status == 0) << read_text(dir / "1.err") << read_text(dir / "2.err");
        for (const auto &[f, err] : {std::pair{f1, dir / "1.err"}, std::pair{f2, dir / "2.err"}})
            if (f.status != 0) {
                EXPECT_EQ(f.status, 2);
                EXPECT_NE(read_text(err).find("another process is writing this directory"), std::string::npos)
                    << read_text(err);
            }
        const int width = whole_render_width(out);
        EXPECT_TRUE(width == 40 || width == 56) << "round " << round << ": width " << width;
        EXPECT_EQ(others(dir, {"specs", "out", "a.log", "a.err", "1.log", "1.err", "2.log", "2.err"}),
                  std::vector<std::string>{});
    }
}

// Every command that writes a directory takes its lock before it renders anything, so a second
// writer fails at once instead of after minutes of work. The lock is held here by this process, and
// the scene asks for far more work than the cost guard's budget: a command that checked the lock only
// when writing would stop at the guard, before any rendering, with the guard's message instead.
TEST(Faults, EveryCommandTakesTheLockBeforeRendering) {
    const fs::path dir = fs::path(DVR_BINARY_DIR) / "faults_test" / "lock_first";
    fs::remove_all(dir);
    fs::create_directories(dir / "specs");
    const fs::path spec = dir / "specs" / "huge.json";
    std::ofstream(spec) << R"({ "volume": { "generator": "molecule", "size": [16, 16, 16] },
      "transfer_function": { "points": [[-2, 0.1, 0.2, 1, 0.5], [2, 1, 0.2, 0.1, 0.5]] },
      "view": { "eye": [40, 30, -25], "target": [7.5, 7.5, 7.5], "width": 64, "height": 64 },
      "algorithm": { "preset": "raycast", "step": 1e-7 } })";
    std::ofstream(dir / "specs" / "study.json")
        << R"({ "scene": "huge.json", "variants": [ { "preset": "raycast", "grid": { "step": [2e-7, 1e-7] } } ] })";
    const dvr::test::CommandResult guard = dvr::test::run_dvrcompare("render '" + spec.string() + "' -o '" +
                                                                     (dir / "unlocked").string() + "'");
    ASSERT_EQ(guard.status, 2) << guard.output;
    ASSERT_EQ(guard.output.find("another process"), std::string::npos) << "the scene must trip the guard: " << guard.output;

    const fs::path out = dir / "out";
    const int fd = open((dir / ".out.lock").c_str(), O_RDWR | O_CREAT, 0644);
    ASSERT_GE(fd, 0);
    ASSERT_EQ(flock(fd, LOCK_EX | LOCK_NB), 0);
    const std::string s = "'" + spec.string() + "'", o = " -o '" + out.string() + "'";
    for (const std::string &command :
         {"render " + s + o, "compare " + s + " " + s + o, "probe " + s + " --pixel 3,3" + o,
          "study '" + (dir / "specs" / "study.json").string() + "'" + o, "tune " + s + " --max-rmse 0.01" + o,
          "verify " + s + o}) {
        const dvr::test::CommandResult r = dvr::test::run_dvrcompare(command);
        EXPECT_EQ(r.status, 2) << command << "\n" << r.output;
        EXPECT_NE(r.output.find(out.string() + ": another process is writing this directory"), std::string::npos)
            << command << "\n" << r.output;
        EXPECT_FALSE(fs::exists(out)) << command;
    }
    flock(fd, LOCK_UN);
    close(fd);
}

TEST(Faults, ARenderKilledAtAnyPointLeavesTheTargetWhole) {
    const fs::path dir = fs::path(DVR_BINARY_DIR) / "faults_killed";
    fs::remove_all(dir);
    const fs::path out = dir / "out";
    // The old directory: 40 x 40. The new one: 768 x 768, about a second of rendering and a second
    // of writing (image and three layers, EXR and PNG each), so the kills land in both.
    ASSERT_EQ(dvr::test::run_dvrcompare(args(molecule_spec(dir / "specs", "old.json", 40), out)).status, 0);
    const fs::path spec = molecule_spec(dir / "specs", "new.json", 768, 24);
    const auto start = std::chrono::steady_clock::now();
    ASSERT_EQ(dvr::test::run_dvrcompare(args(spec, dir / "measure")).status, 0);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    fs::remove_all(dir / "measure");
    ASSERT_EQ(dvr::test::run_dvrcompare(args(molecule_spec(dir / "specs", "old.json", 40), out)).status, 0);

    // Kill points from a fixed seed: five anywhere in the run, five in its last quarter, where the
    // files are written and swapped into place (written in about 0.7 s of 3.6 s here).
    std::mt19937 random(20261214);
    std::uniform_real_distribution<double> anywhere(0.0, 1.05 * seconds), late(0.75 * seconds, 1.05 * seconds);
    int old_seen = 0, new_seen = 0;
    for (int kill_number = 0; kill_number < 10; ++kill_number) {
        const double delay = kill_number % 2 ? late(random) : anywhere(random);
        const pid_t pid = dvr::test::spawn_dvrcompare(args(spec, out), (dir / "k.log").string(), (dir / "k.err").string());
        std::this_thread::sleep_for(std::chrono::duration<double>(delay));
        kill(pid, SIGKILL);
        dvr::test::wait_for(pid, 60.0);
        const int width = whole_render_width(out);
        EXPECT_TRUE(width == 40 || width == 768) << "killed after " << delay << " s: the target is not whole";
        (width == 40 ? old_seen : new_seen) += 1;
        // Beside the target, only names a later write recognises: the temporary and the lock.
        for (const std::string &n : others(dir, {"specs", "out", "k.log", "k.err"}))
            EXPECT_TRUE(n.rfind(".out.tmp-", 0) == 0 || n == ".out.lock") << n;
    }
    // The next render removes what the killed ones left (their processes no longer run).
    ASSERT_EQ(dvr::test::run_dvrcompare(args(molecule_spec(dir / "specs", "old.json", 40), out)).status, 0);
    EXPECT_EQ(whole_render_width(out), 40);
    EXPECT_EQ(others(dir, {"specs", "out", "k.log", "k.err"}), std::vector<std::string>{});
    RecordProperty("old_seen", old_seen);
    RecordProperty("new_seen", new_seen);
}

// A small file system mounted for the test (root only; skipped where mount is not permitted).
class Mounted : public ::testing::Test {
  protected:
    bool mount_tmpfs(const fs::path &where, const std::string &options) {
        fs::create_directories(where);
        if (geteuid() != 0) return false;
        const std::string command = "mount -t tmpfs -o " + options + " tmpfs '" + where.string() + "' 2>/dev/null";
        if (std::system(command.c_str()) != 0) return false;
        mounted_.push_back(where);
        return true;
    }
    void TearDown() override {
        for (const fs::path &m : mounted_) std::system(("umount '" + m.string() + "'").c_str());
    }
    std::vector<fs::path> mounted_;
};

TEST_F(Mounted, AFullDiskIsOneClearErrorAndNoPartialOutput) {
    const fs::path dir = fs::path(DVR_BINARY_DIR) / "faults_full_disk";
    std::system(("umount '" + (dir / "disk").string() + "' 2>/dev/null").c_str());
    fs::remove_all(dir);
    const fs::path spec = molecule_spec(dir, "spec.json", 256);
    // 256 KiB: room for the lock and the first files, not for the image and three float layers.
    if (!mount_tmpfs(dir / "disk", "size=256k")) GTEST_SKIP() << "cannot mount a tmpfs here (needs root)";
    dvr::test::CommandResult r = dvr::test::run_dvrcompare(args(spec, dir / "disk" / "out"));
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_NE(r.output.find("No space left on device"), std::string::npos) << r.output;
    // It names the file asked for, not the temporary it was being written as.
    EXPECT_EQ(r.output.rfind("dvrcompare: " + (dir / "disk" / "out").string() + "/", 0), 0u) << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
    EXPECT_EQ(others(dir / "disk", {}), std::vector<std::string>{}) << "partial output left";
}

TEST_F(Mounted, AnUnwritableDirectoryIsOneClearErrorAndNoOutput) {
    const fs::path dir = fs::path(DVR_BINARY_DIR) / "faults_unwritable";
    std::system(("umount '" + (dir / "locked").string() + "' 2>/dev/null").c_str());
    fs::remove_all(dir);
    const fs::path spec = molecule_spec(dir, "spec.json", 32);
    fs::create_directories(dir / "locked");
    std::string expected;
    if (geteuid() != 0) {
        fs::permissions(dir / "locked", fs::perms::owner_read | fs::perms::owner_exec);  // r-x: no new entries
        expected = "Permission denied";
    } else {
        // Root writes through permission bits: a read-only file system is what stops it.
        if (!mount_tmpfs(dir / "locked", "ro,size=64k")) GTEST_SKIP() << "cannot mount a read-only tmpfs here";
        expected = "Read-only file system";
    }
    dvr::test::CommandResult r = dvr::test::run_dvrcompare(args(spec, dir / "locked" / "out"));
    std::error_code ec;  // (a read-only mount refuses this too; its umount comes in TearDown)
    fs::permissions(dir / "locked", fs::perms::owner_all, fs::perm_options::add, ec);
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_EQ(r.output, "dvrcompare: " + (dir / "locked").string() + ": cannot write here (.out.lock: " + expected + ")\n");
    EXPECT_EQ(others(dir / "locked", {}), std::vector<std::string>{});
}

}  // namespace
