// Speed of splatting in the software base on examples/specs/stent_splatting.json (the CT volume,
// 256x256, orthographic): the default (footprint table, voxel order), the exact footprint, and
// Westover's sheets. Run: build/bench/splatting_bench (--benchmark_filter=Table to pick one);
// the argument is the thread count (0: all cores).
#include <benchmark/benchmark.h>

#include <string>

#include "compare/render_job.h"
#include "core/volume_io.h"

namespace {

using namespace dvr;

void splatting_benchmark(benchmark::State &state, Footprint footprint, SplatOrder order) {
    RenderSpec spec = parse_spec_file(std::string(DVR_SOURCE_DIR) + "/examples/specs/stent_splatting.json");
    spec.metrics = MetricsSpec{};
    spec.algorithm.footprint = footprint;
    spec.algorithm.splat_order = order;
    Volume volume = load_volume(spec.volume);
    resolve_with_volume(spec, volume);
    std::int64_t steps = 0, fragments = 0, visited = 0;
    for (auto _ : state) {
        RenderResult r = render_spec(spec, volume, int(state.range(0)));
        steps = r.frame.stats.steps;
        fragments = r.frame.stats.fragments;
        visited = r.frame.stats.cells_visited;
        benchmark::DoNotOptimize(r.frame.image.pixels.data());
    }
    state.counters["splats"] = double(visited);
    state.counters["fragments"] = double(fragments);
    state.counters["steps"] = double(steps);
    state.counters["fragments_per_s"] =
        benchmark::Counter(double(fragments), benchmark::Counter::kIsIterationInvariantRate);
}

void StentSplattingTable(benchmark::State &state) {
    splatting_benchmark(state, Footprint::table, SplatOrder::voxel);
}
void StentSplattingExact(benchmark::State &state) {
    splatting_benchmark(state, Footprint::exact, SplatOrder::voxel);
}
void StentSplattingSheets(benchmark::State &state) {
    splatting_benchmark(state, Footprint::table, SplatOrder::sheet);
}
BENCHMARK(StentSplattingTable)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);
BENCHMARK(StentSplattingExact)->Arg(0)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(StentSplattingSheets)->Arg(0)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
