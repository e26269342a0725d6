// dvrcompare probe SPEC --pixel X,Y | --cell I,J,K -o DIR: renders the spec with the probe added to
// its metrics, prints the probe as a table and writes DIR/probe.json, DIR/probe.csv and pictures:
// for a pixel, the contributing cells seen from the side (the paper's Fig. 5 d/e), absolute and
// additive alpha, as SVG and PNG, framing the whole volume and (*_cells) zoomed onto the cells; for a cell,
// its data probe (its contribution on every pixel) as EXR layers and framed, colormapped PNGs. DIR is written whole
// or not at all.
#include <fmt/format.h>

#include <cctype>
#include <filesystem>
#include <limits>
#include <fstream>
#include <optional>
#include <random>
#include <sstream>

#include "apps/commands.h"
#include "compare/colormap.h"
#include "compare/contribution_metrics.h"
#include "compare/probe_layer_picture.h"
#include "compare/probe_picture.h"
#include "compare/output_directory.h"
#include "compare/probe_job.h"
#include "compare/render_job.h"
#include "core/error.h"
#include "io/exr_file.h"
#include "io/png_file.h"
#include "core/volume_io.h"

namespace dvr::cli {

namespace {

namespace fs = std::filesystem;

void write_text(const fs::path &path, const std::string &text) {
    std::ofstream out(path, std::ios::binary);
    out << text;
    out.close();
    if (!out) throw_input_error(path.string(), "cannot write");
}

std::string number(double v) { return std::isnan(v) ? "nan" : fmt::format("{:.9g}", v); }


const Layer &find_layer(const Frame &frame, const std::string &name) {
    for (const Layer &layer : frame.layers) {
        if (layer.name == name) return layer;
    }
    throw std::logic_error("missing layer " + name);
}

// ---- pixel probe --------------------------------------------------------------------------------

void print_pixel_probe(const PixelProbeResult &probe, const glm::vec4 &pixel) {
    fmt::print("pixel ({}, {}): {} steps in {} cells, {} contributing (front to back)\n", probe.pixel.x,
               probe.pixel.y, probe.steps, probe.cells_with_steps, probe.contributions.size());
    fmt::print("{:>4}  {:>16}  {:>10}  {:>10}  {:>35}  {:>35}\n", "#", "cell", "t_front", "t_back",
               "absolute r g b a", "additive r g b a");
    auto rgba = [](const glm::dvec4 &v) {
        return fmt::format("{:8.5f} {:8.5f} {:8.5f} {:8.5f}", v.x, v.y, v.z, v.w);
    };
    int order = 0;
    for (const CellContribution &c : probe.contributions) {
        fmt::print("{:>4}  {:>16}  {:>10.4f}  {:>10.4f}  {:>35}  {:>35}\n", order++,
                   fmt::format("({}, {}, {})", c.cell.x, c.cell.y, c.cell.z), c.t_front, c.t_back,
                   rgba(c.absolute), rgba(c.additive()));
    }
    fmt::print("{:>76}  {:>35}\n", "sum of additive", rgba(probe.additive_sum()));
    fmt::print("{:>76}  {:>35}\n", "rendered pixel", rgba(glm::dvec4(pixel)));
}

void write_pixel_probe(const fs::path &dir, const RenderResult &result, const Volume &volume, int channel,
                       const PixelProbeResult &probe) {
    const glm::vec4 pixel = result.frame.image.at(probe.pixel.x, probe.pixel.y);
    nlohmann::json json = {{"spec", result.spec.source_file},
                           {"preset", to_string(result.spec.algorithm.preset)},
                           {"pixel_probe", probe.to_json()},
                           {"rendered_pixel", {pixel.x, pixel.y, pixel.z, pixel.w}}};
    const std::string warning = no_contribution_warning(probe);  // as on stderr
    if (!warning.empty()) json["warning"] = warning;
    write_text(dir / "probe.json", json.dump(2) + "\n");
    write_text(dir / "probe.csv", pixel_probe_csv({probe}));
    const ProbeGeometry geometry = probe_geometry(result.spec.view, volume, result.spec.volume.data_model);
    for (ContributionKind kind : {ContributionKind::absolute, ContributionKind::additive}) {
        for (bool frame_cells : {false, true}) {
            ProbePictureOptions options;
            options.kind = kind;
            options.channel = channel;
            options.frame_cells = frame_cells;
            const std::string stem = fmt::format("probe_{}{}", to_string(kind), frame_cells ? "_cells" : "");
            write_text(dir / (stem + ".svg"), probe_picture_svg(probe, geometry, options));
            write_rgb8_png((dir / (stem + ".png")).string(), options.width, options.height,
                           probe_picture_rgb(probe, geometry, options));
        }
    }
}

// ---- cell probe ---------------------------------------------------------------------------------

std::string cell_probe_csv(const CellProbeResult &probe) {
    std::string out = "quantity,channel,average,min,max,standard_deviation\n";
    static const char *const kChannels[4] = {"r", "g", "b", "a"};
    for (const auto &[name, stats] :
         {std::pair{"absolute", &probe.absolute}, std::pair{"additive", &probe.additive}}) {
        for (int c = 0; c < 4; ++c) {
            const ChannelStatistics &s = stats->channels[c];
            out += fmt::format("{},{},{},{},{},{}\n", name, kChannels[c], number(s.average), number(s.min),
                               number(s.max), number(s.standard_deviation));
        }
    }
    return out;
}

void print_cell_probe(const CellProbeResult &probe) {
    fmt::print("cell ({}, {}, {}): contributes to {} pixels\n", probe.cell.x, probe.cell.y, probe.cell.z,
               probe.pixel_count);
    fmt::print("{:>10}  {:>7}  {:>12}  {:>12}  {:>12}  {:>12}\n", "", "channel", "average", "min", "max",
               "std dev");
    static const char *const kChannels[4] = {"r", "g", "b", "a"};
    for (const auto &[name, stats] :
         {std::pair{"absolute", &probe.absolute}, std::pair{"additive", &probe.additive}}) {
        for (int c = 0; c < 4; ++c) {
            const ChannelStatistics &s = stats->channels[c];
            fmt::print("{:>10}  {:>7}  {:>12.6g}  {:>12.6g}  {:>12.6g}  {:>12.6g}\n", c == 0 ? name : "",
                       kChannels[c], s.average, s.min, s.max, s.standard_deviation);
        }
    }
    const ContributionSpread &s = probe.spread;
    fmt::print(
        "spread of the additive alpha: total {:.6g}, centroid ({:.3f}, {:.3f}), radius {:.3f} px, "
        "coefficient of variation {:.4g}\n",
        s.total_additive_alpha, s.centroid.x, s.centroid.y, s.radius, s.coefficient_of_variation);
    if (probe.pixel_count > 0) {
        fmt::print("pixels x {}..{}, y {}..{}\n", s.lower.x, s.upper.x, s.lower.y, s.upper.y);
    }
}

void write_cell_probe(const fs::path &dir, const RenderResult &result, const CellProbeResult &probe,
                      int data_index) {
    nlohmann::json json = {{"spec", result.spec.source_file},
                           {"preset", to_string(result.spec.algorithm.preset)},
                           {"cell_probe", probe.to_json()}};
    const nlohmann::json &entry = result.frame.probes.at("cell_probe").back();
    if (entry.contains("warning")) json["warning"] = entry["warning"];
    write_text(dir / "probe.json", json.dump(2) + "\n");
    write_text(dir / "probe.csv", cell_probe_csv(probe));
    for (const char *kind : {"absolute", "additive"}) {
        const Layer &layer = find_layer(result.frame, fmt::format("data_probe{}_{}", data_index, kind));
        write_layer_exr((dir / fmt::format("data_probe_{}.exr", kind)).string(), layer);
        // Framed by its title, warning, colour bar and viewing direction (compare/probe_layer_picture.h).
        const ValueRange range = display_range(layer, Colormap::viridis);
        const auto text = data_probe_layer_text(layer.name, result.frame.probes);
        const ProbeLayerPicture picture =
            probe_layer_picture(layer, range.lo, range.hi, Colormap::viridis, result.spec.view, text.value());
        write_rgb8_png((dir / fmt::format("data_probe_{}.png", kind)).string(), picture.width, picture.height,
                       picture.rgb);
    }
}

// "X,Y" or "I,J,K": `count` integers separated by commas; anything else names the option.
std::vector<int> parse_index_list(const std::string &text, std::size_t count, const char *option,
                                  const char *form, const char *example) {
    std::vector<int> values;
    std::size_t start = 0;
    bool ok = true;
    while (ok && start <= text.size()) {
        std::size_t comma = text.find(',', start);
        std::string part = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
        std::size_t used = 0;
        try {
            long long v = std::stoll(part, &used);
            ok = used == part.size() && !part.empty() && std::isdigit(static_cast<unsigned char>(part.back())) &&
                 v >= std::numeric_limits<int>::min() && v <= std::numeric_limits<int>::max();
            values.push_back(static_cast<int>(v));
        } catch (const std::exception &) {
            ok = false;
        }
        if (comma == std::string::npos) break;
        start = comma + 1;
    }
    if (!ok || values.size() != count)
        throw_input_error(option, "\"{}\" is not {} ({} integers separated by commas, e.g. {})", text, form,
                          count, example);
    return values;
}

}  // namespace

int probe(const ProbeOptions &options) {
    const std::string channels = "rgba";
    const bool by_pixel = !options.pixel.empty(), by_cell = !options.cell.empty();
    if (by_pixel == by_cell)
        throw_input_error("dvrcompare probe", "give exactly one of --pixel X,Y and --cell I,J,K");
    if (by_cell && options.channel_given)
        throw_input_error("--channel", "applies only to --pixel (the pixel-probe pictures); a cell probe "
                                       "records every channel");
    if (options.channel.size() != 1 || channels.find(options.channel[0]) == std::string::npos)
        throw_input_error("--channel", "\"{}\" is not one of r, g, b, a", options.channel);
    const int channel = int(channels.find(options.channel[0]));
    const std::vector<int> pixel_given =
        by_pixel ? parse_index_list(options.pixel, 2, "--pixel", "X,Y", "128,128") : std::vector<int>{};
    const std::vector<int> cell_given =
        by_cell ? parse_index_list(options.cell, 3, "--cell", "I,J,K", "64,64,128") : std::vector<int>{};
    // Checked and locked before the rendering, not after: a second writer fails at once.
    const OutputDirectoryLock lock(options.output_dir, "probe.json", "probe");
    const RenderSpec spec = parse_spec_file(options.spec);
    print_spec_warnings(spec.warnings);
    const Volume volume = load_volume(spec.volume);
    std::optional<glm::ivec2> pixel;
    std::optional<glm::ivec3> cell;
    if (by_pixel)
        pixel = glm::ivec2(pixel_given[0], pixel_given[1]);
    else
        cell = glm::ivec3(cell_given[0], cell_given[1], cell_given[2]);
    const ProbeResult probe = run_probe(spec, volume, pixel, cell, options.threads);
    const RenderResult &result = probe.render;
    if (!probe.warning.empty()) fmt::print(stderr, "dvrcompare: warning: {}\n", probe.warning);

    if (by_pixel) {
        print_pixel_probe(*probe.pixel, result.frame.image.at(probe.pixel->pixel.x, probe.pixel->pixel.y));
        write_directory_atomically(options.output_dir, "probe.json", "probe", [&](const fs::path &dir) {
            write_pixel_probe(dir, result, volume, channel, *probe.pixel);
        });
        fmt::print("wrote {}/probe.json, probe.csv, probe_{{absolute,additive}}{{,_cells}}.{{svg,png}}\n",
                   fs::absolute(options.output_dir).string());
    } else {
        print_cell_probe(*probe.cell);
        write_directory_atomically(options.output_dir, "probe.json", "probe", [&](const fs::path &dir) {
            write_cell_probe(dir, result, *probe.cell, probe.data_probe_index);
        });
        fmt::print(
            "wrote {}/probe.json, probe.csv, data_probe_absolute.exr/.png, data_probe_additive.exr/.png\n",
            fs::absolute(options.output_dir).string());
    }
    return 0;
}

}  // namespace dvr::cli
