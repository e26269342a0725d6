// The spec: the format's example specs parse as they are; `base` merging (object merge, array replace,
// null delete, nested bases, paths relative to the file holding them, cycles); every bad input gives an
// InputError naming the file and the key; presets fill what the paper's Table 1 says; to_json parses back to
// the same spec; resolution against the volume.
#include "core/spec.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/spec_reader.h"

namespace dvr {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// A fresh directory for spec files, removed at the end of the test.
class SpecDir {
  public:
    SpecDir() {
        const auto *info = ::testing::UnitTest::GetInstance()->current_test_info();
        path_ = fs::temp_directory_path() /
                fmt::format("dvr_spec_{}_{}_{}", info->test_suite_name(), info->name(), getpid());
        fs::remove_all(path_);
        fs::create_directories(path_);
    }
    ~SpecDir() {
        std::error_code ec;
        fs::remove_all(path_, ec);
    }
    std::string write(const std::string &name, const std::string &text) const {
        fs::path p = path_ / name;
        fs::create_directories(p.parent_path());
        std::ofstream(p) << text;
        return p.string();
    }
    std::string file(const std::string &name) const { return (path_ / name).lexically_normal().string(); }
    const fs::path &path() const { return path_; }

  private:
    fs::path path_;
};

// The message of the InputError that f throws ("" and a test failure if it throws none).
template <typename F>
std::string input_error(F &&f) {
    try {
        f();
    } catch (const InputError &e) {
        return e.what();
    }
    ADD_FAILURE() << "no InputError";
    return "";
}

#define EXPECT_CONTAINS(haystack, needle)                            \
    EXPECT_NE(std::string(haystack).find(needle), std::string::npos) \
        << "\"" << (needle) << "\" not in: " << (haystack)

// A small valid spec; tests patch it with RFC 7386 merge patches (which merge like `base`).
json minimal_spec() {
    return json::parse(R"({
      "volume": { "path": "vol.nrrd" },
      "transfer_function": { "points": [[0, 0, 0, 0, 0], [100, 1, 0.5, 0.25, 0.5]] },
      "view": { "eye": [0, 0, -10], "target": [0, 0, 0] }
    })");
}

RenderSpec parse_patched(const json &patch, const std::string &where = "test.json") {
    json document = minimal_spec();
    document.merge_patch(patch);
    return parse_spec(document, where, "/data");
}

// Four of the example specs (examples/specs), verbatim, with their volume path one folder up.
const char *kStentRaycast = R"({
  "volume": { "path": "../data/ct_stent.nrrd", "data_model": "cell" },
  "transfer_function": {
    "points": [
      [0,    0.0, 0.0, 0.0, 0.0],
      [300,  0.9, 0.5, 0.3, 0.0],
      [800,  0.9, 0.6, 0.4, 0.05],
      [1400, 1.0, 1.0, 0.9, 0.4],
      [2000, 1.0, 1.0, 1.0, 0.9]
    ],
    "opacity_unit_length": 1.0
  },
  "view": {
    "projection": "orthographic",
    "eye": [63.5, 63.5, -400], "target": [63.5, 63.5, 127.5], "up": [0, -1, 0],
    "extent": 300, "width": 256, "height": 256
  },
  "algorithm": { "preset": "raycast", "interpolation": "data", "step": 0.5 },
  "backend": "software"
}
)";
const char *kStentBench = R"({
  "base": "stent_raycast.json",
  "view": {
    "projection": "orthographic",
    "eye": [63.5, 63.5, 527.5], "target": [63.5, 63.5, 127.5], "up": [0, 1, 0],
    "extent": 128, "width": 512, "height": 512
  }
}
)";
const char *kStentMetrics = R"({
  "base": "stent_raycast.json",
  "metrics": {
    "threshold": [ { "condition": "a >= 0.11" }, { "condition": "r >= 0.2 && a >= 0.1" } ],
    "pixel_probe": [ [128, 128] ],
    "data_probe": [ [64, 64, 128] ]
  }
}
)";
const char *kStentCoherentGl = R"({
  "base": "stent_raycast.json",
  "algorithm": { "preset": "coherent_projection", "polygonalization": "coherent" },
  "backend": { "name": "gl", "context": "egl", "framebuffer": "rgba32f" }
}
)";

class FormatSpecs : public ::testing::Test {
  protected:
    void SetUp() override {
        dir.write("specs/stent_raycast.json", kStentRaycast);
        dir.write("specs/stent_bench.json", kStentBench);
        dir.write("specs/stent_metrics.json", kStentMetrics);
        dir.write("specs/stent_coherent_gl.json", kStentCoherentGl);
    }
    SpecDir dir;
};

TEST_F(FormatSpecs, RaycastParsesWithEveryValue) {
    RenderSpec s = parse_spec_file(dir.file("specs/stent_raycast.json"));
    EXPECT_EQ(s.volume.path, dir.file("data/ct_stent.nrrd"));
    EXPECT_EQ(s.volume.data_model, DataModel::cell);
    ASSERT_EQ(s.transfer_function.points().size(), 5u);
    EXPECT_EQ(s.transfer_function.points()[3].scalar, 1400.0);
    EXPECT_EQ(s.transfer_function.points()[3].rgb, glm::dvec3(1.0, 1.0, 0.9));
    EXPECT_EQ(s.transfer_function.points()[3].opacity, 0.4);
    EXPECT_EQ(s.transfer_function.opacity_unit_length(), 1.0);
    EXPECT_EQ(s.view.projection, Projection::orthographic);
    EXPECT_EQ(s.view.eye, glm::dvec3(63.5, 63.5, -400));
    EXPECT_EQ(s.view.target, glm::dvec3(63.5, 63.5, 127.5));
    EXPECT_EQ(s.view.up, glm::dvec3(0, -1, 0));
    EXPECT_EQ(s.view.extent, 300.0);
    EXPECT_EQ(s.view.width, 256);
    EXPECT_EQ(s.view.height, 256);
    EXPECT_EQ(s.algorithm.preset, Preset::raycast);
    EXPECT_EQ(s.algorithm.interpolation, Interpolation::data);
    EXPECT_EQ(s.algorithm.step, 0.5);
    EXPECT_EQ(s.backend.name, BackendName::software);
    EXPECT_FALSE(s.metrics.any());
    EXPECT_EQ(s.source_file, dir.file("specs/stent_raycast.json"));
}

TEST_F(FormatSpecs, BenchReplacesTheViewArraysAndKeepsTheRest) {
    RenderSpec s = parse_spec_file(dir.file("specs/stent_bench.json"));
    EXPECT_EQ(s.volume.path, dir.file("data/ct_stent.nrrd"));  // relative to the base file
    EXPECT_EQ(s.view.eye, glm::dvec3(63.5, 63.5, 527.5));
    EXPECT_EQ(s.view.up, glm::dvec3(0, 1, 0));
    EXPECT_EQ(s.view.extent, 128.0);
    EXPECT_EQ(s.view.width, 512);
    EXPECT_EQ(s.algorithm.step, 0.5);
    EXPECT_EQ(s.transfer_function.points().size(), 5u);
}

