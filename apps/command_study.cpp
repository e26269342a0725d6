// dvrcompare study STUDY.json -o DIR: the speed/accuracy trade of a scene across Table 1 (compare/study.h):
// every variant's points timed and scored against the reference, the Pareto front, convergence orders.
// The shorthand `study SPEC --steps 1,0.5,0.25` sweeps the step of the spec's own algorithm.
#include "apps/commands.h"
#include "compare/output_directory.h"
#include "compare/study.h"
#include "compare/study_report.h"
#include "core/error.h"
#include "core/progress.h"

#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>

namespace dvr::cli {

namespace {

std::string order_text(const StudyVariantResult &v) {
    if (!v.sweeps_step) return "";
    std::string s = v.fit.defined ? fmt::format("order {:.2f}", v.fit.order) : "no order";
    if (v.expected.applies) s += fmt::format(" (expected {:.0f})", v.expected.order);
    return s;
}

}  // namespace

int study(const StudyOptions &options) {
    namespace fs = std::filesystem;
    if (options.threads && *options.threads < 0) throw_input_error("--threads", "{} is negative", *options.threads);
    StudyFile file;
    if (!options.steps.empty()) {
        const double tolerance = options.tolerance.value_or(1e-6);
        if (!(tolerance > 0.0) || !(tolerance < 1.0)) throw_input_error("--tolerance", "{} is not in (0, 1)", tolerance);
        const int repetitions = options.repetitions.value_or(3);
        if (repetitions < 1) throw_input_error("--repetitions", "{} is not at least 1", repetitions);
        file = step_study(options.file, options.steps, tolerance, repetitions, options.threads.value_or(0));
    } else {
        if (options.tolerance)
            throw_input_error("--tolerance", "applies to the --steps shorthand only; a study file sets reference.tolerance");
        if (options.repetitions)
            throw_input_error("--repetitions", "applies to the --steps shorthand only; a study file sets repetitions");
        file = parse_study_file(options.file);
        if (options.threads) file.threads = *options.threads;
    }
    print_spec_warnings(file.scene_warnings);
    if (!options.peers.empty()) {
        if (!std::filesystem::is_regular_file(options.peers))
            throw_input_error("--peers", "\"{}\" is not a file", options.peers);
        file.peers_file = fs::absolute(options.peers).string();
    }
    // Checked and locked before the renderings, not after: a second study into DIR fails at once.
    const OutputDirectoryLock lock(options.output_dir, "study.json", "study");

    // A bar with the point being rendered and the time left, on a terminal only (core/progress.h).
    Progress progress("study");
    std::unique_ptr<Progress::Phase> phase;
    StudyRunOptions run;
    run.progress = [&](const std::string &what, int done, int total) {
        if (progress.total() == 0) progress.set_total(total);
        phase.reset();
        phase = std::make_unique<Progress::Phase>(progress, fmt::format("{}/{} {}", done + 1, total, what));
        if (done > static_cast<int>(progress.done())) progress.advance(done - progress.done());
    };
    StudyResult result = run_study(file, run);
    phase.reset();
    progress.finish();
    write_study_directory(options.output_dir, result);

    fmt::print("{}: reference tolerance {:g} ({:.3f} s), its estimated error {:.3g}\n", file.source_file,
               result.reference.tolerance, result.reference.seconds, result.reference.estimated_error.rmse);
    fmt::print("{:<44} {:>9} {:>9} {:>9} {:>11} {:>11} {:>6}\n", "point", "median s", "min s", "max s", "rmse",
               "max |diff|", "front");
    for (const StudyPointResult &p : result.points)
        fmt::print("{:<44} {:>9.4f} {:>9.4f} {:>9.4f} {:>11.3e} {:>11.3e} {:>6}\n", p.label, p.render.median,
                   p.render.minimum, p.render.maximum, p.error.rmse, p.error.max_abs, p.pareto ? "yes" : "");
    for (const StudyPeerResult &p : result.peers)
        fmt::print("{:<44} {:>9.4f} {:>9.4f} {:>9.4f} {:>11.3e} {:>11.3e} {:>6}\n", p.name, p.render.median,
                   p.render.minimum, p.render.maximum, p.error.rmse, p.error.max_abs, p.pareto ? "yes" : "");
    for (const StudyVariantResult &v : result.variants)
        if (v.sweeps_step) fmt::print("{}: {}\n", v.name, order_text(v));
    for (const std::string &w : result.warnings) std::fprintf(stderr, "dvrcompare: warning: %s\n", w.c_str());
    fmt::print("wrote {}\n", (fs::absolute(options.output_dir) / "study.html").string());
    return 0;
}

}  // namespace dvr::cli
