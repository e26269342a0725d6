// Speed of the software base on the bundled specs. Run: build/bench/render_bench
// (--benchmark_filter=Stent to pick one). Figures are recorded in README.md.
#include "compare/render_job.h"
#include "core/volume_io.h"
#include "software/render_software.h"

#include <benchmark/benchmark.h>

#include <string>

namespace {

using namespace dvr;

void render_spec_benchmark(benchmark::State &state, const std::string &spec_file, bool with_metrics) {
    RenderSpec spec = parse_spec_file(std::string(DVR_SOURCE_DIR) + "/examples/specs/" + spec_file);
    if (!with_metrics) spec.metrics = MetricsSpec{};
    Volume volume = load_volume(spec.volume);
    resolve_with_volume(spec, volume);
    RenderSpec run = spec;
    std::int64_t steps = 0, fragments = 0, visited = 0;
    for (auto _ : state) {
        RenderResult r = render_spec(run, volume, int(state.range(0)));
        steps = r.frame.stats.steps;
        fragments = r.frame.stats.fragments;
        visited = r.frame.stats.cells_visited;
        benchmark::DoNotOptimize(r.frame.image.pixels.data());
    }
    state.counters["steps"] = double(steps);
    state.counters["fragments"] = double(fragments);
    state.counters["cells_visited"] = double(visited);
    state.counters["steps_per_s"] = benchmark::Counter(double(steps), benchmark::Counter::kIsIterationInvariantRate);
}

// examples/specs/stent_bench.json: the CT volume filling 512x512, step 0.5.
void StentBenchRaycast(benchmark::State &state) { render_spec_benchmark(state, "stent_bench.json", false); }
BENCHMARK(StentBenchRaycast)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);

// The same with the metrics of stent_metrics.json (thresholds and probes) collected.
void StentMetrics(benchmark::State &state) { render_spec_benchmark(state, "stent_metrics.json", true); }
void StentMetricsOff(benchmark::State &state) { render_spec_benchmark(state, "stent_metrics.json", false); }
BENCHMARK(StentMetrics)->Arg(0)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(StentMetricsOff)->Arg(0)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