TEST_F(FormatSpecs, MetricsAddsThresholdsAndProbes) {
    RenderSpec s = parse_spec_file(dir.file("specs/stent_metrics.json"));
    ASSERT_EQ(s.metrics.threshold.size(), 2u);
    EXPECT_EQ(s.metrics.threshold[0].condition, "a >= 0.11");
    EXPECT_EQ(s.metrics.threshold[1].condition, "r >= 0.2 && a >= 0.1");
    EXPECT_EQ(s.metrics.threshold[1].on, ThresholdOn::accumulated);
    ASSERT_EQ(s.metrics.pixel_probe.size(), 1u);
    EXPECT_EQ(s.metrics.pixel_probe[0], glm::ivec2(128, 128));
    ASSERT_EQ(s.metrics.data_probe.size(), 1u);
    EXPECT_EQ(s.metrics.data_probe[0], glm::ivec3(64, 64, 128));
    EXPECT_TRUE(s.metrics.cell_probe.empty());
}

TEST_F(FormatSpecs, CoherentGlSwitchesPresetAndBackend) {
    RenderSpec s = parse_spec_file(dir.file("specs/stent_coherent_gl.json"));
    EXPECT_EQ(s.algorithm.preset, Preset::coherent_projection);
    EXPECT_EQ(s.algorithm.scan_conversion, ScanConversion::polygon);
    EXPECT_EQ(s.algorithm.sampling, Sampling::cell_face);
    EXPECT_EQ(s.algorithm.polygonalization, Polygonalization::coherent);
    // The base's "interpolation": "data" is kept; the cell-face rule follows it.
    EXPECT_EQ(s.algorithm.interpolation, Interpolation::data);
    EXPECT_EQ(s.algorithm.cell_face_rule, CellFaceRule::average_data);
    EXPECT_EQ(s.backend.name, BackendName::gl);
    EXPECT_EQ(s.backend.context, GlContext::egl);
    EXPECT_EQ(s.backend.framebuffer, Framebuffer::rgba32f);
}

// The project's example specs.
std::vector<fs::path> example_specs() {
    std::vector<fs::path> files;
    for (const auto &entry : fs::directory_iterator(DVR_SOURCE_DIR "/examples/specs"))
        if (entry.path().extension() == ".json") files.push_back(entry.path());
    std::sort(files.begin(), files.end());
    return files;
}

TEST(ExampleSpecs, EveryOneParsesNamesAnExistingVolumeAndRoundTrips) {
    std::vector<fs::path> files = example_specs();
    EXPECT_GE(files.size(), 25u);  // 4 stent specs, 7 presets x 3 volumes, 4 paper_fig3
    for (const fs::path &file : files) {
        SCOPED_TRACE(file.string());
        RenderSpec s;
        try {
            s = parse_spec_file(file.string());
        } catch (const InputError &e) {
            ADD_FAILURE() << e.what();
            continue;
        }
        if (!s.volume.path.empty()) {
            EXPECT_TRUE(fs::exists(s.volume.path)) << s.volume.path;
        }
        EXPECT_LE(s.view.width * s.view.height, 512 * 512);
        json resolved = to_json(s);
        EXPECT_EQ(to_json(parse_spec(resolved, "resolved.json", "/")), resolved);
    }
}

// ---- base merging -------------------------------------------------------------------------------

TEST(SpecBase, ObjectsMergeArraysReplaceNullDeletes) {
    SpecDir dir;
    dir.write("base.json", R"({
      "volume": { "path": "vol.nrrd" },
      "transfer_function": { "points": [[0, 0, 0, 0, 0], [10, 1, 1, 1, 1]], "opacity_unit_length": 2 },
      "view": { "eye": [0, 0, -10], "target": [0, 0, 0], "width": 64, "height": 32, "extent": 5 },
      "algorithm": { "preset": "raycast", "step": 0.25, "early_termination": 0.99 },
      "metrics": { "pixel_probe": [[1, 1], [2, 2]], "vertex_records": true }
    })");
    std::string top = dir.write("top.json", R"({
      "base": "base.json",
      "transfer_function": { "points": [[5, 0.5, 0.5, 0.5, 0.5]] },
      "view": { "width": 128, "extent": null },
      "algorithm": { "early_termination": null, "interpolation": "color" },
      "metrics": { "pixel_probe": [[3, 3]], "vertex_records": null }
    })");
    RenderSpec s = parse_spec_file(top);
    // Objects merge key by key.
    EXPECT_EQ(s.view.width, 128);
    EXPECT_EQ(s.view.height, 32);
    EXPECT_EQ(s.algorithm.step, 0.25);
    EXPECT_EQ(s.algorithm.interpolation, Interpolation::color);
    EXPECT_EQ(s.transfer_function.opacity_unit_length(), 2.0);
    // Arrays replace.
    ASSERT_EQ(s.transfer_function.points().size(), 1u);
    EXPECT_EQ(s.transfer_function.points()[0].scalar, 5.0);
    ASSERT_EQ(s.metrics.pixel_probe.size(), 1u);
    EXPECT_EQ(s.metrics.pixel_probe[0], glm::ivec2(3, 3));
    // null deletes: back to the defaults.
    EXPECT_EQ(s.view.extent, 0.0);
    EXPECT_FALSE(s.algorithm.early_termination.has_value());
    EXPECT_FALSE(s.metrics.vertex_records);
}

TEST(SpecBase, ObjectReplacesScalarAndScalarReplacesObject) {
    SpecDir dir;
    json base = minimal_spec();
    base["backend"] = {{"name", "gl"}, {"context", "osmesa"}};
    dir.write("base.json", base.dump());
    RenderSpec to_software =
        parse_spec_file(dir.write("a.json", R"({"base": "base.json", "backend": "software"})"));
    EXPECT_EQ(to_software.backend.name, BackendName::software);
    EXPECT_EQ(to_software.backend.context, GlContext::egl);  // the object is gone, not merged
    dir.write("b.json", R"({"base": "a.json", "backend": {"name": "gl", "framebuffer": "rgba8"}})");
    RenderSpec to_gl = parse_spec_file(dir.file("b.json"));
    EXPECT_EQ(to_gl.backend.name, BackendName::gl);
    EXPECT_EQ(to_gl.backend.framebuffer, Framebuffer::rgba8);
    EXPECT_EQ(to_gl.backend.context, GlContext::egl);
}

