#include "compare/tune.h"

#include "compare/output_directory.h"
#include "compare/render_job.h"
#include "compare/report.h"
#include "core/error.h"
#include "core/spec_reader.h"
#include "core/volume_io.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <optional>

namespace dvr {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// Step grid: step0 * 2^(k / kStepsPerOctave), k in [kMinIndex, kMaxIndex] (step0 / 2^6 .. step0 * 2^3).
constexpr int kStepsPerOctave = 4;
constexpr int kMinIndex = -6 * kStepsPerOctave;
constexpr int kMaxIndex = 3 * kStepsPerOctave;

bool step_preset(Preset p) { return p == Preset::raycast || p == Preset::volume_texture; }

class Tuner {
  public:
    Tuner(const TuneRequest &request, const TuneRunOptions &options) : request_(request), options_(options) {
        scene_ = load_spec_document(request.spec_path, spec_path_keys()).json;
        directory_ = fs::path(request.spec_path).parent_path().string();
        spec_ = parse_spec(scene_, request.spec_path, directory_);
        volume_ = load_volume(spec_.volume);
        progress("the reference");
        RenderResult r = render_spec(reference_spec(scene_, request.tolerance, nullptr, request.spec_path, directory_),
                                     volume_, request.threads);
        result_.reference_seconds = r.frame.stats.seconds;
        reference_ = std::move(r.frame.image);
        std::vector<std::string> bounds;
        if (request.max_rmse) bounds.push_back(fmt::format("{} <= {:g}", kStudyErrorName, *request.max_rmse));
        if (request.max_abs) bounds.push_back(fmt::format("max |diff| <= {:g}", *request.max_abs));
        for (const std::string &b : bounds) result_.bound_text += (result_.bound_text.empty() ? "" : " and ") + b;
    }

    TuneResult run() {
        std::vector<std::string> presets = request_.algorithms;
        if (presets.empty()) presets.push_back(to_string(spec_.algorithm.preset));
        // Each preset's best: for each sampling rule, the coarsest step that meets the bound (its
        // cost falls as the step grows, so this needs no timing and is the same on every run), or
        // the fastest choice that meets it. Then the fastest of those; equal medians go to the
        // smaller error.
        std::vector<std::size_t> bests;
        for (const std::string &name : presets) {
            const Preset preset = enum_from_string<Preset>(name, "--algorithms");
            const std::size_t first = result_.candidates.size();
            if (step_preset(preset)) {
                for (const json &rule : step_rules(preset))
                    if (std::optional<std::size_t> best = search_step(preset, rule)) bests.push_back(*best);
            } else if (std::optional<std::size_t> best = search_choices(preset, first)) {
                bests.push_back(*best);
            }
        }
        const TuneCandidate *best = nullptr;
        for (std::size_t i : bests) {
            const TuneCandidate &c = result_.candidates[i];
            if (!best || c.seconds < best->seconds || (c.seconds == best->seconds && c.error.rmse < best->error.rmse))
                best = &c;
        }
        if (best) {
            result_.found = true;
            result_.winner = *best;
            progress("verifying " + best->label);
            // Rendered again from the spec tune writes, so what the user gets is what was checked.
            RenderSpec again = parse_spec(best->resolved, "tune winner", directory_);
            RenderResult r = render_spec(again, volume_, request_.threads);
            result_.verified_error = summarize_error(r.frame.image, reference_);
            result_.verified_meets = meets(result_.verified_error);
        }
        return std::move(result_);
    }

  private:
    void progress(const std::string &what) {
        if (options_.progress) options_.progress(what);
    }

    bool meets(const ErrorSummary &e) const {
        return (!request_.max_rmse || e.rmse <= *request_.max_rmse) && (!request_.max_abs || e.max_abs <= *request_.max_abs);
    }

    // The spec document of one candidate: the scene with the preset and the knob values. The spec's own
    // algorithm keys are kept when the preset is the spec's, so only the knobs change.
    json candidate_document(Preset preset, const json &settings) const {
        json document = scene_;
        json algorithm = preset == spec_.algorithm.preset ? scene_.value("algorithm", json::object()) : json::object();
        algorithm["preset"] = to_string(preset);
        for (const auto &item : settings.items()) algorithm[item.key()] = item.value();
        document["algorithm"] = algorithm;
        if (document.contains("volume")) document["volume"].erase("data_model");
        document.erase("metrics");
        return document;
    }

