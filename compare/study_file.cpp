#include "compare/study_file.h"

#include "compare/study_description.h"

#include "core/error.h"
#include "core/spec_reader.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>

namespace dvr {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// The accepted keys come from the study file's description (compare/study_description.h).
// (Read on first use, not at static initialisation: the description reads other files' tables.)
std::vector<std::string> top_keys() { return study_description().root.member_names(); }
std::vector<std::string> variant_keys() { return study_description().root.member("variants").member_names(); }
// More grid points than any study needs (each is a timed render, repeated): the bound that keeps a
// mistyped grid from expanding for hours.
constexpr std::size_t kMaxStudyPoints = 10000;
const std::vector<std::string> kBackendKeys = {"backend", "context", "framebuffer", "gallium_driver",
                                                "empty_space_skipping", "culling"};

// The algorithm keys a variant may fix or sweep: every key of the resolved spec's `algorithm`
// object but the preset, which names the variant. Taken from to_json so the list cannot drift
// from the spec reader.
const std::vector<std::string> &algorithm_keys() {
    static const std::vector<std::string> keys = [] {
        std::vector<std::string> k;
        const json resolved = to_json(RenderSpec{});
        for (const auto &item : resolved["algorithm"].items())
            if (item.key() != "preset") k.push_back(item.key());
        return k;
    }();
    return keys;
}

std::vector<std::string> grid_keys() {
    std::vector<std::string> keys = algorithm_keys();
    keys.insert(keys.end(), kBackendKeys.begin(), kBackendKeys.end());
    keys.push_back("threads");
    return keys;
}

int read_count(const KeyReader &r, const std::string &key, int fallback, int minimum, int maximum) {
    long long v = r.integer(key, fallback);
    if (v < minimum || v > maximum)
        throw_input_error(r.location(key), "{} is not in {}..{}", v, minimum, maximum);
    return static_cast<int>(v);
}

StudyVariant parse_variant(const KeyReader &v) {
    StudyVariant variant;
    variant.where = v.location();
    v.check_unknown();
    if (!v.has("preset")) v.fail_missing("preset");
    std::string preset = v.string("preset", "");
    (void)enum_from_string<Preset>(preset, v.location("preset"));

    variant.algorithm = json::object();
    if (v.has("algorithm")) {
        KeyReader a = v.object("algorithm", algorithm_keys());
        a.check_unknown();
        variant.algorithm = *v.find("algorithm");
    }
    variant.algorithm["preset"] = preset;
    if (const json *backend = v.find("backend")) {
        if (!backend->is_string() && !backend->is_object())
            v.fail_type("backend", "\"software\", \"gl\" or a backend object {name, context, framebuffer, gallium_driver}");
        variant.backend = *backend;
    }
    if (v.has("threads")) variant.threads = static_cast<int>(v.integer("threads", 0));
    if (variant.threads < -1) throw_input_error(v.location("threads"), "{} is negative", variant.threads);

    if (v.has("grid")) {
        const json &grid = *v.find("grid");
        if (!grid.is_object()) v.fail_type("grid", "an object of key: [values]");
        KeyReader g = v.object("grid", grid_keys());
        g.check_unknown();
        for (const auto &item : grid.items()) {
            if (item.value().is_null()) continue;
            if (!item.value().is_array() || item.value().empty())
                g.fail_type(item.key(), "a non-empty array of values");
            StudyAxis axis;
            axis.key = item.key();
            if (axis.key == "threads")
                axis.section = StudyAxis::Section::threads;
            else if (std::find(kBackendKeys.begin(), kBackendKeys.end(), axis.key) != kBackendKeys.end())
                axis.section = StudyAxis::Section::backend;
            for (const json &value : item.value()) axis.values.push_back(value);
            if (axis.section == StudyAxis::Section::threads)
                for (std::size_t i = 0; i < axis.values.size(); ++i)
                    if (!axis.values[i].is_number_integer() || axis.values[i].get<long long>() < 0)
                        throw_input_error(fmt::format("{}[{}]", g.location(axis.key), i),
                                          "{} is not a thread count (an integer >= 0)",
                                          describe_value(axis.values[i]));
            variant.grid.push_back(std::move(axis));
        }
        // Each grid point is a parsed spec and a timed render: a grid of a few long axes would
        // otherwise expand for hours or overflow the count.
        std::size_t points = 1;
        std::string sizes;
        for (const StudyAxis &axis : variant.grid) {
            sizes += (sizes.empty() ? "" : " x ") + std::to_string(axis.values.size());
            if (__builtin_mul_overflow(points, axis.values.size(), &points)) points = SIZE_MAX;
        }
        if (points > kMaxStudyPoints)
            throw_input_error(v.location("grid"), "{} points ({}); a study has at most {}",
                              points == SIZE_MAX ? std::string("too many") : std::to_string(points), sizes,
                              kMaxStudyPoints);
    }
    std::string name = v.string("name", "");
    if (name.empty()) {
        name = preset;
        std::string backend_name;
        if (variant.backend.is_string()) backend_name = variant.backend.get<std::string>();
        if (variant.backend.is_object() && variant.backend.contains("name") && variant.backend["name"].is_string())
            backend_name = variant.backend["name"].get<std::string>();
        if (backend_name == "gl") name += " gl";
    }
    variant.name = name;
    return variant;
}

StudyFile parse_resolved(const SpecDocument &document, const std::string &directory) {
    KeyReader top(document.json, "", document.origins, top_keys());
    top.check_unknown();
    StudyFile study;
    study.source_file = document.origins.default_file();

    // The scene: a spec file (relative to the study file that names it) or an inline spec.
    const json *scene = top.find("scene");
    if (!scene) top.fail_missing("scene");
    if (scene->is_string()) {
        std::string path = scene->get<std::string>();
        if (!fs::is_regular_file(path))
            throw_input_error(top.location("scene"), "\"{}\" is not a spec file", path);
        SpecDocument resolved = load_spec_document(path, spec_path_keys());
        study.scene = resolved.json;
        study.scene_where = path;
        study.scene_directory = fs::path(path).parent_path().string();
    } else if (scene->is_object()) {
        std::string where = top.location("scene");
        SpecDocument resolved = resolve_spec_document(*scene, where, directory, spec_path_keys());
        study.scene = resolved.json;
        study.scene_where = where;
        study.scene_directory = directory;
    } else {
        top.fail_type("scene", "a spec file name or a spec object");
    }
    // The scene must be a valid spec on its own (its messages name its file).
    study.scene_warnings = parse_spec(study.scene, study.scene_where, study.scene_directory).warnings;

    KeyReader ref = top.object("reference", study_description().root.member("reference").member_names());
    ref.check_unknown();
    study.reference.tolerance = ref.number("tolerance", study.reference.tolerance);
    if (!(study.reference.tolerance > 0.0) || !(study.reference.tolerance < 1.0))
        throw_input_error(ref.location("tolerance"), "{} is not in (0, 1)", study.reference.tolerance);
    study.reference.check_factor = ref.number("check_factor", study.reference.check_factor);
    if (!(study.reference.check_factor > 0.0) || !(study.reference.check_factor < 1.0))
        throw_input_error(ref.location("check_factor"), "{} is not in (0, 1): the check renders the reference at a "
                          "smaller tolerance", study.reference.check_factor);

    study.warmup = read_count(top, "warmup", study.warmup, 0, 100);
    study.repetitions = read_count(top, "repetitions", study.repetitions, 1, 1000);
    study.threads = read_count(top, "threads", study.threads, 0, 4096);

    const std::string channels = top.string("error_channels", "rgba");
    if (channels != "rgba" && channels != "rgb")
        throw_input_error(top.location("error_channels"), "\"{}\" is not one of rgba, rgb", channels);
    study.error_alpha = channels == "rgba";

    study.metrics = json::object();
    if (const json *metrics = top.find("metrics")) {
        KeyReader m = top.object("metrics", {"threshold"});
        m.check_unknown();
        study.metrics = *metrics;
    }

    std::size_t count = top.array_size("variants");
    if (count == 0)
        throw_input_error(top.location("variants"), "expected a non-empty list of variants (each a preset with a grid)");
    for (std::size_t i = 0; i < count; ++i) study.variants.push_back(parse_variant(top.element("variants", i, variant_keys())));

    if (const json *peers = top.find("peers")) {
        if (!peers->is_string()) top.fail_type("peers", "a points file name (JSON)");
        study.peers_file = peers->get<std::string>();
        if (!fs::is_regular_file(study.peers_file))
            throw_input_error(top.location("peers"), "\"{}\" is not a file", study.peers_file);
    }
    return study;
}

const std::vector<std::vector<std::string>> kStudyPathKeys = {{"scene"}, {"peers"}};

}  // namespace