TEST(SpecBase, NestedBasesWithPathsRelativeToTheFileHoldingThem) {
    SpecDir dir;
    // grand/grand.json holds the volume path; mid/mid.json names it as ../grand/grand.json.
    json grand = minimal_spec();
    grand["volume"]["path"] = "volumes/head.nii.gz";
    dir.write("grand/grand.json", grand.dump());
    dir.write("mid/mid.json", R"({"base": "../grand/grand.json", "view": {"width": 100}})");
    dir.write("top.json", R"({"base": "mid/mid.json", "view": {"height": 50}})");
    RenderSpec s = parse_spec_file(dir.file("top.json"));
    EXPECT_EQ(s.volume.path, dir.file("grand/volumes/head.nii.gz"));
    EXPECT_EQ(s.view.width, 100);
    EXPECT_EQ(s.view.height, 50);

    // A path given again in a later file is relative to that file.
    dir.write("mid/mid2.json", R"({"base": "../grand/grand.json", "volume": {"path": "../data/ct.nrrd"}})");
    EXPECT_EQ(parse_spec_file(dir.file("mid/mid2.json")).volume.path, dir.file("data/ct.nrrd"));
    // An absolute path stays.
    dir.write(
        "abs.json",
        R"({"base": "grand/grand.json", "volume": {"path": "/elsewhere/v.raw", "dims": [2,2,2], "type": "uint8"}})");
    EXPECT_EQ(parse_spec_file(dir.file("abs.json")).volume.path, "/elsewhere/v.raw");
    // parse_spec resolves its own paths and bases against base_directory.
    json in_memory = {{"base", "grand/grand.json"}, {"volume", {{"path", "v.nrrd"}}}};
    EXPECT_EQ(parse_spec(in_memory, "memory", dir.path().string()).volume.path, dir.file("v.nrrd"));
}

TEST(SpecBase, GeneratorInBaseCanBeSwitchedToAFileWithNull) {
    SpecDir dir;
    json base = minimal_spec();
    base["volume"] = {{"generator", "corners"}, {"size", {4, 4, 4}}, {"value", 2}};
    dir.write("base.json", base.dump());
    dir.write(
        "top.json",
        R"({"base": "base.json", "volume": {"generator": null, "size": null, "value": null, "path": "v.nrrd"}})");
    RenderSpec s = parse_spec_file(dir.file("top.json"));
    EXPECT_EQ(s.volume.generator, "");
    EXPECT_EQ(s.volume.path, dir.file("v.nrrd"));
    // Without the nulls both remain, which is an error naming the volume.
    dir.write("both.json", R"({"base": "base.json", "volume": {"path": "v.nrrd"}})");
    std::string m = input_error([&] { parse_spec_file(dir.file("both.json")); });
    EXPECT_CONTAINS(m, "volume: give either path or generator, not both");
}

TEST(SpecBase, CyclesAreErrors) {
    SpecDir dir;
    dir.write("a.json", R"({"base": "b.json"})");
    dir.write("b.json", R"({"base": "a.json"})");
    std::string m = input_error([&] { parse_spec_file(dir.file("a.json")); });
    EXPECT_CONTAINS(m, "b.json: base");
    EXPECT_CONTAINS(m, "cycle");
    EXPECT_CONTAINS(m, "a.json -> b.json -> a.json");
    dir.write("self.json", R"({"base": "./self.json"})");
    EXPECT_CONTAINS(input_error([&] { parse_spec_file(dir.file("self.json")); }), "cycle");
}

TEST(SpecBase, MissingOrBadBaseNamesTheIncludingFile) {
    SpecDir dir;
    std::string top = dir.write("top.json", R"({"base": "nowhere.json"})");
    std::string m = input_error([&] { parse_spec_file(top); });
    EXPECT_CONTAINS(m, top + ": base: cannot open");
    EXPECT_CONTAINS(m, "nowhere.json");
    dir.write("num.json", R"({"base": 3})");
    EXPECT_CONTAINS(input_error([&] { parse_spec_file(dir.file("num.json")); }),
                    "num.json: base: expected a spec file name");
    EXPECT_CONTAINS(input_error([&] { parse_spec_file(dir.file("absent.json")); }), "cannot open");
}

// A device or a directory as a spec or a base is refused before reading: /dev/zero would be read
// until memory runs out, a FIFO such as /dev/stdin would block, a directory reads as empty text.
TEST(SpecBase, OnlyRegularFilesAreRead) {
    SpecDir dir;
    std::string top = dir.write("zero.json", R"({"base": "/dev/zero"})");
    std::string m = input_error([&] { parse_spec_file(top); });
    EXPECT_CONTAINS(m, top + ": base: \"/dev/zero\" is not a regular file");
    dir.write("dir.json", R"({"base": "."})");
    EXPECT_CONTAINS(input_error([&] { parse_spec_file(dir.file("dir.json")); }), "is not a regular file");
    EXPECT_CONTAINS(input_error([&] { parse_spec_file("/dev/null"); }), "\"/dev/null\" is not a regular file");
}

TEST(SpecBase, AnErrorInABaseKeyNamesTheBaseFile) {
    SpecDir dir;
    json base = minimal_spec();
    base["algorithm"] = {{"step", -1}};
    dir.write("sub/base.json", base.dump());
    dir.write("top.json", R"({"base": "sub/base.json", "view": {"width": 10}})");
    std::string m = input_error([&] { parse_spec_file(dir.file("top.json")); });
    EXPECT_CONTAINS(m, "sub/base.json: algorithm.step: -1 is out of range");
    // The same key set again in the top file is that file's.
    dir.write("top2.json", R"({"base": "sub/base.json", "algorithm": {"step": 0}})");
    m = input_error([&] { parse_spec_file(dir.file("top2.json")); });
    EXPECT_CONTAINS(m, "top2.json: algorithm.step: 0 is out of range");
}

TEST(SpecJson, SyntaxErrorsNameFileLineAndColumn) {
    SpecDir dir;
    std::string f = dir.write("bad.json", "{\n  \"view\": {\n    \"width\": 256,\n  }\n}\n");
    std::string m = input_error([&] { parse_spec_file(f); });
    EXPECT_CONTAINS(m, f + ": line 4, column 3");
    dir.write("ok.json", R"({"base": "broken.json"})");
    dir.write("broken.json", "{\"volume\": [1, 2");
    m = input_error([&] { parse_spec_file(dir.file("ok.json")); });
    EXPECT_CONTAINS(m, "broken.json: line 1, column 17");
}

TEST(SpecJson, KeysGivenTwiceAreErrors) {
    SpecDir dir;
    std::string f = dir.write("dup.json", R"({"algorithm": {"step": 1, "preset": "raycast", "step": 2}})");
    EXPECT_CONTAINS(input_error([&] { parse_spec_file(f); }), "dup.json: algorithm.step: key given twice");
    f = dir.write(
        "dup2.json",
        R"({"metrics": {"threshold": [{"condition": "a > 0"}, {"on": "sample", "on": "sample"}]}})");
    EXPECT_CONTAINS(input_error([&] { parse_spec_file(f); }), "metrics.threshold[1].on: key given twice");
    // The same key in two different objects is fine.
    EXPECT_NO_THROW(parse_json_text(R"({"a": {"x": 1}, "b": {"x": 2}, "c": [{"x": 1}, {"x": 2}]})", "t"));
}

// Deep nesting is refused while parsing: 100 000 nested arrays used to overflow the stack in the
// recursive walks of the document (found by fuzzing). 256 levels are accepted, 257 are not.
TEST(SpecJson, NestingIsBounded) {
    auto nested = [](int depth) { return R"({"view": )" + std::string(depth - 1, '[') + std::string(depth - 1, ']') + "}"; };
    EXPECT_NO_THROW(parse_json_text(nested(256), "t"));
    EXPECT_CONTAINS(input_error([&] { parse_json_text(nested(257), "deep.json"); }),
                    "deep.json: view: nested deeper than 256 levels");
    EXPECT_CONTAINS(input_error([&] { parse_json_text(nested(100000), "deep.json"); }), "nested deeper");
}

