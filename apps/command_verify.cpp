// `dvrcompare verify SPEC -o DIR`: the GL hardware path against the software base for one spec
// (the procedure: compare/verify_job.h). DIR/verify.json and DIR/verify.html (plus gl.png,
// software.png, difference.png scaled to what it shows, difference_edges.png: the differing pixels
// over the polygon edges) are written whole or not at all.
// Exit status: 0 when the vertex records pass (or do not apply) and every measured difference is
// expected, 1 when they fail or a difference is unexpected (as dEQP fails a test), 2 on bad input.
#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "apps/commands.h"
#include "compare/output_directory.h"
#include "compare/verify_job.h"
#include "core/error.h"
#include "core/spec.h"
#include "core/volume_io.h"

namespace dvr::cli {

int verify(const VerifyOptions &options) {
    namespace fs = std::filesystem;
    const OutputDirectoryLock lock(options.output_dir, "verify.json", "verify");  // before any rendering
    VerifyJobOptions job;
    if (!options.expected_differences.empty()) {
        std::ifstream in(options.expected_differences);
        if (!in) throw_input_error(options.expected_differences, "cannot read the list of expected differences");
        std::stringstream text;
        text << in.rdbuf();
        job.expected_differences_text = text.str();
        job.expected_differences_name = options.expected_differences;
    }
    // OSMesa loads one driver per process: the other is rendered by this program in a subprocess.
    job.render_executable = fs::read_symlink("/proc/self/exe").string();
    RenderSpec spec = parse_spec_file(options.spec);
    print_spec_warnings(spec.warnings);
    const Volume volume = load_volume(spec.volume);
    const VerifyResult result = run_verify(std::move(spec), volume, job);
    write_directory_atomically(options.output_dir, "verify.json", "verify",
                               [&](const fs::path &dir) { write_verify_directory(dir.string(), result); });

    fmt::print("{}\n", result.headline);
    for (const std::string &n : result.notes) fmt::print("note: {}\n", n);
    for (const std::string &line : result.summary) fmt::print("{}\n", line);
    fmt::print("wrote {}/verify.json, verify.html, gl.png, software.png, difference.png{}\n", options.output_dir,
               result.over_edges ? ", difference_edges.png" : "");
    fmt::print("{}\n", result.passed ? "verify: pass" : "verify: FAIL");
    return result.passed ? 0 : 1;
}

}  // namespace dvr::cli
