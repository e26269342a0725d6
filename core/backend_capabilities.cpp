// The capability table of the software base and the GL path.
#include "core/backend_capabilities.h"

#include <fmt/format.h>

#include <algorithm>
#include <limits>

#include "core/error.h"

namespace dvr {

using nlohmann::json;

namespace {

// `schema` applied to the dotted key of a spec file ("algorithm.accumulator"); with `present`, the
// key must also be there (each object on the way too).
json on_key(const std::string &dotted, json schema, bool present = false) {
    std::vector<std::string> parts;
    for (std::size_t start = 0;;) {
        std::size_t dot = dotted.find('.', start);
        parts.push_back(dotted.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
        if (dot == std::string::npos) break;
        start = dot + 1;
    }
    for (auto part = parts.rbegin(); part != parts.rend(); ++part) {
        json object = {{"properties", {{*part, schema}}}};
        if (present) object["required"] = json::array({*part});
        schema = object;
    }
    return schema;
}

// The key is absent, null (its default, which the rule accepts) or one of `values`.
json one_of(json values) {
    values.push_back(nullptr);
    return json{{"enum", values}};
}

// A metric list with at least one entry.
json non_empty_list() { return json{{"type", "array"}, {"minItems", 1}}; }

std::string joined(const std::vector<Preset> &presets) {
    std::string out;
    for (Preset p : presets) out += (out.empty() ? "" : ", ") + std::string(to_string(p));
    return out;
}

// The presets the GL path renders (a function: read by other files' static tables on first use).
const std::vector<Preset> &gl_presets() {
    static const std::vector<Preset> presets = {Preset::raycast, Preset::volume_texture, Preset::coherent_projection,
                                                Preset::splatting};
    return presets;
}

bool cell_model(const RenderSpec &spec) { return spec.volume.data_model == DataModel::cell; }

std::vector<CapabilityRule> make_table() {
    using P = Preset;
    const BackendName sw = BackendName::software, gl = BackendName::gl;
    std::vector<CapabilityRule> t;
    // The GL path renders four presets (first: the other rules assume one of them).
    t.push_back({gl, {}, "algorithm.preset",
                 [](const RenderSpec &s, const Volume &) {
                     return std::find(gl_presets().begin(), gl_presets().end(), s.algorithm.preset) == gl_presets().end();
                 },
                 [](const RenderSpec &s, const Volume &) {
                     return fmt::format("backend gl renders {}, not {}", joined(gl_presets()),
                                        to_string(s.algorithm.preset));
                 }, "the preset is not one of raycast, volume_texture, coherent_projection, splatting"});
    {
        json names = json::array();
        for (Preset p : gl_presets()) names.push_back(to_string(p));
        t.back().schema_requires = on_key("algorithm.preset", one_of(names));
    }
    // Both backends: what a preset fixes (the reader enforces it for spec files; specs built in code
    // meet it here).
    for (BackendName b : {sw, gl}) {
        t.push_back({b, {}, "volume.data_model",
                     [](const RenderSpec &s, const Volume &) {
                         return s.volume.data_model != preset_data_model(s.algorithm.preset);
                     },
                     [](const RenderSpec &s, const Volume &) {
                         return fmt::format("preset {} uses the {} model, not {}", to_string(s.algorithm.preset),
                                            to_string(preset_data_model(s.algorithm.preset)),
                                            to_string(s.volume.data_model));
                     }, "it is not the preset's (see Presets)"});
        t.push_back({b, {}, "algorithm.sampling",
                     [](const RenderSpec &s, const Volume &) {
                         return s.algorithm.sampling != preset_defaults(s.algorithm.preset).sampling;
                     },
                     [](const RenderSpec &s, const Volume &) {
                         return fmt::format("preset {} samples {}, not {}", to_string(s.algorithm.preset),
                                            to_string(preset_defaults(s.algorithm.preset).sampling),
                                            to_string(s.algorithm.sampling));
                     }, "it is not the preset's (see Presets)"});
        t.push_back({b, {}, "algorithm.scan_conversion",
                     [](const RenderSpec &s, const Volume &) {
                         return s.algorithm.scan_conversion != preset_defaults(s.algorithm.preset).scan_conversion;
                     },
                     [](const RenderSpec &s, const Volume &) {
                         return fmt::format("preset {} uses {} scan conversion, not {}", to_string(s.algorithm.preset),
                                            to_string(preset_defaults(s.algorithm.preset).scan_conversion),
                                            to_string(s.algorithm.scan_conversion));
                     }, "it is not the preset's (see Presets)"});
    }
    // Both backends: the grid a data model needs.
    for (BackendName b : {sw, gl}) {
        t.push_back({b, {}, "volume",
                     [](const RenderSpec &s, const Volume &v) {
                         return cell_model(s) && (v.dims.x < 2 || v.dims.y < 2 || v.dims.z < 2);
                     },
                     [](const RenderSpec &, const Volume &v) {
                         return fmt::format("the cell model needs at least 2 grid points per axis, got {}x{}x{}",
                                            v.dims.x, v.dims.y, v.dims.z);
                     }, "a cell-model grid has fewer than 2 points along an axis"});
        t.push_back({b, {P::splatting}, "volume",
                     [](const RenderSpec &, const Volume &v) {
                         return v.point_count() == 0 || v.point_count() > std::numeric_limits<std::uint32_t>::max();
                     },
                     [](const RenderSpec &, const Volume &v) {
                         return fmt::format("splatting takes 1 to 2^32 - 1 voxels, got {}", v.point_count());
                     }, "the grid has 0 or more than 2^32 - 1 voxels"});
    }
    // The pre-integration table classifies the scalar along a segment: raycast_cellface under data
    // interpolation (coherent projection's vertex colours take the exact rules).
    for (BackendName b : {sw, gl}) {
        t.push_back({b, {P::coherent_projection}, "algorithm.cell_face_rule",
                     [](const RenderSpec &s, const Volume &) {
                         return s.algorithm.cell_face_rule == CellFaceRule::preintegrated_table;
                     },
                     [](const RenderSpec &, const Volume &) {
                         return std::string("preintegrated_table is a rule of raycast_cellface; coherent projection's "
                                            "vertex colours take average_data, average_color or preintegrated");
                     }, "`cell_face_rule` is `preintegrated_table`"});
        t.back().schema_requires =
            on_key("algorithm.cell_face_rule", json{{"not", {{"const", "preintegrated_table"}}}});
    }
    t.push_back({sw, {P::raycast_cellface}, "algorithm.cell_face_rule",
                 [](const RenderSpec &s, const Volume &) {
                     return s.algorithm.cell_face_rule == CellFaceRule::preintegrated_table &&
                            s.algorithm.interpolation != Interpolation::data;
                 },
                 [](const RenderSpec &, const Volume &) {
                     return std::string("preintegrated_table integrates the interpolated scalar: it needs "
                                        "interpolation data (under color, preintegrated is exact)");
                 }, "`cell_face_rule` is `preintegrated_table` and `interpolation` is `color`"});
    t.back().schema_when = on_key("algorithm.interpolation", json{{"const", "color"}}, true);
    t.back().schema_requires = on_key("algorithm.cell_face_rule", json{{"not", {{"const", "preintegrated_table"}}}});
    // The software base renders every preset; the ideal shear-warp only collects metrics.
    t.push_back({sw, {P::shear_warp}, "algorithm.intermediate_image",
                 [](const RenderSpec &s, const Volume &) { return s.algorithm.intermediate_image && s.metrics.any(); },
                 [](const RenderSpec &, const Volume &) {
                     return std::string("the data-level metrics are collected on the ideal shear-warp; set "
                                        "intermediate_image to false to collect them");
                 }, "`intermediate_image` is true and metrics are asked for"});
    t.back().schema_when = on_key("algorithm.intermediate_image", json{{"const", true}}, true);
    {
        json metrics = json::object();
        for (const char *list : {"threshold", "pixel_probe", "cell_probe", "data_probe"})
            metrics[list] = json{{"not", non_empty_list()}};
        t.back().schema_requires = json{{"properties", {{"metrics", {{"properties", metrics}}}}}};
    }
    t.push_back({sw, {P::shear_warp}, "algorithm.intermediate_image",
                 [](const RenderSpec &s, const Volume &) {
                     return s.algorithm.intermediate_image && s.view.projection != Projection::orthographic;
                 },
                 [](const RenderSpec &, const Volume &) {
                     return std::string("the warped intermediate image is modelled for orthographic views only; "
                                        "set intermediate_image to false for the ideal shear-warp");
                 }, "`intermediate_image` is true and `view.projection` is not `orthographic`"});
    t.back().schema_when = on_key("algorithm.intermediate_image", json{{"const", true}}, true);
    t.back().schema_requires = on_key("view.projection", one_of(json::array({"orthographic"})));
    // The GL path.
    t.push_back({gl, {}, "algorithm.accumulator",
                 [](const RenderSpec &s, const Volume &) { return s.algorithm.accumulator != Accumulator::float32; },
                 [](const RenderSpec &, const Volume &) {
                     return std::string("backend gl accumulates in its float32 framebuffer; float64 is not available");
                 }, "`accumulator` is `float64`"});
    t.back().schema_requires = on_key("algorithm.accumulator", one_of(json::array({"float32"})));
    t.push_back({gl, {P::volume_texture, P::coherent_projection, P::splatting}, "algorithm.early_termination",
                 [](const RenderSpec &s, const Volume &) { return s.algorithm.early_termination.has_value(); },
                 [](const RenderSpec &s, const Volume &) {
                     return fmt::format("gl {} cannot stop a pixel early (blending has no per-pixel exit); remove it",
                                        to_string(s.algorithm.preset));
                 }, "`early_termination` is given"});
    t.back().schema_requires = on_key("algorithm.early_termination", json{{"type", "null"}});
    // The midpoint rule places each ray's samples from its own entry: slices are planes.
    t.push_back({sw, {P::volume_texture}, "algorithm.sampling_origin",
                 [](const RenderSpec &s, const Volume &) { return s.algorithm.sampling_origin == SamplingOrigin::midpoint; },
                 [](const RenderSpec &, const Volume &) {
                     return std::string("midpoint places each ray's samples from its own entry; texture slices are "
                                        "planes at k * step from the eye or from the entry: use \"eye\" or \"entry\"");
                 }, "`sampling_origin` is `midpoint`"});
    t.back().schema_requires = on_key("algorithm.sampling_origin", json{{"not", {{"const", "midpoint"}}}});
    t.push_back({gl, {P::volume_texture}, "algorithm.sampling_origin",
                 [](const RenderSpec &s, const Volume &) { return s.algorithm.sampling_origin != SamplingOrigin::eye; },
                 [](const RenderSpec &, const Volume &) {
                     return std::string("gl texture slicing places its planes at k * step from the eye; use \"eye\"");
                 }, "`sampling_origin` is not `eye`"});
    t.back().schema_requires = on_key("algorithm.sampling_origin", one_of(json::array({"eye"})));
    t.push_back({gl, {P::splatting}, "algorithm.splat_order",
                 [](const RenderSpec &s, const Volume &) { return s.algorithm.splat_order != SplatOrder::voxel; },
                 [](const RenderSpec &, const Volume &) {
                     return std::string("backend gl splats in voxel order; the sheet buffer (\"sheet\") is in the "
                                        "software base only");
                 }, "`splat_order` is `sheet`"});
    t.back().schema_requires = on_key("algorithm.splat_order", one_of(json::array({"voxel"})));
    return t;
}

bool applies(const CapabilityRule &rule, const RenderSpec &spec) {
    if (rule.backend != spec.backend.name) return false;
    return rule.presets.empty() ||
           std::find(rule.presets.begin(), rule.presets.end(), spec.algorithm.preset) != rule.presets.end();
}

}  // namespace

const std::vector<CapabilityRule> &capability_table() {
    static const std::vector<CapabilityRule> table = make_table();
    return table;
}

std::vector<Preset> presets_rendered_by(BackendName backend) {
    if (backend == BackendName::gl) return gl_presets();
    std::vector<Preset> all;
    for (const std::string &name : enum_names<Preset>()) all.push_back(enum_from_string<Preset>(name, "preset"));
    return all;
}

void check_capabilities(const RenderSpec &spec, const Volume &volume) {
    const std::string file = spec.source_file.empty() ? "spec" : spec.source_file;
    for (const CapabilityRule &rule : capability_table()) {
        if (!applies(rule, spec) || !rule.refuses(spec, volume)) continue;
        std::string key = rule.key;
        if (key == "volume") key = spec.volume.path.empty() ? "volume.generator" : "volume.path";
        throw_input_error(file + ": " + key, "{}", rule.reason(spec, volume));
    }
}

std::string capability_markdown() {
    std::string out = "| backend | renders |\n|---|---|\n";
    for (BackendName b : {BackendName::software, BackendName::gl})
        out += fmt::format("| `{}` | {} |\n", to_string(b), joined(presets_rendered_by(b)));
    out += "\nWhat each refuses, checked when the spec is resolved against its volume (the message names the spec "
           "file and the key). The last column says whether docs/spec.schema.json refuses it too: a schema sees "
           "the spec file alone, so it states a row where the file itself names the backend and the preset (a "
           "key it leaves out may come from a base), and not where the volume file decides:\n\n| backend | presets | key | refused when | in the schema |\n|---|---|---|---|---|\n";
    // Rules both backends share are one row.
    struct Row {
        std::string backends, presets, key, summary, schema;
    };
    std::vector<Row> rows;
    for (const CapabilityRule &rule : capability_table()) {
        Row row{"`" + std::string(to_string(rule.backend)) + "`",
                rule.presets.empty() ? std::string("all") : joined(rule.presets), rule.key, rule.summary,
                !rule.schema_requires.is_null() ? "yes"
                : rule.key == "volume"          ? "no: the volume file decides"
                                                : "yes, by the preset rules (Rules across keys)"};
        auto same = std::find_if(rows.begin(), rows.end(), [&](const Row &r) {
            return r.presets == row.presets && r.key == row.key && r.summary == row.summary;
        });
        if (same != rows.end())
            same->backends += ", " + row.backends;
        else
            rows.push_back(row);
    }
    for (const Row &r : rows)
        out += fmt::format("| {} | {} | `{}` | {} | {} |\n", r.backends, r.presets,
                           r.key == "volume" ? std::string("volume.path / volume.generator") : r.key, r.summary,
                           r.schema);
    return out;
}

}  // namespace dvr
