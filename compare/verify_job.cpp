#include "compare/verify_job.h"

#include <fmt/format.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <random>
#include <sstream>

#include "compare/image_metrics.h"
#include "compare/output_directory.h"
#include "compare/render_job.h"
#include "compare/report.h"
#include "compare/verify_page.h"
#include "core/cost_estimate.h"
#include "core/error.h"
#include "io/png_file.h"
#include "software/render_software.h"
#ifdef DVR_WITH_GL
#include "gl/coherent_projection.h"
#include "gl/edge_distance.h"
#include "gl/expected_differences.h"
#include "gl/render_gl.h"
#include "gl/splatting.h"
#include "gl/texture_slicing.h"
#include "gl/vertex_record_check.h"
#endif

namespace dvr {

void write_verify_directory(const std::string &dir, const VerifyResult &result) {
    namespace fs = std::filesystem;
    const fs::path d(dir);
    write_report_json((d / "verify.json").string(), result.report);
    write_text_file_atomic((d / "verify.html").string(), verify_page_html(result));
    write_png((d / "gl.png").string(), result.gl);
    write_png((d / "software.png").string(), result.software);
    write_png((d / "difference.png").string(), result.difference.picture);
    if (result.over_edges) write_png((d / "difference_edges.png").string(), *result.over_edges);
}

#ifndef DVR_WITH_GL

VerifyResult run_verify(RenderSpec spec, const Volume &, const VerifyJobOptions &) {
    throw_input_error(spec.source_file.empty() ? std::string("the spec") : spec.source_file,
                      "this build has no OpenGL path (DVR_WITH_GL=OFF): nothing to verify");
}

#else

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

double overall_rmse(const ImageMetrics &m) {
    double sum = 0.0;
    for (const ChannelMetrics &c : m.channels) sum += c.mse;
    return std::sqrt(sum / 4.0);
}

double max_abs(const ImageMetrics &m) {
    double v = 0.0;
    for (const ChannelMetrics &c : m.channels) v = std::max(v, c.max_abs_difference);
    return v;
}

json image_summary(const ImageMetrics &m) {
    return {{"max_abs", max_abs(m)}, {"rmse", overall_rmse(m)}, {"metrics", m.to_json()}};
}

std::string figure(double v) { return fmt::format("{:.3g}", v); }

std::string quoted(const std::string &s) { return "'" + s + "'"; }

// Which driver a context ran, from its renderer string ("llvmpipe (LLVM ...)", "softpipe").
std::string driver_of(const Frame &frame) {
    std::string renderer = frame.backend_info.value("renderer", std::string());
    for (const char *name : {"llvmpipe", "softpipe"})
        if (renderer.rfind(name, 0) == 0) return name;
    return renderer;
}

// Renders `spec` with another process's GL (`dvrcompare render`), for OSMesa, which loads its
// driver once per process. Throws std::runtime_error with the child's output on failure.
Image render_in_subprocess(const RenderSpec &spec, const std::string &exe, const fs::path &scratch) {
    fs::create_directories(scratch);
    const fs::path spec_file = scratch / "spec.json", out = scratch / "render", log = scratch / "log.txt";
    {
        std::ofstream f(spec_file);
        f << to_json(spec).dump(2) << "\n";
    }
    const std::string command = quoted(exe) + " render " + quoted(spec_file.string()) + " -o " +
                                quoted(out.string()) + " > " + quoted(log.string()) + " 2>&1";
    int status = std::system(command.c_str());
    if (status != 0) {
        std::ifstream in(log);
        std::stringstream text;
        text << in.rdbuf();
        throw std::runtime_error(fmt::format("`dvrcompare render` in a subprocess failed: {}", text.str()));
    }
    return read_render_directory(out.string()).frame.image;
}

}  // namespace