    const TuneCandidate &evaluate(Preset preset, const json &settings, int grid_index = 0) {
        std::string label = to_string(preset);
        for (const auto &item : settings.items())
            label += fmt::format(" {}={}", item.key(),
                                 item.value().is_string()    ? item.value().get<std::string>()
                                 : item.value().is_boolean() ? std::string(item.value().get<bool>() ? "true" : "false")
                                                             : fmt::format("{:.6g}", item.value().get<double>()));
        auto cached = cache_.find(label);
        if (cached != cache_.end()) return result_.candidates[cached->second];
        progress(label);
        RenderSpec spec = parse_spec(candidate_document(preset, settings), request_.spec_path + " (" + label + ")", directory_);
        std::vector<double> samples;
        Image image;
        json resolved;
        for (int i = 0; i < 1 + request_.repetitions; ++i) {
            RenderResult r = render_spec(spec, volume_, request_.threads);
            if (i > 0) samples.push_back(r.frame.stats.seconds);
            if (i == request_.repetitions) {
                image = std::move(r.frame.image);
                resolved = r.resolved;
            }
        }
        TuneCandidate c;
        c.preset = to_string(preset);
        c.settings = settings;
        c.label = label;
        c.render = summarize_times(samples);
        c.seconds = c.render.median;
        c.error = summarize_error(image, reference_);
        c.meets = meets(c.error);
        c.resolved = resolved;
        c.grid_index = grid_index;
        cache_[label] = result_.candidates.size();
        result_.candidates.push_back(std::move(c));
        return result_.candidates.back();
    }

    // The sampling rules whose steps are searched apart: the spec's own, and for ray casting from
    // the entry point the midpoint rule beside it (second order where the left sum is first, so it
    // often meets a bound at a coarser step: docs/speed.md).
    std::vector<json> step_rules(Preset preset) const {
        std::vector<json> rules{json::object()};
        if (preset != Preset::raycast) return rules;
        RenderSpec probe = parse_spec(candidate_document(preset, json::object()), request_.spec_path, directory_);
        if (probe.algorithm.sampling_origin == SamplingOrigin::entry)
            rules.push_back(json{{"sampling_origin", to_string(SamplingOrigin::midpoint)}});
        // The last rule (the midpoint rule) with its samples' opacity correction from the table,
        // the software base's fast path: about the same error, less time.
        if (probe.backend.name == BackendName::software && !probe.algorithm.opacity_correction_table) {
            json fast = rules.back();
            fast["opacity_correction_table"] = true;
            rules.push_back(fast);
        }
        return rules;
    }

    // The coarsest step on the grid that meets the bound under the sampling rule `rule` (settings
    // beside the step): expand by octaves to bracket it, then bisect, trying first the step the
    // measured order predicts. Error is taken to fall as the step does.
    std::optional<std::size_t> search_step(Preset preset, const json &rule) {
        RenderSpec probe = parse_spec(candidate_document(preset, rule), request_.spec_path, directory_);
        resolve_with_volume(probe, volume_);
        const double step0 = probe.algorithm.step;
        auto step_of = [&](int k) { return step0 * std::pow(2.0, static_cast<double>(k) / kStepsPerOctave); };
        auto eval = [&](int k) -> const TuneCandidate & {
            json settings = rule;
            settings["step"] = step_of(k);
            return evaluate(preset, settings, k);
        };

        int meet = 0, fail = 0;
        bool have_meet = false, have_fail = false;
        const TuneCandidate *c0 = &eval(0);
        if (c0->meets) {
            meet = 0, have_meet = true;
            for (int k = kStepsPerOctave; k <= kMaxIndex; k += kStepsPerOctave) {
                if (eval(k).meets) meet = k;
                else {
                    fail = k, have_fail = true;
                    break;
                }
            }
        } else {
            fail = 0, have_fail = true;
            for (int k = -kStepsPerOctave; k >= kMinIndex; k -= kStepsPerOctave) {
                if (eval(k).meets) {
                    meet = k, have_meet = true;
                    break;
                }
                fail = k;
            }
        }
        if (!have_meet) return std::nullopt;  // nothing meets down to the finest step
        if (!have_fail) return cache_.at(eval(meet).label);  // the coarsest step on the grid meets
        // Bisection on the integer grid, the first trial at the order's prediction.
        bool predicted = false;
        while (fail - meet > 1) {
            int next = meet + (fail - meet) / 2;
            if (!predicted) {
                predicted = true;
                const TuneCandidate &a = eval(meet);
                const TuneCandidate &b = eval(fail);
                const double bound = request_.max_rmse ? *request_.max_rmse : *request_.max_abs;
                const double ea = request_.max_rmse ? a.error.rmse : a.error.max_abs;
                const double eb = request_.max_rmse ? b.error.rmse : b.error.max_abs;
                if (ea > 0 && eb > ea) {
                    const double order = std::log(eb / ea) / std::log(step_of(fail) / step_of(meet));
                    if (order > 0.1) {
                        const double step = step_of(meet) * std::pow(bound / ea, 1.0 / order);
                        int k = static_cast<int>(std::floor(kStepsPerOctave * std::log2(step / step0)));
                        if (k > meet && k < fail) next = k;
                    }
                }
            }
            if (eval(next).meets) meet = next;
            else fail = next;
        }
        return cache_.at(eval(meet).label);
    }

