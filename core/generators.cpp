#include "core/generators.h"

#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/error.h"

namespace dvr {

namespace {

const char *kWhere = "volume.generator";

glm::ivec3 default_size(const std::string &name) {
    if (name == "marschner_lobb") return glm::ivec3(41);
    if (name == "corners") return glm::ivec3(4);
    if (name == "molecule") return glm::ivec3(64);
    return glm::ivec3(16);
}

Volume make_grid(const VolumeSpec &spec) {
    glm::ivec3 dims = spec.size;
    if (dims == glm::ivec3(0)) dims = default_size(spec.generator);
    if (dims.x < 2 || dims.y < 2 || dims.z < 2)
        throw_input_error(kWhere,
                          "{}: size {} x {} x {}: a volume needs at least 2 points per axis (a cell spans "
                          "2 x 2 x 2 points)",
                          spec.generator, dims.x, dims.y, dims.z);
    for (int a = 0; a < 3; ++a) {
        if (!(spec.spacing[a] > 0.0) || !std::isfinite(spec.spacing[a]))
            throw_input_error(kWhere, "{}: spacing[{}] is {}; it must be positive", spec.generator, a,
                              spec.spacing[a]);
    }
    Volume volume;
    volume.dims = dims;
    volume.spacing = spec.spacing;
    volume.origin = glm::dvec3(0.0);
    volume.source_type = "float32";
    volume.source = spec.generator;
    volume.values.assign(volume.point_count(), 0.0f);
    return volume;
}

// Calls f(i, j, k) for every grid point and stores its value.
template <typename F>
void fill(Volume &volume, F &&f) {
    for (int k = 0; k < volume.dims.z; ++k)
        for (int j = 0; j < volume.dims.y; ++j)
            for (int i = 0; i < volume.dims.x; ++i)
                volume.values[volume.index(i, j, k)] = static_cast<float>(f(i, j, k));
}

// Coordinate of index idx on [-1, 1] for n points.
double unit_coordinate(int idx, int n) { return -1.0 + 2.0 * idx / (n - 1); }

}  // namespace

const std::vector<std::string> &generator_names() {
    static const std::vector<std::string> names = {"constant", "ramp", "marschner_lobb", "corners",
                                                   "molecule"};
    return names;
}

double marschner_lobb(double x, double y, double z, double f_m, double alpha) {
    const double pi = std::numbers::pi;
    const double r = std::sqrt(x * x + y * y);
    const double rho_r = std::cos(2.0 * pi * f_m * std::cos(pi * r / 2.0));
    return (1.0 - std::sin(pi * z / 2.0) + alpha * (1.0 + rho_r)) / (2.0 * (1.0 + alpha));
}

std::vector<VolumeSpec::Charge> default_molecule_charges(glm::ivec3 dims) {
    // Defined on a 64^3 grid: a positive cluster around (20, 32, 32) and a negative one around
    // (43, 32, 32), each of six charges of magnitude 1.5 to 3.
    static const VolumeSpec::Charge base[] = {
        {{18, 30, 28}, 3.0},  {{22, 34, 30}, 2.5},  {{16, 36, 34}, 2.0},  {{21, 27, 36}, 2.0},
        {{25, 31, 26}, 1.5},  {{19, 33, 40}, 3.0},  {{44, 30, 30}, -3.0}, {{40, 35, 27}, -2.5},
        {{47, 34, 35}, -2.0}, {{42, 27, 36}, -2.0}, {{38, 32, 40}, -1.5}, {{46, 38, 28}, -3.0},
    };
    const glm::dvec3 scale = glm::dvec3(dims - 1) / 63.0;
    std::vector<VolumeSpec::Charge> charges;
    for (const auto &c : base) charges.push_back({c.position * scale, c.charge});
    return charges;
}

Volume generate_volume(const VolumeSpec &spec) {
    const std::string &name = spec.generator;
    if (std::find(generator_names().begin(), generator_names().end(), name) == generator_names().end())
        throw_input_error(kWhere, "\"{}\" is not one of {}", name, fmt::join(generator_names(), ", "));
    Volume volume = make_grid(spec);
    const glm::ivec3 n = volume.dims;

    if (name == "constant") {
        fill(volume, [&](int, int, int) { return spec.value; });
    } else if (name == "ramp") {
        if (spec.axis < 0 || spec.axis > 2)
            throw_input_error(kWhere, "ramp: axis {} is not one of 0 (x), 1 (y), 2 (z)", spec.axis);
        const int axis = spec.axis;
        fill(volume, [&](int i, int j, int k) {
            const int idx[3] = {i, j, k};
            return spec.value * idx[axis] / (n[axis] - 1);
        });
    } else if (name == "marschner_lobb") {
        fill(volume, [&](int i, int j, int k) {
            return marschner_lobb(unit_coordinate(i, n.x), unit_coordinate(j, n.y), unit_coordinate(k, n.z),
                                  spec.f_m, spec.alpha);
        });
    } else if (name == "corners") {
        std::vector<glm::ivec3> corners = spec.corners;
        if (corners.empty()) corners = {glm::ivec3(0), glm::ivec3(n.x - 1, n.y - 1, 0)};
        for (const glm::ivec3 &c : corners) {
            if (glm::any(glm::lessThan(c, glm::ivec3(0))) || glm::any(glm::greaterThanEqual(c, n)))
                throw_input_error(kWhere, "corners: grid point ({}, {}, {}) is outside the {} x {} x {} grid",
                                  c.x, c.y, c.z, n.x, n.y, n.z);
            volume.values[volume.index(c.x, c.y, c.z)] = static_cast<float>(spec.value);
        }
    } else {  // molecule
        if (!(spec.clamp > 0.0)) throw_input_error(kWhere, "molecule: clamp {} must be positive", spec.clamp);
        const std::vector<VolumeSpec::Charge> charges =
            spec.charges.empty() ? default_molecule_charges(n) : spec.charges;
        fill(volume, [&](int i, int j, int k) {
            const glm::dvec3 p(i, j, k);
            double sum = 0.0;
            for (const auto &c : charges) sum += c.charge / std::max(glm::length(p - c.position), 0.5);
            return std::clamp(sum, -spec.clamp, spec.clamp);
        });
    }
    volume.update_range();
    return volume;
}

}  // namespace dvr