StudyFile parse_study_file(const std::string &path) {
    SpecDocument document = load_spec_document(path, kStudyPathKeys);
    StudyFile study = parse_resolved(document, fs::path(path).parent_path().string());
    study.source_file = path;
    // Every point must parse before anything is rendered.
    (void)expand_study(study);
    return study;
}

StudyFile parse_study(const json &document, const std::string &where, const std::string &base_directory) {
    SpecDocument resolved = resolve_spec_document(document, where, base_directory, kStudyPathKeys);
    StudyFile study = parse_resolved(resolved, base_directory);
    (void)expand_study(study);
    return study;
}

std::vector<StudyPoint> expand_study(const StudyFile &study) {
    std::size_t total = 0;
    for (const StudyVariant &variant : study.variants) {
        std::size_t combinations = 1;
        for (const StudyAxis &axis : variant.grid)
            if (__builtin_mul_overflow(combinations, axis.values.size(), &combinations)) combinations = SIZE_MAX;
        total = combinations > SIZE_MAX - total ? SIZE_MAX : total + combinations;
    }
    if (total > kMaxStudyPoints)
        throw_input_error(study.source_file.empty() ? std::string("study") : study.source_file + ": variants",
                          "{} points in all; a study has at most {}",
                          total == SIZE_MAX ? std::string("too many") : std::to_string(total), kMaxStudyPoints);
    std::vector<StudyPoint> points;
    for (std::size_t vi = 0; vi < study.variants.size(); ++vi) {
        const StudyVariant &variant = study.variants[vi];
        std::size_t combinations = 1;
        for (const StudyAxis &axis : variant.grid) combinations *= axis.values.size();
        for (std::size_t c = 0; c < combinations; ++c) {
            json document = study.scene;
            document["algorithm"] = variant.algorithm;
            if (!variant.backend.is_null()) document["backend"] = variant.backend;
            document.erase("metrics");
            // The preset fixes the data model (Table 1): the scene's would contradict splatting's.
            if (document.contains("volume") && document["volume"].is_object()) document["volume"].erase("data_model");
            StudyPoint point;
            point.variant = static_cast<int>(vi);
            point.threads = variant.threads >= 0 ? variant.threads : study.threads;
            point.settings = json::object();
            std::string label = variant.name;
            // Row-major: the last axis varies fastest.
            std::size_t rest = c;
            std::vector<std::size_t> index(variant.grid.size());
            for (std::size_t a = variant.grid.size(); a-- > 0;) {
                index[a] = rest % variant.grid[a].values.size();
                rest /= variant.grid[a].values.size();
            }
            for (std::size_t a = 0; a < variant.grid.size(); ++a) {
                const StudyAxis &axis = variant.grid[a];
                const json &value = axis.values[index[a]];
                point.settings[axis.key] = value;
                label += fmt::format(" {}={}", axis.key, value.is_string() ? value.get<std::string>() : value.dump());
                switch (axis.section) {
                    case StudyAxis::Section::algorithm:
                        document["algorithm"][axis.key] = value;
                        break;
                    case StudyAxis::Section::backend: {
                        json backend = document.contains("backend") ? document["backend"] : json("software");
                        if (backend.is_string()) backend = json{{"name", backend}};
                        backend[axis.key == "backend" ? "name" : axis.key] = value;
                        document["backend"] = backend;
                        break;
                    }
                    case StudyAxis::Section::threads:
                        point.threads = value.get<int>();
                        break;
                }
            }
            point.label = label;
            std::string where = fmt::format("{}{}", variant.where, point.settings.empty() ? "" : " (" + label + ")");
            point.spec = parse_spec(document, where, study.scene_directory);
            // The data-level metrics are collected by the software base only.
            if (point.spec.backend.name != BackendName::gl && !study.metrics.empty()) {
                json with_metrics = document;
                with_metrics["metrics"] = study.metrics;
                point.spec = parse_spec(with_metrics, where, study.scene_directory);
            }
            point.spec.source_file = where;
            points.push_back(std::move(point));
        }
    }
    return points;
}

