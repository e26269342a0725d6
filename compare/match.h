// Which algorithm made this image: the scene of a spec rendered with the Table 1 simulations and the
// axes that distinguish them, each ranked by its distance to an image another renderer made. The
// search is staged: every preset (raycast and raycast_cellface with data and with colour
// interpolation), then, from the nearest variant of each preset, every axis alone (interpolation,
// associated or separate colours, step, sampling origin, opacity correction, cell-face rule,
// polygonalization, pixel centre), and the changes that brought it nearer combined, each kept only
// when it helps again. The nearest candidate's
// data-level metrics (threshold layers) are compared with the runner-up's, so the answer comes in
// the paper's vocabulary: what the foreign renderer does, and where it would differ.
#pragma once

#include <glm/glm.hpp>
#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

#include "compare/render_job.h"
#include "compare/report.h"
#include "core/image.h"
#include "core/spec.h"
#include "core/volume.h"

namespace dvr {

struct MatchOptions {
    // The colour the image was composited over (compare/foreign_image.h): every candidate is
    // composited over it before the distance, and alpha is left out of it.
    std::optional<glm::dvec3> background;
    int presets_refined = 6;  // how many of the nearest presets the axis search starts from (6: all)
    // The threshold condition of the data-level comparison when the spec asks for none.
    std::string threshold = "a >= 0.5";
    int threads = 0;
};

struct MatchCandidate {
    std::string label;            // the preset and every axis that differs from its defaults
    std::string stage;            // "preset" or "axis <name>"
    RenderSpec spec;              // the candidate, resolved
    double rmse = 0.0;            // sqrt of the mean squared difference over the channels compared
    glm::dvec4 rmse_channels{0};  // per channel (alpha 0 when not compared)
    double max_abs_difference = 0.0;
    double seconds = 0.0;
    nlohmann::json to_json() const;
};

struct MatchResult {
    std::vector<MatchCandidate> candidates;  // nearest first
    bool alpha_compared = true;
    // The nearest against the runner-up of another preset (or, when every candidate shares one
    // preset, the runner-up): image metrics and threshold-layer differences, report.json's form.
    nlohmann::json nearest_against_runner_up = nullptr;
    RenderResult nearest;  // the nearest candidate's rendering, with its threshold layers
    nlohmann::json to_json() const;
};

// Renders candidates of `spec`'s scene (its volume, transfer function and view; its algorithm gives
// the step the search starts from) on the software base. InputError when the image and the view
// differ in size.
MatchResult match_image(const RenderSpec &spec, const Volume &volume, const Image &image,
                        const MatchOptions &options = {});

// The ranking as an HTML section (a table of every candidate, ties marked), for the match page.
std::string match_ranking_html(const MatchResult &result);

// A candidate's label: "coherent_projection, polygonalization tri_diag_02, pixel_center 0".
std::string candidate_label(const RenderSpec &candidate, double base_step);

}  // namespace dvr
