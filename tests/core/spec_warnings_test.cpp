// Keys a spec gives where they do nothing (view.extent with a perspective view, the backend's gl keys
// on the software base, splatting's kernel keys with another preset, ...): one warning each that names
// the file, the key and its value, the key read at its default; none when the key is at its default or
// applies; none for the resolved spec read back; none for the example specs.
#include "core/spec.h"

#include "core/volume_io.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace dvr {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

json scene() {
    return json::parse(R"({
      "volume": { "generator": "ramp", "size": [4, 4, 4] },
      "transfer_function": { "points": [[0, 0, 0, 0, 0], [1, 1, 1, 1, 0.5]] },
      "view": { "eye": [1.5, 1.5, -10], "target": [1.5, 1.5, 1.5], "width": 8, "height": 8 }
    })");
}

RenderSpec parse_patched(const json &patch) {
    json document = scene();
    document.merge_patch(patch);
    return parse_spec(document, "stent.json", "/data");
}

// The resolved spec of `spec` (against its volume, as `render` writes it) read back.
RenderSpec read_back(RenderSpec spec) {
    resolve_with_volume(spec, load_volume(spec.volume));
    return parse_spec(to_json(spec), "spec.resolved.json", "/data");
}

struct Case {
    const char *patch;       // the scene with one key that does not apply
    const char *key_value;   // "view.extent (300)"
    const char *why;         // what decides that it does not apply
    const char *at_default;  // the same key at its default: no warning
    const char *applies;     // the key where it applies: no warning
};

