// The cheapest setting within an error bound ("model only what a scene requires"): for each preset
// asked for, the knobs that trade its speed for accuracy are searched against the reference, and the
// fastest candidate whose error stays within the bound wins; it is rendered again from its written
// spec to verify. The knobs: the step (raycast, volume_texture) on a log grid of ratio
// 2^(1/4), by expansion and bisection guided by the measured order, for raycast from the entry
// point also under the midpoint rule; the cell-face rule, with the pre-integration table in double
// and in float under data interpolation (raycast_cellface); the footprint and its table size
// (splatting); the polygonalization (coherent_projection). Errors are those of the study (compare/study.h): rmse_rgba and max |diff|.
#pragma once

#include "compare/study.h"

#include <nlohmann/json.hpp>

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace dvr {

struct TuneRequest {
    std::string spec_path;
    std::optional<double> max_rmse;      // on rmse_rgba, 0-1 scale
    std::optional<double> max_abs;       // on the largest |difference| of any channel
    std::vector<std::string> algorithms;  // presets; empty: the spec's
    double tolerance = 1e-6;             // the reference's bound
    int repetitions = 3;                 // timed renders per candidate (after one warm-up)
    int threads = 0;
};

// InputError naming the option for a bound that is not in (0, 1), an unknown or untunable preset,
// or a spec that cannot be read.
void check_tune_request(const TuneRequest &request);

struct TuneCandidate {
    std::string preset;
    nlohmann::json settings;  // the knob values, e.g. {"step": 0.354}
    std::string label;
    double seconds = 0.0;     // median render time
    TimingSummary render;
    ErrorSummary error;
    bool meets = false;
    nlohmann::json resolved;  // the candidate's resolved spec
    int grid_index = 0;       // step searches: k of step = step0 * 2^(k/4)
};

struct TuneResult {
    std::string bound_text;   // "rmse_rgba <= 0.001"
    double reference_seconds = 0.0;
    std::vector<TuneCandidate> candidates;  // in the order they were rendered
    bool found = false;
    TuneCandidate winner;
    ErrorSummary verified_error;  // of the winner rendered again from its written spec
    bool verified_meets = false;
    nlohmann::json to_json() const;
};

struct TuneRunOptions {
    std::function<void(const std::string &what)> progress;
};

TuneResult run_tune(const TuneRequest &request, const TuneRunOptions &options = {});

// spec.json (the winner's resolved spec: render it and the bound holds) and tune.json (every
// candidate), whole or not at all; with no winner, tune.json alone.
void write_tune_directory(const std::string &dir, const TuneResult &result);

}  // namespace dvr
