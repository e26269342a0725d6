// Pages safe to share: every string a user controls that reaches an HTML or SVG page (spec file
// names, spec values such as the volume path, NRRD header content, comments and key/value pairs) is
// escaped. Each such field below holds "<script>"; the pages written by compare, probe and verify
// must hold no "<script" at all (case-insensitive), and the fields that do reach a page must be
// there escaped (so the test would notice an injection that was merely dropped, not escaped).
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "apps/command_runner.h"

namespace {

namespace fs = std::filesystem;

using Result = dvr::test::CommandResult;
Result run(const std::string &arguments) { return dvr::test::run_dvrcompare(arguments); }

std::string quoted(const fs::path &p) { return "'" + p.string() + "'"; }

void write_file(const fs::path &path, const std::string &text) {
    std::ofstream out(path, std::ios::binary);
    out << text;
}

std::string read_file(const fs::path &path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
}

std::string lowercase(std::string s) {
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return s;
}

// Every .html and .svg file under `dir`, with no "<script" in any.
int expect_no_script(const fs::path &dir) {
    int pages = 0;
    for (const auto &entry : fs::recursive_directory_iterator(dir)) {
        const std::string ext = entry.path().extension().string();
        if (ext != ".html" && ext != ".svg") continue;
        ++pages;
        const std::string page = lowercase(read_file(entry.path()));
        EXPECT_EQ(page.find("<script"), std::string::npos) << entry.path() << " holds an unescaped <script>";
    }
    return pages;
}

// A 2 x 2 x 2 uchar NRRD whose comment, `content` field and key/value pair hold <script>.
const char *kNrrdHeader =
    "NRRD0005\n"
    "# <script>alert('comment')</script>\n"
    "type: uchar\n"
    "dimension: 3\n"
    "sizes: 2 2 2\n"
    "content: <script>alert('content')</script>\n"
    "spacings: 1 1 1\n"
    "encoding: raw\n"
    "<script>key</script>:=<script>alert('value')</script>\n"
    "\n";

class HtmlEscaping : public ::testing::Test {
  protected:
    void SetUp() override {
        // One directory per test: ctest runs the tests of this fixture in parallel.
        dir_ = fs::path(DVR_BINARY_DIR) / "html_escaping_test" /
               ::testing::UnitTest::GetInstance()->current_test_info()->name() / "<script>dir";
        fs::remove_all(dir_.parent_path());
        fs::create_directories(dir_);
        write_file(dir_ / "v<script>.nrrd", std::string(kNrrdHeader) + std::string("\x00\x40\x80\xff\x10\x20\x30\x40", 8));
        const std::string common = R"(
  "volume": { "path": "v<script>.nrrd", "data_model": "cell" },
  "transfer_function": { "points": [[0, 0.0, 0.0, 1.0, 0.0], [255, 1.0, 1.0, 0.0, 0.9]],
                         "opacity_unit_length": 1.0 },
  "view": { "projection": "orthographic", "eye": [0.5, 0.5, -5], "target": [0.5, 0.5, 0.5], "up": [0, -1, 0],
            "extent": 1.6, "width": 16, "height": 16 },
  "metrics": { "threshold": [ { "condition": "a >= 0.05" } ] },)";
        write_file(dir_ / "a<script>.json",
                   "{" + common + R"( "algorithm": { "preset": "raycast", "step": 0.1 } })");
        write_file(dir_ / "b<script>.json",
                   "{" + common + R"( "algorithm": { "preset": "raycast_cellface" } })");
        write_file(dir_ / "c<script>.json",
                   "{" + common + R"( "algorithm": { "preset": "coherent_projection" },
  "backend": { "name": "gl", "context": "egl" } })");
    }
    void TearDown() override { fs::remove_all(dir_.parent_path()); }
    fs::path dir_;
};

TEST_F(HtmlEscaping, CompareReport) {
    const fs::path out = dir_ / "compare<script>";
    const Result r = run("compare " + quoted(dir_ / "a<script>.json") + " " + quoted(dir_ / "b<script>.json") +
                         " -o " + quoted(out));
    ASSERT_TRUE(r.status == 0 || r.status == 1) << r.output;
    ASSERT_TRUE(fs::exists(out / "report.html")) << r.output;
    EXPECT_GE(expect_no_script(out), 1);
    const std::string page = read_file(out / "report.html");
    // The spec names (title, headings, captions) and the volume path (the resolved specs) reach it.
    EXPECT_NE(page.find("a&lt;script&gt;"), std::string::npos);
    EXPECT_NE(page.find("b&lt;script&gt;"), std::string::npos);
    EXPECT_NE(page.find("v&lt;script&gt;.nrrd"), std::string::npos);
}

TEST_F(HtmlEscaping, ProbePictures) {
    const fs::path out = dir_ / "probe<script>";
    const Result r = run("probe " + quoted(dir_ / "a<script>.json") + " --pixel 8,8 -o " + quoted(out));
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_GE(expect_no_script(out), 1);
}

TEST_F(HtmlEscaping, VerifyPage) {
    const fs::path out = dir_ / "verify<script>";
    const Result r = run("verify " + quoted(dir_ / "c<script>.json") + " -o " + quoted(out));
    if (r.status == 2 && (r.output.find("OpenGL context could be created") != std::string::npos ||
                          r.output.find("has no OpenGL path") != std::string::npos))
        GTEST_SKIP() << r.output;
    ASSERT_TRUE(fs::exists(out / "verify.html")) << r.output;
    EXPECT_GE(expect_no_script(out), 1);
    const std::string page = read_file(out / "verify.html");
    EXPECT_NE(page.find("c&lt;script&gt;"), std::string::npos);
}

}  // namespace
