// dvrcompare match SPEC IMAGE -o DIR: which algorithm made IMAGE. Renders SPEC's scene with the
// Table 1 simulations and the axes that distinguish them (compare/match.h), prints them ranked by
// their distance to the image, and writes DIR/match.json (every candidate), DIR/nearest/ (the
// nearest's render directory, with threshold layers) and DIR/report.html, report.json (the nearest
// against the image). The image is read with the conventions of `compare` (--alpha, --background,
// --transfer, --row-order). DIR is written whole or not at all.
#include <fmt/format.h>

#include <filesystem>

#include "apps/commands.h"
#include "io/foreign_image.h"
#include "compare/match.h"
#include "compare/output_directory.h"
#include "compare/render_job.h"
#include "compare/report.h"
#include "core/error.h"
#include "core/volume_io.h"

namespace dvr::cli {

namespace fs = std::filesystem;

int match(const MatchCommandOptions &options) {
    const ForeignImageConventions conventions = parse_image_conventions(options.conventions);
    // Checked and locked before the renderings, not after: a second writer fails at once.
    const OutputDirectoryLock lock(options.output_dir, "match.json", "match");
    ForeignImage image = read_foreign_image(options.image, conventions);
    const RenderSpec spec = parse_spec_file(options.spec);
    print_spec_warnings(spec.warnings);
    const Volume volume = load_volume(spec.volume);
    MatchOptions match_options;
    match_options.background = conventions.background;
    match_options.threads = options.threads;
    const MatchResult result = match_image(spec, volume, image.image, match_options);

    nlohmann::json json = result.to_json();
    json["image"] = image.description;
    json["spec"] = fs::absolute(options.spec).string();

    // The nearest against the image, as compare writes it.
    Frame shown = result.nearest.frame;
    if (conventions.background) shown.image = composite_over(shown.image, *conventions.background);
    Frame foreign;
    foreign.image = image.image;
    ReportOptions report_options;
    report_options.title = fmt::format("dvrcompare match: nearest ({}) versus {}", result.candidates.front().label,
                                       fs::path(options.image).filename().string());
    const FrameComparison comparison = compare_frames(shown, foreign, report_options);
    const ReportSide side_a{"nearest: " + result.candidates.front().label, result.nearest.resolved, &shown};
    const ReportSide side_b{fs::path(options.image).filename().string() + " (image)", nullptr, &foreign};
    nlohmann::json report = make_report_json(side_a, side_b, comparison, report_options);
    report["b"]["foreign_image"] = image.description;

    write_directory_atomically(options.output_dir, "match.json", "match", [&](const fs::path &dir) {
        write_report_json((dir / "match.json").string(), json);
        write_report_json((dir / "report.json").string(), report);
        // The comparison page of the nearest against the image, with the ranking above it.
        std::string html = make_report_html(side_a, side_b, comparison, report_options);
        const std::size_t images = html.find("<h2>Images</h2>");
        html.insert(images == std::string::npos ? html.size() : images, match_ranking_html(result));
        write_text_file_atomic((dir / "report.html").string(), html);
        write_render_directory((dir / "nearest").string(), result.nearest);
    });

    fmt::print("{}: {} x {}, {}\n", options.image, image.image.width, image.image.height,
               result.alpha_compared ? "RMSE over r, g, b, a"
                                     : "RMSE over r, g, b, both composited over the background");
    fmt::print("{:>4}  {:>11}  {:>11}  {}\n", "rank", "RMSE", "max |diff|", "candidate");
    for (std::size_t n = 0; n < result.candidates.size(); ++n) {
        const MatchCandidate &c = result.candidates[n];
        // Equal distances are ties: the candidates render the same image here (e.g. shear-warp and
        // ray casting at the grid spacing for an axis-aligned view).
        const bool tie = n > 0 && c.rmse == result.candidates[n - 1].rmse;
        fmt::print("{:>4}  {:>11.4e}  {:>11.4e}  {}{}\n", n + 1, c.rmse, c.max_abs_difference, c.label,
                   tie ? "  (tie)" : "");
    }
    if (!result.nearest_against_runner_up.is_null()) {
        const nlohmann::json &d = result.nearest_against_runner_up;
        fmt::print("nearest against the runner-up of another preset ({}):\n", d["b"].get<std::string>());
        for (const auto &layer : d["layers"]) {
            const auto &s = layer["difference"]["statistics"];
            auto num = [](const nlohmann::json &v) { return v.is_number() ? fmt::format("{:.4g}", v.get<double>()) : std::string("-"); };
            fmt::print("  layer {}: nearest - runner-up average {} min {} max {}; only nearest {}, only runner-up {}\n",
                       layer["name"].get<std::string>(), num(s["average"]), num(s["minimum"]), num(s["maximum"]),
                       layer["difference"].value("count_only_a", 0), layer["difference"].value("count_only_b", 0));
        }
    }
    fmt::print("wrote {}/match.json, report.html, report.json, nearest/\n", fs::absolute(options.output_dir).string());
    return 0;
}

}  // namespace dvr::cli