TEST(SpecJson, NumbersTooLargeForADoubleAreErrors) {
    SpecDir dir;
    std::string f = dir.write("t.json", R"({"view": {"extent": 1e999}})");
    std::string m = input_error([&] { parse_spec_file(f); });
    EXPECT_EQ(m.rfind(f + ": ", 0), 0u) << m;
    EXPECT_CONTAINS(m, "overflow");
}

// ---- bad input ----------------------------------------------------------------------------------

struct BadCase {
    const char *patch;  // merged over minimal_spec()
    const char *key;    // expected after "test.json: "
    const char *words;  // part of the explanation
};

TEST(SpecErrors, EveryBadValueNamesFileKeyAndProblem) {
    const BadCase cases[] = {
        {R"({"volumes": {}})", "volumes", "did you mean volume?"},
        {R"({"algorithm": {"stpe": 1}})", "algorithm.stpe", "did you mean step?"},
        {R"({"view": {"widht": 1}})", "view.widht", "did you mean width?"},
        {R"({"algorithm": {"zzzz": 1}})", "algorithm.zzzz", "accepted keys here: preset, interpolation"},
        {R"({"view": {"width": "256"}})", "view.width", "expected an integer, got \"256\""},
        {R"({"view": {"width": 2.5}})", "view.width", "expected an integer"},
        {R"({"view": {"eye": [0, 0]}})", "view.eye", "expected an array of 3 numbers"},
        {R"({"view": {"eye": "here"}})", "view.eye", "expected an array of 3 numbers"},
        {R"({"algorithm": "raycast"})", "algorithm", "expected an object"},
        {R"({"algorithm": {"step": -1}})", "algorithm.step", "-1 is out of range: must be > 0"},
        {R"({"algorithm": {"step": 0}})", "algorithm.step", "must be > 0"},
        {R"({"algorithm": {"intermediate_image": 1}})", "algorithm.intermediate_image",
         "expected true or false"},
        {R"({"transfer_function": {"points": [[0, 0, 0, 0, 1.5]]}})", "transfer_function.points[0]",
         "opacity = 1.5 is outside [0, 1]"},
        {R"({"transfer_function": {"points": [[0, 0, -0.1, 0, 0]]}})", "transfer_function.points[0]",
         "g = -0.1 is outside [0, 1]"},
        {R"({"transfer_function": {"points": [[0, 1.01, 0, 0, 0]]}})", "transfer_function.points[0]",
         "r = 1.01"},
        {R"({"transfer_function": {"points": [[5, 0, 0, 0, 0], [3, 0, 0, 0, 0]]}})",
         "transfer_function.points[1]", "sorted by scalar"},
        {R"({"transfer_function": {"points": [[1, 0, 0, 0, 0], [1, 0, 0, 0, 0], [1, 0, 0, 0, 0]]}})",
         "transfer_function.points[2]", "at most two"},
        {R"({"transfer_function": {"points": []}})", "transfer_function.points", "at least 1 control point"},
        {R"({"transfer_function": {"points": [[0, 0, 0, 0]]}})", "transfer_function.points[0]",
         "expected an array of 5 numbers"},
        {R"({"transfer_function": {"points": [[0, 0, 0, 0, 0, 0]]}})", "transfer_function.points[0]",
         "5 numbers"},
        {R"({"transfer_function": {"points": 3}})", "transfer_function.points",
         "expected an array of rows of 5 numbers"},
        {R"({"transfer_function": {"opacity_unit_length": 0}})", "transfer_function.opacity_unit_length",
         "must be > 0"},
        {R"({"transfer_function": {"opacity_unit_length": -2}})", "transfer_function.opacity_unit_length",
         "must be > 0"},
        {R"({"view": {"width": 0}})", "view.width", "in 1..16384"},
        {R"({"view": {"height": -3}})", "view.height", "in 1..16384"},
        {R"({"view": {"height": 16385}})", "view.height", "in 1..16384"},
        {R"({"view": {"eye": [0, 0, 0]}})", "view.target", "equals view.eye"},
        {R"({"view": {"up": [0, 0, 2]}})", "view.up", "parallel to the view direction"},
        {R"({"view": {"up": [0, 0, -1e-9]}})", "view.up", "parallel"},
        {R"({"view": {"up": [0, 0, 0]}})", "view.up", "zero length"},
        {R"({"view": {"fov_y": 0}})", "view.fov_y", "in (0, 180)"},
        {R"({"view": {"fov_y": 180}})", "view.fov_y", "in (0, 180)"},
        {R"({"view": {"projection": "perspective", "fov_y": -5}})", "view.fov_y", "in (0, 180)"},
        {R"({"view": {"extent": 0}})", "view.extent", "must be > 0"},
        {R"({"view": {"extent": -1}})", "view.extent", "must be > 0"},
        {R"({"view": {"pixel_center": 1}})", "view.pixel_center", "in [0, 1)"},
        {R"({"view": {"pixel_center": -0.5}})", "view.pixel_center", "in [0, 1)"},
        {R"({"view": {"projection": "ortho"}})", "view.projection",
         "\"ortho\" is not one of orthographic, perspective"},
        {R"({"algorithm": {"kernel_radius": 0}})", "algorithm.kernel_radius", "must be > 0"},
        {R"({"algorithm": {"kernel_sigma": -0.7}})", "algorithm.kernel_sigma", "must be > 0"},
        {R"({"algorithm": {"early_termination": 0}})", "algorithm.early_termination", "in (0, 1]"},
        {R"({"algorithm": {"early_termination": 1.5}})", "algorithm.early_termination", "in (0, 1]"},
        {R"({"algorithm": {"footprint_table_size": 4}})", "algorithm.footprint_table_size", "in 8.."},
        {R"({"algorithm": {"tolerance": 0}})", "algorithm.tolerance", "must be > 0"},
        {R"({"algorithm": {"sampling": "regualr"}})", "algorithm.sampling",
         "\"regualr\" is not one of cell_face, regular, slices, object_slices, splat"},
        {R"({"algorithm": {"preset": "raytrace"}})", "algorithm.preset",
         "is not one of raycast, raycast_cellface"},
        {R"({"algorithm": {"sampling": 3}})", "algorithm.sampling", "expected one of cell_face, regular"},
        {R"({"algorithm": {"sampling": "splat"}})", "algorithm.sampling",
         "\"splat\" contradicts algorithm.preset \"raycast\" (the default), which uses sampling regular"},
        {R"({"algorithm": {"preset": "raycast", "scan_conversion": "polygon"}})", "algorithm.scan_conversion",
         "contradicts algorithm.preset \"raycast\", which uses scan_conversion volume"},
        {R"({"algorithm": {"preset": "splatting"}, "volume": {"data_model": "cell"}})", "volume.data_model",
         "\"cell\" contradicts algorithm.preset \"splatting\", which uses data_model voxel"},
        {R"({"algorithm": {"preset": "shear_warp", "sampling": "slices"}})", "algorithm.sampling",
         "object_slices"},
        {R"({"volume": {"generator": "ramp"}})", "volume", "not both"},
        {R"({"volume": {"path": null}})", "volume", "needs path"},
        {R"({"volume": {"path": ""}})", "volume.path", "empty file name"},
        {R"({"volume": {"path": "ct.vtk"}})", "volume.path", "unknown extension"},
        {R"({"volume": {"path": "ct.nrrd.bak"}})", "volume.path", "unknown extension"},
        {R"({"volume": {"path": "v.raw"}})", "volume.dims", "required key is missing"},
        {R"({"volume": {"path": "v.raw", "dims": [2, 2, 2]}})", "volume.type", "required key is missing"},
        {R"({"volume": {"path": "v.raw", "dims": [2, 2, 2], "type": "int128"}})", "volume.type",
         "is not one of uint8"},
        {R"({"volume": {"path": "v.raw", "dims": [2, 0, 2], "type": "uint8"}})", "volume.dims",
         "must be >= 1"},
        {R"({"volume": {"path": "v.raw", "dims": [2, 2, 2], "type": "uint8", "endian": "middle"}})",
         "volume.endian", "little, big"},
        {R"({"volume": {"path": "v.raw", "dims": [2, 2, 2], "type": "uint8", "header_bytes": -1}})",
         "volume.header_bytes", ">= 0"},
        {R"({"volume": {"path": "v.raw", "dims": [2, 2, 2], "type": "uint8", "spacing": [1, 0, 1]}})",
         "volume.spacing", "must be > 0"},
        {R"({"volume": {"dims": [2, 2, 2]}})", "volume.dims", "applies only to .raw files"},
        {R"({"volume": {"spacing": [1, 1, 1]}})", "volume.spacing", "holds its own"},
        {R"({"volume": {"f_m": 6}})", "volume.f_m", "applies only to generators"},
        {R"({"volume": {"non_finite": "nan"}})", "volume.non_finite", "is not one of error, zero"},
        {R"({"volume": {"path": null, "generator": "sphere"}})", "volume.generator",
         "is not one of constant, ramp"},
        {R"({"volume": {"path": null, "generator": "ramp", "axis": 3}})", "volume.axis",
         "in 0..2"},
        {R"({"volume": {"path": null, "generator": "ramp", "size": [1, 4, 4]}})", "volume.size",
         "must be >= 2"},
        {R"({"volume": {"path": null, "generator": "ramp", "f_m": 3}})", "volume.f_m",
         "applies only to generator marschner_lobb, not ramp"},
        {R"({"volume": {"path": null, "generator": "constant", "dims": [4, 4, 4]}})", "volume.dims",
         "generators take size"},
        {R"({"volume": {"path": null, "generator": "marschner_lobb", "f_m": 0}})", "volume.f_m",
         "must be > 0"},
        {R"({"volume": {"path": null, "generator": "corners", "corners": [[4, 0, 0]]}})", "volume.corners[0]",
         "not a grid point"},
        {R"({"volume": {"path": null, "generator": "corners", "corners": [[1, 0]]}})", "volume.corners[0]",
         "3 integers"},
        {R"({"volume": {"path": null, "generator": "molecule", "charges": [[1, 2, 3]]}})",
         "volume.charges[0]", "4 numbers"},
        {R"({"volume": {"path": null, "generator": "molecule", "clamp": 0}})", "volume.clamp", "must be > 0"},
        {R"({"backend": "vulkan"})", "backend", "\"vulkan\" is not one of software, gl"},
        {R"({"backend": 1})", "backend", "expected \"software\", \"gl\" or an object"},
        {R"({"backend": {"context": "egl"}})", "backend.name", "required key is missing"},
        {R"({"backend": {"name": "gl", "context": "glx"}})", "backend.context", "is not one of egl, osmesa"},
        {R"({"backend": {"name": "gl", "framebuffer": "rgb8"}})", "backend.framebuffer", "rgba32f, rgba8"},
        {R"({"backend": {"name": "gl", "gallium_driver": "zink"}})", "backend.gallium_driver",
         "llvmpipe, softpipe"},
        {R"({"backend": {"name": "gl", "ctx": "egl"}})", "backend.ctx", "unknown key"},
        {R"({"metrics": {"threshold": [{"condition": "a >= 0.1"}, {"condition": "a >> 0.1"}]}})",
         "metrics.threshold[1].condition",
         "\"a >> 0.1\": malformed comparison operator; expected >=, >, <=, <, == or != at character 3"},
        {R"({"metrics": {"threshold": [{"on": "sample"}]}})", "metrics.threshold[0].condition",
         "required key is missing"},
        {R"({"metrics": {"threshold": [{"condition": "a > 0", "on": "both"}]}})", "metrics.threshold[0].on",
         "accumulated, sample"},
        {R"({"metrics": {"threshold": ["a > 0"]}})", "metrics.threshold[0]", "expected an object"},
        {R"({"metrics": {"threshold": {"condition": "a > 0"}}})", "metrics.threshold", "expected an array"},
        {R"({"metrics": {"pixel_probe": [[1, 2, 3]]}})", "metrics.pixel_probe[0]", "2 integers"},
        {R"({"metrics": {"pixel_probe": [[-1, 2]]}})", "metrics.pixel_probe[0]", "negative"},
        {R"({"metrics": {"cell_probe": [[0, 0, 0], [0, -1, 0]]}})", "metrics.cell_probe[1]", "negative"},
        {R"({"metrics": {"data_probe": [[0.5, 0, 0]]}})", "metrics.data_probe[0]", "3 integers"},
        {R"({"metrics": {"vertex_records": "yes"}})", "metrics.vertex_records", "true or false"},
        {R"({"metrics": {"pixel_probes": []}})", "metrics.pixel_probes", "did you mean pixel_probe?"},
    };
    for (const BadCase &c : cases) {
        SCOPED_TRACE(c.patch);
        std::string m = input_error([&] { parse_patched(json::parse(c.patch)); });
        EXPECT_EQ(m.rfind(std::string("test.json: ") + c.key + ": ", 0), 0u) << m;
        EXPECT_CONTAINS(m, c.words);
    }
}

