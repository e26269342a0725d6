// The capability table (core/backend_capabilities.h): each refusal names the spec file and the key,
// and comes when the spec is resolved against its volume, before any rendering.
#include "core/backend_capabilities.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "core/error.h"
#include "core/generators.h"
#include "core/spec.h"

namespace dvr {
namespace {

using nlohmann::json;

json scene(const std::string &preset, const json &backend, const json &algorithm_extra = json::object()) {
    json spec = json::parse(R"({"volume": {"generator": "ramp", "size": [4, 4, 4]},
        "transfer_function": {"points": [[0, 1, 1, 1, 0.5]]},
        "view": {"eye": [1.5, 1.5, -10], "target": [1.5, 1.5, 1.5], "width": 8, "height": 8}})");
    spec["algorithm"] = algorithm_extra;
    spec["algorithm"]["preset"] = preset;
    if (preset == "splatting") spec["volume"]["data_model"] = "voxel";
    spec["backend"] = backend;
    return spec;
}

std::string refusal(const json &document) {
    RenderSpec spec = parse_spec(document, "scene.json", ".");
    Volume volume = generate_volume(spec.volume);
    try {
        resolve_with_volume(spec, volume);
    } catch (const InputError &e) {
        return e.what();
    }
    return "";
}

TEST(BackendCapabilities, GlRefusalsNameTheSpecFileAndKey) {
    struct Case {
        json spec;
        std::string starts;
    };
    const Case cases[] = {
        {scene("reference", "gl"), "scene.json: algorithm.preset: backend gl renders"},
        {scene("shear_warp", "gl"), "scene.json: algorithm.preset:"},
        {scene("raycast", "gl", {{"accumulator", "float64"}}), "scene.json: algorithm.accumulator:"},
        {scene("volume_texture", "gl", {{"early_termination", 0.95}}), "scene.json: algorithm.early_termination:"},
        {scene("coherent_projection", "gl", {{"early_termination", 0.95}}), "scene.json: algorithm.early_termination:"},
        {scene("volume_texture", "gl", {{"sampling_origin", "entry"}}), "scene.json: algorithm.sampling_origin:"},
        {scene("splatting", "gl", {{"splat_order", "sheet"}}), "scene.json: algorithm.splat_order:"},
    };
    for (const Case &c : cases) {
        SCOPED_TRACE(c.spec.dump());
        EXPECT_EQ(refusal(c.spec).rfind(c.starts, 0), 0u) << refusal(c.spec);
    }
}

TEST(BackendCapabilities, TheMidpointRuleIsForRaysNotSlices) {
    EXPECT_EQ(refusal(scene("volume_texture", "software", {{"sampling_origin", "midpoint"}}))
                  .rfind("scene.json: algorithm.sampling_origin: midpoint places each ray's samples", 0),
              0u);
    EXPECT_EQ(refusal(scene("raycast", "software", {{"sampling_origin", "midpoint"}})), "");
    EXPECT_EQ(refusal(scene("raycast", "gl", {{"sampling_origin", "midpoint"}})), "");
}

TEST(BackendCapabilities, TheIntermediateImageIsOrthographicAndCollectsNoMetrics) {
    json with_metrics = scene("shear_warp", "software", {{"intermediate_image", true}});
    with_metrics["metrics"] = {{"pixel_probe", {{1, 1}}}};
    EXPECT_EQ(refusal(with_metrics).rfind("scene.json: algorithm.intermediate_image: the data-level metrics", 0), 0u)
        << refusal(with_metrics);
    json perspective = scene("shear_warp", "software", {{"intermediate_image", true}});
    perspective["view"]["projection"] = "perspective";
    EXPECT_EQ(refusal(perspective).rfind("scene.json: algorithm.intermediate_image: the warped intermediate image is "
                                         "modelled for orthographic views only",
                                         0),
              0u)
        << refusal(perspective);
    // The ideal shear-warp (no intermediate image) takes both.
    json ideal = perspective;
    ideal["algorithm"]["intermediate_image"] = false;
    ideal["metrics"] = with_metrics["metrics"];
    EXPECT_EQ(refusal(ideal), "");
}

TEST(BackendCapabilities, ThePreintegrationTableIsForRaycastCellfaceUnderDataInterpolation) {
    const json table = {{"cell_face_rule", "preintegrated_table"}};
    EXPECT_EQ(refusal(scene("raycast_cellface", "software", table)), "");
    for (const char *backend : {"software", "gl"})
        EXPECT_EQ(refusal(scene("coherent_projection", backend, table))
                      .rfind("scene.json: algorithm.cell_face_rule: preintegrated_table is a rule of raycast_cellface", 0),
                  0u)
            << backend;
    json color = table;
    color["interpolation"] = "color";
    EXPECT_EQ(refusal(scene("raycast_cellface", "software", color))
                  .rfind("scene.json: algorithm.cell_face_rule: preintegrated_table integrates the interpolated scalar", 0),
              0u)
        << refusal(scene("raycast_cellface", "software", color));
}

TEST(BackendCapabilities, TheSoftwareBaseRendersEveryPresetTheGlPathFour) {
    EXPECT_EQ(presets_rendered_by(BackendName::software).size(), enum_names<Preset>().size());
    EXPECT_EQ(presets_rendered_by(BackendName::gl).size(), 4u);
    for (const std::string &preset : enum_names<Preset>()) EXPECT_EQ(refusal(scene(preset, "software")), "") << preset;
    for (const char *preset : {"raycast", "volume_texture", "coherent_projection", "splatting"})
        EXPECT_EQ(refusal(scene(preset, "gl")), "") << preset;
}

TEST(BackendCapabilities, SpecsBuiltInCodeMeetWhatThePresetFixes) {
    RenderSpec spec = parse_spec(scene("coherent_projection", "software"), "scene.json", ".");
    Volume volume = generate_volume(spec.volume);
    spec.algorithm.sampling = Sampling::regular;
    try {
        resolve_with_volume(spec, volume);
        ADD_FAILURE() << "accepted";
    } catch (const InputError &e) {
        EXPECT_EQ(std::string(e.what()).rfind("scene.json: algorithm.sampling: preset coherent_projection samples cell_face", 0), 0u)
            << e.what();
    }
}

TEST(BackendCapabilities, TheCellModelNeedsTwoPointsPerAxis) {
    RenderSpec spec = parse_spec(scene("raycast", "software"), "scene.json", ".");
    Volume volume = generate_volume(spec.volume);
    volume.dims = glm::ivec3(4, 4, 1);  // a one-plane grid, as a .raw file may hold
    volume.values.resize(16);
    try {
        resolve_with_volume(spec, volume);
        ADD_FAILURE() << "accepted";
    } catch (const InputError &e) {
        EXPECT_EQ(std::string(e.what()).rfind("scene.json: volume.generator: the cell model needs at least 2", 0), 0u)
            << e.what();
    }
}

}  // namespace
}  // namespace dvr