VerifyResult run_verify(RenderSpec spec, const Volume &volume, const VerifyJobOptions &options) {
    // Parsed first: a broken list is an error before any rendering.
    const std::string expected_name = options.expected_differences_name.empty()
                                          ? std::string("gl/expected_differences.txt")
                                          : options.expected_differences_name;
    const std::vector<gl::ExpectedDifference> expected_list =
        options.expected_differences_name.empty()
            ? gl::expected_differences()
            : gl::parse_expected_differences(options.expected_differences_text, expected_name);
    const std::string spec_name = spec.source_file.empty() ? std::string("the spec") : spec.source_file;
    const Preset preset = spec.algorithm.preset;
    if (preset != Preset::coherent_projection && preset != Preset::splatting && preset != Preset::raycast &&
        preset != Preset::volume_texture)
        throw_input_error(
            spec_name + ": algorithm.preset",
            "verify compares the GL path with the software base; backend gl renders coherent_projection, "
            "splatting, raycast and volume_texture, not {}",
            to_string(preset));
    resolve_with_volume(spec, volume);
    check_cost(spec, estimate_cost(spec, volume), cost_budget());  // before either backend renders
    const std::string preset_name = to_string(preset);
    const bool coherent = preset == Preset::coherent_projection;
    VerifyResult result;
    std::vector<std::string> &notes = result.notes;

    RenderSpec gl_spec = spec;
    if (spec.backend.name == BackendName::software) {
        gl_spec.backend.name = BackendName::gl;
        gl_spec.backend.context = GlContext::egl;
        gl_spec.backend.framebuffer = Framebuffer::rgba32f;
        gl_spec.backend.gallium_driver.clear();
        notes.push_back(
            "the spec names backend software: the GL side renders with backend gl, context egl, "
            "framebuffer rgba32f");
    }
    if (spec.metrics.any())
        notes.push_back(
            "the spec's data-level metrics are not collected: verify compares images and vertex records");
    gl_spec.metrics = MetricsSpec{};
    gl_spec.metrics.vertex_records = coherent;

    // The software base with the hardware's rules where GL rasterizes what the software scan
    // converts (coherent projection, splatting): top-left fill with 8 sub-pixel bits, and for
    // coherent projection the triangles GL draws (quad and hardware: the GL_TRIANGLE_FAN; the other
    // policies are handed to GL as triangles already). Volume scan conversion keeps its fill rule.
    RenderSpec base = gl_spec;
    base.backend.name = BackendName::software;
    const bool rasterized = coherent || preset == Preset::splatting;  // polygon scan conversion
    if (rasterized) base.algorithm.fill_rule = FillRule::top_left;
    const Polygonalization drawn = gl::drawn_polygonalization(spec.algorithm.polygonalization);
    if (coherent) {
        base.algorithm.polygonalization = drawn;
        if (spec.algorithm.polygonalization == Polygonalization::quad)
            notes.push_back(
                "polygonalization quad: the GL core profile has no quad primitive, so each polygon is "
                "drawn as a GL_TRIANGLE_FAN (policy hardware)");
        if (drawn != Polygonalization::hardware)
            notes.push_back(
                fmt::format("polygonalization {}: GL draws the triangles that policy makes, so the "
                            "software base uses {} too",
                            to_string(drawn), to_string(drawn)));
    }
    if (rasterized && spec.algorithm.fill_rule != FillRule::top_left)
        notes.push_back(
            fmt::format("the spec's fill rule {} is replaced by top_left (the hardware's) in the "
                        "software base",
                        to_string(spec.algorithm.fill_rule)));

    Frame gl_frame = render_gl(gl_spec, volume);
    Frame software = render_software(base, volume, nullptr, 0);
    const std::string driver = driver_of(gl_frame);
    std::vector<std::string> &summary = result.summary;
    std::vector<gl::MeasuredDifference> measured;
    json &report = result.report;
    report["spec"] = spec_name;
    report["resolved_spec"] = to_json(gl_spec);
    report["gl"] = {{"backend", gl_frame.backend_info}, {"stats", gl_frame.stats.to_json()}};
    report["software"] = {{"fill_rule", to_string(base.algorithm.fill_rule)},
                          {"polygonalization", to_string(base.algorithm.polygonalization)},
                          {"stats", software.stats.to_json()}};

    // (a) vertex records.
    bool records_pass = true;
    if (coherent) {
        gl::VertexRecordComparison records =
            gl::compare_vertex_records(gl_frame.vertex_records, software.vertex_records);
        records_pass = records.passed();
        report["vertex_records"] = records.to_json();
        report["vertex_records"]["applicable"] = true;
        gl::MeasuredDifference m{"vertex_records gl vs software", records.max_relative() > 0.0, {}};
        m.quantities["max_relative"] = records.max_relative();
        m.quantities["unmatched"] = double(records.only_in_gl + records.only_in_software);
        measured.push_back(m);
        summary.push_back(fmt::format(
            "(a) vertex records: {} matched of {} (GL) and {} (software), max relative "
            "difference {} (tolerance {} relative): {}",
            records.matched, records.gl_records, records.software_records, figure(records.max_relative()),
            figure(records.tolerance), records_pass ? "pass" : "FAIL"));
    } else {
        report["vertex_records"] = {{"applicable", false}, {"passed", true}};
        summary.push_back("(a) vertex records: not applicable (only coherent projection has them)");
    }

    // (b) the image, binned by edge distance.
    ImageMetrics image_metrics = compare_images(gl_frame.image, software.image);
    report["image"] = image_summary(image_metrics);
    gl::MeasuredDifference image_difference{
        preset_name + " gl vs software", max_abs(image_metrics) > 0.0, {}};
    image_difference.quantities["max_abs"] = max_abs(image_metrics);
    image_difference.quantities["rmse"] = overall_rmse(image_metrics);
    std::optional<Layer> distance;
    std::vector<double> limits = gl::kDefaultEdgeDistanceLimits;
    const bool slicing = preset == Preset::volume_texture;
    if (coherent) distance = gl::coherent_projection_edge_distance(gl_spec, volume, drawn);
    if (preset == Preset::splatting) distance = gl::splatting_edge_distance(gl_spec, volume);
    if (slicing) {
        // Slice edges lie on the box's faces, a fraction of a pixel apart on faces seen
        // obliquely, so nearly every pixel is within half a pixel of one: the bin that tells the
        // samples GL's snapped coverage may take or miss is the first 1/32 pixel (snapping moves
        // an edge by at most 1/512 pixel per coordinate).
        distance = gl::texture_slicing_edge_distance(gl_spec, volume);
        limits.insert(limits.begin() + 1, 1.0 / 32.0);
    }
    if (distance) {
        gl::EdgeBinnedDifference binned =
            gl::bin_difference_by_edge_distance(gl_frame.image, software.image, *distance, limits);
        report["image"]["edge_distance"] = binned.to_json();
        report["image"]["edge_distance"]["edges"] =
            coherent  ? fmt::format("triangle edges of polygonalization {}", to_string(drawn))
            : slicing ? std::string("slice polygons of the volume box")
                      : std::string("footprint quads");
        image_difference.quantities["max_abs_beyond_1px"] = binned.max_abs_beyond(1.0);
        image_difference.quantities["max_abs_beyond_2px"] = binned.max_abs_beyond(2.0);
        image_difference.quantities["share_within_1px"] = binned.share_within_1px();
        if (slicing) {
            image_difference.quantities["max_abs_beyond_1/32px"] = binned.max_abs_beyond(1.0 / 32.0);
            report["image"]["edge_distance"]["max_abs_beyond_1/32px"] = binned.max_abs_beyond(1.0 / 32.0);
        }
        if (slicing)
            summary.push_back(fmt::format(
                "(b) image: max |gl - software| {}, RMSE {}; beyond 1/32 pixel from every slice "
                "polygon edge at most {}",
                figure(max_abs(image_metrics)), figure(overall_rmse(image_metrics)),
                figure(binned.max_abs_beyond(1.0 / 32.0))));
        else
            summary.push_back(
                fmt::format("(b) image: max |gl - software| {}, RMSE {}; {:.2f}% of the total difference "
                            "within one pixel of an edge; beyond one pixel at most {}",
                            figure(max_abs(image_metrics)), figure(overall_rmse(image_metrics)),
                            100.0 * binned.share_within_1px(), figure(binned.max_abs_beyond(1.0))));
    } else {
        report["image"]["edge_distance"] = nullptr;
        summary.push_back(
            fmt::format("(b) image: max |gl - software| {}, RMSE {} (no projected polygons to bin by)",
                        figure(max_abs(image_metrics)), figure(overall_rmse(image_metrics))));
    }
    measured.push_back(image_difference);

    // (c) the triangulation GL makes, against the software's policies.
    if (coherent) {
        json policies = json::array();
        std::string best;
        double best_rmse = INFINITY, drawn_rmse = INFINITY;
        for (Polygonalization policy : {Polygonalization::tri_diag_02, Polygonalization::tri_diag_13,
                                        Polygonalization::coherent, Polygonalization::hardware}) {
            double rmse;
            if (policy == base.algorithm.polygonalization) {
                rmse = overall_rmse(image_metrics);
            } else {
                RenderSpec s = base;
                s.algorithm.polygonalization = policy;
                s.metrics.vertex_records = false;
                rmse = overall_rmse(
                    compare_images(gl_frame.image, render_software(s, volume, nullptr, 0).image));
            }
            policies.push_back({{"policy", to_string(policy)}, {"rmse", rmse}});
            if (rmse < best_rmse) {
                best_rmse = rmse;
                best = to_string(policy);
            }
            if (policy == drawn) drawn_rmse = rmse;
        }
        std::vector<std::string> tied;
        for (const auto &p : policies)
            if (p["rmse"].get<double>() == best_rmse) tied.push_back(p["policy"].get<std::string>());
        report["triangulation"] = {
            {"policies", policies},
            {"best", tied},
            {"drawn", to_string(drawn)},
            {"note", "tri_diag_02 and hardware make the same triangles (a fan from vertex 0)"}};
        gl::MeasuredDifference m{"triangulation, coherent_projection", drawn_rmse > best_rmse, {}};
        m.quantities["rmse_drawn_minus_best"] = drawn_rmse - best_rmse;
        measured.push_back(m);
        std::string list;
        for (const std::string &t : tied) list += (list.empty() ? "" : ", ") + t;
        summary.push_back(
            fmt::format("(c) triangulation: the GL image matches software {} best (RMSE {}); GL drew {}",
                        list, figure(best_rmse), to_string(drawn)));
    } else {
        report["triangulation"] = {{"applicable", false}};
    }

    // (d) RGBA8 against RGBA32F, both on GL.
    {
        RenderSpec other = gl_spec;
        other.metrics.vertex_records = false;
        other.backend.framebuffer =
            gl_spec.backend.framebuffer == Framebuffer::rgba32f ? Framebuffer::rgba8 : Framebuffer::rgba32f;
        Image other_image = render_gl(other, volume).image;
        const bool is8 = gl_spec.backend.framebuffer == Framebuffer::rgba8;
        ImageMetrics m =
            compare_images(is8 ? gl_frame.image : other_image, is8 ? other_image : gl_frame.image);
        report["framebuffer"] = image_summary(m);
        report["framebuffer"]["comparison"] = "rgba8 - rgba32f";
        gl::MeasuredDifference d{"rgba8 vs rgba32f, " + preset_name, max_abs(m) > 0.0, {}};
        d.quantities["max_abs"] = max_abs(m);
        d.quantities["rmse"] = overall_rmse(m);
        measured.push_back(d);
        summary.push_back(fmt::format("(d) rgba8 vs rgba32f: max {} ({} steps of 1/255), RMSE {}",
                                      figure(max_abs(m)), figure(max_abs(m) * 255.0),
                                      figure(overall_rmse(m))));
    }

    // (e) llvmpipe against softpipe.
    {
        const std::string other_driver = driver == "softpipe" ? "llvmpipe" : "softpipe";
        RenderSpec other = gl_spec;
        other.metrics.vertex_records = false;
        other.backend.gallium_driver = other_driver;
        try {
            Image other_image;
            std::string how;
            if (other.backend.context == GlContext::egl) {
                other_image = render_gl(other, volume).image;
                how = "in this process (EGL loads the driver at each eglInitialize)";
            } else {
                if (options.render_executable.empty())
                    throw std::runtime_error("OSMesa loads one driver per process, and no dvrcompare executable "
                                             "was given to render the other in a subprocess");
                const fs::path scratch = fs::temp_directory_path() /
                                         fmt::format("dvrcompare-verify-{:08x}", std::random_device()());
                try {
                    other_image = render_in_subprocess(other, options.render_executable, scratch);
                } catch (...) {
                    fs::remove_all(scratch);
                    throw;
                }
                fs::remove_all(scratch);
                how = "in a `dvrcompare render` subprocess (OSMesa loads its driver once per process)";
            }
            const bool soft_first = driver == "softpipe";
            ImageMetrics m = compare_images(soft_first ? gl_frame.image : other_image,
                                            soft_first ? other_image : gl_frame.image);
            report["gallium_driver"] = image_summary(m);
            report["gallium_driver"]["comparison"] = "softpipe - llvmpipe";
            report["gallium_driver"]["rendered"] = how;
            gl::MeasuredDifference d{"softpipe vs llvmpipe, " + preset_name, max_abs(m) > 0.0, {}};
            d.quantities["max_abs"] = max_abs(m);
            d.quantities["rmse"] = overall_rmse(m);
            measured.push_back(d);
            summary.push_back(fmt::format("(e) softpipe vs llvmpipe: max {}, RMSE {} ({} rendered {})",
                                          figure(max_abs(m)), figure(overall_rmse(m)), other_driver, how));
        } catch (const std::exception &e) {
            report["gallium_driver"] = {{"available", false}, {"reason", e.what()}};
            summary.push_back(fmt::format("(e) softpipe vs llvmpipe: not measured: {}", e.what()));
        }
    }

    // Against the list of known differences.
    std::vector<gl::DifferenceVerdict> verdicts = gl::check_expected(measured, expected_list);
    report["expected_differences_list"] = expected_name;
    json verdict_json = json::array();
    json unexpected = json::array();
    for (const gl::DifferenceVerdict &v : verdicts) {
        verdict_json.push_back(v.to_json());
        if (!v.expected) unexpected.push_back(v.comparison);
    }
    report["expected_differences"] = verdict_json;
    report["unexpected"] = unexpected;
    report["notes"] = notes;
    // An unexpected difference fails verify as failed vertex records do.
    const bool passed = records_pass && unexpected.empty();
    report["vertex_records_passed"] = records_pass;
    report["passed"] = passed;
    report["status"] = passed ? 0 : 1;
    if (unexpected.empty()) {
        summary.push_back("every difference measured is listed in " + expected_name);
    } else {
        for (const gl::DifferenceVerdict &v : verdicts)
            if (!v.expected)
                for (const std::string &r : v.reasons)
                    summary.push_back("UNEXPECTED " + v.comparison + ": " + r);
    }

    result.difference = scaled_difference(gl_frame.image, software.image);
    if (distance)
        result.over_edges =
            differences_over_edges(gl_frame.image, software.image, *distance, result.difference.shown_max);
    report["image"]["difference_picture"] = {{"magnify", result.difference.scale},
                                             {"white_at", result.difference.shown_max},
                                             {"rule", "|gl - software| * magnify, clamped; white at the 99th percentile "
                                                      "of the differing pixels' largest channel difference"}};
    result.headline = fmt::format(
        "verify {}: {} on GL ({}, {}, {}) against the software base ({}{})", spec_name, preset_name,
        to_string(gl_spec.backend.context), gl_frame.backend_info.value("renderer", std::string()),
        to_string(gl_spec.backend.framebuffer), to_string(base.algorithm.fill_rule),
        coherent ? ", " + std::string(to_string(base.algorithm.polygonalization)) : std::string());
    result.passed = passed;
    result.gl = std::move(gl_frame.image);
    result.software = std::move(software.image);
    return result;
}

#endif

}  // namespace dvr
