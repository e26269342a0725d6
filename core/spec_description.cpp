// Every key of a spec, written once: core/spec.cpp reads by it, `dvrcompare schema spec` prints it.
#include "core/spec_description.h"

#include <fmt/format.h>

#include <algorithm>

#include "core/backend_capabilities.h"
#include "core/spec.h"

namespace dvr {

using nlohmann::json;

namespace {

// Every key starts as its name, type and meaning.
constexpr auto key = &KeyDescription::make;

KeyDescription with_default(KeyDescription k, json value) {
    k.default_value = std::move(value);
    return k;
}

KeyDescription with_default_text(KeyDescription k, std::string text) {
    k.default_text = std::move(text);
    return k;
}

KeyDescription with_range(KeyDescription k, NumberRange range) {
    k.range = std::move(range);
    return k;
}

KeyDescription required(KeyDescription k) {
    k.required = true;
    return k;
}

template <typename Enum>
KeyDescription choice(std::string name, std::string meaning) {
    KeyDescription k = key(std::move(name), KeyType::choice, std::move(meaning));
    k.values = enum_names<Enum>();
    return k;
}

template <typename Enum>
KeyDescription choice(std::string name, Enum fallback, std::string meaning) {
    KeyDescription k = choice<Enum>(std::move(name), std::move(meaning));
    k.default_value = to_string(fallback);
    return k;
}

KeyDescription rows(std::string name, std::vector<RowColumn> columns, std::string meaning) {
    KeyDescription k = key(std::move(name), KeyType::rows, std::move(meaning));
    k.columns = std::move(columns);
    return k;
}

// The key is used only when the spec's `key` holds one of `values` (core/document_description.h).
KeyDescription used_only_when(KeyDescription k, std::string key, std::vector<std::string> values, std::string text) {
    k.used_only_when.push_back(UsedOnlyWhen{std::move(key), std::move(values), std::move(text)});
    return k;
}

KeyDescription only_orthographic(KeyDescription k) {
    return used_only_when(std::move(k), "view.projection", {"orthographic"}, "an orthographic view");
}
KeyDescription only_perspective(KeyDescription k) {
    return used_only_when(std::move(k), "view.projection", {"perspective"}, "a perspective view");
}
KeyDescription only_preset(KeyDescription k, Preset preset) {
    return used_only_when(std::move(k), "algorithm.preset", {to_string(preset)},
                          "preset `" + std::string(to_string(preset)) + "`");
}
KeyDescription only_gl(KeyDescription k) {
    return used_only_when(std::move(k), "backend.name", {"gl"}, "backend `gl`");
}

RowColumn index_column(std::string name) { return RowColumn{std::move(name), NumberRange::at_least(0), true}; }

AppliesWhen to_generators(std::vector<std::string> generators) {
    std::string text;
    for (std::size_t i = 0; i < generators.size(); ++i)
        text += (i == 0 ? "" : i + 1 == generators.size() ? " or " : ", ") + ("`" + generators[i] + "`");
    return AppliesWhen{"generator", generators, {}, "generator " + text};
}

KeyDescription for_generators(KeyDescription k, std::vector<std::string> generators) {
    k.applies_when.push_back(to_generators(std::move(generators)));
    k.excluded_by.push_back("path");
    return k;
}

const AppliesWhen kRawPath{"path", {}, {".raw"}, "a `.raw` path"};

KeyDescription for_raw(KeyDescription k) {
    k.applies_when.push_back(kRawPath);
    k.excluded_by.push_back("generator");
    return k;
}

KeyDescription volume_description() {
    KeyDescription v = required(key("volume", KeyType::object, "The scalar grid: a file or a generator."));
    v.exactly_one_of = {"path", "generator"};
    v.members = {
        key("path", KeyType::string,
            "A volume file, relative to the spec file that holds this key: NRRD (`.nrrd`, `.nhdr`), NIfTI-1 "
            "(`.nii`, `.nii.gz`), VTK XML image data (`.vti`), MetaImage (`.mha`, `.mhd`) or `.raw` (a headerless "
            "grid, described by `dims` and `type`)."),
        [] {
            KeyDescription g = key("generator", KeyType::choice,
                                   "A synthetic volume with known values (constant, a linear ramp, "
                                   "Marschner and Lobb's test function, the paper's Fig. 3 corners, a "
                                   "Hipip-like molecule's potential).");
            g.values = {"constant", "ramp", "marschner_lobb", "corners", "molecule"};
            return g;
        }(),
        with_default_text(choice<DataModel>("data_model",
                                            "`cell`: values at the grid points, trilinear inside each cell; "
                                            "`voxel`: each grid point the centre of a box (splatting). "
                                            "A preset fixes it."),
                          "the preset's"),
        choice<NonFinitePolicy>("non_finite", NonFinitePolicy::error,
                                "What a NaN or infinite value in the file does: `error` refuses the file "
                                "naming the first such point, `zero` reads it as 0."),
        for_raw(with_range(required(key("dims", KeyType::integer_triple,
                                        "Grid points along x, y, z of a `.raw` file (x fastest).")),
                           NumberRange::at_least(1))),
        [] {
            KeyDescription t = for_raw(required(key("type", KeyType::choice, "Value type of a `.raw` file.")));
            t.values = {"uint8", "int8",   "uint16", "int16",   "uint32",
                        "int32", "uint64", "int64",  "float32", "float64"};
            return t;
        }(),
        [] {
            KeyDescription s = with_range(with_default(key("spacing", KeyType::number_triple,
                                                           "Distance between grid points along x, y, z (world "
                                                           "units); files other than `.raw` hold their own."),
                                                       json::array({1.0, 1.0, 1.0})),
                                          NumberRange::above(0));
            s.applies_when.push_back(AppliesWhen{"path", {}, {".raw"}, "a `.raw` path or a generator"});
            return s;
        }(),
        [] {
            KeyDescription e = for_raw(key("endian", KeyType::choice, "Byte order of a `.raw` file."));
            e.values = {"little", "big"};
            e.default_value = "little";
            return e;
        }(),
        for_raw(with_range(with_default(key("header_bytes", KeyType::integer,
                                            "Bytes to skip at the start of a `.raw` file."),
                                        0),
                           NumberRange::at_least(0))),
        [] {
            KeyDescription s = with_range(with_default_text(key("size", KeyType::integer_triple,
                                                                "Grid points of a generator along x, y, z."),
                                                            "16^3 (constant, ramp), 4^3 (corners), 41^3 "
                                                            "(marschner_lobb), 64^3 (molecule)"),
                                          NumberRange::at_least(2));
            s.excluded_by.push_back("path");
            return s;
        }(),
        for_generators(with_default(key("value", KeyType::number,
                                        "constant: the value; ramp: the value at the last plane (0 at the "
                                        "first); corners: the value at the corner points (0 elsewhere)."),
                                    1.0),
                       {"constant", "ramp", "corners"}),
        for_generators(with_range(with_default(key("axis", KeyType::integer,
                                                   "The axis the ramp runs along: 0 (x), 1 (y) or 2 (z)."),
                                               0),
                                  NumberRange::between(0, 2)),
                       {"ramp"}),
        for_generators(with_range(with_default(key("f_m", KeyType::number,
                                                   "Marschner and Lobb's frequency f_M."),
                                               6.0),
                                  NumberRange::above(0)),
                       {"marschner_lobb"}),
        for_generators(with_range(with_default(key("alpha", KeyType::number, "Marschner and Lobb's alpha."),
                                               0.25),
                                  NumberRange::at_least(0)),
                       {"marschner_lobb"}),
        for_generators(with_default_text(rows("corners", {index_column("i"), index_column("j"), index_column("k")},
                                              "The grid points that hold `value`; each must lie in the grid."),
                                         "[[0, 0, 0], [size.x - 1, size.y - 1, 0]] (the paper's Fig. 3)"),
                       {"corners"}),
        for_generators(with_default_text(rows("charges",
                                              {RowColumn{"x", {}, false}, RowColumn{"y", {}, false},
                                               RowColumn{"z", {}, false}, RowColumn{"charge", {}, false}},
                                              "Point charges, positions in grid units; the potential is "
                                              "sum q / max(distance, 0.5)."),
                                         "12 charges in two clusters, positive near x = 0.3 (n - 1), negative "
                                         "near x = 0.7 (n - 1)"),
                       {"molecule"}),
        for_generators(with_range(with_default(key("clamp", KeyType::number,
                                                   "Potentials are clamped to [-clamp, clamp]."),
                                               10.0),
                                  NumberRange::above(0)),
                       {"molecule"}),
    };
    return v;
}

KeyDescription transfer_function_description() {
    KeyDescription t = required(key("transfer_function", KeyType::object,
                                    "Piecewise linear colour and opacity of the scalar, constant beyond the "
                                    "first and last points."));
    KeyDescription points = required(rows("points",
                                          {RowColumn{"scalar", {}, false},
                                           RowColumn{"r", NumberRange::between(0, 1), false},
                                           RowColumn{"g", NumberRange::between(0, 1), false},
                                           RowColumn{"b", NumberRange::between(0, 1), false},
                                           RowColumn{"opacity", NumberRange::between(0, 1), false}},
                                          "Control points sorted by scalar; two points at one scalar make a "
                                          "step (the later holds at that scalar), a third is an error. "
                                          "`opacity` is that of a slab `opacity_unit_length` thick."));
    points.minimum_rows = 1;
    t.members = {points,
                 with_range(with_default(key("opacity_unit_length", KeyType::number,
                                             "The thickness the points' opacities are given for: a segment "
                                             "of length L has alpha = 1 - (1 - opacity)^(L / unit)."),
                                         1.0),
                            NumberRange::above(0, "world units"))};
    return t;
}

KeyDescription view_description() {
    const View defaults;
    KeyDescription v = required(key("view", KeyType::object, "The camera and the image."));
    v.members = {
        choice<Projection>("projection", defaults.projection,
                           "`orthographic` (parallel rays from the eye plane) or `perspective` (rays from "
                           "the eye)."),
        required(key("eye", KeyType::number_triple, "The eye position (world units).")),
        required(key("target", KeyType::number_triple,
                     "The point the view looks at; target - eye is the viewing direction.")),
        with_default(key("up", KeyType::number_triple,
                         "The up direction of the image; not parallel to the viewing direction."),
                     json::array({defaults.up.x, defaults.up.y, defaults.up.z})),
        with_range(with_default(key("width", KeyType::integer, "Image width."), defaults.width),
                   NumberRange::between(1, 16384, "pixels")),
        with_range(with_default(key("height", KeyType::integer, "Image height."), defaults.height),
                   NumberRange::between(1, 16384, "pixels")),
        only_orthographic(with_range(with_default_text(key("extent", KeyType::number,
                                                           "Orthographic: the height of the view on the image "
                                                           "plane."),
                                                       "the diameter of the volume box's bounding sphere"),
                                     NumberRange::above(0, "world units"))),
        [&] {
            NumberRange r = NumberRange::between(0, 180, "degrees");
            r.minimum_exclusive = r.maximum_exclusive = true;
            return only_perspective(with_range(
                with_default(key("fov_y", KeyType::number, "Perspective: the vertical field of view."),
                             defaults.fov_y_degrees),
                r));
        }(),
        [&] {
            NumberRange r = NumberRange::between(0, 1);
            r.maximum_exclusive = true;
            return with_range(with_default(key("pixel_center", KeyType::number,
                                               "Where in its pixel a pixel's ray starts: pixel (x, y)'s "
                                               "centre is (x + c, y + c), row 0 at the top."),
                                           defaults.pixel_center),
                              r);
        }(),
    };
    return v;
}

KeyDescription algorithm_description() {
    const AlgorithmSpec defaults = preset_defaults(Preset::raycast);
    const char *kPreset = "the preset's";
    KeyDescription a = key("algorithm", KeyType::object,
                           "How the volume is rendered: a preset (one of the paper's algorithms, simulated "
                           "by the base algorithm) and the choices it leaves open.");
    a.members = {
        choice<Preset>("preset", Preset::raycast,
                       "The algorithm; it fixes the data model, scan conversion and sampling pattern and "
                       "gives every other key below its default (see Presets)."),
        with_default_text(choice<Interpolation>("interpolation",
                                                "`data`: classify the interpolated scalar; `color`: "
                                                "interpolate the classified grid points."),
                          kPreset),
        with_default_text(choice<ScanConversion>("scan_conversion",
                                                 "`volume`: per-pixel rays (simulated ray casting); "
                                                 "`polygon`: projected polygons with Gouraud shading. "
                                                 "Fixed by the preset."),
                          kPreset),
        with_default_text(choice<Sampling>("sampling",
                                           "The sampling pattern along a ray. Fixed by the preset."),
                          kPreset),
        with_default_text(choice<SamplingOrigin>("sampling_origin",
                                                 "Where regular samples start: at the ray's volume `entry`, "
                                                 "or at the `eye` (planes parallel to the image); each sample "
                                                 "stands for the step after it. `midpoint` (ray casting's "
                                                 "regular sampling only): half a step after the entry, each "
                                                 "sample standing for the step around it and the last one "
                                                 "for the rest of the ray to its exit -- the midpoint rule, "
                                                 "second order where the volume's faces are not transparent "
                                                 "(docs/rendering-model.md (6))."),
                          kPreset),
        with_range(with_default_text(key("step", KeyType::number,
                                         "Distance between samples (regular sampling, slices)."),
                                     "half the smallest grid spacing"),
                   NumberRange::above(0, "world units")),
        with_default_text(choice<CellFaceRule>("cell_face_rule",
                                               "Cell-face sampling: one segment per cell, coloured by the "
                                               "average of the front and back data, of their colours, "
                                               "pre-integrated exactly, or pre-integrated from a table "
                                               "(`preintegrated_table`: the exact rule's opacity, its colour "
                                               "within 3e-5 for the bundled transfer functions; "
                                               "raycast_cellface under data interpolation)."),
                          "`average_data` under data interpolation, `average_color` under color"),
        choice<ColorInterpolation>("color_interpolation", defaults.color_interpolation,
                                   "Colour interpolation: opacity-weighted (`associated`) or not (`separate`)."),
        choice<OpacityCorrection>("opacity_correction", defaults.opacity_correction,
                                  "`per_ray`: opacity corrected for the sample spacing along each ray "
                                  "(step / cos(theta) for perspective slices); `none`: not corrected."),
        used_only_when(used_only_when(with_default(key("opacity_correction_table", KeyType::boolean,
                                                       "Software regular sampling: a fast path, the "
                                                       "corrected opacity of each sample of the step's "
                                                       "length read from a table (linear between nodes "
                                                       "spaced for an error below 2^-24 of it) where the "
                                                       "formula calls log2 and exp2, unit-slab opacities "
                                                       "1/32 to 1/2: within 2.5e-7 of the exact value "
                                                       "relative to it, where the formula in float is "
                                                       "within 2e-6 (docs/rendering-model.md (3))."),
                                                   defaults.opacity_correction_table),
                                      "algorithm.preset", {"raycast", "volume_texture"},
                                      "preset `raycast` or `volume_texture`"),
                       "backend.name", {"software"}, "backend `software`"),
        only_preset(choice<Polygonalization>("polygonalization", defaults.polygonalization,
                                             "Coherent projection: how a projected polygon is cut into Gouraud "
                                             "triangles (`quad` interpolates along the edges and spans of the "
                                             "whole polygon; `hardware` as GL draws a triangle fan)."),
                    Preset::coherent_projection),
        with_default_text(choice<FillRule>("fill_rule",
                                           "Which pixels a polygon covers: `top_left` snaps vertices to "
                                           "1/256 pixel like the hardware; `exact` uses unsnapped positions."),
                          "`exact` for volume scan conversion, `top_left` for polygon"),
        only_preset(with_range(with_default(key("kernel_radius", KeyType::number,
                                                "Splatting: the kernel's radius (voxels)."),
                                            defaults.kernel_radius),
                               NumberRange::above(0)),
                    Preset::splatting),
        only_preset(with_range(with_default(key("kernel_sigma", KeyType::number,
                                                "Splatting: the Gaussian kernel's standard deviation (voxels)."),
                                            defaults.kernel_sigma),
                               NumberRange::above(0)),
                    Preset::splatting),
        only_preset(choice<Footprint>("footprint", defaults.footprint,
                                      "Splatting: the footprint read from Westover's radial `table` or "
                                      "evaluated `exact`."),
                    Preset::splatting),
        used_only_when(only_preset(with_range(with_default(key("footprint_table_size", KeyType::integer,
                                                               "Splatting: radial samples of the footprint "
                                                               "table."),
                                                           defaults.footprint_table_size),
                                              NumberRange::between(8, 1 << 20)),
                                   Preset::splatting),
                       "algorithm.footprint", {"table"}, "`footprint: table`"),
        used_only_when(only_preset(with_range(with_default(key("preintegration_table_size", KeyType::integer,
                                                               "raycast_cellface: nodes per axis of the "
                                                               "pre-integration table (colour error falls "
                                                               "as its square)."),
                                                           defaults.preintegration_table_size),
                                              NumberRange::between(8, 1024)),
                                   Preset::raycast_cellface),
                       "algorithm.cell_face_rule", {"preintegrated_table"}, "`cell_face_rule: preintegrated_table`"),
        used_only_when(only_preset(choice<PreintegrationArithmetic>(
                                       "preintegration_arithmetic", defaults.preintegration_arithmetic,
                                       "raycast_cellface: the arithmetic of a segment under the "
                                       "pre-integration table: `float64` (double), or `float32`, a "
                                       "fast path with the optical depth, its weights and the lookup in "
                                       "float (within 3e-6 per channel of `float64` on a segment for the "
                                       "bundled transfer functions) and, under orthographic views, the "
                                       "front and back points of a projected polygon's pixels stepped "
                                       "from its first pixel's."),
                                   Preset::raycast_cellface),
                       "algorithm.cell_face_rule", {"preintegrated_table"}, "`cell_face_rule: preintegrated_table`"),
        only_preset(choice<SplatOrder>("splat_order", defaults.splat_order,
                                       "Splatting: each `voxel` composited in depth order, or a `sheet` buffer "
                                       "per grid plane (Westover)."),
                    Preset::splatting),
        only_preset(with_default(key("intermediate_image", KeyType::boolean,
                                     "Shear-warp: render the sheared intermediate image and warp it onto the "
                                     "screen."),
                                 defaults.intermediate_image),
                    Preset::shear_warp),
        with_default_text(choice<Accumulator>("accumulator", "Precision of the compositing sums."), kPreset),
        [] {
            NumberRange r = NumberRange::between(0, 1);
            r.minimum_exclusive = true;
            return with_range(with_default_text(key("early_termination", KeyType::number,
                                                    "Stop a ray once its opacity reaches this: each "
                                                    "channel stays within 1 minus it of the full "
                                                    "composite (colours are in [0, 1]); it changes the "
                                                    "metrics."),
                                                "off (null)"),
                              r);
        }(),
        only_preset(with_range(with_default(key("tolerance", KeyType::number,
                                                "Reference: the bound on the absolute error per channel."),
                                            defaults.tolerance),
                               NumberRange::above(0)),
                    Preset::reference),
    };
    return a;
}

KeyDescription backend_description() {
    const BackendSpec defaults;
    KeyDescription b = key("backend", KeyType::object,
                           "Where the rendering runs: the software base, or OpenGL on offscreen Mesa "
                           "(`gl`, in builds with GL; see docs/gl.md).");
    b.shorthand = "name";
    b.default_text = "`\"software\"`";
    b.members = {
        required(choice<BackendName>("name", defaults.name, "`software` or `gl`.")),
        only_gl(choice<GlContext>("context", defaults.context, "gl: the context, EGL surfaceless or OSMesa.")),
        only_gl(choice<Framebuffer>("framebuffer", defaults.framebuffer,
                                    "gl: the colour buffer's format, float32 or 8 bits per channel.")),
        [] {
            KeyDescription d = key("gallium_driver", KeyType::choice,
                                   "gl: Mesa's software rasterizer; \"\" leaves Mesa's default.");
            d.values = {"", "llvmpipe", "softpipe"};
            d.default_value = "";
            return only_gl(d);
        }(),
        used_only_when(only_gl(with_default(key("empty_space_skipping", KeyType::boolean,
                                                "gl ray caster and texture slicing: bricks of 4^3 cells that the "
                                                "transfer function makes transparent are skipped (the ray caster's "
                                                "rays advance across them; each slice is drawn only where it may "
                                                "meet other bricks). Exact: every sample left out would add 0, so "
                                                "the image is the same bit for bit (docs/gl.md); `false` samples "
                                                "everything."),
                                            defaults.empty_space_skipping)),
                       "algorithm.preset", {to_string(Preset::raycast), to_string(Preset::volume_texture)},
                       "preset `raycast` or `volume_texture`"),
        only_preset(only_gl(with_default(key("culling", KeyType::boolean,
                                             "gl coherent projection: cells, polygons and triangles that cover "
                                             "no pixel centre (with a margin for the rasterizer's snapping) are "
                                             "not sent to GL. Exact: they draw nothing, so the image is the same "
                                             "bit for bit (docs/gl.md); `false` sends every triangle."),
                                         defaults.culling)),
                    Preset::coherent_projection),
    };
    return b;
}

KeyDescription metrics_description() {
    KeyDescription m = key("metrics", KeyType::object,
                           "What the render directory records beside the image (layers/, probes.json): "
                           "nothing by default.");
    KeyDescription threshold = key("threshold", KeyType::object_list,
                                   "Threshold metrics: per pixel, the first composite step at which the "
                                   "condition holds, the number of cells entered up to it, and more "
                                   "(layers/threshold_N_*.exr).");
    KeyDescription condition = required(key("condition", KeyType::string,
                                            "A condition on r, g, b, a, e.g. \"r >= 0.2 && a >= 0.1\"."));
    condition.grammar =
        "condition   := conjunction (\"||\" conjunction)*\n"
        "conjunction := primary (\"&&\" primary)*        (&& binds tighter than ||)\n"
        "primary     := \"(\" condition \")\" | channel operator number\n"
        "channel     := r | g | b | a\n"
        "operator    := >= | > | <= | < | == | !=";
    threshold.members = {condition,
                         choice<ThresholdOn>("on", ThresholdOn::accumulated,
                                             "What the condition tests after each step: the `accumulated` "
                                             "associated RGBA, or the step's own `sample` RGBA (not "
                                             "premultiplied).")};
    m.members = {
        threshold,
        rows("pixel_probe", {index_column("x"), index_column("y")},
             "Pixels whose every contribution (cell, depth, colour) is recorded; each must lie in the image."),
        rows("cell_probe", {index_column("i"), index_column("j"), index_column("k")},
             "Cells (voxels for splatting) whose contributions' statistics over all pixels are recorded; "
             "each must lie in the grid."),
        rows("data_probe", {index_column("i"), index_column("j"), index_column("k")},
             "Cells whose contribution on every pixel is recorded as an image layer."),
        only_preset(with_default(key("vertex_records", KeyType::boolean,
                                     "Coherent projection: keep every projected vertex's record "
                                     "(vertex_records.csv)."),
                                 false),
                    Preset::coherent_projection),
    };
    return m;
}

// The presets' fixed keys and defaults, as a table drawn from preset_defaults.
std::string preset_table() {
    std::string out =
        "A preset fixes `volume.data_model`, `algorithm.scan_conversion` and `algorithm.sampling` (restating "
        "them is fine, a different value is an error) and gives the other algorithm keys their defaults:\n\n"
        "| preset | data_model | scan_conversion | sampling | interpolation | sampling_origin | cell_face_rule "
        "| fill_rule | accumulator |\n|---|---|---|---|---|---|---|---|---|\n";
    for (const std::string &name : enum_names<Preset>()) {
        Preset p = enum_from_string<Preset>(name, "preset");
        AlgorithmSpec a = preset_defaults(p);
        out += fmt::format("| `{}` | {} | {} | {} | {} | {} | {} | {} | {} |\n", name,
                           to_string(preset_data_model(p)), to_string(a.scan_conversion), to_string(a.sampling),
                           to_string(a.interpolation), to_string(a.sampling_origin), to_string(a.cell_face_rule),
                           to_string(a.fill_rule), to_string(a.accumulator));
    }
    return out;
}

// Conditions on a spec file, for rules across keys. A schema sees one file, which may take keys from a
// base or be the base of another, so it assumes no default: a condition holds where the file names
// the value.

// The file names `backend`, as the string or the object's name.
json names_backend(BackendName backend) {
    const std::string name = to_string(backend);
    json object = {{"type", "object"}, {"required", {"name"}}, {"properties", {{"name", {{"const", name}}}}}};
    return json{{"required", {"backend"}},
                {"properties", {{"backend", {{"anyOf", json::array({json{{"const", name}}, object})}}}}}};
}

// The file names one of `presets`.
json names_preset(const std::vector<Preset> &presets) {
    json names = json::array();
    for (Preset p : presets) names.push_back(to_string(p));
    return json{{"required", {"algorithm"}},
                {"properties",
                 {{"algorithm", {{"required", {"preset"}}, {"properties", {{"preset", {{"enum", names}}}}}}}}}};
}

// The capability table's rules that a schema can state (core/backend_capabilities.h); the reference
// page shows the table itself under Backends.
std::vector<DocumentRule> capability_rules() {
    const std::vector<Preset> gl_presets = presets_rendered_by(BackendName::gl);
    std::vector<DocumentRule> rules;
    for (const CapabilityRule &rule : capability_table()) {
        if (rule.schema_requires.is_null()) continue;
        json condition = json::array();
        // A software rule on presets the GL path does not render needs no backend condition: on gl the
        // preset itself is refused.
        bool gl_renders_one = std::any_of(rule.presets.begin(), rule.presets.end(), [&](Preset p) {
            return std::find(gl_presets.begin(), gl_presets.end(), p) != gl_presets.end();
        });
        if (rule.backend != BackendName::software || rule.presets.empty() || gl_renders_one)
            condition.push_back(names_backend(rule.backend));
        if (!rule.presets.empty()) condition.push_back(names_preset(rule.presets));
        if (!rule.schema_when.is_null()) condition.push_back(rule.schema_when);
        rules.push_back(DocumentRule{"", json{{"if", {{"allOf", condition}}}, {"then", rule.schema_requires}}});
    }
    return rules;
}

std::vector<DocumentRule> preset_rules() {
    std::vector<DocumentRule> rules;
    for (const std::string &name : enum_names<Preset>()) {
        Preset p = enum_from_string<Preset>(name, "preset");
        AlgorithmSpec a = preset_defaults(p);
        auto fixed = [](const char *value) { return json{{"enum", json::array({value, nullptr})}}; };
        json condition = names_preset({p});
        json then = {{"properties",
                      {{"algorithm",
                        {{"properties",
                          {{"scan_conversion", fixed(to_string(a.scan_conversion))},
                           {"sampling", fixed(to_string(a.sampling))}}}}},
                       {"volume", {{"properties", {{"data_model", fixed(to_string(preset_data_model(p)))}}}}}}}};
        rules.push_back(DocumentRule{
            fmt::format("`preset: {}` fixes data_model {}, scan_conversion {}, sampling {}.", name,
                        to_string(preset_data_model(p)), to_string(a.scan_conversion), to_string(a.sampling)),
            json{{"if", condition}, {"then", then}}});
    }
    rules.push_back(DocumentRule{
        "`algorithm.preset` absent means `raycast`, unless a base gives it: a base's data_model that the "
        "derived spec's preset contradicts is deleted with `\"data_model\": null`.",
        nullptr});
    rules.push_back(DocumentRule{
        "Each `metrics.threshold` entry gives its `condition`, whatever the base holds: a list replaces a "
        "base's list whole.",
        nullptr});
    rules.push_back(DocumentRule{
        "Which presets each backend renders, and which options it refuses with which preset: the table under "
        "Backends (the schema states each row that the spec file decides).",
        nullptr});
    for (DocumentRule &rule : capability_rules()) rules.push_back(std::move(rule));
    return rules;
}

DocumentDescription describe_spec() {
    DocumentDescription d;
    d.schema_id = "urn:dvrcompare:spec.schema.json";
    d.title = "The spec file";
    d.generated_by = "dvrcompare schema spec --markdown";
    d.summary =
        "A spec is a JSON file that describes one rendering completely: the volume, the transfer "
        "function, the view, the algorithm, the backend and the metrics to record. `dvrcompare render`, "
        "`compare`, `probe`, `verify` and `study` read it; a render directory's `spec.resolved.json` is "
        "the spec with every default filled in, and reads back as the same rendering. The JSON Schema of "
        "this page is docs/spec.schema.json (`dvrcompare schema spec`); editors that know JSON Schema "
        "validate and complete specs with it.\n\n"
        "- A key that is absent or `null` takes its default. A key that is not described here is an "
        "error that names the closest accepted key.\n"
        "- `base` names another spec, relative to the file holding it; this file is merged over it "
        "(objects key by key, arrays and scalars replace, `null` deletes the base's value). A key marked "
        "required must be given by the file or one of its bases.\n"
        "- Paths (`base`, `volume.path`) are relative to the file that holds them.\n"
        "- Integers may be written as 256 or 256.0. Numbers must be finite.\n"
        "- Every error names the file that gave the key, the key and what was expected, and exits with "
        "status 2.\n"
        "- The rendering model these keys choose between is docs/rendering-model.md.";
    d.root.name = "";
    d.root.type = KeyType::object;
    d.root.members = {key("base", KeyType::string,
                          "Another spec this one is merged over, relative to this file."),
                      volume_description(),
                      transfer_function_description(),
                      view_description(),
                      algorithm_description(),
                      backend_description(),
                      metrics_description()};
    d.rules = preset_rules();
    d.sections.emplace_back("Presets", preset_table());
    d.sections.emplace_back("Backends", capability_markdown());
    return d;
}

}  // namespace

const DocumentDescription &spec_description() {
    static const DocumentDescription description = describe_spec();
    return description;
}

}  // namespace dvr