TEST(SpecErrors, TheStyleGuideMessageExactly) {
    std::string m = input_error(
        [] { parse_patched(json::parse(R"({"algorithm": {"sampling": "regualr"}})"), "stent.json"); });
    EXPECT_EQ(m,
              "stent.json: algorithm.sampling: \"regualr\" is not one of cell_face, regular, slices, "
              "object_slices, splat");
}

TEST(SpecErrors, RequiredKeysAreNamed) {
    const std::pair<const char *, const char *> cases[] = {
        {"/volume", "test.json: volume: required key is missing"},
        {"/transfer_function", "test.json: transfer_function.points: required key is missing"},
        {"/transfer_function/points", "test.json: transfer_function.points: required key is missing"},
        {"/view", "test.json: view: required key is missing"},
        {"/view/eye", "test.json: view.eye: required key is missing"},
        {"/view/target", "test.json: view.target: required key is missing"},
    };
    for (const auto &[pointer, message] : cases) {
        json document = minimal_spec();
        document.at(json::json_pointer(pointer).parent_pointer()).erase(json::json_pointer(pointer).back());
        EXPECT_EQ(input_error([&] { parse_spec(document, "test.json", "/"); }), message);
    }
    EXPECT_CONTAINS(input_error([] { parse_spec(json::array(), "test.json", "/"); }),
                    "test.json: a spec is a JSON object");
}

