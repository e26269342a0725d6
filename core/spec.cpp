// The spec: enum names, presets (the paper's Table 1), parsing and validation of every key, resolution
// against the loaded volume, and the resolved JSON. File reading and `base` merging: spec_reader.cpp.
#include "core/spec.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <span>

#include "core/backend_capabilities.h"
#include "core/condition.h"
#include "core/error.h"
#include "core/generators.h"
#include "core/spec_description.h"
#include "core/spec_reader.h"

namespace dvr {

namespace fs = std::filesystem;
using nlohmann::json;

// ---- enum names ---------------------------------------------------------------------------------

namespace {

constexpr const char *kPresetNames[] = {"raycast",    "raycast_cellface",    "volume_texture",
                                        "shear_warp", "coherent_projection", "splatting",
                                        "reference"};
constexpr const char *kInterpolationNames[] = {"data", "color"};
constexpr const char *kScanConversionNames[] = {"volume", "polygon"};
constexpr const char *kSamplingNames[] = {"cell_face", "regular", "slices", "object_slices", "splat"};
constexpr const char *kSamplingOriginNames[] = {"entry", "eye", "midpoint"};
constexpr const char *kCellFaceRuleNames[] = {"average_data", "average_color", "preintegrated",
                                             "preintegrated_table"};
constexpr const char *kColorInterpolationNames[] = {"associated", "separate"};
constexpr const char *kOpacityCorrectionNames[] = {"per_ray", "none"};
constexpr const char *kPolygonalizationNames[] = {"quad", "tri_diag_02", "tri_diag_13", "coherent",
                                                  "hardware"};
constexpr const char *kFillRuleNames[] = {"top_left", "exact"};
constexpr const char *kAccumulatorNames[] = {"float32", "float64"};
constexpr const char *kFootprintNames[] = {"table", "exact"};
constexpr const char *kPreintegrationArithmeticNames[] = {"float64", "float32"};
constexpr const char *kSplatOrderNames[] = {"voxel", "sheet"};
constexpr const char *kBackendNames[] = {"software", "gl"};
constexpr const char *kGlContextNames[] = {"egl", "osmesa"};
constexpr const char *kFramebufferNames[] = {"rgba32f", "rgba8"};
constexpr const char *kThresholdOnNames[] = {"accumulated", "sample"};
constexpr const char *kNonFiniteNames[] = {"error", "zero"};
constexpr const char *kDataModelNames[] = {"cell", "voxel"};
constexpr const char *kProjectionNames[] = {"orthographic", "perspective"};

using Names = std::span<const char *const>;
Names names_of(Preset) { return kPresetNames; }
Names names_of(Interpolation) { return kInterpolationNames; }
Names names_of(ScanConversion) { return kScanConversionNames; }
Names names_of(Sampling) { return kSamplingNames; }
Names names_of(SamplingOrigin) { return kSamplingOriginNames; }
Names names_of(CellFaceRule) { return kCellFaceRuleNames; }
Names names_of(ColorInterpolation) { return kColorInterpolationNames; }
Names names_of(OpacityCorrection) { return kOpacityCorrectionNames; }
Names names_of(Polygonalization) { return kPolygonalizationNames; }
Names names_of(FillRule) { return kFillRuleNames; }
Names names_of(Accumulator) { return kAccumulatorNames; }
Names names_of(Footprint) { return kFootprintNames; }
Names names_of(PreintegrationArithmetic) { return kPreintegrationArithmeticNames; }
Names names_of(SplatOrder) { return kSplatOrderNames; }
Names names_of(BackendName) { return kBackendNames; }
Names names_of(GlContext) { return kGlContextNames; }
Names names_of(Framebuffer) { return kFramebufferNames; }
Names names_of(ThresholdOn) { return kThresholdOnNames; }
Names names_of(NonFinitePolicy) { return kNonFiniteNames; }
Names names_of(DataModel) { return kDataModelNames; }
Names names_of(Projection) { return kProjectionNames; }

template <typename Enum>
const char *name_of(Enum value) {
    return names_of(Enum{})[static_cast<std::size_t>(value)];
}

std::string join(Names names) {
    std::string out;
    for (const char *n : names) out += (out.empty() ? "" : ", ") + std::string(n);
    return out;
}

}  // namespace

const char *to_string(Preset v) { return name_of(v); }
const char *to_string(Interpolation v) { return name_of(v); }
const char *to_string(ScanConversion v) { return name_of(v); }
const char *to_string(Sampling v) { return name_of(v); }
const char *to_string(SamplingOrigin v) { return name_of(v); }
const char *to_string(CellFaceRule v) { return name_of(v); }
const char *to_string(ColorInterpolation v) { return name_of(v); }
const char *to_string(OpacityCorrection v) { return name_of(v); }
const char *to_string(Polygonalization v) { return name_of(v); }
const char *to_string(FillRule v) { return name_of(v); }
const char *to_string(Accumulator v) { return name_of(v); }
const char *to_string(Footprint v) { return name_of(v); }
const char *to_string(PreintegrationArithmetic v) { return name_of(v); }
const char *to_string(SplatOrder v) { return name_of(v); }
const char *to_string(BackendName v) { return name_of(v); }
const char *to_string(GlContext v) { return name_of(v); }
const char *to_string(Framebuffer v) { return name_of(v); }
const char *to_string(ThresholdOn v) { return name_of(v); }
const char *to_string(NonFinitePolicy v) { return name_of(v); }

template <typename Enum>
Enum enum_from_string(const std::string &text, const std::string &where) {
    Names names = names_of(Enum{});
    for (std::size_t i = 0; i < names.size(); ++i)
        if (text == names[i]) return static_cast<Enum>(i);
    throw_input_error(where, "\"{}\" is not one of {}", text, join(names));
}

template <typename Enum>
std::vector<std::string> enum_names() {
    Names names = names_of(Enum{});
    return std::vector<std::string>(names.begin(), names.end());
}

#define DVR_INSTANTIATE_ENUM(Enum)                                                  \
    template Enum enum_from_string<Enum>(const std::string &, const std::string &); \
    template std::vector<std::string> enum_names<Enum>();
DVR_INSTANTIATE_ENUM(Preset)
DVR_INSTANTIATE_ENUM(Interpolation)
DVR_INSTANTIATE_ENUM(ScanConversion)
DVR_INSTANTIATE_ENUM(Sampling)
DVR_INSTANTIATE_ENUM(SamplingOrigin)
DVR_INSTANTIATE_ENUM(CellFaceRule)
DVR_INSTANTIATE_ENUM(ColorInterpolation)
DVR_INSTANTIATE_ENUM(OpacityCorrection)
DVR_INSTANTIATE_ENUM(Polygonalization)
DVR_INSTANTIATE_ENUM(FillRule)
DVR_INSTANTIATE_ENUM(Accumulator)
DVR_INSTANTIATE_ENUM(Footprint)
DVR_INSTANTIATE_ENUM(PreintegrationArithmetic)
DVR_INSTANTIATE_ENUM(SplatOrder)
DVR_INSTANTIATE_ENUM(BackendName)
DVR_INSTANTIATE_ENUM(GlContext)
DVR_INSTANTIATE_ENUM(Framebuffer)
DVR_INSTANTIATE_ENUM(ThresholdOn)
DVR_INSTANTIATE_ENUM(NonFinitePolicy)
DVR_INSTANTIATE_ENUM(DataModel)
DVR_INSTANTIATE_ENUM(Projection)
#undef DVR_INSTANTIATE_ENUM

// ---- presets ------------------------------------------------------------------------------------

namespace {

// What makes a preset the algorithm it is (the paper's Table 1): data_model, scan_conversion and sampling
// are fixed. The rest are defaults a spec may change; interpolation among them, since the base
// algorithm simulates either classification order with every sampling pattern (Table 1's "color" is
// the usual choice of those algorithms, and the default here).
struct PresetNature {
    DataModel data_model;
    ScanConversion scan_conversion;
    Sampling sampling;
    Interpolation interpolation;
    SamplingOrigin sampling_origin;
    Accumulator accumulator;
};

const PresetNature &nature_of(Preset preset) {
    using DM = DataModel;
    using SC = ScanConversion;
    using S = Sampling;
    using I = Interpolation;
    using O = SamplingOrigin;
    using A = Accumulator;
    static const PresetNature table[] = {
        /* raycast             */ {DM::cell, SC::volume, S::regular, I::data, O::entry, A::float32},
        /* raycast_cellface    */ {DM::cell, SC::volume, S::cell_face, I::data, O::entry, A::float32},
        /* volume_texture      */ {DM::cell, SC::volume, S::slices, I::color, O::eye, A::float32},
        /* shear_warp          */ {DM::cell, SC::volume, S::object_slices, I::color, O::entry, A::float32},
        /* coherent_projection */ {DM::cell, SC::polygon, S::cell_face, I::color, O::entry, A::float32},
        /* splatting           */ {DM::voxel, SC::polygon, S::splat, I::color, O::entry, A::float32},
        /* reference           */ {DM::cell, SC::volume, S::regular, I::data, O::entry, A::float64},
    };
    return table[static_cast<std::size_t>(preset)];
}

CellFaceRule default_cell_face_rule(Interpolation interpolation) {
    return interpolation == Interpolation::data ? CellFaceRule::average_data : CellFaceRule::average_color;
}

}  // namespace

DataModel preset_data_model(Preset preset) { return nature_of(preset).data_model; }

AlgorithmSpec preset_defaults(Preset preset) {
    const PresetNature &n = nature_of(preset);
    AlgorithmSpec a;
    a.preset = preset;
    a.interpolation = n.interpolation;
    a.scan_conversion = n.scan_conversion;
    a.sampling = n.sampling;
    a.sampling_origin = n.sampling_origin;
    a.cell_face_rule = default_cell_face_rule(n.interpolation);
    a.opacity_correction = OpacityCorrection::per_ray;
    a.polygonalization = Polygonalization::coherent;
    // Volume scan conversion simulates ray casting, which has no sub-pixel snapping: snapped
    // coverage with exact per-pixel depths would count samples in slivers twice or not at all
    // (docs/rendering-model.md). Polygon scan conversion emulates the hardware: top-left, 8 bits.
    a.fill_rule = n.scan_conversion == ScanConversion::volume ? FillRule::exact : FillRule::top_left;
    a.kernel_radius = 2.0;  // Westover's footprint radius, in voxels
    a.kernel_sigma = 0.7;
    a.accumulator = n.accumulator;
    a.tolerance = 1e-6;
    return a;
}

// ---- parsing ------------------------------------------------------------------------------------

namespace {

// The key paths whose values are file paths, resolved against the file that holds them.
const std::vector<std::vector<std::string>> kPathKeys = {{"volume", "path"}};


template <typename Enum>
Enum read_enum(const KeyReader &r, const std::string &key, Enum fallback) {
    const json *value = r.find(key);
    if (!value) return fallback;
    if (!value->is_string())
        throw_input_error(r.location(key), "expected one of {}, got {}", join(names_of(Enum{})),
                          describe_value(*value));
    return enum_from_string<Enum>(value->get<std::string>(), r.location(key));
}

std::string format_number(double v) { return fmt::format("{}", v); }

[[noreturn]] void fail_range(const KeyReader &r, const std::string &key, double value, const char *range) {
    throw_input_error(r.location(key), "{} is out of range: must be {}", format_number(value), range);
}

// The description of the spec's object at `key` (core/spec_description.h): its accepted keys,
// defaults and ranges are the reader's.
const KeyDescription &described(const std::string &key) { return spec_description().root.member(key); }

KeyReader described_object(const KeyReader &parent, const KeyDescription &object) {
    KeyReader r = parent.object(object.name, object.member_names());
    r.check_unknown();
    return r;
}

// A number key read with its described default (or `fallback` where the default depends on other
// keys) and checked against its described range.
double number_key(const KeyReader &r, const KeyDescription &object, const std::string &key,
                  std::optional<double> fallback = std::nullopt) {
    const KeyDescription &d = object.member(key);
    double v = r.number(key, fallback ? *fallback : d.default_value.is_number() ? d.default_value.get<double>() : 0.0);
    if (r.has(key) && !d.range.contains(v)) fail_range(r, key, v, d.range.text(false).c_str());
    return v;
}

long long integer_key(const KeyReader &r, const KeyDescription &object, const std::string &key) {
    const KeyDescription &d = object.member(key);
    long long v = r.integer(key, d.default_value.is_number() ? d.default_value.get<long long>() : 0);
    if (r.has(key) && !d.range.contains(static_cast<double>(v)))
        fail_range(r, key, static_cast<double>(v), d.range.text(true).c_str());
    return v;
}

template <typename Enum>
Enum described_default(const KeyDescription &object, const std::string &key) {
    return enum_from_string<Enum>(object.member(key).default_value.get<std::string>(), "the spec description");
}

// An enum key with its described default, or `fallback` where the default depends on other keys.
template <typename Enum>
Enum enum_key(const KeyReader &r, const KeyDescription &object, const std::string &key,
              std::optional<Enum> fallback = std::nullopt) {
    return read_enum(r, key, fallback ? *fallback : described_default<Enum>(object, key));
}

// Names the preset for "contradicts" messages, saying when it is the default.
struct PresetContext {
    Preset preset;
    bool given;
    std::string describe() const {
        return fmt::format("algorithm.preset \"{}\"{}", to_string(preset), given ? "" : " (the default)");
    }
};

template <typename Enum>
void require_fixed(const KeyReader &r, const std::string &key, Enum value, Enum required,
                   const PresetContext &preset) {
    if (value == required) return;
    std::string hint;
    if (r.file_of(key) != r.document_file())  // the value came from a base: say how to override it
        hint = fmt::format("; to override the base, write \"{}\": null (or \"{}\") in {}'s {}", key, to_string(required),
                           r.document_file(), r.key_path());
    throw_input_error(r.location(key), "\"{}\" contradicts {}, which uses {} {}{}", to_string(value),
                      preset.describe(), key, to_string(required), hint);
}

AlgorithmSpec parse_algorithm(const KeyReader &top, PresetContext &preset) {
    const KeyDescription &d = described("algorithm");
    KeyReader r = described_object(top, d);
    preset = PresetContext{enum_key<Preset>(r, d, "preset"), r.has("preset")};
    const PresetNature &n = nature_of(preset.preset);
    AlgorithmSpec a = preset_defaults(preset.preset);

    a.interpolation = read_enum(r, "interpolation", n.interpolation);
    a.scan_conversion = read_enum(r, "scan_conversion", n.scan_conversion);
    require_fixed(r, "scan_conversion", a.scan_conversion, n.scan_conversion, preset);
    a.sampling = read_enum(r, "sampling", n.sampling);
    require_fixed(r, "sampling", a.sampling, n.sampling, preset);
    a.sampling_origin = read_enum(r, "sampling_origin", n.sampling_origin);

    a.step = number_key(r, d, "step", 0.0);  // 0 until resolve_with_volume
    a.cell_face_rule = read_enum(r, "cell_face_rule", default_cell_face_rule(a.interpolation));
    a.color_interpolation = enum_key<ColorInterpolation>(r, d, "color_interpolation");
    a.opacity_correction = enum_key<OpacityCorrection>(r, d, "opacity_correction");
    a.polygonalization = enum_key<Polygonalization>(r, d, "polygonalization");
    a.fill_rule = read_enum(r, "fill_rule", a.fill_rule);
    a.kernel_radius = number_key(r, d, "kernel_radius");
    a.kernel_sigma = number_key(r, d, "kernel_sigma");
    a.footprint = enum_key<Footprint>(r, d, "footprint");
    a.footprint_table_size = static_cast<int>(integer_key(r, d, "footprint_table_size"));
    a.preintegration_table_size = static_cast<int>(integer_key(r, d, "preintegration_table_size"));
    a.preintegration_arithmetic = enum_key<PreintegrationArithmetic>(r, d, "preintegration_arithmetic");
    a.splat_order = enum_key<SplatOrder>(r, d, "splat_order");
    a.intermediate_image = r.boolean("intermediate_image", d.member("intermediate_image").default_value.get<bool>());
    a.opacity_correction_table =
        r.boolean("opacity_correction_table", d.member("opacity_correction_table").default_value.get<bool>());
    a.accumulator = read_enum(r, "accumulator", n.accumulator);
    a.early_termination = r.optional_number("early_termination");
    if (a.early_termination && !d.member("early_termination").range.contains(*a.early_termination))
        fail_range(r, "early_termination", *a.early_termination,
                   (d.member("early_termination").range.text() + ", or null for off").c_str());
    a.tolerance = number_key(r, d, "tolerance");
    return a;
}

bool ends_with(const std::string &s, const std::string &suffix) {
    return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::string lowercase(std::string s) {
    for (char &c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

std::string join(const std::vector<std::string> &names) {
    std::string out;
    for (const std::string &n : names) out += (out.empty() ? "" : ", ") + n;
    return out;
}

bool contains(const std::vector<std::string> &names, const std::string &name) {
    return std::find(names.begin(), names.end(), name) != names.end();
}

// The grid of a generator when `size` is not given (as core/generators.h documents): 16^3 for
// constant and ramp, the paper's 4^3 for corners, Marschner and Lobb's 41^3, 64^3 like the paper's
// Hipip for molecule.
glm::ivec3 default_generator_size(const std::string &generator) {
    if (generator == "corners") return glm::ivec3(4);
    if (generator == "marschner_lobb") return glm::ivec3(41);
    if (generator == "molecule") return glm::ivec3(64);
    return glm::ivec3(16);
}

// The generators each generator-specific key applies to, and the keys of .raw files, from the
// description's applies_when.
struct GeneratorKey {
    std::string key;
    std::vector<std::string> generators;
};
std::vector<GeneratorKey> generator_keys(const KeyDescription &volume) {
    std::vector<GeneratorKey> keys;
    for (const KeyDescription &m : volume.members)
        for (const AppliesWhen &when : m.applies_when)
            if (when.sibling == "generator") keys.push_back(GeneratorKey{m.name, when.values});
    return keys;
}
std::vector<std::string> raw_keys(const KeyDescription &volume) {
    std::vector<std::string> keys;
    for (const KeyDescription &m : volume.members)
        if (contains(m.excluded_by, "generator")) keys.push_back(m.name);
    return keys;
}

void check_grid_size(const KeyReader &r, const std::string &key, const glm::ivec3 &size, int minimum) {
    for (int a = 0; a < 3; ++a)
        if (size[a] < minimum)
            throw_input_error(r.location(key), "[{}, {}, {}]: every size must be >= {}", size.x, size.y,
                              size.z, minimum);
    // 2^30 points is 4 GiB of float32 values: far beyond any grid this tool is for.
    if (static_cast<double>(size.x) * size.y * size.z > double(1 << 30))
        throw_input_error(r.location(key), "[{}, {}, {}] is more than 2^30 grid points", size.x, size.y,
                          size.z);
}

// A string key that must be one of the described values.
std::string choice_key(const KeyReader &r, const KeyDescription &object, const std::string &key) {
    const KeyDescription &d = object.member(key);
    std::string v = r.string(key, d.default_value.is_string() ? d.default_value.get<std::string>() : "");
    if (!contains(d.values, v)) throw_input_error(r.location(key), "\"{}\" is not one of {}", v, join(d.values));
    return v;
}

glm::dvec3 read_spacing(const KeyReader &r, const KeyDescription &volume) {
    const json &fallback = volume.member("spacing").default_value;
    glm::dvec3 s = r.vec3("spacing", glm::dvec3(fallback[0].get<double>(), fallback[1].get<double>(),
                                                fallback[2].get<double>()));
    if (!(s.x > 0.0 && s.y > 0.0 && s.z > 0.0))
        throw_input_error(r.location("spacing"), "[{}, {}, {}]: every spacing must be > 0", s.x, s.y, s.z);
    return s;
}

VolumeSpec parse_volume(const KeyReader &top, const PresetContext &preset,
                        const std::string &base_directory) {
    if (!top.has("volume")) top.fail_missing("volume");
    const KeyDescription &d = described("volume");
    KeyReader r = described_object(top, d);
    const std::vector<std::string> &generators = d.member("generator").values;
    const std::vector<GeneratorKey> kGeneratorKeys = generator_keys(d);
    const std::vector<std::string> kRawKeys = raw_keys(d);
    VolumeSpec v;
    std::optional<std::string> path = r.optional_string("path");
    std::optional<std::string> generator = r.optional_string("generator");
    if (path && generator)
        throw_input_error(r.location(),
                          "give either path or generator, not both (path \"{}\", generator \"{}\")", *path,
                          *generator);
    if (!path && !generator)
        throw_input_error(r.location(),
                          "needs path (a .nrrd, .nhdr, .nii, .nii.gz, .vti, .mha, .mhd or .raw file) or generator (one of {})",
                          join(generators));

    v.data_model = read_enum(r, "data_model", preset_data_model(preset.preset));
    require_fixed(r, "data_model", v.data_model, preset_data_model(preset.preset), preset);
    v.non_finite = enum_key<NonFinitePolicy>(r, d, "non_finite");

    if (path) {
        if (path->empty()) throw_input_error(r.location("path"), "empty file name");
        fs::path p(*path);
        if (p.is_relative()) p = fs::absolute(fs::path(base_directory.empty() ? "." : base_directory) / p);
        v.path = p.lexically_normal().string();
        std::string name = lowercase(p.filename().string());
        bool raw = ends_with(name, ".raw");
        bool known = raw;
        for (const char *extension : {".nrrd", ".nhdr", ".nii", ".nii.gz", ".vti", ".mha", ".mhd"})
            known = known || ends_with(name, extension);
        if (!known)
            throw_input_error(r.location("path"),
                              "\"{}\" has an unknown extension; expected .nrrd, .nhdr, .nii, .nii.gz, .vti, .mha, "
                              ".mhd or .raw",
                              *path);
        for (const GeneratorKey &g : kGeneratorKeys)
            if (r.has(g.key))
                throw_input_error(r.location(g.key), "applies only to generators, not to files");
        if (r.has("size"))
            throw_input_error(r.location("size"), "applies only to generators{}",
                              raw ? "; a .raw file takes dims" : "");
        if (raw) {
            if (!r.has("dims")) r.fail_missing("dims");
            if (!r.has("type")) r.fail_missing("type");
            v.raw_dims = r.ivec3("dims", v.raw_dims);
            check_grid_size(r, "dims", v.raw_dims, 1);
            v.raw_type = choice_key(r, d, "type");
            v.raw_spacing = read_spacing(r, d);
            v.raw_endian = choice_key(r, d, "endian");
            v.raw_header_bytes = integer_key(r, d, "header_bytes");
        } else {
            for (const std::string &key : kRawKeys)
                if (r.has(key)) throw_input_error(r.location(key), "applies only to .raw files");
            if (r.has("spacing"))
                throw_input_error(r.location("spacing"),
                                  "applies only to .raw files and generators; \"{}\" holds its own",
                                  p.filename().string());
        }
        return v;
    }

    v.generator = *generator;
    v.generator = choice_key(r, d, "generator");
    for (const std::string &key : kRawKeys)
        if (r.has(key))
            throw_input_error(r.location(key), "applies only to .raw files{}",
                              key == "dims" ? "; generators take size" : "");
    for (const GeneratorKey &g : kGeneratorKeys)
        if (r.has(g.key) &&
            std::find(g.generators.begin(), g.generators.end(), v.generator) == g.generators.end()) {
            std::string list;
            for (const std::string &name : g.generators) list += (list.empty() ? "" : ", ") + name;
            throw_input_error(r.location(g.key), "applies only to generator {}, not {}", list, v.generator);
        }

    v.size = r.ivec3("size", default_generator_size(v.generator));
    check_grid_size(r, "size", v.size, 2);
    v.spacing = read_spacing(r, d);
    v.value = number_key(r, d, "value");
    v.axis = static_cast<int>(integer_key(r, d, "axis"));
    v.f_m = number_key(r, d, "f_m");
    v.alpha = number_key(r, d, "alpha");
    std::vector<std::vector<long long>> corners = r.integer_rows("corners", 3);
    for (std::size_t i = 0; i < corners.size(); ++i) {
        glm::ivec3 c(corners[i][0], corners[i][1], corners[i][2]);
        if (glm::any(glm::lessThan(c, glm::ivec3(0))) || glm::any(glm::greaterThanEqual(c, v.size)))
            throw_input_error(fmt::format("{}[{}]", r.location("corners"), i),
                              "[{}, {}, {}] is not a grid point of size [{}, {}, {}]", c.x, c.y, c.z,
                              v.size.x, v.size.y, v.size.z);
        v.corners.push_back(c);
    }
    for (const std::vector<double> &row : r.number_rows("charges", 4))
        v.charges.push_back(VolumeSpec::Charge{glm::dvec3(row[0], row[1], row[2]), row[3]});
    v.clamp = number_key(r, d, "clamp");
    // The resolved spec names the grid points and charges the generator uses by default.
    if (v.generator == "corners" && !r.has("corners"))
        v.corners = {glm::ivec3(0), glm::ivec3(v.size.x - 1, v.size.y - 1, 0)};
    if (v.generator == "molecule" && !r.has("charges")) v.charges = default_molecule_charges(v.size);
    return v;
}

TransferFunction parse_transfer_function(const KeyReader &top) {
    const KeyDescription &d = described("transfer_function");
    KeyReader r = described_object(top, d);
    if (!r.has("points")) r.fail_missing("points");
    std::vector<std::vector<double>> rows = r.number_rows("points", 5);
    if (rows.empty())
        throw_input_error(r.location("points"), "needs at least 1 control point [scalar, r, g, b, opacity]");
    std::vector<ControlPoint> points;
    static const char *const channel[] = {"scalar", "r", "g", "b", "opacity"};
    for (std::size_t i = 0; i < rows.size(); ++i) {
        const std::vector<double> &row = rows[i];
        std::string where = fmt::format("{}[{}]", r.location("points"), i);
        for (int c = 1; c < 5; ++c)
            if (row[c] < 0.0 || row[c] > 1.0)
                throw_input_error(where, "{} = {} is outside [0, 1]", channel[c], format_number(row[c]));
        if (i > 0 && row[0] < rows[i - 1][0])
            throw_input_error(where,
                              "scalar {} is below the previous point's {}: points must be sorted by scalar",
                              format_number(row[0]), format_number(rows[i - 1][0]));
        // Two points at one scalar make a step; a third between them would never be used.
        if (i > 1 && row[0] == rows[i - 1][0] && row[0] == rows[i - 2][0])
            throw_input_error(where,
                              "a third point at scalar {}: at most two points (a step) may share a scalar",
                              format_number(row[0]));
        points.push_back(ControlPoint{row[0], glm::dvec3(row[1], row[2], row[3]), row[4]});
    }
    double unit = number_key(r, d, "opacity_unit_length");
    return TransferFunction(std::move(points), unit);
}

std::string format_vec(const glm::dvec3 &v) {
    return fmt::format("[{}, {}, {}]", format_number(v.x), format_number(v.y), format_number(v.z));
}

View parse_view(const KeyReader &top) {
    if (!top.has("view")) top.fail_missing("view");
    const KeyDescription &d = described("view");
    KeyReader r = described_object(top, d);
    View v;
    v.projection = enum_key<Projection>(r, d, "projection");
    if (!r.has("eye")) r.fail_missing("eye");
    if (!r.has("target")) r.fail_missing("target");
    v.eye = r.vec3("eye", v.eye);
    v.target = r.vec3("target", v.target);
    const json &up = d.member("up").default_value;
    v.up = r.vec3("up", glm::dvec3(up[0].get<double>(), up[1].get<double>(), up[2].get<double>()));
    v.width = static_cast<int>(integer_key(r, d, "width"));
    v.height = static_cast<int>(integer_key(r, d, "height"));
    v.extent = number_key(r, d, "extent", 0.0);  // 0 until resolve_with_volume
    v.fov_y_degrees = number_key(r, d, "fov_y");
    v.pixel_center = number_key(r, d, "pixel_center");

    glm::dvec3 view = v.target - v.eye;
    double distance = glm::length(view);
    if (!(distance > 0.0) || !std::isfinite(distance))
        throw_input_error(r.location("target"), "{} equals view.eye: no view direction",
                          format_vec(v.target));
    double up_length = glm::length(v.up);
    if (!(up_length > 0.0)) throw_input_error(r.location("up"), "{} has zero length", format_vec(v.up));
    // sin of the angle between up and the view direction; 1e-6 rad leaves a usable frame in double.
    if (glm::length(glm::cross(view / distance, v.up / up_length)) < 1e-6)
        throw_input_error(r.location("up"), "{} is parallel to the view direction (target - eye = {})",
                          format_vec(v.up), format_vec(view));
    v.finalize();
    return v;
}

BackendSpec parse_backend(const KeyReader &top) {
    const KeyDescription &d = described("backend");
    BackendSpec b;
    b.name = described_default<BackendName>(d, "name");
    b.context = described_default<GlContext>(d, "context");
    b.framebuffer = described_default<Framebuffer>(d, "framebuffer");
    b.gallium_driver = d.member("gallium_driver").default_value.get<std::string>();
    b.empty_space_skipping = d.member("empty_space_skipping").default_value.get<bool>();
    b.culling = d.member("culling").default_value.get<bool>();
    const json *value = top.find("backend");
    if (!value) return b;
    if (value->is_string()) {
        b.name = read_enum(top, "backend", b.name);
        return b;
    }
    if (!value->is_object())
        top.fail_type("backend",
                      "\"software\", \"gl\" or an object {name, context, framebuffer, gallium_driver, "
                      "empty_space_skipping, culling}");
    KeyReader r = described_object(top, d);
    if (!r.has("name")) r.fail_missing("name");
    b.name = enum_key<BackendName>(r, d, "name");
    b.context = enum_key<GlContext>(r, d, "context");
    b.framebuffer = enum_key<Framebuffer>(r, d, "framebuffer");
    b.gallium_driver = r.string("gallium_driver", b.gallium_driver);
    if (!contains(d.member("gallium_driver").values, b.gallium_driver))
        throw_input_error(r.location("gallium_driver"),
                          "\"{}\" is not one of llvmpipe, softpipe (or \"\" for Mesa's default)",
                          b.gallium_driver);
    b.empty_space_skipping = r.boolean("empty_space_skipping", b.empty_space_skipping);
    b.culling = r.boolean("culling", b.culling);
    return b;
}

MetricsSpec parse_metrics(const KeyReader &top) {
    const KeyDescription &d = described("metrics");
    const KeyDescription &threshold = d.member("threshold");
    KeyReader r = described_object(top, d);
    MetricsSpec m;
    for (std::size_t i = 0, n = r.array_size("threshold"); i < n; ++i) {
        KeyReader t = r.element("threshold", i, threshold.member_names());
        t.check_unknown();
        if (!t.has("condition")) t.fail_missing("condition");
        ThresholdSpec spec;
        spec.condition = Condition::parse(t.string("condition", ""), t.location("condition")).to_string();
        spec.on = enum_key<ThresholdOn>(t, threshold, "on");
        m.threshold.push_back(spec);
    }
    for (const std::vector<long long> &p : r.integer_rows("pixel_probe", 2)) {
        if (p[0] < 0 || p[1] < 0)
            throw_input_error(fmt::format("{}[{}]", r.location("pixel_probe"), m.pixel_probe.size()),
                              "[{}, {}] has a negative coordinate", p[0], p[1]);
        m.pixel_probe.emplace_back(p[0], p[1]);
    }
    for (const char *key : {"cell_probe", "data_probe"}) {
        std::vector<glm::ivec3> &probes = std::string(key) == "cell_probe" ? m.cell_probe : m.data_probe;
        for (const std::vector<long long> &c : r.integer_rows(key, 3)) {
            if (c[0] < 0 || c[1] < 0 || c[2] < 0)
                throw_input_error(fmt::format("{}[{}]", r.location(key), probes.size()),
                                  "[{}, {}, {}] has a negative index", c[0], c[1], c[2]);
            probes.emplace_back(c[0], c[1], c[2]);
        }
    }
    m.vertex_records = r.boolean("vertex_records", d.member("vertex_records").default_value.get<bool>());
    return m;
}

RenderSpec parse_keys(const SpecDocument &document, const std::string &base_directory) {
    KeyReader top(document.json, "", document.origins, spec_description().root.member_names());
    top.check_unknown();
    RenderSpec spec;
    spec.source_file = document.origins.default_file();
    PresetContext preset{Preset::raycast, false};
    spec.algorithm = parse_algorithm(top, preset);
    spec.volume = parse_volume(top, preset, base_directory);
    spec.transfer_function = parse_transfer_function(top);
    spec.view = parse_view(top);
    spec.backend = parse_backend(top);
    spec.metrics = parse_metrics(top);
    return spec;
}

// The value at a dotted key path ("view.projection"), or nullptr.
const json *at_path(const json &document, const std::string &dotted) {
    const json *at = &document;
    for (std::size_t start = 0;;) {
        std::size_t dot = dotted.find('.', start);
        std::string part = dotted.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
        if (!at->is_object() || !at->contains(part)) return nullptr;
        at = &(*at)[part];
        if (dot == std::string::npos) return at;
        start = dot + 1;
    }
}

// A key the document gives, away from its default, where the spec does not use it
// (KeyDescription::used_only_when), and the warning that says so.
struct IgnoredKey {
    std::string object, key, warning;
};

std::vector<IgnoredKey> ignored_keys(const SpecDocument &document, const RenderSpec &spec) {
    const json resolved = to_json(spec);  // what decides whether a key is used, at its resolved value
    std::vector<IgnoredKey> ignored;
    for (const KeyDescription &object : spec_description().root.members) {
        auto given = document.json.find(object.name);
        if (given == document.json.end() || !given->is_object()) continue;
        for (const KeyDescription &k : object.members) {
            auto value = given->find(k.name);
            if (k.used_only_when.empty() || value == given->end() || value->is_null() || *value == k.default_value)
                continue;
            for (const UsedOnlyWhen &when : k.used_only_when) {
                const json *decides = at_path(resolved, when.key);
                std::string held = decides && decides->is_string() ? decides->get<std::string>() : "";
                if (contains(when.values, held)) continue;
                std::string text = when.text;
                text.erase(std::remove(text.begin(), text.end(), '`'), text.end());
                const std::string path = object.name + "." + k.name;
                ignored.push_back(IgnoredKey{
                    object.name, k.name,
                    fmt::format("{}: {} ({}) does not apply with {} {} (it is used only with {}); it is ignored",
                                document.origins.file_of(path), path, describe_value(*value), when.key, held,
                                text)});
                break;
            }
        }
    }
    return ignored;
}

// Parses the document, warning of the keys it gives where they are not used. Those keys are read
// at their defaults, so the resolved spec names what the rendering uses and reads back without
// warnings.
RenderSpec parse_document(const SpecDocument &document, const std::string &base_directory) {
    RenderSpec spec = parse_keys(document, base_directory);
    std::vector<IgnoredKey> ignored = ignored_keys(document, spec);
    if (ignored.empty()) return spec;
    SpecDocument used = document;
    for (const IgnoredKey &i : ignored) used.json[i.object].erase(i.key);
    spec = parse_keys(used, base_directory);
    for (IgnoredKey &i : ignored) spec.warnings.push_back(std::move(i.warning));
    return spec;
}

}  // namespace

const std::vector<std::vector<std::string>> &spec_path_keys() { return kPathKeys; }

RenderSpec parse_spec_file(const std::string &path) {
    SpecDocument document = load_spec_document(path, kPathKeys);
    return parse_document(document, fs::path(path).parent_path().string());
}

RenderSpec parse_spec(const json &document, const std::string &where, const std::string &base_directory) {
    SpecDocument resolved = resolve_spec_document(document, where, base_directory, kPathKeys);
    return parse_document(resolved, base_directory);
}

// ---- resolution against the volume --------------------------------------------------------------

void resolve_with_volume(RenderSpec &spec, const Volume &volume) {
    const std::string where = spec.source_file.empty() ? "spec" : spec.source_file;
    check_capabilities(spec, volume);
    if (spec.view.extent == 0.0) {
        Box box = volume.box(spec.volume.data_model);
        spec.view.extent = glm::length(box.upper - box.lower);  // the bounding sphere's diameter
        if (!(spec.view.extent > 0.0))
            throw_input_error(where + ": view.extent",
                              "cannot default to the volume's size: its box is empty");
    }
    if (spec.algorithm.step == 0.0)
        spec.algorithm.step = 0.5 * std::min({volume.spacing.x, volume.spacing.y, volume.spacing.z});
    spec.view.finalize();

    const MetricsSpec &m = spec.metrics;
    for (std::size_t i = 0; i < m.pixel_probe.size(); ++i) {
        glm::ivec2 p = m.pixel_probe[i];
        if (p.x < 0 || p.y < 0 || p.x >= spec.view.width || p.y >= spec.view.height)
            throw_input_error(fmt::format("{}: metrics.pixel_probe[{}]", where, i),
                              "[{}, {}] is outside the image: x in 0..{}, y in 0..{}", p.x, p.y,
                              spec.view.width - 1, spec.view.height - 1);
    }
    bool voxels = spec.volume.data_model == DataModel::voxel;
    glm::ivec3 last = voxels ? volume.dims - 1 : volume.dims - 2;
    const char *what = voxels ? "voxels" : "cells";
    for (const char *key : {"cell_probe", "data_probe"}) {
        const std::vector<glm::ivec3> &probes =
            std::string(key) == "cell_probe" ? m.cell_probe : m.data_probe;
        for (std::size_t i = 0; i < probes.size(); ++i) {
            glm::ivec3 c = probes[i];
            if (glm::any(glm::lessThan(c, glm::ivec3(0))) || glm::any(glm::greaterThan(c, last)))
                throw_input_error(fmt::format("{}: metrics.{}[{}]", where, key, i),
                                  "[{}, {}, {}] is outside the grid's {}: i in 0..{}, j in 0..{}, k in 0..{}",
                                  c.x, c.y, c.z, what, last.x, last.y, last.z);
        }
    }
}

// ---- resolved JSON ------------------------------------------------------------------------------

namespace {

json array_of(const glm::dvec3 &v) { return json::array({v.x, v.y, v.z}); }
json array_of(const glm::ivec3 &v) { return json::array({v.x, v.y, v.z}); }
json zero_as_null(double v) { return v == 0.0 ? json(nullptr) : json(v); }

json volume_json(const VolumeSpec &v) {
    json j = json::object();
    if (!v.path.empty()) {
        j["path"] = v.path;
        if (ends_with(lowercase(v.path), ".raw")) {
            j["dims"] = array_of(v.raw_dims);
            j["type"] = v.raw_type;
            j["spacing"] = array_of(v.raw_spacing);
            j["endian"] = v.raw_endian;
            j["header_bytes"] = v.raw_header_bytes;
        }
    } else {
        j["generator"] = v.generator;
        j["size"] = array_of(v.size);
        j["spacing"] = array_of(v.spacing);
        const std::string &g = v.generator;
        if (g == "constant" || g == "ramp" || g == "corners") j["value"] = v.value;
        if (g == "ramp") j["axis"] = v.axis;
        if (g == "marschner_lobb") {
            j["f_m"] = v.f_m;
            j["alpha"] = v.alpha;
        }
        if (g == "corners") {
            j["corners"] = json::array();
            for (const glm::ivec3 &c : v.corners) j["corners"].push_back(array_of(c));
        }
        if (g == "molecule") {
            j["charges"] = json::array();
            for (const VolumeSpec::Charge &c : v.charges)
                j["charges"].push_back(json::array({c.position.x, c.position.y, c.position.z, c.charge}));
            j["clamp"] = v.clamp;
        }
    }
    j["data_model"] = to_string(v.data_model);
    j["non_finite"] = to_string(v.non_finite);
    return j;
}

json algorithm_json(const AlgorithmSpec &a) {
    return json{{"preset", to_string(a.preset)},
                {"interpolation", to_string(a.interpolation)},
                {"scan_conversion", to_string(a.scan_conversion)},
                {"sampling", to_string(a.sampling)},
                {"sampling_origin", to_string(a.sampling_origin)},
                {"step", zero_as_null(a.step)},
                {"cell_face_rule", to_string(a.cell_face_rule)},
                {"color_interpolation", to_string(a.color_interpolation)},
                {"opacity_correction", to_string(a.opacity_correction)},
                {"polygonalization", to_string(a.polygonalization)},
                {"fill_rule", to_string(a.fill_rule)},
                {"kernel_radius", a.kernel_radius},
                {"kernel_sigma", a.kernel_sigma},
                {"footprint", to_string(a.footprint)},
                {"footprint_table_size", a.footprint_table_size},
                {"preintegration_table_size", a.preintegration_table_size},
                {"preintegration_arithmetic", to_string(a.preintegration_arithmetic)},
                {"splat_order", to_string(a.splat_order)},
                {"intermediate_image", a.intermediate_image},
                {"opacity_correction_table", a.opacity_correction_table},
                {"accumulator", to_string(a.accumulator)},
                {"early_termination", a.early_termination ? json(*a.early_termination) : json(nullptr)},
                {"tolerance", a.tolerance}};
}

}  // namespace

json to_json(const RenderSpec &spec) {
    json j = json::object();
    j["volume"] = volume_json(spec.volume);

    json points = json::array();
    for (const ControlPoint &p : spec.transfer_function.points())
        points.push_back(json::array({p.scalar, p.rgb.r, p.rgb.g, p.rgb.b, p.opacity}));
    j["transfer_function"] = {{"points", points},
                              {"opacity_unit_length", spec.transfer_function.opacity_unit_length()}};

    const View &v = spec.view;
    j["view"] = {{"projection", to_string(v.projection)},
                 {"eye", array_of(v.eye)},
                 {"target", array_of(v.target)},
                 {"up", array_of(v.up)},
                 {"width", v.width},
                 {"height", v.height},
                 // A perspective view does not use extent: null, so the resolved spec reads back
                 // without a warning that it is ignored.
                 {"extent", v.projection == Projection::perspective ? json(nullptr) : zero_as_null(v.extent)},
                 {"fov_y", v.fov_y_degrees},
                 {"pixel_center", v.pixel_center}};

    j["algorithm"] = algorithm_json(spec.algorithm);

    const BackendSpec &b = spec.backend;
    j["backend"] = {{"name", to_string(b.name)},
                    {"context", to_string(b.context)},
                    {"framebuffer", to_string(b.framebuffer)},
                    {"gallium_driver", b.gallium_driver},
                    {"empty_space_skipping", b.empty_space_skipping},
                    {"culling", b.culling}};

    const MetricsSpec &m = spec.metrics;
    json metrics = json::object();
    metrics["threshold"] = json::array();
    for (const ThresholdSpec &t : m.threshold)
        metrics["threshold"].push_back({{"condition", t.condition}, {"on", to_string(t.on)}});
    metrics["pixel_probe"] = json::array();
    for (const glm::ivec2 &p : m.pixel_probe) metrics["pixel_probe"].push_back(json::array({p.x, p.y}));
    metrics["cell_probe"] = json::array();
    for (const glm::ivec3 &c : m.cell_probe) metrics["cell_probe"].push_back(array_of(c));
    metrics["data_probe"] = json::array();
    for (const glm::ivec3 &c : m.data_probe) metrics["data_probe"].push_back(array_of(c));
    metrics["vertex_records"] = m.vertex_records;
    j["metrics"] = metrics;
    return j;
}

}  // namespace dvr
