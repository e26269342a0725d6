#include "compare/render_job.h"

#include "compare/collectors.h"
#include "compare/contribution_metrics.h"
#include "compare/output_directory.h"
#include "compare/probe_layer_picture.h"
#include "compare/colormap.h"
#include "compare/report.h"
#include "core/cancellation.h"
#include "core/error.h"
#include "io/exr_file.h"
#include "io/png_file.h"
#include "core/volume_io.h"
#include "software/render_software.h"
#ifdef DVR_WITH_GL
#include "gl/render_gl.h"
#endif

#include <fmt/format.h>
#include <tbb/task_arena.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

namespace dvr {

namespace fs = std::filesystem;

RenderResult render_spec(RenderSpec spec, const Volume &volume, int threads) {
    resolve_with_volume(spec, volume);
    RenderResult result;
    result.estimate = estimate_cost(spec, volume);
    check_cost(spec, result.estimate, cost_budget());
    std::unique_ptr<MetricCollection> collectors = make_collectors(spec);
    if (spec.backend.name == BackendName::gl) {
#ifdef DVR_WITH_GL
        // Not in the capability table: verify resolves GL specs that keep their metrics, and ignores them.
        if (collectors)
            throw_input_error(spec.source_file + ": metrics",
                              "the data-level metrics are collected by the software base; render this spec "
                              "with backend \"software\" (dvrcompare verify compares the two)");
        // The GL renderers' CPU work (the coherent projection's cell walk) runs on `threads`.
        if (threads > 0) {
            tbb::task_arena arena(threads);
            result.frame = arena.execute([&] { return render_gl(spec, volume); });
        } else {
            result.frame = render_gl(spec, volume);
        }
#else
        throw_input_error(spec.source_file + ": backend", "this build has no OpenGL path (DVR_WITH_GL=OFF)");
#endif
    } else {
        result.frame = render_software(spec, volume, collectors.get(), threads);
    }
    if (collectors) collectors->finish(result.frame);
    result.resolved = to_json(spec);
    result.spec = std::move(spec);
    result.threads = software_threads_used(threads);
    return result;
}

RenderResult render_spec(RenderSpec spec, int threads) {
    Volume volume = load_volume(spec.volume);
    throw_if_cancelled();  // loading does not poll; stop before the render starts
    return render_spec(std::move(spec), volume, threads);
}

RenderResult render_spec_file(const std::string &path, int threads) {
    return render_spec(parse_spec_file(path), threads);
}

namespace {

void write_text(const fs::path &path, const std::string &text) {
    std::ofstream out(path, std::ios::binary);
    out << text;
    if (!out) throw InputError(fmt::format("{}: cannot write", path.string()));
}

std::string vec_csv(const glm::dvec4 &v) { return fmt::format("{},{},{},{}", v.x, v.y, v.z, v.w); }

// The pixel probes of probes.json, typed.
std::vector<PixelProbeResult> pixel_probes(const nlohmann::json &probes) {
    std::vector<PixelProbeResult> out;
    if (probes.contains("pixel_probe"))
        for (const auto &probe : probes["pixel_probe"]) out.push_back(PixelProbeResult::from_json(probe));
    return out;
}

std::string vertex_records_csv(const std::vector<VertexRecord> &records) {
    std::ostringstream out;
    out << "cell_i,cell_j,cell_k,polygon,vertex,screen_x,screen_y,t_front,t_back,data_front,data_back,thickness,r,g,b,a\n";
    for (const VertexRecord &v : records)
        out << fmt::format("{},{},{},{},{},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{}\n", v.cell.x,
                           v.cell.y, v.cell.z, v.polygon, v.vertex, v.screen.x, v.screen.y, v.t_front, v.t_back,
                           v.data_front, v.data_back, v.thickness, vec_csv(v.rgba));
    return out.str();
}

}  // namespace

bool is_render_directory(const std::string &path) {
    return fs::is_directory(path) && fs::exists(fs::path(path) / "render.json");
}

void write_render_directory(const std::string &dir, const RenderResult &result) {
    write_directory_atomically(dir, "render.json", "render", [&](const fs::path &temp) {
        if (!result.frame.layers.empty()) fs::create_directories(temp / "layers");
        const Frame &f = result.frame;
        write_exr((temp / "image.exr").string(), f.image);
        write_png((temp / "image.png").string(), f.image);
        write_text(temp / "spec.resolved.json", result.resolved.dump(2) + "\n");
        nlohmann::json render = f.stats.to_json();
        render["threads"] = result.threads;
        render["estimate"] = result.estimate.to_json();
        render["backend"] = f.backend_info.empty() ? nlohmann::json("software") : f.backend_info;
        render["width"] = f.image.width;
        render["height"] = f.image.height;
        nlohmann::json layer_names = nlohmann::json::array();
        nlohmann::json layer_ranges = nlohmann::json::object();
        for (const Layer &layer : f.layers) {
            write_layer_exr((temp / "layers" / (layer.name + ".exr")).string(), layer);
            // A picture of the layer: viridis over its range, NaN ("not reached") black; a data probe's is
            // framed by its title, colour bar and viewing direction (compare/probe_layer_picture.h).
            ValueRange range = display_range(layer, Colormap::viridis);
            const std::string png = (temp / "layers" / (layer.name + ".png")).string();
            if (const auto text = data_probe_layer_text(layer.name, f.probes)) {
                const ProbeLayerPicture picture =
                    probe_layer_picture(layer, range.lo, range.hi, Colormap::viridis, result.spec.view, *text);
                write_rgb8_png(png, picture.width, picture.height, picture.rgb);
            } else {
                write_rgb8_png(png, layer.width, layer.height, colormap_rgb(layer, range.lo, range.hi, Colormap::viridis));
            }
            layer_names.push_back(layer.name);
            layer_ranges[layer.name] = {range.lo, range.hi};
        }
        render["layer_png_ranges"] = layer_ranges;
        render["layers"] = layer_names;
        if (!f.probes.empty()) {
            write_text(temp / "probes.json", f.probes.dump(2) + "\n");
            write_text(temp / "probes.csv", pixel_probe_csv(pixel_probes(f.probes)));
        }
        if (!f.vertex_records.empty()) write_text(temp / "vertex_records.csv", vertex_records_csv(f.vertex_records));
        write_text(temp / "render.json", render.dump(2) + "\n");
    });
}

RenderDirectory read_render_directory(const std::string &dir) {
    if (!is_render_directory(dir)) throw_input_error(dir, "is not a render directory (no render.json)");
    RenderDirectory rd;
    rd.path = dir;
    auto read_json = [&](const fs::path &p) {
        std::ifstream in(p);
        if (!in) throw_input_error(p.string(), "cannot read");
        try {
            return nlohmann::json::parse(in);
        } catch (const nlohmann::json::exception &e) {
            throw_input_error(p.string(), "not valid JSON: {}", e.what());
        }
    };
    fs::path base(dir);
    rd.render = read_json(base / "render.json");
    rd.resolved = read_json(base / "spec.resolved.json");
    rd.frame.image = read_exr((base / "image.exr").string());
    for (const auto &name : rd.render.value("layers", nlohmann::json::array()))
        rd.frame.layers.push_back(read_layer_exr((base / "layers" / (name.get<std::string>() + ".exr")).string()));
    if (fs::exists(base / "probes.json")) rd.frame.probes = read_json(base / "probes.json");
    rd.frame.stats.seconds = rd.render.value("seconds", 0.0);
    rd.frame.stats.cells_visited = rd.render.value("cells_visited", 0);
    rd.frame.stats.cells_skipped = rd.render.value("cells_skipped", 0);
    rd.frame.stats.fragments = rd.render.value("fragments", 0);
    rd.frame.stats.steps = rd.render.value("steps", 0);
    return rd;
}

}  // namespace dvr
