// dvrcompare compare A B -o DIR: A and B are spec files (rendered here), render directories (read
// back) or image files another renderer made (read through OpenImageIO with the stated conventions:
// --alpha, --background, --transfer, --row-order; compare/foreign_image.h). Writes DIR/report.json, DIR/report.html (self-contained), the difference images
// (difference.png: |A - B| x magnify, difference_signed.png, difference.exr: A - B in float), the
// A - B metric layers (layers/NAME.exr), and for each side rendered here its render directory
// (a/, b/). DIR is written whole or not at all.
// Exit status: without --fail, 0 when the images are identical and 1 when they differ (as diff);
// with --fail T, 1 when more than --failpercent % of the pixels differ by more than T in some
// channel. --warn T only prints how many pixels differ by more than T. Bad input: 2.
#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <optional>
#include <random>

#include "apps/commands.h"
#include "io/foreign_image.h"
#include "compare/output_directory.h"
#include "compare/render_job.h"
#include "compare/report.h"
#include "core/error.h"
#include "io/exr_file.h"
#include "io/png_file.h"

namespace dvr::cli {
namespace {

namespace fs = std::filesystem;

// One side: rendered from a spec file, read from a render directory, or another renderer's image.
struct Side {
    std::string source;                  // the path given on the command line
    bool rendered = false;               // true: rendered here from a spec file
    bool foreign = false;                // true: an image file another renderer made
    std::optional<RenderResult> result;  // when rendered
    nlohmann::json resolved;
    nlohmann::json foreign_description;  // when foreign: the file and the conventions applied
    Frame frame;
    std::string name;
};

bool is_spec_path(const std::string &path) {
    const std::string extension = fs::path(path).extension().string();
    return extension == ".json" || extension == ".JSON";
}

Side load_side(const std::string &path, int threads, const ForeignImageConventions &conventions) {
    Side side;
    side.source = path;
    // Neither a directory nor a .json spec: an image file (any format OpenImageIO reads).
    if (!fs::is_directory(path) && !is_spec_path(path)) {
        ForeignImage image = read_foreign_image(path, conventions);
        side.foreign = true;
        side.frame.image = std::move(image.image);
        side.foreign_description = std::move(image.description);
        side.name = fs::path(path).filename().string() + " (image)";
        return side;
    }
    if (is_render_directory(path)) {
        RenderDirectory dir = read_render_directory(path);
        side.resolved = std::move(dir.resolved);
        side.frame = std::move(dir.frame);
    } else {
        if (fs::is_directory(path))
            throw_input_error(path, "is a directory but not a render directory (no render.json)");
        side.rendered = true;
        side.result = render_spec_file(path, threads);
        print_spec_warnings(side.result->spec.warnings);
        side.resolved = side.result->resolved;
        side.frame = side.result->frame;
    }
    fs::path p(path);
    std::string stem = p.filename().empty() ? p.parent_path().filename().string() : p.stem().string();
    if (side.resolved.is_object() && side.resolved.contains("algorithm") &&
        side.resolved["algorithm"].contains("preset")) {
        const std::string preset = side.resolved["algorithm"]["preset"].get<std::string>();
        if (preset != stem) stem += " (" + preset + ")";
    }
    side.name = stem;
    return side;
}

// A - B in float RGBA (for EXR; not clamped, not magnified).
Image signed_difference(const Image &a, const Image &b) {
    Image d(a.width, a.height);
    for (std::size_t i = 0; i < a.pixels.size(); ++i) d.pixels[i] = a.pixels[i] - b.pixels[i];
    return d;
}

// A layer name as a file name: path separators and other odd characters become '_'.
std::string file_stem(const std::string &name) {
    std::string out = name;
    for (char &c : out) {
        if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-')) c = '_';
    }
    return out.empty() ? "layer" : out;
}

std::string figure(double v) {
    return std::isnan(v) ? "-" : std::isinf(v) ? "inf" : fmt::format("{:.6g}", v);
}

void print_summary(const Side &a, const Side &b, const FrameComparison &c) {
    auto side_line = [](const char *which, const Side &s) {
        fmt::print("{}: {} {}, {}x{}", which, s.rendered ? "rendered" : s.foreign ? "read image" : "read", s.source,
                   s.frame.image.width, s.frame.image.height);
        if (s.rendered) fmt::print(" in {:.3f} s", s.frame.stats.seconds);
        fmt::print("\n");
    };
    side_line("A", a);
    side_line("B", b);
    const ImageMetrics &m = c.image_metrics;
    fmt::print("{:>8} {:>12} {:>12} {:>12} {:>12} {:>14} {:>10} {:>10}\n", "channel", "MSE", "RMSE",
               "MSE(255)", "RMSE(255)", "max |A-B|", "PSNR dB", "SSIM");
    for (int ch = 0; ch < 4; ++ch) {
        const ChannelMetrics &cm = m.channels[static_cast<std::size_t>(ch)];
        fmt::print(
            "{:>8} {:>12} {:>12} {:>12} {:>12} {:>14} {:>10} {:>10}\n", kChannelNames[ch], figure(cm.mse),
            figure(cm.rmse), figure(cm.mse_255), figure(cm.rmse_255),
            fmt::format("{} ({},{})", figure(cm.max_abs_difference), cm.max_location.x, cm.max_location.y),
            figure(cm.psnr_db), figure(cm.ssim));
    }
    for (const LayerComparison &lc : c.layers) {
        const LayerStatistics &s = lc.difference.statistics;
        fmt::print(
            "layer {}: A-B average {} min {} max {} std {} over {} pixels; only A {}, only B {}; "
            "correlation {}{}\n",
            lc.name, figure(s.average), figure(s.minimum), figure(s.maximum), figure(s.standard_deviation),
            lc.difference.count_both, lc.difference.count_only_a, lc.difference.count_only_b,
            figure(lc.correlation.value), lc.correlation.defined() ? "" : " (" + lc.correlation.reason + ")");
    }
    for (const std::string &n : c.layers_only_in_a) fmt::print("layer {}: only in A\n", n);
    for (const std::string &n : c.layers_only_in_b) fmt::print("layer {}: only in B\n", n);
}

}  // namespace

int compare(const CompareOptions &options) {
    std::optional<double> magnify;  // none: auto
    if (options.magnify != "auto") {
        std::size_t used = 0;
        try {
            magnify = std::stod(options.magnify, &used);
        } catch (const std::exception &) {
            used = 0;
        }
        if (options.magnify.empty() || used != options.magnify.size() || !(*magnify > 0.0) || !std::isfinite(*magnify))
            throw_input_error("--magnify", "\"{}\" is not a positive number or auto", options.magnify);
    }
    if (options.fail_percent < 0.0 || options.fail_percent > 100.0) {
        throw_input_error("--failpercent", "{} is not a percentage in [0, 100]", options.fail_percent);
    }
    if (options.threads < 0) throw_input_error("--threads", "{} is not >= 0 (0: all cores)", options.threads);
    const OutputDirectoryLock lock(options.output_dir, "report.json", "comparison");  // before any rendering
    const ForeignImageConventions conventions = parse_image_conventions(options.conventions);
    Side a = load_side(options.a, options.threads, conventions);
    Side b = load_side(options.b, options.threads, conventions);
    if (!a.foreign && !b.foreign && options.conventions.any_given())
        throw_input_error("--alpha, --background, --transfer, --row-order",
                          "apply to image files only, and neither {} nor {} is one", options.a, options.b);
    // Over a background both sides are compared as a viewer sees them: composited over that colour.
    if (conventions.background) {
        for (Side *side : {&a, &b})
            if (!side->foreign) side->frame.image = composite_over(side->frame.image, *conventions.background);
    }
    const Image &ia = a.frame.image, &ib = b.frame.image;
    if (ia.width != ib.width || ia.height != ib.height)
        throw_input_error(options.b, "its image is {}x{} but A's ({}) is {}x{}: compare needs two images of one "
                                     "size (view.width and view.height)",
                          ib.width, ib.height, options.a, ia.width, ia.height);

    ReportOptions report_options;
    report_options.title = fmt::format("dvrcompare: {} versus {}", a.name, b.name);
    report_options.magnify = magnify ? *magnify : auto_magnify(ia, ib);
    // The report always counts the default tolerances; --fail and --warn add theirs.
    std::vector<double> &tolerances = report_options.image.tolerances;
    const auto tolerance_index = [&](double t) {
        const auto it = std::find(tolerances.begin(), tolerances.end(), t);
        if (it != tolerances.end()) return static_cast<std::size_t>(it - tolerances.begin());
        tolerances.push_back(t);
        return tolerances.size() - 1;
    };
    const std::size_t fail_at = options.fail >= 0.0 ? tolerance_index(options.fail) : 0;
    const std::size_t warn_at = options.warn >= 0.0 ? tolerance_index(options.warn) : 0;

    const FrameComparison comparison = compare_frames(a.frame, b.frame, report_options);
    const ReportSide side_a{a.name, a.resolved, &a.frame};
    const ReportSide side_b{b.name, b.resolved, &b.frame};
    nlohmann::json report = make_report_json(side_a, side_b, comparison, report_options);
    report["a"]["source"] = fs::absolute(a.source).string();
    report["b"]["source"] = fs::absolute(b.source).string();
    for (const auto &[key, side] : {std::pair{"a", &a}, std::pair{"b", &b}})
        if (side->foreign) report[key]["foreign_image"] = side->foreign_description;
    if (conventions.background)
        report["composited_over_background"] = {conventions.background->x, conventions.background->y,
                                                conventions.background->z};

    const ImageMetrics &m = comparison.image_metrics;
    const std::int64_t pixels = static_cast<std::int64_t>(m.width) * m.height;
    int status = 0;
    std::string verdict;
    if (options.fail >= 0.0) {
        const std::int64_t over = m.pixels_over_tolerance[fail_at];
        const double percent =
            pixels > 0 ? 100.0 * static_cast<double>(over) / static_cast<double>(pixels) : 0.0;
        status = percent > options.fail_percent ? 1 : 0;
        verdict = fmt::format("{}: {} pixels ({:.4g}%) differ by more than {:g} (allowed: {:g}%)",
                              status ? "FAIL" : "PASS", over, percent, options.fail, options.fail_percent);
    } else {
        bool identical = true;
        for (const ChannelMetrics &cm : m.channels) identical = identical && cm.identical();
        status = identical ? 0 : 1;
        verdict = identical ? "identical images" : "the images differ";
    }
    report["verdict"] = {{"status", status},
                         {"text", verdict},
                         {"fail", options.fail},
                         {"fail_percent", options.fail_percent},
                         {"warn", options.warn}};

    write_directory_atomically(options.output_dir, "report.json", "comparison", [&](const fs::path &dir) {
        write_report_json((dir / "report.json").string(), report);
        write_report_html((dir / "report.html").string(), side_a, side_b, comparison, report_options);
        if (m.width > 0 && m.height > 0) {
            write_png((dir / "difference.png").string(),
                      difference_image(a.frame.image, b.frame.image, report_options.magnify, false));
            write_png((dir / "difference_signed.png").string(),
                      difference_image(a.frame.image, b.frame.image, report_options.magnify, true));
            write_exr((dir / "difference.exr").string(), signed_difference(a.frame.image, b.frame.image));
        }
        if (!comparison.layers.empty()) fs::create_directories(dir / "layers");
        for (const LayerComparison &lc : comparison.layers) {
            Layer layer = lc.difference.layer;
            layer.name = lc.name;  // the channel keeps the metric's name; the file says it is A - B
            write_layer_exr((dir / "layers" / (file_stem(lc.name) + ".difference.exr")).string(), layer);
        }
        if (a.rendered) write_render_directory((dir / "a").string(), *a.result);
        if (b.rendered) write_render_directory((dir / "b").string(), *b.result);
    });

    print_summary(a, b, comparison);
    if (options.warn >= 0.0 && m.pixels_over_tolerance[warn_at] > 0) {
        fmt::print("WARNING: {} pixels differ by more than {:g}\n", m.pixels_over_tolerance[warn_at],
                   options.warn);
    }
    fmt::print("{}\n", verdict);
    fmt::print(
        "wrote {}/report.html, report.json, difference.png, difference_signed.png, difference.exr{}{}\n",
        fs::absolute(options.output_dir).string(), comparison.layers.empty() ? "" : ", layers/",
        a.rendered || b.rendered ? ", render directories a/ b/ of the sides rendered here" : "");
    return status;
}

}  // namespace dvr::cli
