// The study file: one scene, a list of variants (a preset with fixed keys and a grid of values for
// any algorithm or backend key), the timing and the data-level metrics of a speed/accuracy study
// (dvrcompare study STUDY.json). JSON with `base` inheritance as specs have; every key checked, so a
// misspelt key or a value of the wrong type is one line naming the study file and the key.
// expand_study turns the variants into points: one fully parsed RenderSpec per grid combination.
#pragma once

#include "core/spec.h"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace dvr {

// One swept key of a variant and its values, in the order given.
struct StudyAxis {
    enum class Section { algorithm, backend, threads };
    std::string key;  // "step", "cell_face_rule", "context", "threads", ...
    Section section = Section::algorithm;
    std::vector<nlohmann::json> values;
};

struct StudyVariant {
    std::string name;            // shown in tables and plots ("raycast", "coherent_projection gl", ...)
    std::string where;           // "tradeoff.json: variants[2]", for messages
    nlohmann::json algorithm;    // the fixed algorithm keys, "preset" among them
    nlohmann::json backend;      // "software", "gl" or a backend object (null: the scene's)
    int threads = -1;            // -1: the study's
    std::vector<StudyAxis> grid;  // swept keys; the points are their Cartesian product
};

struct StudyReferenceSettings {
    double tolerance = 1e-6;     // the reference preset's bound on the absolute error per channel
    // Its own error is estimated by rendering it again at tolerance * check_factor.
    double check_factor = 0.1;
};

struct StudyFile {
    std::string source_file;     // the study file ("" when parsed from memory)
    std::string scene_where;     // where the scene came from (its spec file, or "<study>: scene")
    std::string scene_directory;
    nlohmann::json scene;        // the scene's spec document, `base` resolved, paths absolute
    std::vector<std::string> scene_warnings;  // the scene's keys that do not apply (RenderSpec::warnings)
    StudyReferenceSettings reference;
    int warmup = 1;              // untimed renders before the timed ones, per point
    int repetitions = 3;         // timed renders per point
    int threads = 0;             // 0: all cores
    nlohmann::json metrics;      // the data-level metrics to compare (spec `metrics` syntax, thresholds)
    bool error_alpha = true;     // "error_channels": "rgba" (true) or "rgb"
    std::vector<StudyVariant> variants;
    std::string peers_file;      // optional points file of other renderers (absolute)
};

// Reads a study file. Throws InputError naming the file and the key.
StudyFile parse_study_file(const std::string &path);
// The same from memory; relative paths resolve against base_directory, messages name `where`.
StudyFile parse_study(const nlohmann::json &document, const std::string &where, const std::string &base_directory);

// The shorthand `study SPEC --steps ...`: the spec is the scene, its algorithm (every key it sets but
// the step) the one variant, swept over `steps`. InputError naming --steps when the spec's preset has
// no step to vary.
StudyFile step_study(const std::string &spec_path, const std::vector<double> &steps, double tolerance,
                     int repetitions, int threads);

// One point of a study: a variant at one combination of its grid values.
struct StudyPoint {
    int variant = 0;
    std::string label;          // "raycast step=0.5"
    nlohmann::json settings;    // the grid values of this point: {"step": 0.5}
    RenderSpec spec;            // parsed, not yet resolved against the volume
    int threads = 0;
};

// Every point, variant by variant, grid in row-major order (the last axis fastest). InputError
// naming the variant and its key when a combination is not a valid spec.
std::vector<StudyPoint> expand_study(const StudyFile &study);

// The reference of a scene (a resolved spec document): the reference preset at `tolerance`, a
// float64 accumulator, the cell data model and the software backend, with `metrics` (null: none).
// Shared by the study and the tuner, so both measure against the same thing.
RenderSpec reference_spec(const nlohmann::json &scene, double tolerance, const nlohmann::json &metrics,
                          const std::string &where, const std::string &directory);

// The spec of the study's reference: the scene with the reference preset at `tolerance`, a float64
// accumulator, the cell data model, the software backend and the study's metrics.
RenderSpec study_reference_spec(const StudyFile &study, double tolerance);

}  // namespace dvr
