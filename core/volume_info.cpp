#include "core/volume_info.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

namespace dvr {

namespace {

constexpr int kBins = 16;
constexpr std::size_t kBatch = 4096;  // partial sums of this many values, then summed in double

struct Statistics {
    double mean = 0.0;
    double std = 0.0;
    std::size_t zeros = 0;
    std::array<double, kBins + 1> edges{};
    std::array<std::size_t, kBins> counts{};
};

Statistics statistics(const Volume &volume) {
    Statistics s;
    const std::vector<float> &v = volume.values;
    const std::size_t n = v.size();
    const double lo = volume.min_value, hi = volume.max_value;
    for (int b = 0; b <= kBins; ++b) s.edges[b] = lo + (hi - lo) * b / kBins;
    if (n == 0) return s;

    double sum = 0.0;
    for (std::size_t start = 0; start < n; start += kBatch) {
        double part = 0.0;
        for (std::size_t i = start; i < std::min(n, start + kBatch); ++i) part += v[i];
        sum += part;
    }
    s.mean = sum / static_cast<double>(n);
    double squares = 0.0;
    for (std::size_t start = 0; start < n; start += kBatch) {
        double part = 0.0;
        for (std::size_t i = start; i < std::min(n, start + kBatch); ++i) {
            const double d = v[i] - s.mean;
            part += d * d;
        }
        squares += part;
    }
    s.std = std::sqrt(squares / static_cast<double>(n));

    const double scale = hi > lo ? kBins / (hi - lo) : 0.0;
    for (float x : v) {
        if (x == 0.0f) ++s.zeros;
        const int b = std::clamp(static_cast<int>(std::floor((x - lo) * scale)), 0, kBins - 1);
        ++s.counts[b];
    }
    return s;
}

nlohmann::json vec3(const glm::dvec3 &v) { return {v.x, v.y, v.z}; }
nlohmann::json box_json(const Box &b) { return {{"lower", vec3(b.lower)}, {"upper", vec3(b.upper)}}; }

std::string vec3_text(const glm::dvec3 &v) { return fmt::format("{:g} {:g} {:g}", v.x, v.y, v.z); }
std::string box_text(const Box &b) {
    return fmt::format("[{:g}, {:g}, {:g}] .. [{:g}, {:g}, {:g}]", b.lower.x, b.lower.y, b.lower.z, b.upper.x,
                       b.upper.y, b.upper.z);
}

}  // namespace

nlohmann::json volume_info(const Volume &volume) {
    const Statistics s = statistics(volume);
    const glm::ivec3 cells = volume.cell_dims();
    nlohmann::json info;
    info["source"] = volume.source;
    info["dims"] = {volume.dims.x, volume.dims.y, volume.dims.z};
    info["points"] = volume.point_count();
    info["cells"] = {cells.x, cells.y, cells.z};
    info["source_type"] = volume.source_type;
    info["spacing"] = vec3(volume.spacing);
    info["origin"] = vec3(volume.origin);
    info["box_cell"] = box_json(volume.box(DataModel::cell));
    info["box_voxel"] = box_json(volume.box(DataModel::voxel));
    info["min"] = volume.min_value;
    info["max"] = volume.max_value;
    info["mean"] = s.mean;
    info["std"] = s.std;
    info["zeros"] = s.zeros;
    info["histogram"] = {{"edges", s.edges}, {"counts", s.counts}};
    return info;
}

std::string format_volume_info(const Volume &volume) {
    const Statistics s = statistics(volume);
    const glm::ivec3 cells = volume.cell_dims();
    const std::size_t n = volume.point_count();
    std::string out;
    auto line = [&out](const char *key, const std::string &value) {
        out += fmt::format("{:<12} {}\n", key, value);
    };
    line("source", volume.source);
    line("grid", fmt::format("{} x {} x {} points ({}), {} x {} x {} cells", volume.dims.x, volume.dims.y,
                             volume.dims.z, n, cells.x, cells.y, cells.z));
    line("type", volume.source_type);
    line("spacing", vec3_text(volume.spacing));
    line("origin", vec3_text(volume.origin));
    line("box (cell)", box_text(volume.box(DataModel::cell)));
    line("box (voxel)", box_text(volume.box(DataModel::voxel)));
    line("range", fmt::format("{:g} .. {:g}", volume.min_value, volume.max_value));
    line("mean", fmt::format("{:.6g}", s.mean));
    line("std", fmt::format("{:.6g}", s.std));
    line("zeros", fmt::format("{} ({:.2f}%)", s.zeros, n ? 100.0 * s.zeros / n : 0.0));
    out += "histogram\n";
    const std::size_t largest = *std::max_element(s.counts.begin(), s.counts.end());
    constexpr int kBarWidth = 40;
    for (int b = 0; b < kBins; ++b) {
        const int bar =
            largest ? static_cast<int>(std::lround(double(kBarWidth) * s.counts[b] / largest)) : 0;
        out +=
            fmt::format("  [{:>11.5g}, {:>11.5g}{} {:>12}{}\n", s.edges[b], s.edges[b + 1],
                        b + 1 == kBins ? "]" : ")", s.counts[b], bar > 0 ? "  " + std::string(bar, '#') : "");
    }
    return out;
}

}  // namespace dvr
