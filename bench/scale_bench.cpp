// Cost at scale: render time, fragments and peak memory of the software base against the volume's
// size (Marschner-Lobb on N^3 grid points, N = 32 .. 512, the same world box and view) and against the
// image size (128^2 .. 4096^2 on N = 128), with the exponents of power laws fitted by least squares on
// log-log axes: time against N, time against contributing fragments, time against pixels. Prints a
// table (a command that prints figures, not a timed test). Peak memory is the process's resident high
// water mark, reset before each render through /proc/self/clear_refs (it includes the volume), also
// printed as a multiple of the volume's size, and the cells visited (projected and tested against
// the pixel centres: not transparent, reaching the image). Usage: scale_bench [MAX_N] [MIN_N] [--volumes]
// (--volumes: the volume series alone, without the image series).
#include "bench/convergence_scene.h"
#include "compare/render_job.h"
#include "core/generators.h"

#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

namespace {

using namespace dvr;

double peak_resident_mb() {
    std::ifstream status("/proc/self/status");
    std::string line;
    while (std::getline(status, line))
        if (line.rfind("VmHWM:", 0) == 0) return std::atof(line.c_str() + 6) / 1024.0;
    return -1.0;
}

void reset_peak() { std::ofstream("/proc/self/clear_refs") << "5"; }

double fitted_exponent(const std::vector<double> &x, const std::vector<double> &y) {
    double mx = 0, my = 0;
    for (std::size_t i = 0; i < x.size(); ++i) mx += std::log(x[i]), my += std::log(y[i]);
    mx /= x.size(), my /= x.size();
    double sxy = 0, sxx = 0;
    for (std::size_t i = 0; i < x.size(); ++i) {
        const double dx = std::log(x[i]) - mx;
        sxy += dx * (std::log(y[i]) - my), sxx += dx * dx;
    }
    return sxy / sxx;
}

struct Row {
    int n, pixels;
    double seconds, fragments, volume_mb, peak_mb, cells_visited;
};

Row measure(int n, int image) {
    Volume volume = convergence::smooth_field(n);
    RenderSpec spec = convergence::scene(Preset::raycast, image);
    spec.algorithm.step = 0.5 * volume.spacing.x;  // half a cell, as the default step
    const double volume_mb = volume.values.size() * sizeof(float) / (1024.0 * 1024.0);
    // The first render warms up; its time decides whether a second is worth it (renders over a
    // second vary by a few per cent, which the fits do not notice). The best of the two is kept.
    reset_peak();
    RenderResult r = render_spec(spec, volume, 0);
    double best = r.frame.stats.seconds;
    if (best < 1.0) {
        r = render_spec(spec, volume, 0);
        best = std::min(best, r.frame.stats.seconds);
    }
    return {n,         image * image,       best, static_cast<double>(r.frame.stats.fragments), volume_mb,
            peak_resident_mb(), static_cast<double>(r.frame.stats.cells_visited)};
}

}  // namespace

int main(int argc, char **argv) {
    int max_n = 512, min_n = 32;
    bool image_series = true;
    for (int a = 1, position = 0; a < argc; ++a) {
        const std::string arg = argv[a];
        if (arg == "--volumes") image_series = false;
        else if (position++ == 0) max_n = std::atoi(argv[a]);
        else min_n = std::atoi(argv[a]);
    }
    std::vector<Row> by_volume, by_image;
    auto print = [](const Row &r, const std::string &image) {
        fmt::print("{:>6} {:>10} {:>10.3f} {:>12.0f} {:>14.3e} {:>10.1f} {:>10.1f} {:>8.2f} {:>13.0f}\n", r.n, image,
                   r.seconds, r.fragments, r.fragments / r.seconds, r.volume_mb, r.peak_mb, r.peak_mb / r.volume_mb,
                   r.cells_visited);
        std::fflush(stdout);
    };
    fmt::print("{:>6} {:>10} {:>10} {:>12} {:>14} {:>10} {:>10} {:>8} {:>13}\n", "N", "image", "seconds", "fragments",
               "fragments/s", "volume MB", "peak MB", "peak/vol", "cells visited");
    for (int n = min_n; n <= max_n; n *= 2) {
        by_volume.push_back(measure(n, 512));
        print(by_volume.back(), "512^2");
    }
    for (int image = 128; image_series && image <= 4096; image *= 2) {
        by_image.push_back(measure(128, image));
        print(by_image.back(), fmt::format("{}^2", image));
    }
    std::vector<double> n, t, f, p, ti;
    for (const Row &r : by_volume) n.push_back(r.n), t.push_back(r.seconds), f.push_back(r.fragments);
    for (const Row &r : by_image) p.push_back(r.pixels), ti.push_back(r.seconds);
    if (by_volume.size() >= 2)
        fmt::print("fitted exponents: time ~ N^{:.2f}, time ~ fragments^{:.2f} (over N = {}..{})\n", fitted_exponent(n, t),
                   fitted_exponent(f, t), min_n, max_n);
    if (by_image.size() >= 2) fmt::print("fitted exponent: time ~ pixels^{:.2f} (128^2..4096^2)\n", fitted_exponent(p, ti));
    return 0;
}