const Case kCases[] = {
    {R"({"view": {"projection": "perspective", "extent": 300}})", "view.extent (300)", "view.projection perspective",
     R"({"view": {"projection": "perspective", "extent": null}})", R"({"view": {"extent": 300}})"},
    {R"({"view": {"fov_y": 45}})", "view.fov_y (45)", "view.projection orthographic", R"({"view": {"fov_y": 30}})",
     R"({"view": {"projection": "perspective", "fov_y": 45}})"},
    {R"({"backend": {"name": "software", "context": "osmesa"}})", "backend.context (\"osmesa\")",
     "backend.name software", R"({"backend": {"name": "software", "context": "egl"}})",
     R"({"backend": {"name": "gl", "context": "osmesa"}})"},
    {R"({"backend": {"name": "software", "framebuffer": "rgba8"}})", "backend.framebuffer (\"rgba8\")",
     "backend.name software", R"({"backend": {"name": "software", "framebuffer": "rgba32f"}})",
     R"({"backend": {"name": "gl", "framebuffer": "rgba8"}})"},
    {R"({"backend": {"name": "software", "gallium_driver": "softpipe"}})", "backend.gallium_driver (\"softpipe\")",
     "backend.name software", R"({"backend": {"name": "software", "gallium_driver": ""}})",
     R"({"backend": {"name": "gl", "gallium_driver": "softpipe"}})"},
    {R"({"backend": {"name": "gl", "empty_space_skipping": false}, "algorithm": {"preset": "splatting"}})",
     "backend.empty_space_skipping (false)", "algorithm.preset splatting",
     R"({"backend": {"name": "gl", "empty_space_skipping": true}, "algorithm": {"preset": "splatting"}})",
     R"({"backend": {"name": "gl", "empty_space_skipping": false}, "algorithm": {"preset": "volume_texture"}})"},
    {R"({"backend": {"name": "gl", "culling": false}})", "backend.culling (false)", "algorithm.preset raycast",
     R"({"backend": {"name": "gl", "culling": true}})",
     R"({"backend": {"name": "gl", "culling": false}, "algorithm": {"preset": "coherent_projection"}})"},
    {R"({"algorithm": {"kernel_radius": 1.5}})", "algorithm.kernel_radius (1.5)", "algorithm.preset raycast",
     R"({"algorithm": {"kernel_radius": 2}})", R"({"algorithm": {"preset": "splatting", "kernel_radius": 1.5}})"},
    {R"({"algorithm": {"kernel_sigma": 0.5}})", "algorithm.kernel_sigma (0.5)", "algorithm.preset raycast",
     R"({"algorithm": {"kernel_sigma": 0.7}})", R"({"algorithm": {"preset": "splatting", "kernel_sigma": 0.5}})"},
    {R"({"algorithm": {"footprint": "exact"}})", "algorithm.footprint (\"exact\")", "algorithm.preset raycast",
     R"({"algorithm": {"footprint": "table"}})", R"({"algorithm": {"preset": "splatting", "footprint": "exact"}})"},
    {R"({"algorithm": {"preset": "shear_warp", "footprint_table_size": 64}})", "algorithm.footprint_table_size (64)",
     "algorithm.preset shear_warp", R"({"algorithm": {"footprint_table_size": 256.0}})",
     R"({"algorithm": {"preset": "splatting", "footprint_table_size": 64}})"},
    {R"({"algorithm": {"preset": "splatting", "footprint": "exact", "footprint_table_size": 64}})",
     "algorithm.footprint_table_size (64)", "algorithm.footprint exact",
     R"({"algorithm": {"preset": "splatting", "footprint": "exact", "footprint_table_size": 256}})",
     R"({"algorithm": {"preset": "splatting", "footprint": "table", "footprint_table_size": 64}})"},
    {R"({"algorithm": {"preset": "raycast_cellface", "cell_face_rule": "preintegrated",
                       "preintegration_arithmetic": "float32"}})",
     "algorithm.preintegration_arithmetic (\"float32\")", "algorithm.cell_face_rule preintegrated",
     R"({"algorithm": {"preset": "raycast_cellface", "cell_face_rule": "preintegrated",
                       "preintegration_arithmetic": "float64"}})",
     R"({"algorithm": {"preset": "raycast_cellface", "cell_face_rule": "preintegrated_table",
                       "preintegration_arithmetic": "float32"}})"},
    {R"({"algorithm": {"splat_order": "sheet"}})", "algorithm.splat_order (\"sheet\")", "algorithm.preset raycast",
     R"({"algorithm": {"splat_order": "voxel"}})", R"({"algorithm": {"preset": "splatting", "splat_order": "sheet"}})"},
    {R"({"algorithm": {"intermediate_image": true}})", "algorithm.intermediate_image (true)",
     "algorithm.preset raycast", R"({"algorithm": {"intermediate_image": false}})",
     R"({"algorithm": {"preset": "shear_warp", "intermediate_image": true}})"},
    {R"({"algorithm": {"polygonalization": "quad"}})", "algorithm.polygonalization (\"quad\")",
     "algorithm.preset raycast", R"({"algorithm": {"polygonalization": "coherent"}})",
     R"({"algorithm": {"preset": "coherent_projection", "polygonalization": "quad"}})"},
    {R"({"algorithm": {"tolerance": 1e-4}})", "algorithm.tolerance (0.0001)", "algorithm.preset raycast",
     R"({"algorithm": {"tolerance": 1e-6}})", R"({"algorithm": {"preset": "reference", "tolerance": 1e-4}})"},
    {R"({"metrics": {"vertex_records": true}})", "metrics.vertex_records (true)", "algorithm.preset raycast",
     R"({"metrics": {"vertex_records": false}})",
     R"({"algorithm": {"preset": "coherent_projection"}, "metrics": {"vertex_records": true}})"},
};

#define EXPECT_CONTAINS(haystack, needle)                            \
    EXPECT_NE(std::string(haystack).find(needle), std::string::npos) \
        << "\"" << (needle) << "\" not in: " << (haystack)

TEST(SpecWarnings, AKeyThatDoesNotApplyIsOneWarningNamingFileKeyValueAndWhy) {
    for (const Case &c : kCases) {
        SCOPED_TRACE(c.patch);
        RenderSpec s = parse_patched(json::parse(c.patch));
        ASSERT_EQ(s.warnings.size(), 1u);
        const std::string &w = s.warnings[0];
        EXPECT_EQ(w.rfind(std::string("stent.json: ") + c.key_value + " does not apply with ", 0), 0u) << w;
        EXPECT_CONTAINS(w, c.why);
        EXPECT_CONTAINS(w, "it is ignored");
    }
}