StudyFile step_study(const std::string &spec_path, const std::vector<double> &steps, double tolerance,
                     int repetitions, int threads) {
    if (steps.empty()) throw_input_error("--steps", "expected at least one step");
    for (double s : steps)
        if (!(s > 0.0) || !std::isfinite(s)) throw_input_error("--steps", "{} is not a positive step (world units)", s);
    SpecDocument scene = load_spec_document(spec_path, spec_path_keys());
    const RenderSpec spec = parse_spec(scene.json, spec_path, fs::path(spec_path).parent_path().string());
    switch (spec.algorithm.preset) {
        case Preset::raycast:
        case Preset::volume_texture:
            break;
        default:
            throw_input_error("--steps", "{}: preset {} has no step to vary (it does not sample at a step); sweep "
                              "its other keys with a study file", spec_path, to_string(spec.algorithm.preset));
    }
    json algorithm = scene.json.value("algorithm", json::object());
    json variant = {{"preset", to_string(spec.algorithm.preset)}, {"grid", {{"step", steps}}}};
    algorithm.erase("preset");
    algorithm.erase("step");
    if (!algorithm.empty()) variant["algorithm"] = algorithm;
    json document = {{"scene", fs::absolute(spec_path).string()},
                     {"reference", {{"tolerance", tolerance}}},
                     {"repetitions", repetitions},
                     {"threads", threads},
                     {"variants", json::array({variant})}};
    StudyFile study = parse_study(document, fmt::format("{} --steps", spec_path), fs::current_path().string());
    study.source_file = spec_path;
    return study;
}

RenderSpec reference_spec(const json &scene, double tolerance, const json &metrics, const std::string &where,
                          const std::string &directory) {
    json document = scene;
    document["algorithm"] = {{"preset", "reference"}, {"tolerance", tolerance}, {"accumulator", "float64"}};
    document["backend"] = "software";
    document["volume"]["data_model"] = "cell";
    if (metrics.is_null())
        document.erase("metrics");
    else
        document["metrics"] = metrics;
    return parse_spec(document, where + " (reference)", directory);
}

RenderSpec study_reference_spec(const StudyFile &study, double tolerance) {
    return reference_spec(study.scene, tolerance, study.metrics, study.scene_where, study.scene_directory);
}

}  // namespace dvr
