// Cost at scale: render time, fragments and peak memory of the software base against the volume's
// size (Marschner-Lobb on N^3 grid points, N = 32 .. 512, the same world box and view) and against the
// image size (128^2 .. 4096^2 on N = 128), with the exponents of power laws fitted by least squares on
// log-log axes: time against N, time against contributing fragments, time against pixels. Prints a
// table (a command that prints figures, not a timed test). Peak memory is the process's resident high
// water mark, reset before each render through /proc/self/clear_refs. Usage: scale_bench [MAX_N]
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
    double seconds, fragments, volume_mb, peak_mb;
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
    return {n, image * image, best, static_cast<double>(r.frame.stats.fragments), volume_mb, peak_resident_mb()};
}

}  // namespace

int main(int argc, char **argv) {
    const int max_n = argc > 1 ? std::atoi(argv[1]) : 512;
    std::vector<Row> by_volume, by_image;
    fmt::print("{:>6} {:>10} {:>10} {:>12} {:>14} {:>10} {:>10}\n", "N", "image", "seconds", "fragments",
               "fragments/s", "volume MB", "peak MB");
    for (int n = 32; n <= max_n; n *= 2) {
        Row r = measure(n, 512);
        by_volume.push_back(r);
        fmt::print("{:>6} {:>10} {:>10.3f} {:>12.0f} {:>14.3e} {:>10.1f} {:>10.1f}\n", r.n, "512^2", r.seconds,
                   r.fragments, r.fragments / r.seconds, r.volume_mb, r.peak_mb);
    }
    for (int image = 128; image <= 4096; image *= 2) {
        Row r = measure(128, image);
        by_image.push_back(r);
        fmt::print("{:>6} {:>10} {:>10.3f} {:>12.0f} {:>14.3e} {:>10.1f} {:>10.1f}\n", r.n,
                   fmt::format("{}^2", image), r.seconds, r.fragments, r.fragments / r.seconds, r.volume_mb, r.peak_mb);
    }
    std::vector<double> n, t, f, p, ti;
    for (const Row &r : by_volume) n.push_back(r.n), t.push_back(r.seconds), f.push_back(r.fragments);
    for (const Row &r : by_image) p.push_back(r.pixels), ti.push_back(r.seconds);
    fmt::print("fitted exponents: time ~ N^{:.2f}, time ~ fragments^{:.2f} (over N = 32..{}), time ~ pixels^{:.2f} "
               "(128^2..4096^2)\n",
               fitted_exponent(n, t), fitted_exponent(f, t), max_n, fitted_exponent(p, ti));
    return 0;
}
