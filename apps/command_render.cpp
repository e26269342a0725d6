// dvrcompare render SPEC -o DIR: one rendering into a render directory.
#include "apps/commands.h"
#include "compare/render_job.h"

#include <fmt/format.h>

#include <filesystem>

namespace dvr::cli {

int render(const RenderOptions &options) {
    RenderResult result = render_spec_file(options.spec, options.threads);
    write_render_directory(options.output_dir, result);
    const RenderStats &s = result.frame.stats;
    fmt::print("{}: {} {}x{} in {:.3f} s ({} cells visited, {} skipped as transparent, {} fragments, {} steps)\n",
               options.spec, to_string(result.spec.algorithm.preset), result.frame.image.width,
               result.frame.image.height, s.seconds, s.cells_visited, s.cells_skipped, s.fragments, s.steps);
    std::filesystem::path dir = std::filesystem::absolute(options.output_dir);
    fmt::print("wrote {}/image.png, image.exr, spec.resolved.json, render.json", dir.string());
    if (!result.frame.layers.empty()) fmt::print(", {} layers in layers/", result.frame.layers.size());
    if (!result.frame.probes.empty()) fmt::print(", probes.json, probes.csv");
    fmt::print("\n");
    return 0;
}

}  // namespace dvr::cli