TEST(SpecErrors, NaNAndInfinityAnywhereAreErrors) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();
    const std::pair<const char *, const char *> places[] = {
        {"/view/eye/1", "view.eye"},
        {"/view/extent", "view.extent"},
        {"/view/fov_y", "view.fov_y"},
        {"/transfer_function/points/1/0", "transfer_function.points[1]"},
        {"/transfer_function/opacity_unit_length", "transfer_function.opacity_unit_length"},
        {"/algorithm/step", "algorithm.step"},
        {"/algorithm/early_termination", "algorithm.early_termination"},
        {"/algorithm/tolerance", "algorithm.tolerance"},
    };
    for (double bad : {nan, inf, -inf})
        for (const auto &[pointer, key] : places) {
            json document = minimal_spec();
            document[json::json_pointer(pointer)] = bad;
            std::string m = input_error([&] { parse_spec(document, "test.json", "/"); });
            EXPECT_EQ(m.rfind(std::string("test.json: ") + key + ": ", 0), 0u) << m;
            EXPECT_CONTAINS(m, "finite");
        }
}

// ---- presets ------------------------------------------------------------------------------------

RenderSpec with_preset(const char *preset) {
    return parse_patched(json{{"algorithm", {{"preset", preset}}}});
}

TEST(SpecPresets, FillTable1) {
    struct Row {
        const char *preset;
        DataModel model;
        Interpolation interpolation;
        ScanConversion scan;
        Sampling sampling;
    };
    using DM = DataModel;
    using I = Interpolation;
    using SC = ScanConversion;
    using S = Sampling;
    const Row table[] = {
        {"raycast", DM::cell, I::data, SC::volume, S::regular},
        {"raycast_cellface", DM::cell, I::data, SC::volume, S::cell_face},
        {"volume_texture", DM::cell, I::color, SC::volume, S::slices},
        {"shear_warp", DM::cell, I::color, SC::volume, S::object_slices},
        {"coherent_projection", DM::cell, I::color, SC::polygon, S::cell_face},
        {"splatting", DM::voxel, I::color, SC::polygon, S::splat},
        {"reference", DM::cell, I::data, SC::volume, S::regular},
    };
    for (const Row &row : table) {
        SCOPED_TRACE(row.preset);
        RenderSpec s = with_preset(row.preset);
        EXPECT_STREQ(to_string(s.algorithm.preset), row.preset);
        EXPECT_EQ(s.volume.data_model, row.model);
        EXPECT_EQ(preset_data_model(s.algorithm.preset), row.model);
        EXPECT_EQ(s.algorithm.interpolation, row.interpolation);
        EXPECT_EQ(s.algorithm.scan_conversion, row.scan);
        EXPECT_EQ(s.algorithm.sampling, row.sampling);
        EXPECT_EQ(s.algorithm.cell_face_rule,
                  row.interpolation == I::data ? CellFaceRule::average_data : CellFaceRule::average_color);
        EXPECT_EQ(s.algorithm.step, 0.0);  // resolved from the volume
        // The explicit preset defaults agree with what parsing fills.
        EXPECT_EQ(to_json(s)["algorithm"], [&] {
            RenderSpec t = s;
            t.algorithm = preset_defaults(s.algorithm.preset);
            return to_json(t)["algorithm"];
        }());
    }
}

TEST(SpecPresets, TheAxesEachPresetSetsBeyondTheTable) {
    EXPECT_EQ(with_preset("raycast").algorithm.sampling_origin, SamplingOrigin::entry);
    RenderSpec texture = with_preset("volume_texture");
    EXPECT_EQ(texture.algorithm.sampling_origin, SamplingOrigin::eye);
    EXPECT_EQ(texture.algorithm.opacity_correction, OpacityCorrection::per_ray);
    EXPECT_EQ(with_preset("coherent_projection").algorithm.polygonalization, Polygonalization::coherent);
    RenderSpec splat = with_preset("splatting");
    EXPECT_EQ(splat.algorithm.kernel_radius, 2.0);
    EXPECT_EQ(splat.algorithm.kernel_sigma, 0.7);
    EXPECT_EQ(splat.algorithm.footprint, Footprint::table);
    RenderSpec reference = with_preset("reference");
    EXPECT_EQ(reference.algorithm.accumulator, Accumulator::float64);
    EXPECT_EQ(reference.algorithm.tolerance, 1e-6);
    EXPECT_EQ(with_preset("raycast").algorithm.accumulator, Accumulator::float32);
    // No preset: raycast.
    EXPECT_EQ(parse_patched(json::object()).algorithm.preset, Preset::raycast);
}

TEST(SpecPresets, CompatibleOverridesAreAccepted) {
    RenderSpec color =
        parse_patched(json::parse(R"({"algorithm": {"preset": "raycast", "interpolation": "color"}})"));
    EXPECT_EQ(color.algorithm.interpolation, Interpolation::color);
    EXPECT_EQ(color.algorithm.cell_face_rule, CellFaceRule::average_color);
    RenderSpec cellface = parse_patched(
        json::parse(R"({"algorithm": {"preset": "raycast_cellface", "cell_face_rule": "preintegrated"}})"));
    EXPECT_EQ(cellface.algorithm.cell_face_rule, CellFaceRule::preintegrated);
    RenderSpec quad = parse_patched(json::parse(
        R"({"algorithm": {"preset": "coherent_projection", "polygonalization": "quad", "fill_rule": "exact"}})"));
    EXPECT_EQ(quad.algorithm.polygonalization, Polygonalization::quad);
    EXPECT_EQ(quad.algorithm.fill_rule, FillRule::exact);
    RenderSpec slices_at_entry = parse_patched(json::parse(
        R"({"algorithm": {"preset": "volume_texture", "sampling_origin": "entry", "opacity_correction": "none"}})"));
    EXPECT_EQ(slices_at_entry.algorithm.sampling_origin, SamplingOrigin::entry);
    EXPECT_EQ(slices_at_entry.algorithm.opacity_correction, OpacityCorrection::none);
    // Restating what the preset fixes is fine.
    RenderSpec splat = parse_patched(json::parse(
        R"({"algorithm": {"preset": "splatting", "sampling": "splat", "scan_conversion": "polygon"}, "volume": {"data_model": "voxel"}})"));
    EXPECT_EQ(splat.volume.data_model, DataModel::voxel);
}

// ---- enums --------------------------------------------------------------------------------------

template <typename Enum>
void expect_names_round_trip() {
    std::vector<std::string> names = enum_names<Enum>();
    ASSERT_FALSE(names.empty());
    for (std::size_t i = 0; i < names.size(); ++i)
        EXPECT_EQ(enum_from_string<Enum>(names[i], "w"), static_cast<Enum>(i)) << names[i];
    std::string m = input_error([] { enum_from_string<Enum>("nonsense", "w.json: k"); });
    std::string list;
    for (const std::string &n : names) list += (list.empty() ? "" : ", ") + n;
    EXPECT_EQ(m, "w.json: k: \"nonsense\" is not one of " + list);
}