    std::optional<std::size_t> search_choices(Preset preset, std::size_t first) {
        std::vector<json> choices;
        switch (preset) {
            case Preset::raycast_cellface: {
                RenderSpec probe = parse_spec(candidate_document(preset, json::object()), request_.spec_path, directory_);
                const char *average = probe.algorithm.interpolation == Interpolation::data ? "average_data" : "average_color";
                choices = {json{{"cell_face_rule", average}}, json{{"cell_face_rule", "preintegrated"}}};
                if (probe.algorithm.interpolation == Interpolation::data) {
                    // The pre-integration table, its segments in double and in float.
                    choices.push_back(json{{"cell_face_rule", "preintegrated_table"}});
                    choices.push_back(json{{"cell_face_rule", "preintegrated_table"}, {"preintegration_arithmetic", "float32"}});
                }
                break;
            }
            case Preset::splatting:
                for (int size : {16, 32, 64, 128, 256, 1024})
                    choices.push_back(json{{"footprint", "table"}, {"footprint_table_size", size}});
                choices.push_back(json{{"footprint", "exact"}});
                break;
            case Preset::coherent_projection:
                for (const char *p : {"quad", "tri_diag_02", "tri_diag_13", "coherent"})
                    choices.push_back(json{{"polygonalization", p}});
                break;
            default:
                throw_input_error("--algorithms", "preset {} has no knob to tune", to_string(preset));
        }
        for (const json &c : choices) evaluate(preset, c);
        std::optional<std::size_t> best;
        for (std::size_t i = first; i < result_.candidates.size(); ++i) {
            const TuneCandidate &c = result_.candidates[i];
            if (c.meets && (!best || c.seconds < result_.candidates[*best].seconds)) best = i;
        }
        return best;
    }

    const TuneRequest &request_;
    const TuneRunOptions &options_;
    json scene_;
    std::string directory_;
    RenderSpec spec_;
    Volume volume_;
    Image reference_;
    TuneResult result_;
    std::map<std::string, std::size_t> cache_;
};

json candidate_json(const TuneCandidate &c) {
    return {{"preset", c.preset},     {"settings", c.settings},         {"label", c.label},
            {"render_seconds", c.render.to_json()}, {"error", c.error.to_json()}, {"meets", c.meets}};
}

}  // namespace

void check_tune_request(const TuneRequest &request) {
    if (request.max_rmse && !(*request.max_rmse > 0.0 && *request.max_rmse < 1.0))
        throw_input_error("--max-rmse", "{} is not in (0, 1) (the 0-1 scale)", *request.max_rmse);
    if (request.max_abs && !(*request.max_abs > 0.0 && *request.max_abs < 1.0))
        throw_input_error("--max-abs", "{} is not in (0, 1) (the 0-1 scale)", *request.max_abs);
    if (!request.max_rmse && !request.max_abs) throw_input_error("tune", "give --max-rmse and/or --max-abs");
    if (!(request.tolerance > 0.0 && request.tolerance < 1.0))
        throw_input_error("--tolerance", "{} is not in (0, 1)", request.tolerance);
    if (request.repetitions < 1) throw_input_error("--repetitions", "{} is not at least 1", request.repetitions);
    if (request.threads < 0) throw_input_error("--threads", "{} is negative", request.threads);
    for (const std::string &name : request.algorithms) {
        Preset p = enum_from_string<Preset>(name, "--algorithms");
        if (p == Preset::reference)
            throw_input_error("--algorithms", "reference is what the candidates are measured against; it is not tuned");
    }
    RenderSpec spec = parse_spec_file(request.spec_path);
    if (spec.backend.name != BackendName::software)
        throw_input_error(request.spec_path + ": backend", "tune searches the software base; set backend \"software\"");
    if (request.algorithms.empty() && spec.algorithm.preset == Preset::reference)
        throw_input_error(request.spec_path + ": algorithm.preset",
                          "reference is what the candidates are measured against; name presets with --algorithms");
}

TuneResult run_tune(const TuneRequest &request, const TuneRunOptions &options) {
    check_tune_request(request);
    Tuner tuner(request, options);
    return tuner.run();
}

json TuneResult::to_json() const {
    json candidate_list = json::array();
    for (const TuneCandidate &c : candidates) candidate_list.push_back(candidate_json(c));
    json j = {{"bound", bound_text},
              {"error", {{"name", kStudyErrorName}, {"meaning", "RMSE over premultiplied r, g, b, a, 0-1 scale"}}},
              {"reference_seconds", reference_seconds},
              {"candidates", candidate_list},
              {"found", found}};
    if (found) {
        j["winner"] = candidate_json(winner);
        j["verified"] = {{"error", verified_error.to_json()}, {"meets", verified_meets}};
    }
    return j;
}

void write_tune_directory(const std::string &dir, const TuneResult &result) {
    write_directory_atomically(dir, "tune.json", "tune", [&](const fs::path &tmp) {
        write_text_file_atomic((tmp / "tune.json").string(), result.to_json().dump(2) + "\n");
        if (result.found) write_text_file_atomic((tmp / "spec.json").string(), result.winner.resolved.dump(2) + "\n");
    });
}

}  // namespace dvr
