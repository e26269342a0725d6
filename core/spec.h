// RenderSpec: one rendering, fully described (its keys: docs/spec.md).
// parse_spec_file reads a JSON spec (with `base` inheritance), validates every key and value, fills
// every default from the preset, and resolves relative paths; to_json writes the resolved spec
// (spec.resolved.json), which parses back to the same RenderSpec.
#pragma once

#include "core/transfer_function.h"
#include "core/view.h"
#include "core/volume.h"

#include <glm/glm.hpp>
#include <nlohmann/json_fwd.hpp>

#include <optional>
#include <string>
#include <vector>

namespace dvr {

// ---- volume -------------------------------------------------------------------------------------
enum class NonFinitePolicy { error, zero };
const char *to_string(NonFinitePolicy);

struct VolumeSpec {
    // Exactly one of path / generator is set.
    std::string path;       // absolute after resolution; .nrrd, .nii, .nii.gz, .raw
    std::string generator;  // constant, ramp, marschner_lobb, corners, molecule
    DataModel data_model = DataModel::cell;
    NonFinitePolicy non_finite = NonFinitePolicy::error;
    // raw files
    glm::ivec3 raw_dims{0};
    std::string raw_type;         // uint8 ... float64
    glm::dvec3 raw_spacing{1.0};
    std::string raw_endian = "little";
    long long raw_header_bytes = 0;
    // generators
    glm::ivec3 size{0};
    glm::dvec3 spacing{1.0};  // generators only
    double value = 1.0;       // constant: the value; corners: the corner value
    int axis = 0;             // ramp: 0 = x, 1 = y, 2 = z; values run 0..value along it
    double f_m = 6.0;         // marschner_lobb
    double alpha = 0.25;      // marschner_lobb
    std::vector<glm::ivec3> corners;  // corners: grid points set to `value` (default the paper's two)
    struct Charge {
        glm::dvec3 position{0.0};  // in grid units
        double charge = 1.0;
    };
    std::vector<Charge> charges;  // molecule (default: a fixed Hipip-like set)
    double clamp = 10.0;          // molecule: potentials clamped to [-clamp, clamp]
};

// ---- algorithm ----------------------------------------------------------------------------------
enum class Preset { raycast, raycast_cellface, volume_texture, shear_warp, coherent_projection, splatting, reference };
enum class Interpolation { data, color };
enum class ScanConversion { volume, polygon };
enum class Sampling { cell_face, regular, slices, object_slices, splat };
enum class SamplingOrigin { entry, eye, midpoint };
enum class CellFaceRule { average_data, average_color, preintegrated, preintegrated_table };
enum class ColorInterpolation { associated, separate };
enum class OpacityCorrection { per_ray, none };
enum class Polygonalization { quad, tri_diag_02, tri_diag_13, coherent, hardware };
enum class FillRule { top_left, exact };
enum class Accumulator { float32, float64 };
enum class Footprint { table, exact };
enum class PreintegrationArithmetic { float64, float32 };
enum class SplatOrder { voxel, sheet };

const char *to_string(Preset);
const char *to_string(Interpolation);
const char *to_string(ScanConversion);
const char *to_string(Sampling);
const char *to_string(SamplingOrigin);
const char *to_string(CellFaceRule);
const char *to_string(ColorInterpolation);
const char *to_string(OpacityCorrection);
const char *to_string(Polygonalization);
const char *to_string(FillRule);
const char *to_string(Accumulator);
const char *to_string(Footprint);
const char *to_string(PreintegrationArithmetic);
const char *to_string(SplatOrder);

struct AlgorithmSpec {
    Preset preset = Preset::raycast;
    Interpolation interpolation = Interpolation::data;
    ScanConversion scan_conversion = ScanConversion::volume;
    Sampling sampling = Sampling::regular;
    SamplingOrigin sampling_origin = SamplingOrigin::entry;
    double step = 0.0;  // world units (regular, slices); 0 until resolved: half the smallest spacing
    CellFaceRule cell_face_rule = CellFaceRule::average_color;
    ColorInterpolation color_interpolation = ColorInterpolation::associated;
    OpacityCorrection opacity_correction = OpacityCorrection::per_ray;
    Polygonalization polygonalization = Polygonalization::coherent;
    FillRule fill_rule = FillRule::top_left;
    double kernel_radius = 2.0;  // voxel units
    double kernel_sigma = 0.7;   // voxel units
    Footprint footprint = Footprint::table;
    int footprint_table_size = 256;  // radial samples of the footprint table
    int preintegration_table_size = 256;  // nodes per axis of the pre-integration table
    // The arithmetic of a segment under the pre-integration table: double, or the float fast path.
    PreintegrationArithmetic preintegration_arithmetic = PreintegrationArithmetic::float64;
    SplatOrder splat_order = SplatOrder::voxel;
    bool intermediate_image = false;  // shear-warp: render to the sheared intermediate image, then warp
    // Regular samples of the step's length: the opacity correction read from a table (the fast path)
    // where the formula would call log2 and exp2.
    bool opacity_correction_table = false;
    Accumulator accumulator = Accumulator::float32;
    std::optional<double> early_termination;  // off unless given (it changes metrics)
    double tolerance = 1e-6;  // reference: bound on the absolute error per channel
};

// ---- backend ------------------------------------------------------------------------------------
enum class BackendName { software, gl };
enum class GlContext { egl, osmesa };
enum class Framebuffer { rgba32f, rgba8 };
const char *to_string(BackendName);
const char *to_string(GlContext);
const char *to_string(Framebuffer);

struct BackendSpec {
    BackendName name = BackendName::software;
    GlContext context = GlContext::egl;
    Framebuffer framebuffer = Framebuffer::rgba32f;
    std::string gallium_driver;  // "" (Mesa's default), "llvmpipe" or "softpipe"
    bool empty_space_skipping = true;  // gl ray caster and texture slicing; exact (the same bits)
    bool culling = true;  // gl coherent projection: no triangle that covers no pixel centre; exact
};

// ---- metrics ------------------------------------------------------------------------------------
enum class ThresholdOn { accumulated, sample };
const char *to_string(ThresholdOn);

struct ThresholdSpec {
    std::string condition;  // e.g. "r >= 0.2 && a >= 0.1"; parsed by core/condition.h
    ThresholdOn on = ThresholdOn::accumulated;
};

struct MetricsSpec {
    std::vector<ThresholdSpec> threshold;
    std::vector<glm::ivec2> pixel_probe;  // pixels [x, y]
    std::vector<glm::ivec3> cell_probe;   // cells [i, j, k]: statistics of the cell's contributions
    std::vector<glm::ivec3> data_probe;   // cells [i, j, k]: the cell's contribution on every pixel
    bool vertex_records = false;          // coherent projection: keep the per-vertex records
    bool any() const {
        return !threshold.empty() || !pixel_probe.empty() || !cell_probe.empty() || !data_probe.empty();
    }
};

// ---- the whole rendering ------------------------------------------------------------------------
struct RenderSpec {
    std::string source_file;  // the spec file this came from ("" for specs built in code)
    VolumeSpec volume;
    TransferFunction transfer_function;
    View view;
    AlgorithmSpec algorithm;
    BackendSpec backend;
    MetricsSpec metrics;
    // Keys the spec file gave away from their defaults where they do nothing (view.extent with a
    // perspective view, ...: docs/spec.md says where each is used), one line each naming the file, the
    // key, its value and why; they are ignored (held at their defaults here), and the commands print
    // these lines on stderr. Not part of the resolved spec.
    std::vector<std::string> warnings;
};

// The inverse of to_string, for every enum above and DataModel, Projection: the value named `text`.
// An unknown name throws InputError "<where>: "regualr" is not one of cell_face, regular, ...".
template <typename Enum>
Enum enum_from_string(const std::string &text, const std::string &where);
// The names of an enum's values, in declaration order.
template <typename Enum>
std::vector<std::string> enum_names();

// What a preset fills in (the paper's Table 1): its data model, and every algorithm axis at its default
// (cell_face_rule follows the preset's interpolation: average_data for data, average_color for color).
DataModel preset_data_model(Preset preset);
AlgorithmSpec preset_defaults(Preset preset);

// Reads, merges `base` chains, validates and resolves a spec file. Throws InputError naming the
// file and key; records a warning for each key given where it is not used (RenderSpec::warnings). Values that depend on the volume (default extent and step) are resolved by
// resolve_with_volume once the volume is loaded.
RenderSpec parse_spec_file(const std::string &path);
// The same from an in-memory JSON document; relative paths resolve against base_directory.
RenderSpec parse_spec(const nlohmann::json &document, const std::string &where,
                      const std::string &base_directory);
// Fills the defaults that need the volume: view.extent (bounding-sphere diameter of the volume's
// box) and algorithm.step (half the smallest spacing) where they are still 0, then view.finalize(). Validates probes against the
// grid and image.
void resolve_with_volume(RenderSpec &spec, const Volume &volume);

// The key paths of a spec document that hold file paths (relative to the file that holds them), for
// resolve_spec_document: {{"volume", "path"}}.
const std::vector<std::vector<std::string>> &spec_path_keys();

// The resolved spec as JSON: every key present, paths absolute.
nlohmann::json to_json(const RenderSpec &spec);

}  // namespace dvr