TEST(SpecEnums, NamesRoundTrip) {
    expect_names_round_trip<Preset>();
    expect_names_round_trip<Interpolation>();
    expect_names_round_trip<ScanConversion>();
    expect_names_round_trip<Sampling>();
    expect_names_round_trip<SamplingOrigin>();
    expect_names_round_trip<CellFaceRule>();
    expect_names_round_trip<ColorInterpolation>();
    expect_names_round_trip<OpacityCorrection>();
    expect_names_round_trip<Polygonalization>();
    expect_names_round_trip<FillRule>();
    expect_names_round_trip<Accumulator>();
    expect_names_round_trip<Footprint>();
    expect_names_round_trip<SplatOrder>();
    expect_names_round_trip<BackendName>();
    expect_names_round_trip<GlContext>();
    expect_names_round_trip<Framebuffer>();
    expect_names_round_trip<ThresholdOn>();
    expect_names_round_trip<NonFinitePolicy>();
    expect_names_round_trip<DataModel>();
    expect_names_round_trip<Projection>();
    EXPECT_STREQ(to_string(Sampling::object_slices), "object_slices");
    EXPECT_STREQ(to_string(Polygonalization::tri_diag_13), "tri_diag_13");
    EXPECT_STREQ(to_string(Projection::perspective), "perspective");
    EXPECT_STREQ(to_string(DataModel::voxel), "voxel");
}

// ---- resolved output ----------------------------------------------------------------------------

void expect_same_spec(const RenderSpec &a, const RenderSpec &b) {
    EXPECT_EQ(a.volume.path, b.volume.path);
    EXPECT_EQ(a.volume.generator, b.volume.generator);
    EXPECT_EQ(a.volume.data_model, b.volume.data_model);
    EXPECT_EQ(a.volume.size, b.volume.size);
    EXPECT_EQ(a.volume.raw_dims, b.volume.raw_dims);
    EXPECT_EQ(a.volume.raw_spacing, b.volume.raw_spacing);
    EXPECT_EQ(a.volume.raw_header_bytes, b.volume.raw_header_bytes);
    EXPECT_EQ(a.volume.corners, b.volume.corners);
    ASSERT_EQ(a.volume.charges.size(), b.volume.charges.size());
    for (std::size_t i = 0; i < a.volume.charges.size(); ++i) {
        EXPECT_EQ(a.volume.charges[i].position, b.volume.charges[i].position);
        EXPECT_EQ(a.volume.charges[i].charge, b.volume.charges[i].charge);
    }
    ASSERT_EQ(a.transfer_function.points().size(), b.transfer_function.points().size());
    for (std::size_t i = 0; i < a.transfer_function.points().size(); ++i) {
        EXPECT_EQ(a.transfer_function.points()[i].scalar, b.transfer_function.points()[i].scalar);
        EXPECT_EQ(a.transfer_function.points()[i].rgb, b.transfer_function.points()[i].rgb);
        EXPECT_EQ(a.transfer_function.points()[i].opacity, b.transfer_function.points()[i].opacity);
    }
    EXPECT_EQ(a.view.eye, b.view.eye);
    EXPECT_EQ(a.view.up, b.view.up);
    EXPECT_EQ(a.view.extent, b.view.extent);
    EXPECT_EQ(a.view.fov_y_degrees, b.view.fov_y_degrees);
    EXPECT_EQ(a.algorithm.step, b.algorithm.step);
    EXPECT_EQ(a.algorithm.early_termination, b.algorithm.early_termination);
    EXPECT_EQ(a.algorithm.kernel_sigma, b.algorithm.kernel_sigma);
    EXPECT_EQ(a.backend.gallium_driver, b.backend.gallium_driver);
    ASSERT_EQ(a.metrics.threshold.size(), b.metrics.threshold.size());
    for (std::size_t i = 0; i < a.metrics.threshold.size(); ++i) {
        EXPECT_EQ(a.metrics.threshold[i].condition, b.metrics.threshold[i].condition);
        EXPECT_EQ(a.metrics.threshold[i].on, b.metrics.threshold[i].on);
    }
    EXPECT_EQ(a.metrics.pixel_probe, b.metrics.pixel_probe);
    EXPECT_EQ(a.metrics.cell_probe, b.metrics.cell_probe);
    EXPECT_EQ(a.metrics.data_probe, b.metrics.data_probe);
    EXPECT_EQ(a.metrics.vertex_records, b.metrics.vertex_records);
    // Everything else is compared through the resolved JSON, which names every key.
    EXPECT_EQ(to_json(a), to_json(b));
}

TEST(SpecResolved, ToJsonParsesBackToTheSameSpec) {
    const char *patches[] = {
        "{}",
        R"({"view": {"projection": "perspective", "fov_y": 42.5, "up": [0.1, 1, 0.3], "pixel_center": 0, "width": 17, "height": 9}})",
        R"({"algorithm": {"preset": "splatting", "kernel_radius": 1.5, "kernel_sigma": 0.55, "footprint": "exact",
            "footprint_table_size": 64, "splat_order": "sheet", "early_termination": 0.95}})",
        R"({"algorithm": {"preset": "shear_warp", "intermediate_image": true, "step": 0.1, "accumulator": "float64"},
            "backend": {"name": "gl", "context": "osmesa", "framebuffer": "rgba8", "gallium_driver": "softpipe"}})",
        R"({"algorithm": {"preset": "reference", "tolerance": 1e-9, "color_interpolation": "separate"},
            "transfer_function": {"points": [[-1.5, 0.1, 0.2, 0.3, 0.4], [-1.5, 1, 1, 1, 1], [7e-3, 0.3333333333333333, 0, 1, 0]],
                                  "opacity_unit_length": 0.25}})",
        R"({"metrics": {"threshold": [{"condition": "(a>=0.1||r>0.2)&&g<1"}, {"condition": "a >= 0.5", "on": "sample"}],
            "pixel_probe": [[0, 0], [5, 6]], "cell_probe": [[1, 2, 3]], "data_probe": [[0, 0, 0]], "vertex_records": true}})",
        R"({"volume": {"path": "sub/v.raw", "dims": [3, 4, 5], "type": "int16", "spacing": [0.5, 1, 2], "endian": "big",
            "header_bytes": 352, "non_finite": "zero"}})",
        R"({"volume": {"path": null, "generator": "constant", "size": [3, 3, 3], "value": 0.5}})",
        R"({"volume": {"path": null, "generator": "ramp", "axis": 2, "value": 10, "spacing": [1, 2, 3]}})",
        R"({"volume": {"path": null, "generator": "marschner_lobb", "f_m": 4, "alpha": 0.5}})",
        R"({"volume": {"path": null, "generator": "corners", "corners": [[0, 0, 0], [3, 3, 3]], "value": 1}})",
        R"({"volume": {"path": null, "generator": "corners"}})",
        R"({"volume": {"path": null, "generator": "molecule", "size": [8, 9, 10], "charges": [[1, 2, 3, -0.5]], "clamp": 3}})",
        R"({"volume": {"path": null, "generator": "molecule", "size": [8, 8, 8]}})",
    };
    for (const char *patch : patches) {
        SCOPED_TRACE(patch);
        RenderSpec s = parse_patched(json::parse(patch));
        json resolved = to_json(s);
        RenderSpec back = parse_spec(resolved, "resolved.json", "/somewhere/else");
        expect_same_spec(s, back);
    }
}

