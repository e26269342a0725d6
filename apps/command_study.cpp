// dvrcompare study SPEC --steps 1,0.5,0.25 -o DIR: the speed/accuracy trade of one algorithm. Renders
// the spec's `reference` (the same volume, transfer function and view; adaptive, float64) once, then
// the spec at each step, and tabulates render time against the error (RMSE and max on the 0-1
// scale, per channel) with the measured order of convergence between successive steps.
#include "apps/commands.h"
#include "compare/image_metrics.h"
#include "compare/output_directory.h"
#include "compare/render_job.h"
#include "compare/report.h"
#include "core/error.h"
#include "core/volume_io.h"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>

namespace dvr::cli {

int study(const StudyOptions &options) {
    if (options.steps.empty()) throw_input_error("--steps", "expected at least one step");
    for (double s : options.steps)
        if (!(s > 0.0)) throw_input_error("--steps", "{} is not a positive step (world units)", s);
    if (!(options.tolerance > 0.0)) throw_input_error("--tolerance", "{} is not positive", options.tolerance);
    namespace fs = std::filesystem;
    check_output_directory(options.output_dir, "study.json", "study");

    RenderSpec spec = parse_spec_file(options.spec);
    Volume volume = load_volume(spec.volume);

    RenderSpec reference = spec;
    reference.algorithm = preset_defaults(Preset::reference);
    reference.algorithm.tolerance = options.tolerance;
    reference.volume.data_model = DataModel::cell;
    reference.backend = BackendSpec{};
    reference.metrics = MetricsSpec{};
    RenderResult ref = render_spec(reference, volume, options.threads);

    nlohmann::json rows = nlohmann::json::array();
    fmt::print("{}: {} against reference (tolerance {:g}, {:.3f} s)\n", options.spec,
               to_string(spec.algorithm.preset), options.tolerance, ref.frame.stats.seconds);
    fmt::print("{:>10} {:>10} {:>12} {:>12} {:>10}\n", "step", "seconds", "rmse (rgba)", "max |diff|", "order");
    double previous_error = NAN, previous_step = NAN;
    for (double step : options.steps) {
        RenderSpec s = spec;
        s.algorithm.step = step;
        s.metrics = MetricsSpec{};
        RenderResult r = render_spec(s, volume, options.threads);
        ImageMetrics m = compare_images(r.frame.image, ref.frame.image);
        double rmse = 0.0, max_diff = 0.0;
        for (const ChannelMetrics &c : m.channels) {
            rmse = std::max(rmse, c.rmse);
            max_diff = std::max(max_diff, c.max_abs_difference);
        }
        double order = std::isnan(previous_error) || rmse <= 0.0
                           ? NAN
                           : std::log(previous_error / rmse) / std::log(previous_step / step);
        fmt::print("{:>10g} {:>10.3f} {:>12.3e} {:>12.3e} {:>10}\n", step, r.frame.stats.seconds, rmse, max_diff,
                   std::isnan(order) ? std::string("") : fmt::format("{:.2f}", order));
        rows.push_back({{"step", step},
                        {"seconds", r.frame.stats.seconds},
                        {"steps", r.frame.stats.steps},
                        {"rmse_max_channel", rmse},
                        {"max_abs_difference", max_diff},
                        {"order", std::isnan(order) ? nlohmann::json(nullptr) : nlohmann::json(order)},
                        {"metrics", m.to_json()}});
        previous_error = rmse;
        previous_step = step;
    }
    nlohmann::json study = {{"spec", fs::absolute(options.spec).string()},
                            {"resolved", to_json(spec)},
                            {"reference", {{"tolerance", options.tolerance}, {"seconds", ref.frame.stats.seconds}}},
                            {"rows", rows}};
    fs::create_directories(options.output_dir);
    write_text_file_atomic((fs::path(options.output_dir) / "study.json").string(), study.dump(2) + "\n");
    fmt::print("wrote {}\n", (fs::absolute(options.output_dir) / "study.json").string());
    return 0;
}

}  // namespace dvr::cli
