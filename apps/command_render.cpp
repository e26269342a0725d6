// dvrcompare render SPEC -o DIR: one rendering into a render directory.
#include "apps/commands.h"
#include "compare/output_directory.h"
#include "compare/render_job.h"

#include "core/spec.h"
#include "core/volume_io.h"

#include <fmt/format.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

namespace dvr::cli {

int render(const RenderOptions &options) {
    using clock = std::chrono::steady_clock;
    const auto start = clock::now();
    // Checked and locked before the rendering: a second render into the same directory fails at once.
    const OutputDirectoryLock lock(options.output_dir, "render.json", "render");
    RenderSpec spec = parse_spec_file(options.spec);
    print_spec_warnings(spec.warnings);
    const Volume volume = load_volume(spec.volume);
    const auto loaded = clock::now();
    RenderResult result = render_spec(std::move(spec), volume, options.threads);
    const auto rendered = clock::now();
    write_render_directory(options.output_dir, result);
    const auto written = clock::now();
    auto seconds = [](clock::duration d) { return std::chrono::duration<double>(d).count(); };
    const RenderStats &s = result.frame.stats;
    fmt::print("{}: {} {}x{} in {:.3f} s ({} cells visited, {} skipped as transparent, {} fragments, {} steps)\n",
               options.spec, to_string(result.spec.algorithm.preset), result.frame.image.width,
               result.frame.image.height, s.seconds, s.cells_visited, s.cells_skipped, s.fragments, s.steps);
    std::filesystem::path dir = std::filesystem::absolute(options.output_dir);
    fmt::print("wrote {}/image.png, image.exr, spec.resolved.json, render.json", dir.string());
    if (!result.frame.layers.empty()) fmt::print(", {} layers in layers/", result.frame.layers.size());
    if (!result.frame.probes.empty()) fmt::print(", probes.json, probes.csv");
    fmt::print("\n");
    // Where the process's time went (the whole process adds only start-up and exit to these).
    fmt::print("times: spec and volume loaded in {:.3f} s, rendered in {:.3f} s, written in {:.3f} s\n",
               seconds(loaded - start), seconds(rendered - loaded), seconds(written - rendered));
    // Probes that light few or no pixels (their entries in probes.json carry the same warning).
    for (const char *kind : {"pixel_probe", "cell_probe", "data_probe"})
        for (const nlohmann::json &entry : result.frame.probes.value(kind, nlohmann::json::array()))
            if (entry.contains("warning"))
                fmt::print(stderr, "dvrcompare: warning: metrics.{}: {}\n", kind, entry["warning"].get<std::string>());
    return 0;
}

}  // namespace dvr::cli
