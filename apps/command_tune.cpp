// dvrcompare tune SPEC --max-rmse E -o DIR: the cheapest setting of the spec's algorithm (or of
// --algorithms) whose error against the reference stays within the bound (compare/tune.h).
#include "apps/commands.h"
#include "compare/output_directory.h"
#include "compare/tune.h"
#include "core/error.h"
#include "core/progress.h"
#include "core/spec.h"

#include <fmt/format.h>

#include <cstdio>
#include <filesystem>
#include <memory>

namespace dvr::cli {

int tune(const TuneOptions &options) {
    TuneRequest request;
    request.spec_path = options.spec;
    if (!options.max_rmse && !options.max_abs)
        throw_input_error("tune", "give the bound: --max-rmse E and/or --max-abs E (0-1 scale)");
    request.max_rmse = options.max_rmse;
    request.max_abs = options.max_abs;
    request.algorithms = options.algorithms;
    request.tolerance = options.tolerance;
    request.repetitions = options.repetitions;
    request.threads = options.threads;
    check_tune_request(request);
    print_spec_warnings(parse_spec_file(options.spec).warnings);
    // Checked and locked before the renderings, not after: a second tune into DIR fails at once.
    const OutputDirectoryLock lock(options.output_dir, "tune.json", "tune");
    // The number of candidates is not known ahead: the bar shows what is rendered (core/progress.h).
    Progress progress("tune");
    std::unique_ptr<Progress::Phase> phase;
    TuneRunOptions run;
    run.progress = [&](const std::string &what) {
        phase.reset();
        phase = std::make_unique<Progress::Phase>(progress, what);
        progress.advance();
    };
    TuneResult result = run_tune(request, run);
    phase.reset();
    progress.finish();
    write_tune_directory(options.output_dir, result);
    for (const TuneCandidate &c : result.candidates)
        fmt::print("{:<48} {:>9.4f} s  rmse {:.3e}  max {:.3e}  {}\n", c.label, c.seconds, c.error.rmse, c.error.max_abs,
                   c.meets ? "meets" : "over");
    if (!result.found) {
        std::fprintf(stderr, "dvrcompare: tune: no setting searched meets the bound (%s); the closest is listed in tune.json\n",
                     result.bound_text.c_str());
        return 1;
    }
    fmt::print("fastest within {}: {} ({:.4f} s, rmse {:.3e}, max {:.3e}; verified by rendering it again)\n",
               result.bound_text, result.winner.label, result.winner.seconds, result.verified_error.rmse,
               result.verified_error.max_abs);
    fmt::print("wrote {}\n", (std::filesystem::absolute(options.output_dir) / "spec.json").string());
    return 0;
}

}  // namespace dvr::cli
