// Convergence study: the error of each volume scan conversion preset (and coherent projection)
// against `reference` as its step, slice spacing or cell size is halved, with the measured order
// log2(e(h) / e(h/2)). A plain program, not a Google Benchmark: it prints a Markdown table
// (docs/convergence.md records it). Run: build/bench/convergence_bench [--size 24] [--threads 0]
//
// Scene: the Marschner-Lobb field (f_M = 2, alpha = 0.25: smooth enough to be resolved by the
// coarsest grid) on the world box [0, 4]^3, a transfer function linear in every channel, an
// oblique orthographic view, a 24 x 24 image. Every algorithm uses data interpolation, so its
// error against the reference on the same grid is the error of its integration alone. The
// reference runs at tolerance 1e-8 with a float64 accumulator.
#include <fmt/format.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "bench/convergence_scene.h"
#include "core/generators.h"
#include "core/spec.h"
#include "software/render_software.h"

namespace {

using namespace dvr;

using namespace convergence;

struct Error {
    double rms = 0.0, max = 0.0;
};
Error error_between(const Image &a, const Image &b) {
    Error e;
    double sum = 0.0;
    for (size_t n = 0; n < a.pixels.size(); ++n)
        for (int c = 0; c < 4; ++c) {
            double d = double(a.pixels[n][c]) - double(b.pixels[n][c]);
            sum += d * d;
            e.max = std::max(e.max, std::abs(d));
        }
    e.rms = std::sqrt(sum / (4.0 * a.pixels.size()));
    return e;
}

struct Row {
    double parameter;
    Error error;
};

// The slope of log(error) against log(parameter), least squares over all levels: less sensitive
// than one ratio to where the samples happen to fall at one level.
double fitted_order(const std::vector<Row> &rows, bool use_max) {
    double sx = 0, sy = 0, sxx = 0, sxy = 0, n = double(rows.size());
    for (const Row &r : rows) {
        double x = std::log(r.parameter), y = std::log(use_max ? r.error.max : r.error.rms);
        sx += x;
        sy += y;
        sxx += x * x;
        sxy += x * y;
    }
    return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

void print_series(const std::string &title, const std::string &parameter, const std::vector<Row> &rows) {
    fmt::print("\n### {}\n\n| {} | RMS error | order | max error | order |\n|---|---|---|---|---|\n", title,
               parameter);
    for (size_t n = 0; n < rows.size(); ++n) {
        std::string o_rms = "", o_max = "";
        if (n > 0) {
            double ratio = rows[n - 1].parameter / rows[n].parameter;
            o_rms =
                fmt::format("{:.2f}", std::log(rows[n - 1].error.rms / rows[n].error.rms) / std::log(ratio));
            o_max =
                fmt::format("{:.2f}", std::log(rows[n - 1].error.max / rows[n].error.max) / std::log(ratio));
        }
        fmt::print("| {:g} | {:.3e} | {} | {:.3e} | {} |\n", rows[n].parameter, rows[n].error.rms, o_rms,
                   rows[n].error.max, o_max);
    }
    fmt::print(
        "\nFitted order (least squares of log error on log parameter, all levels): RMS {:.2f}, max {:.2f}\n",
        fitted_order(rows, false), fitted_order(rows, true));
}

Image render(const RenderSpec &spec, const Volume &volume, int threads) {
    return render_software(spec, volume, nullptr, threads).image;
}

}  // namespace

int main(int argc, char **argv) {
    int size = 24, threads = 0;
    for (int a = 1; a + 1 < argc; a += 2) {
        if (!std::strcmp(argv[a], "--size"))
            size = std::atoi(argv[a + 1]);
        else if (!std::strcmp(argv[a], "--threads"))
            threads = std::atoi(argv[a + 1]);
        else {
            fmt::print(stderr, "usage: convergence_bench [--size N] [--threads N]\n");
            return 2;
        }
    }
    fmt::print(
        "Convergence against reference (tolerance 1e-8, float64): Marschner-Lobb f_M = 2 on [0, {}]^3, "
        "linear transfer function, orthographic, {}x{} pixels, data interpolation, RMS and max over "
        "every pixel and channel.\n",
        kBoxSize, size, size);

    const std::vector<double> steps = {0.4, 0.2, 0.1, 0.05, 0.025};
    const std::vector<int> grids = {11, 21, 41, 81};
    const int fixed_grid = 21;

    {
        Volume volume = smooth_field(fixed_grid);
        Image ref = render(scene(Preset::reference, size), volume, threads);
        for (Preset preset : {Preset::raycast, Preset::volume_texture}) {
            std::vector<Row> rows;
            for (double dt : steps) {
                RenderSpec s = scene(preset, size);
                s.algorithm.step = dt;
                rows.push_back({dt, error_between(render(s, volume, threads), ref)});
            }
            print_series(
                fmt::format("{} (left Riemann sum), {}^3 grid, step halved", to_string(preset), fixed_grid),
                "step", rows);
        }
        std::vector<Row> rows;
        for (double dt : steps) {
            RenderSpec s = scene(Preset::raycast, size);
            s.algorithm.step = dt;
            s.algorithm.interpolation = Interpolation::color;
            rows.push_back({dt, error_between(render(s, volume, threads), ref)});
        }
        print_series(
            fmt::format(
                "raycast with color interpolation against the data-interpolation reference, {}^3 grid",
                fixed_grid),
            "step", rows);
    }

    struct GridSeries {
        std::string title;
        Preset preset;
        CellFaceRule rule;
    };
    const std::vector<GridSeries> grid_series = {
        {"raycast_cellface average_data", Preset::raycast_cellface, CellFaceRule::average_data},
        {"raycast_cellface average_color", Preset::raycast_cellface, CellFaceRule::average_color},
        {"raycast_cellface preintegrated", Preset::raycast_cellface, CellFaceRule::preintegrated},
        {"shear_warp", Preset::shear_warp, CellFaceRule::average_data},
        {"coherent_projection average_data (top_left, coherent)", Preset::coherent_projection,
         CellFaceRule::average_data},
    };
    std::vector<std::vector<Row>> grid_rows(grid_series.size());
    for (int n : grids) {
        Volume volume = smooth_field(n);
        Image ref = render(scene(Preset::reference, size), volume, threads);
        double h = kBoxSize / (n - 1);
        for (size_t g = 0; g < grid_series.size(); ++g) {
            RenderSpec s = scene(grid_series[g].preset, size);
            s.algorithm.cell_face_rule = grid_series[g].rule;
            if (grid_series[g].preset == Preset::coherent_projection)
                s.algorithm.fill_rule = FillRule::top_left;
            grid_rows[g].push_back({h, error_between(render(s, volume, threads), ref)});
        }
    }
    for (size_t g = 0; g < grid_series.size(); ++g)
        print_series(fmt::format("{}, grid refined ({} to {} points per axis, same field)",
                                 grid_series[g].title, grids.front(), grids.back()),
                     "cell size", grid_rows[g]);

    {
        Volume volume = smooth_field(11);
        std::vector<Row> rows;
        for (int px : {size, 2 * size, 4 * size, 8 * size}) {
            RenderSpec cp = scene(Preset::coherent_projection, px);
            cp.algorithm.fill_rule = FillRule::top_left;
            RenderSpec cf = scene(Preset::raycast_cellface, px);
            rows.push_back(
                {double(size) / px, error_between(render(cp, volume, threads), render(cf, volume, threads))});
        }
        print_series(
            "coherent_projection against raycast_cellface (both average_data), 11^3 grid, image refined",
            "pixel size (1 = "
            "base image)",
            rows);
    }
    return 0;
}