TEST(SpecResolved, EveryKeyIsPresentAndUnresolvedValuesAreNull) {
    json j = to_json(parse_patched(json::object()));
    EXPECT_EQ(j["volume"]["path"], "/data/vol.nrrd");  // absolute
    EXPECT_EQ(j["volume"]["data_model"], "cell");
    EXPECT_EQ(j["view"]["projection"], "orthographic");
    EXPECT_TRUE(j["view"]["extent"].is_null());
    EXPECT_TRUE(j["algorithm"]["step"].is_null());
    EXPECT_TRUE(j["algorithm"]["early_termination"].is_null());
    EXPECT_EQ(j["backend"]["name"], "software");
    EXPECT_EQ(j["backend"]["context"], "egl");
    EXPECT_EQ(j["algorithm"].size(), 23u);
    EXPECT_EQ(j["algorithm"]["opacity_correction_table"], false);
    EXPECT_EQ(j["view"].size(), 9u);
    EXPECT_EQ(j["metrics"].size(), 5u);
    // Generator defaults are written out: the grid and the default corners.
    json g = to_json(parse_patched(json::parse(R"({"volume": {"path": null, "generator": "corners"}})")));
    EXPECT_EQ(g["volume"]["size"], json::parse("[4, 4, 4]"));
    EXPECT_EQ(g["volume"]["corners"], json::parse("[[0, 0, 0], [3, 3, 0]]"));
}

Volume grid(glm::ivec3 dims, glm::dvec3 spacing) {
    Volume v;
    v.dims = dims;
    v.spacing = spacing;
    v.values.assign(v.point_count(), 0.0f);
    return v;
}

TEST(SpecResolved, ResolveWithVolumeFillsExtentAndStep) {
    RenderSpec s = parse_patched(json::object());
    resolve_with_volume(s, grid({128, 128, 256}, {1.0, 1.0, 1.0}));
    // Cell model box: (127, 127, 255); its diagonal is the bounding sphere's diameter.
    EXPECT_DOUBLE_EQ(s.view.extent, std::sqrt(127.0 * 127.0 * 2 + 255.0 * 255.0));
    EXPECT_EQ(s.algorithm.step, 0.5);
    EXPECT_DOUBLE_EQ(s.view.view_height(), s.view.extent);  // finalize() ran

    RenderSpec voxels = with_preset("splatting");
    resolve_with_volume(voxels, grid({4, 5, 6}, {0.5, 2.0, 1.0}));
    // Voxel model: the box grows by half a spacing on each side: 4*0.5, 5*2, 6*1.
    EXPECT_DOUBLE_EQ(voxels.view.extent, std::sqrt(2.0 * 2.0 + 10.0 * 10.0 + 6.0 * 6.0));
    EXPECT_EQ(voxels.algorithm.step, 0.25);

    RenderSpec given = parse_patched(json::parse(R"({"view": {"extent": 7}, "algorithm": {"step": 0.3}})"));
    resolve_with_volume(given, grid({4, 4, 4}, {1.0, 1.0, 1.0}));
    EXPECT_EQ(given.view.extent, 7.0);
    EXPECT_EQ(given.algorithm.step, 0.3);
    // The resolved spec parses back with its filled values.
    json resolved = to_json(given);
    EXPECT_EQ(resolved["view"]["extent"], 7.0);
    expect_same_spec(given, parse_spec(resolved, "r.json", "/"));
}

TEST(SpecResolved, ProbesOutsideTheImageOrGridAreErrors) {
    auto resolve = [](const char *patch, glm::ivec3 dims) {
        RenderSpec s = parse_patched(json::parse(patch));
        resolve_with_volume(s, grid(dims, glm::dvec3(1.0)));
        return s;
    };
    // Inside: the last pixel and the last cell.
    EXPECT_NO_THROW(
        resolve(R"({"view": {"width": 10, "height": 5}, "metrics": {"pixel_probe": [[9, 4]]}})", {4, 4, 4}));
    EXPECT_NO_THROW(
        resolve(R"({"metrics": {"cell_probe": [[2, 2, 2]], "data_probe": [[0, 1, 2]]}})", {4, 4, 4}));
    std::string m = input_error([&] {
        resolve(R"({"view": {"width": 10, "height": 5}, "metrics": {"pixel_probe": [[0, 0], [10, 4]]}})",
                {4, 4, 4});
    });
    EXPECT_EQ(m, "test.json: metrics.pixel_probe[1]: [10, 4] is outside the image: x in 0..9, y in 0..4");
    m = input_error([&] { resolve(R"({"metrics": {"cell_probe": [[3, 0, 0]]}})", {4, 4, 4}); });
    EXPECT_EQ(m,
              "test.json: metrics.cell_probe[0]: [3, 0, 0] is outside the grid's cells: i in 0..2, j in "
              "0..2, k in 0..2");
    m = input_error([&] { resolve(R"({"metrics": {"data_probe": [[0, 0, 5]]}})", {4, 4, 5}); });
    EXPECT_CONTAINS(m, "test.json: metrics.data_probe[0]: [0, 0, 5] is outside the grid's cells");
    // The voxel model's probes name voxels: 0..dims-1.
    EXPECT_NO_THROW(resolve(
        R"({"algorithm": {"preset": "splatting"}, "metrics": {"cell_probe": [[3, 3, 3]]}})", {4, 4, 4}));
    m = input_error([&] {
        resolve(R"({"algorithm": {"preset": "splatting"}, "metrics": {"cell_probe": [[4, 0, 0]]}})",
                {4, 4, 4});
    });
    EXPECT_CONTAINS(m, "outside the grid's voxels: i in 0..3");
}

// ---- the reader's helpers -----------------------------------------------------------------------

TEST(SpecReader, ClosestMatch) {
    std::vector<std::string> keys = {"step", "sampling", "sampling_origin", "interpolation", "tolerance"};
    EXPECT_EQ(closest_match("stpe", keys), "step");
    EXPECT_EQ(closest_match("Step", keys), "step");
    EXPECT_EQ(closest_match("samplng", keys), "sampling");
    EXPECT_EQ(closest_match("sampling_orgin", keys), "sampling_origin");
    EXPECT_EQ(closest_match("interp", keys), "interpolation");
    EXPECT_EQ(closest_match("colour", keys), "");
}

TEST(SpecReader, KeyOriginsUseTheLongestRecordedPrefix) {
    KeyOrigins origins("top.json");
    origins.set("metrics", "a.json");
    origins.set("metrics.threshold", "b.json");
    EXPECT_EQ(origins.file_of("metrics.threshold[2].condition"), "b.json");
    EXPECT_EQ(origins.file_of("metrics.pixel_probe"), "a.json");
    EXPECT_EQ(origins.file_of("view.eye"), "top.json");
    origins.erase_under("metrics");
    EXPECT_EQ(origins.file_of("metrics.threshold"), "top.json");
}

}  // namespace
}  // namespace dvr
