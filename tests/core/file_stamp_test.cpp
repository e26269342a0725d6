// A volume file that changes while it is read: FileStamp sees every kind of change (append,
// truncation, a rewrite of the same size, a replacement), and load_volume against a program that
// keeps rewriting the file returns either a whole version or an error, never a mixture.
#include "core/error.h"
#include "core/file_stamp.h"
#include "core/spec.h"
#include "core/volume_io.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

namespace dvr {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string &name) {
    const fs::path dir = fs::path(DVR_BINARY_DIR) / "file_stamp_test";
    fs::create_directories(dir);
    return dir / name;
}

void write_bytes(const fs::path &path, std::size_t count, unsigned char value) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    std::vector<char> bytes(count, char(value));
    out.write(bytes.data(), std::streamsize(bytes.size()));
}

// Sets the modification time explicitly, so the test does not depend on the clock's granularity.
void set_mtime(const fs::path &path, long seconds) {
    timespec times[2] = {{seconds, 0}, {seconds, 0}};
    ASSERT_EQ(utimensat(AT_FDCWD, path.c_str(), times, 0), 0);
}

std::string message_of(const fs::path &path, const FileStamp &before) {
    try {
        check_unchanged(path.string(), before);
    } catch (const InputError &e) {
        return e.what();
    }
    return "";
}

TEST(FileStamp, SeesAppendTruncateRewriteAndReplace) {
    const fs::path path = scratch("a.raw");
    write_bytes(path, 1000, 1);
    set_mtime(path, 1000);
    FileStamp before = stamp_file(path.string());
    EXPECT_EQ(message_of(path, before), "");  // unchanged

    { std::ofstream(path, std::ios::binary | std::ios::app) << 'x'; }
    EXPECT_EQ(message_of(path, before),
              path.string() + ": changed while it was read (size 1000 -> 1001 bytes); read it again once it is complete");

    write_bytes(path, 1000, 2);  // same size, other contents, the same mtime put back: ctime still moves
    set_mtime(path, 1000);
    EXPECT_NE(message_of(path, before).find("changed while it was read"), std::string::npos);

    before = stamp_file(path.string());
    const fs::path other = scratch("b.raw");
    write_bytes(other, 1000, 3);
    fs::rename(other, path);  // replaced by another file, as an editor's save does
    EXPECT_NE(message_of(path, before).find("(replaced by another file)"), std::string::npos);

    before = stamp_file(path.string());
    fs::remove(path);
    EXPECT_NE(message_of(path, before).find("changed while it was read (it is gone now"), std::string::npos);
    EXPECT_THROW(stamp_file(path.string()), InputError);
}

TEST(FileStamp, AChangeDuringTheReadIsAnError) {
    const fs::path path = scratch("c.raw");
    write_bytes(path, 4096, 1);
    // The "read" changes the file half way, as another program would.
    EXPECT_THROW(read_unchanged(path.string(),
                                [&] {
                                    std::ofstream(path, std::ios::binary | std::ios::app) << 'x';
                                    return 0;
                                }),
                 InputError);
    EXPECT_EQ(read_unchanged(path.string(), [] { return 7; }), 7);
}

TEST(FileStamp, LoadVolumeAgainstAWriterGivesAWholeVersionOrAnError) {
    // A writer truncates the file and writes a new version (every byte one value, 1 or 2) in chunks,
    // then leaves it whole for 3 ms, again and again. Each load must give a volume of one
    // value, or an InputError naming the file (the loader's size check when the file is short at the
    // start, the stamp when it changes during the read); a volume with both values is garbage.
    // 128^3 uint8 = 2 MiB: a read and conversion take about as long as a rewrite (16 chunks). Loads
    // go on for 0.4 s, some hundred rewrites.
    const fs::path path = scratch("d.raw");
    const int n = 128;
    const std::size_t bytes = std::size_t(n) * n * n;
    write_bytes(path, bytes, 1);
    nlohmann::json doc = {{"volume", {{"path", path.string()}, {"dims", {n, n, n}}, {"type", "uint8"}}},
                          {"transfer_function", {{"points", {{0, 1, 1, 1, 0}, {2, 1, 1, 1, 1}}}}},
                          {"view", {{"eye", {0, 0, -100}}, {"target", {63.5, 63.5, 63.5}}}}};
    const RenderSpec spec = parse_spec(doc, "spec.json", ".");

    std::atomic<bool> stop{false};
    std::thread writer([&] {
        std::vector<char> chunk(bytes / 16);
        for (int version = 0; !stop; ++version) {
            std::fill(chunk.begin(), chunk.end(), char(1 + version % 2));
            const int fd = open(path.c_str(), O_WRONLY | O_TRUNC);
            for (int c = 0; c < 16 && fd >= 0; ++c) {
                if (write(fd, chunk.data(), chunk.size()) != ssize_t(chunk.size())) break;
            }
            if (fd >= 0) close(fd);
            std::this_thread::sleep_for(std::chrono::milliseconds(3));
        }
    });
    int whole = 0, refused = 0, mixed = 0, changed = 0;
    const auto start = std::chrono::steady_clock::now();
    while (std::chrono::steady_clock::now() - start < std::chrono::milliseconds(400)) {
        try {
            const Volume v = load_volume(spec.volume);
            if (v.min_value == v.max_value)
                ++whole;
            else
                ++mixed;
        } catch (const InputError &e) {
            ++refused;
            const std::string m = e.what();
            if (m.find("changed while") != std::string::npos) ++changed;
            EXPECT_EQ(m.rfind(path.string() + ": ", 0), 0u) << m;  // one line naming the file
        }
    }
    stop = true;
    writer.join();
    EXPECT_EQ(mixed, 0) << whole << " whole, " << refused << " refused, " << changed << " seen changing";
    EXPECT_GT(refused, 0) << "no load overlapped a rewrite";
}

}  // namespace
}  // namespace dvr
