// Speed of the GL hardware path (llvmpipe on offscreen Mesa) against the software base, on the CT
// stent at 512 x 512 (examples/specs/stent_bench.json, with each preset's defaults), each GL
// benchmark beside the software base on the same spec in one run. Run: build/bench/gl_bench
// (LP_NUM_THREADS sets llvmpipe's threads; --benchmark_filter=Gl to pick). One context serves
// every iteration; each iteration uploads the volume (or walks the cells and streams their
// triangles, or uploads the splats), draws and reads the image back. The *Frame benchmarks take
// the frame's size and whether its programs are built again every frame (as before they were
// kept in the context) or kept. GlRaycastMriTop times the ray caster on the MRI head from the top
// (examples/specs/mri_head_top.json) at steps 0.5, 0.6, 0.7, 2 and 8, with and without early termination
// and empty-space skipping, and counts every thread's CPU time per frame (process_cpu_s).
#include <benchmark/benchmark.h>

#include <sys/resource.h>

#include <memory>
#include <string>

#include "core/volume_io.h"
#include "gl/context.h"
#include "gl/program_cache.h"
#include "gl/render_gl.h"
#include "software/render_software.h"

namespace {

using namespace dvr;

RenderSpec stent_spec(Preset preset, BackendName backend) {
    RenderSpec spec = parse_spec_file(std::string(DVR_SOURCE_DIR) + "/examples/specs/stent_bench.json");
    spec.algorithm.preset = preset;
    if (preset == Preset::coherent_projection || preset == Preset::splatting) {
        // The preset's own defaults (colour interpolation, cell faces or splats).
        spec.algorithm = preset_defaults(preset);
        spec.volume.data_model = preset_data_model(preset);
    }
    if (preset == Preset::volume_texture) {
        spec.algorithm.interpolation = Interpolation::color;
        spec.algorithm.sampling = Sampling::slices;
        spec.algorithm.sampling_origin = SamplingOrigin::eye;
    }
    spec.backend.name = backend;
    return spec;
}

const Volume &stent_volume(RenderSpec &spec) {
    static const Volume volume = [&] {
        VolumeSpec v = spec.volume;
        return load_volume(v);
    }();
    resolve_with_volume(spec, volume);
    return volume;
}

// A context of `kind` for a benchmark's frames; null, with the benchmark
// skipped and the reason given, when it cannot be made.
std::unique_ptr<gl::GlContext> make_context(benchmark::State &state, GlContext kind) {
    try {
        return gl::GlContext::create(kind, 64, 64);
    } catch (const std::exception &e) {
        state.SkipWithError(e.what());
        return nullptr;
    }
}

void gl_benchmark(benchmark::State &state, Preset preset, GlContext kind) {
    RenderSpec spec = stent_spec(preset, BackendName::gl);
    const Volume &volume = stent_volume(spec);
    std::unique_ptr<gl::GlContext> context = make_context(state, kind);
    if (!context) return;
    std::int64_t fragments = 0, cells = 0;
    for (auto _ : state) {
        Frame frame = render_gl(spec, volume, *context);
        fragments = frame.stats.fragments;
        cells = frame.stats.cells_visited;
        benchmark::DoNotOptimize(frame.image.pixels.data());
    }
    state.counters["fragments"] = double(fragments);
    state.counters["cells"] = double(cells);
    state.SetLabel(context->info().renderer);
}

// render_gl per frame at size x size, the context's programs kept across frames (rebuild 0) or
// built again every frame (rebuild 1: what every frame paid before the programs were cached).
void frame_benchmark(benchmark::State &state, Preset preset) {
    RenderSpec spec = stent_spec(preset, BackendName::gl);
    spec.view.width = spec.view.height = int(state.range(0));
    const bool rebuild = state.range(1) != 0;
    const Volume &volume = stent_volume(spec);
    std::unique_ptr<gl::GlContext> context = make_context(state, GlContext::egl);
    if (!context) return;
    render_gl(spec, volume, *context);  // warm: the first frame builds the programs either way
    for (auto _ : state) {
        if (rebuild) context->programs().clear();
        Frame frame = render_gl(spec, volume, *context);
        benchmark::DoNotOptimize(frame.image.pixels.data());
    }
    state.counters["programs_built"] = double(context->programs().builds());
}

double process_cpu_seconds() {
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    auto seconds = [](const timeval &t) { return double(t.tv_sec) + 1e-6 * double(t.tv_usec); };
    return seconds(usage.ru_utime) + seconds(usage.ru_stime);
}

// The GL ray caster per frame on the MRI head seen from the top (examples/specs/mri_head_top.json,
// 512 x 512, data interpolation), as scripts/bench_vs_vtk.sh times it: at step range(0) / 1000,
// early termination at 1 - 1/255 where range(1) is 1, empty-space skipping where range(2) is 1.
void mri_top_benchmark(benchmark::State &state) {
    static RenderSpec base = parse_spec_file(std::string(DVR_SOURCE_DIR) + "/examples/specs/mri_head_top.json");
    static const Volume volume = [] {
        VolumeSpec v = base.volume;
        return load_volume(v);
    }();
    RenderSpec spec = base;
    spec.backend.name = BackendName::gl;
    spec.algorithm.step = double(state.range(0)) / 1000.0;
    if (state.range(1) != 0) spec.algorithm.early_termination = 1.0 - 1.0 / 255.0;
    spec.backend.empty_space_skipping = state.range(2) != 0;
    resolve_with_volume(spec, volume);
    std::unique_ptr<gl::GlContext> context = make_context(state, GlContext::egl);
    if (!context) return;
    render_gl(spec, volume, *context);  // warm-up, as VTK's harness renders once first
    const double cpu_start = process_cpu_seconds();
    for (auto _ : state) {
        Frame frame = render_gl(spec, volume, *context);
        benchmark::DoNotOptimize(frame.image.pixels.data());
    }
    // Every thread's CPU time (llvmpipe's included) per frame: steadier than the wall time on a
    // shared machine.
    state.counters["process_cpu_s"] =
        benchmark::Counter((process_cpu_seconds() - cpu_start) / double(state.iterations()));
}

void software_benchmark(benchmark::State &state, Preset preset) {
    RenderSpec spec = stent_spec(preset, BackendName::software);
    const Volume &volume = stent_volume(spec);
    std::int64_t fragments = 0, cells = 0;
    for (auto _ : state) {
        Frame frame = render_software(spec, volume, nullptr, int(state.range(0)));
        fragments = frame.stats.fragments;
        cells = frame.stats.cells_visited;
        benchmark::DoNotOptimize(frame.image.pixels.data());
    }
    state.counters["fragments"] = double(fragments);
    state.counters["cells"] = double(cells);
}

void GlRaycastEgl(benchmark::State &state) { gl_benchmark(state, Preset::raycast, GlContext::egl); }
void GlRaycastOsmesa(benchmark::State &state) { gl_benchmark(state, Preset::raycast, GlContext::osmesa); }
void GlVolumeTextureEgl(benchmark::State &state) {
    gl_benchmark(state, Preset::volume_texture, GlContext::egl);
}
void GlCoherentProjectionEgl(benchmark::State &state) {
    gl_benchmark(state, Preset::coherent_projection, GlContext::egl);
}
void GlSplattingEgl(benchmark::State &state) { gl_benchmark(state, Preset::splatting, GlContext::egl); }
void GlRaycastFrame(benchmark::State &state) { frame_benchmark(state, Preset::raycast); }
void GlVolumeTextureFrame(benchmark::State &state) { frame_benchmark(state, Preset::volume_texture); }
void GlCoherentProjectionFrame(benchmark::State &state) { frame_benchmark(state, Preset::coherent_projection); }
void GlRaycastMriTop(benchmark::State &state) { mri_top_benchmark(state); }
void SoftwareRaycast(benchmark::State &state) { software_benchmark(state, Preset::raycast); }
void SoftwareCoherentProjection(benchmark::State &state) {
    software_benchmark(state, Preset::coherent_projection);
}
void SoftwareSplatting(benchmark::State &state) { software_benchmark(state, Preset::splatting); }
void SoftwareVolumeTexture(benchmark::State &state) { software_benchmark(state, Preset::volume_texture); }

BENCHMARK(GlRaycastEgl)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);
BENCHMARK(GlRaycastOsmesa)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);
BENCHMARK(GlVolumeTextureEgl)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);
BENCHMARK(GlCoherentProjectionEgl)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);
BENCHMARK(SoftwareCoherentProjection)->Arg(0)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);
BENCHMARK(GlSplattingEgl)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);
BENCHMARK(SoftwareSplatting)->Arg(0)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);
BENCHMARK(GlRaycastFrame)->ArgsProduct({{128, 512}, {0, 1}})->ArgNames({"size", "rebuild"})
    ->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(1.0);
BENCHMARK(GlVolumeTextureFrame)->ArgsProduct({{128, 512}, {0, 1}})->ArgNames({"size", "rebuild"})
    ->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(1.0);
BENCHMARK(GlCoherentProjectionFrame)->ArgsProduct({{128}, {0, 1}})->ArgNames({"size", "rebuild"})
    ->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(1.0);
BENCHMARK(GlRaycastMriTop)->ArgsProduct({{500, 600, 700, 2000, 8000}, {0, 1}, {1, 0}})
    ->ArgNames({"step_milli", "early", "skipping"})
    ->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);
BENCHMARK(SoftwareRaycast)->Arg(0)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);
BENCHMARK(SoftwareVolumeTexture)->Arg(0)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);

}  // namespace

BENCHMARK_MAIN();
