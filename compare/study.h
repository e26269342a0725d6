// A speed/accuracy study (Meißner et al.'s practical evaluation, on any scene): every point of a study
// file rendered with a warm-up and timed repetitions, scored against the reference preset (whose own
// error is estimated by rendering it again at a smaller tolerance), with the data-level differences
// the study asks for, the Pareto front of error against time, and per-variant convergence orders
// fitted beside the order the theory expects for the scene. Peers (images other renderers made, with
// their times) are scored against the same reference and join the front.
#pragma once

#include "compare/convergence_order.h"
#include "compare/image_metrics.h"
#include "compare/study_file.h"
#include "core/frame.h"

#include <nlohmann/json.hpp>

#include <functional>
#include <string>
#include <vector>

namespace dvr {

// The error the study ranks points by: RMSE over the premultiplied r, g, b, a on the 0-1 scale (the
// square root of the mean of the four channels' MSE), or over r, g, b alone when the study file says
// "error_channels": "rgb" (the colour over black, what another renderer's 8-bit framebuffer holds);
// a peer image without a meaningful alpha is always compared on r, g, b.
inline constexpr const char *kStudyErrorName = "rmse_rgba";
inline const char *study_error_name(bool alpha) { return alpha ? "rmse_rgba" : "rmse_rgb"; }

struct TimingSummary {
    double median = 0.0, minimum = 0.0, maximum = 0.0;
    std::vector<double> samples;  // seconds of each timed render
    nlohmann::json to_json() const;
};
TimingSummary summarize_times(std::vector<double> samples);

// The figures of one image against the reference.
struct ErrorSummary {
    double rmse = 0.0;      // study_error_name(channels == "rgba")
    double rmse_255 = 0.0;  // rmse * 255
    double max_abs = 0.0;   // largest |difference| of any channel
    double psnr_db = 0.0;   // of the rmse, peak 1 (+inf when identical: null in JSON)
    double ssim = 1.0;      // mean SSIM of the channels compared
    std::string channels = "rgba";
    ImageMetrics metrics;   // every per-channel figure
    nlohmann::json to_json() const;
};
ErrorSummary summarize_error(const Image &image, const Image &reference, bool use_alpha = true);

// A data-level metric layer of a point against the reference's.
struct LayerErrorSummary {
    std::string name;
    double mean_abs_difference = 0.0;  // over pixels where both are defined (NaN when none)
    double max_abs_difference = 0.0;
    std::int64_t count_both = 0;
    std::int64_t only_point = 0;      // the threshold reached by the point only
    std::int64_t only_reference = 0;  // by the reference only
    nlohmann::json to_json() const;
};

struct StudyPointResult {
    int variant = 0;
    std::string label;
    nlohmann::json settings;
    nlohmann::json resolved;  // the point's resolved spec
    std::string backend;      // "software" or "gl"
    int threads = 0;          // threads used (software), 1 for gl
    TimingSummary render;
    double context_seconds = -1.0;  // gl: creating the context, apart from the render (< 0: none)
    nlohmann::json backend_info;    // gl: renderer string (the driver), version
    RenderStats stats;              // of the last timed render
    ErrorSummary error;
    std::vector<LayerErrorSummary> layers;
    bool pareto = false;
    Image image;  // the last render (for thumbnails)
};

struct StudyPeerResult {
    std::string name;
    std::string image_path;
    TimingSummary render;
    nlohmann::json info;  // the points file's entry as given
    ErrorSummary error;
    bool pareto = false;
    Image image;
};

struct StudyVariantResult {
    std::string name;
    Preset preset = Preset::raycast;
    std::vector<std::string> swept;  // grid keys
    bool sweeps_step = false;
    OrderFit fit;               // error against step (when the variant sweeps the step alone)
    ExpectedOrder expected;
    std::string finding;        // "" or what differs from the expectation
};

struct StudyReferenceResult {
    double tolerance = 0.0;
    double check_tolerance = 0.0;
    double seconds = 0.0;
    double check_seconds = 0.0;
    ErrorSummary estimated_error;  // the reference against the check rendering
    bool converged = true;         // its estimated error well below every point's error
    std::string note;
    Image image;
};

struct StudyResult {
    std::string study_file;
    bool error_alpha = true;        // the error is over r, g, b, a (else r, g, b)
    std::string scene;
    nlohmann::json scene_resolved;  // the reference's resolved spec minus the algorithm
    double load_seconds = 0.0;      // reading the volume, once
    bool boundary_transparent = false;
    StudyReferenceResult reference;
    std::vector<StudyPointResult> points;
    std::vector<StudyPeerResult> peers;
    std::vector<StudyVariantResult> variants;
    std::vector<std::string> warnings;
    nlohmann::json to_json() const;  // everything (study.json); times are the only non-deterministic figures
};

struct StudyRunOptions {
    // Called before each rendering with what is rendered, how many points are done and the total.
    std::function<void(const std::string &what, int done, int total)> progress;
};

// Runs the study. InputError naming the study file and key for a variant that cannot be rendered or
// whose swept key does not change the rendering.
StudyResult run_study(const StudyFile &study, const StudyRunOptions &options = {});

// The front over points and peers together (flags set in place).
void mark_pareto_front(StudyResult &result);

}  // namespace dvr
