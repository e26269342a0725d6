#include "compare/study.h"

#include "compare/difference.h"
#include "compare/pareto.h"
#include "compare/render_job.h"
#include "core/error.h"
#include "core/spec_reader.h"
#include "core/volume_io.h"
#include "io/foreign_image.h"
#ifdef DVR_WITH_GL
#include "gl/context.h"
#include "gl/render_gl.h"
#endif

#include <fmt/format.h>
#include <tbb/info.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>

namespace dvr {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

json finite_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

double seconds_since(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// The presets the GL path renders (gl/render_gl.h); the others are refused before anything is
// rendered, naming the variant.
bool gl_renders(Preset preset) {
    return preset == Preset::volume_texture || preset == Preset::raycast || preset == Preset::coherent_projection ||
           preset == Preset::splatting;
}

bool same_bits(const Image &a, const Image &b) {
    return a.width == b.width && a.height == b.height &&
           std::equal(a.pixels.begin(), a.pixels.end(), b.pixels.begin(), [](const glm::vec4 &p, const glm::vec4 &q) {
               return std::memcmp(&p, &q, sizeof(glm::vec4)) == 0;
           });
}

std::vector<LayerErrorSummary> layer_errors(const Frame &point, const Frame &reference) {
    std::vector<LayerErrorSummary> out;
    for (const Layer &layer : point.layers) {
        auto it = std::find_if(reference.layers.begin(), reference.layers.end(),
                               [&](const Layer &l) { return l.name == layer.name; });
        if (it == reference.layers.end()) continue;
        LayerDifference d = difference(layer, *it);
        LayerErrorSummary s;
        s.name = layer.name;
        s.count_both = d.count_both;
        s.only_point = d.count_only_a;
        s.only_reference = d.count_only_b;
        s.mean_abs_difference = std::numeric_limits<double>::quiet_NaN();
        if (d.count_both > 0) {
            double sum = 0.0, largest = 0.0;
            for (float v : d.layer.values)
                if (!std::isnan(v)) sum += std::fabs(v), largest = std::max(largest, static_cast<double>(std::fabs(v)));
            s.mean_abs_difference = sum / static_cast<double>(d.count_both);
            s.max_abs_difference = largest;
        }
        out.push_back(s);
    }
    return out;
}

struct TimedFrames {
    TimingSummary render;
    Frame last;
    double context_seconds = -1.0;
    int threads = 0;
};

TimedFrames render_software_point(const RenderSpec &spec, const Volume &volume, int threads, int warmup,
                                  int repetitions) {
    TimedFrames t;
    std::vector<double> samples;
    for (int i = 0; i < warmup + repetitions; ++i) {
        RenderResult r = render_spec(spec, volume, threads);
        if (i >= warmup) samples.push_back(r.frame.stats.seconds);
        if (i + 1 == warmup + repetitions) t.last = std::move(r.frame);
    }
    t.render = summarize_times(samples);
    t.threads = threads > 0 ? threads : tbb::info::default_concurrency();
    return t;
}

#ifdef DVR_WITH_GL
// One context for all the point's renderings (its programs are kept between them); the CPU work
// of the GL renderers (the coherent projection's cell walk) runs on `threads`.
TimedFrames render_gl_point(RenderSpec spec, const Volume &volume, int threads, int warmup, int repetitions) {
    TimedFrames t;
    resolve_with_volume(spec, volume);
    auto start = std::chrono::steady_clock::now();
    std::unique_ptr<gl::GlContext> context =
        gl::GlContext::create(spec.backend.context, spec.view.width, spec.view.height, spec.backend.gallium_driver);
    t.context_seconds = seconds_since(start);
    std::vector<double> samples;
    tbb::task_arena arena(threads > 0 ? threads : tbb::info::default_concurrency());
    for (int i = 0; i < warmup + repetitions; ++i) {
        Frame f = arena.execute([&] { return render_gl(spec, volume, *context); });
        if (i >= warmup) samples.push_back(f.stats.seconds);
        if (i + 1 == warmup + repetitions) t.last = std::move(f);
    }
    t.render = summarize_times(samples);
    t.threads = threads > 0 ? threads : tbb::info::default_concurrency();
    return t;
}
#endif

// Refuses a swept key whose values all give the same bits, for every combination of the other keys:
// it does not change the rendering (threads, empty-space skipping and culling must not, and
// contexts may not: these are exempt).
void check_swept_keys(const StudyVariant &variant, const std::vector<const StudyPointResult *> &points) {
    for (std::size_t a = 0; a < variant.grid.size(); ++a) {
        const StudyAxis &axis = variant.grid[a];
        if (axis.values.size() < 2 || axis.section == StudyAxis::Section::threads || axis.key == "context" ||
            axis.key == "empty_space_skipping" || axis.key == "culling")
            continue;
        std::map<std::string, std::vector<const StudyPointResult *>> groups;
        for (const StudyPointResult *p : points) {
            json others = p->settings;
            others.erase(axis.key);
            groups[others.dump()].push_back(p);
        }
        bool changes = false;
        for (const auto &[key, group] : groups)
            for (std::size_t i = 1; i < group.size() && !changes; ++i)
                if (!same_bits(group[i]->image, group[0]->image)) changes = true;
        if (!changes) {
            std::string values;
            for (const json &v : axis.values) values += (values.empty() ? "" : ", ") + v.dump();
            throw_input_error(fmt::format("{}.grid.{}", variant.where, axis.key),
                              "{} of preset {} renders the same image at every value ({}): the key does not "
                              "change this rendering; leave it out of the grid",
                              axis.key, variant.algorithm.value("preset", "?"), values);
        }
    }
}

std::vector<StudyPeerResult> read_peers(const std::string &path, const Image &reference, bool error_alpha) {
    std::ifstream in(path);
    if (!in) throw_input_error(path, "cannot be read");
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    json document = parse_json_text(text, path);
    const json *list = &document;
    if (document.is_object()) {
        if (!document.contains("peers")) throw_input_error(path, "expected {{\"peers\": [...]}} or a list of peers");
        list = &document["peers"];
    }
    if (!list->is_array()) throw_input_error(path + ": peers", "expected a list of {{name, seconds, image}}");
    std::vector<StudyPeerResult> peers;
    const fs::path directory = fs::path(path).parent_path();
    for (std::size_t i = 0; i < list->size(); ++i) {
        const json &e = (*list)[i];
        const std::string where = fmt::format("{}: peers[{}]", path, i);
        if (!e.is_object()) throw_input_error(where, "expected an object {{name, seconds, image}}");
        for (const char *key : {"name", "seconds", "image"})
            if (!e.contains(key)) throw_input_error(where, "missing key \"{}\"", key);
        if (!e["name"].is_string() || !e["image"].is_string() || !e["seconds"].is_number())
            throw_input_error(where, "name and image must be strings and seconds a number");
        StudyPeerResult peer;
        peer.name = e["name"].get<std::string>();
        fs::path image_file = e["image"].get<std::string>();
        if (image_file.is_relative()) image_file = directory / image_file;
        peer.image_path = image_file.string();
        const double seconds = e["seconds"].get<double>();
        if (!(seconds > 0.0)) throw_input_error(where + ".seconds", "{} is not positive", seconds);
        peer.render.median = seconds;
        peer.render.minimum = e.value("seconds_min", seconds);
        peer.render.maximum = e.value("seconds_max", seconds);
        peer.info = e;
        // The conventions of the peer's image file: premultiplied colour over a background (black by
        // default, taken out again), or straight colour; linear or sRGB codes; rows from the top or
        // the bottom; with or without a meaningful alpha channel (without: compared on r, g, b).
        bool premultiplied = true, srgb = false, bottom_up = false, alpha = true;
        glm::dvec3 background(0.0);
        if (e.contains("image_conventions")) {
            const json &c = e["image_conventions"];
            const std::string at = where + ".image_conventions";
            if (!c.is_object()) throw_input_error(at, "expected an object");
            for (const auto &item : c.items())
                if (item.key() != "premultiplied" && item.key() != "background" && item.key() != "transfer" &&
                    item.key() != "row_order" && item.key() != "alpha")
                    throw_input_error(at + "." + item.key(), "unknown key (accepted: premultiplied, background, "
                                      "transfer, row_order, alpha)");
            premultiplied = c.value("premultiplied", true);
            alpha = c.value("alpha", true);
            if (c.contains("background")) {
                const json &b = c["background"];
                if (!b.is_array() || b.size() < 3 || !b[0].is_number() || !b[1].is_number() || !b[2].is_number())
                    throw_input_error(at + ".background", "expected [r, g, b]");
                background = glm::dvec3(b[0].get<double>(), b[1].get<double>(), b[2].get<double>());
            }
            const std::string transfer = c.value("transfer", "linear");
            if (transfer != "linear" && transfer != "srgb")
                throw_input_error(at + ".transfer", "\"{}\" is not one of linear, srgb", transfer);
            srgb = transfer == "srgb";
            const std::string rows = c.value("row_order", "top_down");
            if (rows != "top_down" && rows != "bottom_up")
                throw_input_error(at + ".row_order", "\"{}\" is not one of top_down, bottom_up", rows);
            bottom_up = rows == "bottom_up";
        }
        Image stored = read_foreign_image(peer.image_path);
        Image image(stored.width, stored.height);
        for (int y = 0; y < stored.height; ++y)
            for (int x = 0; x < stored.width; ++x) {
                glm::dvec4 c(stored.at(x, bottom_up ? stored.height - 1 - y : y));
                if (!alpha) c.a = 1.0;
                if (srgb)
                    for (int k = 0; k < 3; ++k) c[k] = c[k] <= 0.04045 ? c[k] / 12.92 : std::pow((c[k] + 0.055) / 1.055, 2.4);
                for (int k = 0; k < 3; ++k) c[k] = premultiplied ? c[k] - (1.0 - c.a) * background[k] : c[k] * c.a;
                image.at(x, y) = glm::vec4(c);
            }
        if (image.width != reference.width || image.height != reference.height)
            throw_input_error(where + ".image", "{} is {} x {}; the study's images are {} x {}", peer.image_path,
                              image.width, image.height, reference.width, reference.height);
        peer.error = summarize_error(image, reference, alpha && error_alpha);
        peer.image = std::move(image);
        peers.push_back(std::move(peer));
    }
    return peers;
}

}  // namespace

json TimingSummary::to_json() const {
    return {{"median", median}, {"min", minimum}, {"max", maximum}, {"samples", samples}};
}

TimingSummary summarize_times(std::vector<double> samples) {
    TimingSummary t;
    t.samples = samples;
    if (samples.empty()) return t;
    std::sort(samples.begin(), samples.end());
    const std::size_t n = samples.size();
    t.median = n % 2 ? samples[n / 2] : 0.5 * (samples[n / 2 - 1] + samples[n / 2]);
    t.minimum = samples.front();
    t.maximum = samples.back();
    return t;
}

ErrorSummary summarize_error(const Image &image, const Image &reference, bool use_alpha) {
    ErrorSummary e;
    e.metrics = compare_images(image, reference);
    const int channels = use_alpha ? 4 : 3;
    e.channels = use_alpha ? "rgba" : "rgb";
    double mse = 0.0, ssim = 0.0;
    for (int c = 0; c < channels; ++c) {
        mse += e.metrics.channels[c].mse;
        ssim += e.metrics.channels[c].ssim;
        e.max_abs = std::max(e.max_abs, e.metrics.channels[c].max_abs_difference);
    }
    mse /= channels;
    e.rmse = std::sqrt(mse);
    e.rmse_255 = 255.0 * e.rmse;
    e.psnr_db = mse > 0.0 ? 10.0 * std::log10(1.0 / mse) : std::numeric_limits<double>::infinity();
    e.ssim = ssim / channels;
    return e;
}

json ErrorSummary::to_json() const {
    return {{"name", study_error_name(channels == "rgba")}, {"channels", channels}, {"rmse", rmse}, {"rmse_255", rmse_255},
            {"max_abs", max_abs}, {"psnr_db", finite_or_null(psnr_db)}, {"ssim", ssim},
            {"per_channel", metrics.to_json()}};
}

json LayerErrorSummary::to_json() const {
    return {{"name", name},
            {"mean_abs_difference", finite_or_null(mean_abs_difference)},
            {"max_abs_difference", max_abs_difference},
            {"pixels_both", count_both},
            {"pixels_only_point", only_point},
            {"pixels_only_reference", only_reference}};
}

void mark_pareto_front(StudyResult &result) {
    std::vector<TradeoffPoint> points;
    for (const StudyPointResult &p : result.points)
        points.push_back({p.render.median, p.render.minimum, p.render.maximum, p.error.rmse});
    for (const StudyPeerResult &p : result.peers)
        points.push_back({p.render.median, p.render.minimum, p.render.maximum, p.error.rmse});
    std::vector<bool> front = pareto_front(points);
    for (std::size_t i = 0; i < result.points.size(); ++i) result.points[i].pareto = front[i];
    for (std::size_t i = 0; i < result.peers.size(); ++i) result.peers[i].pareto = front[result.points.size() + i];
}

StudyResult run_study(const StudyFile &study, const StudyRunOptions &options) {
    StudyResult result;
    result.study_file = study.source_file;
    result.error_alpha = study.error_alpha;
    result.scene = study.scene_where;
    const std::vector<StudyPoint> points = expand_study(study);

    // Refuse what cannot be rendered before rendering anything.
    bool any_gl = false;
    for (const StudyPoint &p : points) {
        if (p.spec.backend.name != BackendName::gl) continue;
        any_gl = true;
        const StudyVariant &v = study.variants[p.variant];
#ifdef DVR_WITH_GL
        if (!gl_renders(p.spec.algorithm.preset))
            throw_input_error(v.where + ".backend", "the gl backend does not render preset {} (it renders "
                              "volume_texture, raycast, coherent_projection and splatting)",
                              to_string(p.spec.algorithm.preset));
#else
        throw_input_error(v.where + ".backend", "this build has no OpenGL path (DVR_WITH_GL=OFF)");
#endif
    }
#ifdef DVR_WITH_GL
    if (any_gl) {
        for (const StudyPoint &p : points) {
            if (p.spec.backend.name != BackendName::gl) continue;
            try {
                (void)gl::GlContext::create(p.spec.backend.context, 16, 16, p.spec.backend.gallium_driver);
            } catch (const gl::GlUnavailable &e) {
                throw_input_error(study.variants[p.variant].where + ".backend", "no {} context on this machine: {}",
                                  to_string(p.spec.backend.context), e.what());
            }
            break;
        }
    }
#endif

    const int total = static_cast<int>(points.size()) + 2;
    int done = 0;
    auto report = [&](const std::string &what) {
        if (options.progress) options.progress(what, done, total);
    };

    RenderSpec reference_spec = study_reference_spec(study, study.reference.tolerance);
    auto start = std::chrono::steady_clock::now();
    Volume volume = load_volume(reference_spec.volume);
    result.load_seconds = seconds_since(start);
    result.boundary_transparent = transparent_at_boundary(volume, reference_spec.transfer_function);

    report("reference");
    RenderResult reference = render_spec(reference_spec, volume, study.threads);
    ++done;
    result.reference.tolerance = study.reference.tolerance;
    result.reference.seconds = reference.frame.stats.seconds;
    result.scene_resolved = reference.resolved;
    result.scene_resolved.erase("algorithm");
    result.scene_resolved.erase("metrics");
    report("reference check");
    result.reference.check_tolerance = study.reference.tolerance * study.reference.check_factor;
    RenderSpec check_spec = study_reference_spec(study, result.reference.check_tolerance);
    check_spec.metrics = MetricsSpec{};
    RenderResult check = render_spec(check_spec, volume, study.threads);
    ++done;
    result.reference.check_seconds = check.frame.stats.seconds;
    result.reference.estimated_error = summarize_error(reference.frame.image, check.frame.image, study.error_alpha);
    const Frame &ref = reference.frame;

    std::vector<std::size_t> first_of_variant(study.variants.size() + 1, 0);
    for (std::size_t i = 0; i < points.size(); ++i) {
        const StudyPoint &p = points[i];
        report(p.label);
        StudyPointResult r;
        r.variant = p.variant;
        r.label = p.label;
        r.settings = p.settings;
        TimedFrames timed;
        if (p.spec.backend.name == BackendName::gl) {
#ifdef DVR_WITH_GL
            timed = render_gl_point(p.spec, volume, p.threads, study.warmup, study.repetitions);
#endif
            r.backend = "gl";
        } else {
            timed = render_software_point(p.spec, volume, p.threads, study.warmup, study.repetitions);
            r.backend = "software";
        }
        RenderSpec resolved = p.spec;
        resolve_with_volume(resolved, volume);
        r.resolved = to_json(resolved);
        r.threads = timed.threads;
        r.render = timed.render;
        r.context_seconds = timed.context_seconds;
        r.backend_info = timed.last.backend_info;
        r.stats = timed.last.stats;
        r.error = summarize_error(timed.last.image, ref.image, study.error_alpha);
        r.layers = layer_errors(timed.last, ref);
        r.image = std::move(timed.last.image);
        result.points.push_back(std::move(r));
        ++done;
        // A variant is complete: its swept keys must change the rendering.
        const bool last_of_variant = i + 1 == points.size() || points[i + 1].variant != p.variant;
        if (last_of_variant) {
            std::vector<const StudyPointResult *> of_variant;
            for (const StudyPointResult &q : result.points)
                if (q.variant == p.variant) of_variant.push_back(&q);
            check_swept_keys(study.variants[p.variant], of_variant);
        }
    }
    if (!study.peers_file.empty()) result.peers = read_peers(study.peers_file, ref.image, study.error_alpha);
    mark_pareto_front(result);

    // The reference must be converged well below the smallest error measured (a tenth of it).
    double smallest = std::numeric_limits<double>::infinity();
    for (const StudyPointResult &p : result.points) smallest = std::min(smallest, p.error.rmse);
    const double reference_error = result.reference.estimated_error.rmse;
    result.reference.converged = reference_error <= 0.1 * smallest;
    if (!result.reference.converged) {
        result.reference.note = fmt::format(
            "the reference's estimated error {:.3g} is not below a tenth of the smallest error in the study "
            "({:.3g}): lower reference.tolerance", reference_error, smallest);
        result.warnings.push_back(result.reference.note);
    } else {
        result.reference.note = fmt::format("estimated error {:.3g} <= a tenth of the smallest error {:.3g}",
                                            reference_error, smallest);
    }

    // Convergence orders of the variants that sweep the step alone.
    const double floor = 3.0 * reference_error;
    for (std::size_t vi = 0; vi < study.variants.size(); ++vi) {
        const StudyVariant &v = study.variants[vi];
        StudyVariantResult vr;
        vr.name = v.name;
        vr.preset = enum_from_string<Preset>(v.algorithm.value("preset", "raycast"), v.where + ".preset");
        for (const StudyAxis &a : v.grid) vr.swept.push_back(a.key);
        vr.sweeps_step = vr.swept.size() == 1 && vr.swept[0] == "step";
        // The variant's sampling origin, as its points resolved it (the rule depends on it).
        SamplingOrigin origin = preset_defaults(vr.preset).sampling_origin;
        for (const StudyPointResult &p : result.points)
            if (p.variant == static_cast<int>(vi)) {
                origin = enum_from_string<SamplingOrigin>(p.resolved["algorithm"]["sampling_origin"].get<std::string>(),
                                                          v.where + ".sampling_origin");
                break;
            }
        vr.expected = expected_step_order(vr.preset, origin, result.boundary_transparent);
        if (vr.sweeps_step) {
            std::vector<double> steps, errors;
            for (const StudyPointResult &p : result.points)
                if (p.variant == static_cast<int>(vi)) {
                    steps.push_back(p.resolved["algorithm"]["step"].get<double>());
                    errors.push_back(p.error.rmse);
                }
            vr.fit = fit_convergence_order(steps, errors, floor);
            if (vr.fit.defined && vr.expected.applies && std::fabs(vr.fit.order - vr.expected.order) > 0.3)
                vr.finding = fmt::format("measured order {:.2f} differs from the expected {:.0f} ({})", vr.fit.order,
                                         vr.expected.order, vr.expected.reason);
            if (!vr.finding.empty()) result.warnings.push_back(v.name + ": " + vr.finding);
        }
        result.variants.push_back(std::move(vr));
    }
    result.reference.image = std::move(reference.frame.image);
    return result;
}

json StudyResult::to_json() const {
    json j;
    j["study_file"] = study_file;
    j["scene"] = scene;
    j["scene_resolved"] = scene_resolved;
    j["error"] = {{"name", study_error_name(error_alpha)},
                  {"meaning", error_alpha ? "RMSE over the premultiplied r, g, b, a on the 0-1 scale against the "
                                            "reference (r, g, b only for a peer image without alpha)"
                                          : "RMSE over the premultiplied r, g, b (the colour over black) on the 0-1 "
                                            "scale against the reference"}};
    j["load_seconds"] = load_seconds;
    j["boundary_transparent"] = boundary_transparent;
    j["reference"] = {{"tolerance", reference.tolerance},
                      {"check_tolerance", reference.check_tolerance},
                      {"seconds", reference.seconds},
                      {"check_seconds", reference.check_seconds},
                      {"estimated_error", reference.estimated_error.to_json()},
                      {"converged", reference.converged},
                      {"note", reference.note}};
    json pts = json::array();
    for (const StudyPointResult &p : points) {
        json layer_list = json::array();
        for (const LayerErrorSummary &l : p.layers) layer_list.push_back(l.to_json());
        pts.push_back({{"variant", variants.empty() ? json(p.variant) : json(variants[p.variant].name)},
                       {"label", p.label},
                       {"settings", p.settings},
                       {"backend", p.backend},
                       {"threads", p.threads},
                       {"render_seconds", p.render.to_json()},
                       {"context_seconds", p.context_seconds >= 0.0 ? json(p.context_seconds) : json(nullptr)},
                       {"backend_info", p.backend_info},
                       {"stats", p.stats.to_json()},
                       {"error", p.error.to_json()},
                       {"layers", layer_list},
                       {"pareto", p.pareto},
                       {"resolved", p.resolved}});
    }
    j["points"] = pts;
    json peer_list = json::array();
    for (const StudyPeerResult &p : peers)
        peer_list.push_back({{"name", p.name},
                             {"image", p.image_path},
                             {"render_seconds", p.render.to_json()},
                             {"info", p.info},
                             {"error", p.error.to_json()},
                             {"pareto", p.pareto}});
    j["peers"] = peer_list;
    json variant_list = json::array();
    for (const StudyVariantResult &v : variants) {
        json fit = nullptr;
        if (v.sweeps_step)
            fit = {{"defined", v.fit.defined},
                   {"order", v.fit.defined ? json(v.fit.order) : json(nullptr)},
                   {"constant", v.fit.defined ? json(v.fit.constant) : json(nullptr)},
                   {"points_in_range", v.fit.count},
                   {"max_deviation", v.fit.max_deviation},
                   {"note", v.fit.note}};
        variant_list.push_back({{"name", v.name},
                                {"preset", to_string(v.preset)},
                                {"swept", v.swept},
                                {"order_fit", fit},
                                {"expected_order", v.expected.applies ? json(v.expected.order) : json(nullptr)},
                                {"expected_reason", v.expected.reason},
                                {"finding", v.finding}});
    }
    j["variants"] = variant_list;
    j["warnings"] = warnings;
    return j;
}

}  // namespace dvr