TEST(SpecWarnings, TheMessageExactly) {
    RenderSpec s = parse_patched(json::parse(R"({"view": {"projection": "perspective", "extent": 300}})"));
    ASSERT_EQ(s.warnings.size(), 1u);
    EXPECT_EQ(s.warnings[0],
              "stent.json: view.extent (300) does not apply with view.projection perspective (it is used only "
              "with an orthographic view); it is ignored");
}

TEST(SpecWarnings, TheIgnoredKeyIsReadAtItsDefault) {
    RenderSpec s = parse_patched(json::parse(R"({"algorithm": {"kernel_radius": 1.5}, "view": {"fov_y": 45}})"));
    EXPECT_EQ(s.warnings.size(), 2u);
    EXPECT_EQ(s.algorithm.kernel_radius, preset_defaults(Preset::raycast).kernel_radius);
    EXPECT_EQ(s.view.fov_y_degrees, View{}.fov_y_degrees);
}

TEST(SpecWarnings, NoWarningAtTheDefaultOrWhereTheKeyApplies) {
    for (const Case &c : kCases) {
        SCOPED_TRACE(c.patch);
        EXPECT_TRUE(parse_patched(json::parse(c.at_default)).warnings.empty()) << c.at_default;
        EXPECT_TRUE(parse_patched(json::parse(c.applies)).warnings.empty()) << c.applies;
    }
}

TEST(SpecWarnings, TheResolvedSpecReadsBackWithoutWarnings) {
    for (const Case &c : kCases) {
        SCOPED_TRACE(c.patch);
        EXPECT_TRUE(read_back(parse_patched(json::parse(c.patch))).warnings.empty());
        EXPECT_TRUE(read_back(parse_patched(json::parse(c.applies))).warnings.empty());
    }
    // A perspective view's resolved extent (filled from the volume) is not written: it does not apply.
    RenderSpec perspective = parse_patched(json::parse(R"({"view": {"projection": "perspective"}})"));
    resolve_with_volume(perspective, load_volume(perspective.volume));
    EXPECT_GT(perspective.view.extent, 0.0);
    EXPECT_TRUE(to_json(perspective)["view"]["extent"].is_null());
}

TEST(SpecWarnings, AKeyFromABaseNamesTheBase) {
    const fs::path dir = fs::temp_directory_path() / ("dvr_spec_warnings_" + std::to_string(getpid()));
    fs::create_directories(dir);
    json base = scene();
    base["view"]["extent"] = 300;
    std::ofstream(dir / "base.json") << base.dump();
    std::ofstream(dir / "derived.json") << R"({"base": "base.json", "view": {"projection": "perspective"}})";
    RenderSpec s = parse_spec_file((dir / "derived.json").string());
    fs::remove_all(dir);
    ASSERT_EQ(s.warnings.size(), 1u);
    EXPECT_EQ(s.warnings[0].rfind((dir / "base.json").string() + ": view.extent (300) does not apply", 0), 0u)
        << s.warnings[0];
}

TEST(SpecWarnings, TheExampleSpecsGiveNone) {
    std::size_t specs = 0;
    for (const char *folder : {"/examples/specs", "/examples/paper"})
        for (const auto &entry : fs::recursive_directory_iterator(DVR_SOURCE_DIR + std::string(folder))) {
            if (entry.path().extension() != ".json") continue;
            std::ifstream in(entry.path());
            json document = json::parse(in, nullptr, false);
            // Only specs: a study file or a list of expected differences has no transfer function.
            if (!document.is_object() || (!document.contains("transfer_function") && !document.contains("base"))) continue;
            SCOPED_TRACE(entry.path().string());
            RenderSpec s = parse_spec_file(entry.path().string());
            ++specs;
            for (const std::string &w : s.warnings) ADD_FAILURE() << w;
        }
    EXPECT_GE(specs, 25u);
}

}  // namespace
}  // namespace dvr
