#include "compare/match.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>

#include "compare/batched_sum.h"
#include "compare/render_job.h"
#include "compare/svg_text.h"
#include "core/error.h"
#include "io/foreign_image.h"

namespace dvr {

namespace {

// RMSE per channel and over the compared channels; sums in double, batched (compare/batched_sum.h).
void measure(const Image &candidate, const Image &target, bool alpha, MatchCandidate &out) {
    BatchedSum sums[4];
    double largest = 0.0;
    for (std::size_t n = 0; n < target.pixels.size(); ++n) {
        for (int c = 0; c < 4; ++c) {
            const double d = static_cast<double>(candidate.pixels[n][c]) - static_cast<double>(target.pixels[n][c]);
            sums[c].add(d * d);
            if (c < 3 || alpha) largest = std::max(largest, std::fabs(d));
        }
    }
    const double count = static_cast<double>(target.pixels.size());
    double total = 0.0;
    const int channels = alpha ? 4 : 3;
    for (int c = 0; c < 4; ++c) {
        const double mse = count > 0 ? sums[c].total() / count : 0.0;
        out.rmse_channels[c] = c < channels ? std::sqrt(mse) : 0.0;
        if (c < channels) total += mse;
    }
    out.rmse = std::sqrt(total / channels);
    out.max_abs_difference = largest;
}

std::string step_text(double step, double base_step) {
    const double ratio = step / base_step;
    return fmt::format("step {:g}{}", step, std::fabs(ratio - 1.0) < 1e-12 ? "" : fmt::format(" ({:g} x)", ratio));
}

bool uses_step(Sampling s) { return s == Sampling::regular || s == Sampling::slices; }

}  // namespace

std::string candidate_label(const RenderSpec &c, double base_step) {
    const AlgorithmSpec &a = c.algorithm;
    const AlgorithmSpec d = preset_defaults(a.preset);
    std::string label = to_string(a.preset);
    auto add = [&](const std::string &text) { label += ", " + text; };
    if (a.interpolation != d.interpolation) add(fmt::format("{} interpolation", to_string(a.interpolation)));
    if (a.interpolation == Interpolation::color && a.color_interpolation != d.color_interpolation)
        add(fmt::format("{} colours", to_string(a.color_interpolation)));
    if (uses_step(a.sampling) && std::fabs(a.step / base_step - 1.0) > 1e-12) add(step_text(a.step, base_step));
    if (uses_step(a.sampling) && a.sampling_origin != d.sampling_origin)
        add(fmt::format("sampling_origin {}", to_string(a.sampling_origin)));
    if (a.opacity_correction != d.opacity_correction)
        add(fmt::format("opacity_correction {}", to_string(a.opacity_correction)));
    if (a.sampling == Sampling::cell_face && a.cell_face_rule != d.cell_face_rule &&
        !(a.interpolation != d.interpolation && a.cell_face_rule == (a.interpolation == Interpolation::data
                                                                          ? CellFaceRule::average_data
                                                                          : CellFaceRule::average_color)))
        add(fmt::format("cell_face_rule {}", to_string(a.cell_face_rule)));
    if (a.scan_conversion == ScanConversion::polygon && a.polygonalization != d.polygonalization)
        add(fmt::format("polygonalization {}", to_string(a.polygonalization)));
    if (c.view.pixel_center != 0.5) add(fmt::format("pixel_center {:g}", c.view.pixel_center));
    return label;
}

nlohmann::json MatchCandidate::to_json() const {
    const nlohmann::json resolved = dvr::to_json(spec);
    return {{"label", label},
            {"stage", stage},
            {"rmse", rmse},
            {"rmse_channels", {rmse_channels.x, rmse_channels.y, rmse_channels.z, rmse_channels.w}},
            {"max_abs_difference", max_abs_difference},
            {"seconds", seconds},
            {"algorithm", resolved.at("algorithm")},
            {"pixel_center", spec.view.pixel_center}};
}

nlohmann::json MatchResult::to_json() const {
    nlohmann::json ranked = nlohmann::json::array();
    for (std::size_t n = 0; n < candidates.size(); ++n) {
        nlohmann::json c = candidates[n].to_json();
        c["rank"] = n + 1;
        ranked.push_back(std::move(c));
    }
    return {{"distance", alpha_compared ? "RMSE over r, g, b, a (premultiplied)"
                                        : "RMSE over r, g, b (both composited over the background)"},
            {"candidates", ranked},
            {"nearest", candidates.empty() ? nlohmann::json() : nlohmann::json(candidates.front().label)},
            {"nearest_resolved_spec", nearest.resolved},
            {"nearest_against_runner_up", nearest_against_runner_up}};
}

std::string match_ranking_html(const MatchResult &result) {
    std::string h = fmt::format(
        "<h2>Candidates</h2>\n<p>Every candidate rendered, nearest first; distance: {}. Equal distances are "
        "ties: those candidates render the same image of this scene.</p>\n<table>\n<tr><th>rank</th><th>RMSE</th>"
        "<th>max |A&minus;B|</th><th>candidate</th><th>found in</th></tr>\n",
        result.alpha_compared ? "RMSE over r, g, b, a (premultiplied)"
                              : "RMSE over r, g, b (both composited over the background)");
    for (std::size_t n = 0; n < result.candidates.size(); ++n) {
        const MatchCandidate &c = result.candidates[n];
        const bool tie = n > 0 && c.rmse == result.candidates[n - 1].rmse;
        h += fmt::format("<tr><td>{}{}</td><td>{:.4e}</td><td>{:.4e}</td><td style=\"text-align:left\">{}</td>"
                         "<td style=\"text-align:left\">{}</td></tr>\n",
                         n + 1, tie ? " (tie)" : "", c.rmse, c.max_abs_difference, xml_escape(c.label),
                         xml_escape(c.stage));
    }
    h += "</table>\n";
    return h;
}

MatchResult match_image(const RenderSpec &spec, const Volume &volume, const Image &image, const MatchOptions &options) {
    const std::string where = spec.source_file.empty() ? "spec" : spec.source_file;
    if (image.width != spec.view.width || image.height != spec.view.height)
        throw_input_error(where + ": view",
                          "the image is {} x {} but the view renders {} x {}; give the spec the image's size",
                          image.width, image.height, spec.view.width, spec.view.height);
    MatchResult result;
    result.alpha_compared = !options.background.has_value();
    const Image target = image;

    // The scene alone: candidates carry no metrics (they cost nothing then) and the software backend.
    RenderSpec scene = spec;
    scene.metrics = MetricsSpec{};
    scene.backend = BackendSpec{};
    {
        RenderSpec probe = scene;
        resolve_with_volume(probe, volume);
        scene.algorithm.step = probe.algorithm.step;  // the search's base step: the spec's, else its default
        scene.view = probe.view;
    }
    const double base_step = scene.algorithm.step;

    std::vector<MatchCandidate> &all = result.candidates;
    auto evaluate = [&](RenderSpec candidate, const std::string &stage) -> const MatchCandidate & {
        const std::string label = candidate_label(candidate, base_step);
        for (const MatchCandidate &c : all)
            if (c.label == label) return c;  // reached again from another starting point
        MatchCandidate c;
        c.label = label;
        c.stage = stage;
        const auto start = std::chrono::steady_clock::now();
        RenderResult r = render_spec(candidate, volume, options.threads);
        c.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        const Image shown = options.background ? composite_over(r.frame.image, *options.background) : r.frame.image;
        measure(shown, target, result.alpha_compared, c);
        c.spec = std::move(r.spec);
        all.push_back(std::move(c));
        return all.back();
    };
    auto with_preset = [&](Preset preset) {
        RenderSpec c = scene;
        c.algorithm = preset_defaults(preset);
        c.algorithm.step = base_step;
        c.volume.data_model = preset_data_model(preset);
        return c;
    };

    // Stage 1: the presets of Table 1 (the reference is ground truth, not a renderer to match).
    std::vector<std::pair<double, RenderSpec>> presets;
    for (Preset p : {Preset::raycast, Preset::raycast_cellface, Preset::volume_texture, Preset::shear_warp,
                     Preset::coherent_projection, Preset::splatting}) {
        RenderSpec c = with_preset(p);
        presets.emplace_back(evaluate(c, "preset").rmse, c);
        if (p == Preset::raycast || p == Preset::raycast_cellface) {
            c.algorithm.interpolation = Interpolation::color;
            c.algorithm.cell_face_rule = CellFaceRule::average_color;
            presets.emplace_back(evaluate(c, "preset").rmse, c);
        }
    }
    std::stable_sort(presets.begin(), presets.end(),
                     [](const auto &x, const auto &y) { return x.first < y.first; });

    // Stage 2: from the nearest variant of each of the nearest presets, one axis at a time, keeping
    // what brings it nearer. (A preset's defaults can be far from the image while one of its axes
    // makes it exact, so by default every preset is refined.)
    std::vector<std::pair<double, RenderSpec>> starts;
    for (const auto &candidate : presets) {
        bool seen = false;
        for (const auto &s : starts) seen = seen || s.second.algorithm.preset == candidate.second.algorithm.preset;
        if (!seen) starts.push_back(candidate);
    }
    const int refined = std::min<int>(options.presets_refined, static_cast<int>(starts.size()));
    using Change = std::pair<std::string, std::function<void(RenderSpec &)>>;  // (axis, set its value)
    for (int n = 0; n < refined; ++n) {
        const RenderSpec start = starts[static_cast<std::size_t>(n)].second;
        const double start_rmse = starts[static_cast<std::size_t>(n)].first;
        const AlgorithmSpec &a = start.algorithm;
        std::vector<Change> changes;
        {
            const Interpolation other = a.interpolation == Interpolation::data ? Interpolation::color : Interpolation::data;
            changes.push_back({"interpolation", [other](RenderSpec &c) {
                                   c.algorithm.interpolation = other;
                                   c.algorithm.cell_face_rule = other == Interpolation::data ? CellFaceRule::average_data
                                                                                             : CellFaceRule::average_color;
                               }});
        }
        if (a.interpolation == Interpolation::color)
            changes.push_back({"color_interpolation",
                               [](RenderSpec &c) { c.algorithm.color_interpolation = ColorInterpolation::separate; }});
        if (uses_step(a.sampling)) {
            for (double factor : {0.5, 2.0})
                changes.push_back({"step", [factor, base_step](RenderSpec &c) { c.algorithm.step = factor * base_step; }});
            // The other origins: the midpoint rule is ray casting's alone (texture slices are planes).
            for (SamplingOrigin o : {SamplingOrigin::entry, SamplingOrigin::eye, SamplingOrigin::midpoint})
                if (o != a.sampling_origin && (o != SamplingOrigin::midpoint || a.preset == Preset::raycast))
                    changes.push_back({"sampling_origin", [o](RenderSpec &c) { c.algorithm.sampling_origin = o; }});
            if (start.view.projection == Projection::perspective)
                changes.push_back({"opacity_correction",
                                   [](RenderSpec &c) { c.algorithm.opacity_correction = OpacityCorrection::none; }});
        }
        if (a.sampling == Sampling::cell_face)
            for (CellFaceRule r : {CellFaceRule::average_data, CellFaceRule::average_color, CellFaceRule::preintegrated})
                if (r != a.cell_face_rule)
                    changes.push_back({"cell_face_rule", [r](RenderSpec &c) { c.algorithm.cell_face_rule = r; }});
        if (a.scan_conversion == ScanConversion::polygon && a.sampling != Sampling::splat)
            for (Polygonalization p : {Polygonalization::quad, Polygonalization::tri_diag_02, Polygonalization::tri_diag_13,
                                       Polygonalization::coherent})
                if (p != a.polygonalization)
                    changes.push_back({"polygonalization", [p](RenderSpec &c) { c.algorithm.polygonalization = p; }});
        const double other_centre = start.view.pixel_center == 0.5 ? 0.0 : 0.5;
        changes.push_back({"pixel_center", [other_centre](RenderSpec &c) { c.view.pixel_center = other_centre; }});

        // Every axis alone from the preset's start (so one hidden setting is always found), then the
        // changes that brought it nearer combined, nearest first, each kept only if it helps again.
        std::vector<std::pair<double, std::size_t>> improving;
        for (std::size_t i = 0; i < changes.size(); ++i) {
            RenderSpec c = start;
            changes[i].second(c);
            const double rmse = evaluate(c, "axis " + changes[i].first).rmse;
            if (rmse < start_rmse) improving.emplace_back(rmse, i);
        }
        std::stable_sort(improving.begin(), improving.end());
        if (improving.size() < 2) continue;
        RenderSpec best = start;
        changes[improving[0].second].second(best);
        double best_rmse = improving[0].first;
        for (std::size_t k = 1; k < improving.size(); ++k) {
            const Change &change = changes[improving[k].second];
            RenderSpec c = best;
            change.second(c);
            const double rmse = evaluate(c, "axes combined").rmse;
            if (rmse < best_rmse) {
                best = c;
                best_rmse = rmse;
            }
        }
    }
    std::stable_sort(all.begin(), all.end(), [](const MatchCandidate &x, const MatchCandidate &y) { return x.rmse < y.rmse; });

    // The data-level comparison: the nearest against the nearest of another preset, with the spec's
    // threshold metrics (or options.threshold) collected on both.
    const MatchCandidate &nearest = all.front();
    const MatchCandidate *runner_up = nullptr;
    for (const MatchCandidate &c : all)
        if (&c != &nearest && c.spec.algorithm.preset != nearest.spec.algorithm.preset) {
            runner_up = &c;
            break;
        }
    if (!runner_up && all.size() > 1) runner_up = &all[1];
    auto with_metrics = [&](RenderSpec c) {
        c.metrics.threshold = spec.metrics.threshold;
        if (c.metrics.threshold.empty()) c.metrics.threshold.push_back(ThresholdSpec{options.threshold});
        return c;
    };
    RenderResult near_render = render_spec(with_metrics(nearest.spec), volume, options.threads);
    if (runner_up) {
        const RenderResult other = render_spec(with_metrics(runner_up->spec), volume, options.threads);
        const FrameComparison comparison = compare_frames(near_render.frame, other.frame);
        nlohmann::json report = make_report_json({"nearest: " + nearest.label, near_render.resolved, &near_render.frame},
                                                 {"runner-up: " + runner_up->label, other.resolved, &other.frame},
                                                 comparison);
        result.nearest_against_runner_up = {{"a", nearest.label},
                                            {"b", runner_up->label},
                                            {"image_metrics", report.at("image_metrics")},
                                            {"layers", report.at("layers")}};
    }
    result.nearest = std::move(near_render);
    return result;
}

}  // namespace dvr
