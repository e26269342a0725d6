// Scenes for the software tests: hand-built volumes, transfer functions and views, so the tests do
// not depend on the spec parser or the loaders.
#pragma once

#include "core/spec.h"
#include "core/volume.h"

#include <random>

namespace dvr::test {

inline Volume random_volume(glm::ivec3 dims, glm::dvec3 spacing, glm::dvec3 origin, unsigned seed) {
    Volume v;
    v.dims = dims;
    v.spacing = spacing;
    v.origin = origin;
    v.source = "random";
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    v.values.resize(v.point_count());
    for (float &f : v.values) f = u(rng);
    v.update_range();
    return v;
}

inline Volume constant_volume(glm::ivec3 dims, float value) {
    Volume v;
    v.dims = dims;
    v.values.assign(v.point_count(), value);
    v.source = "constant";
    v.update_range();
    return v;
}

inline TransferFunction ramp_tf(double unit = 1.0) {
    return TransferFunction({{0.0, {0.1, 0.2, 0.9}, 0.0},
                             {0.3, {0.2, 0.8, 0.3}, 0.05},
                             {0.6, {0.9, 0.5, 0.1}, 0.3},
                             {1.0, {1.0, 1.0, 0.8}, 0.6}},
                            unit);
}

// A spec for the base algorithm with the given preset's axes set by hand.
inline RenderSpec base_spec(const Volume &volume, Preset preset, Projection projection, glm::dvec3 eye,
                            int size = 48) {
    RenderSpec s;
    s.transfer_function = ramp_tf();
    s.view.projection = projection;
    Box box = volume.box(DataModel::cell);
    glm::dvec3 centre = 0.5 * (box.lower + box.upper);
    s.view.eye = centre + eye;
    s.view.target = centre;
    s.view.up = glm::dvec3(0.0, 1.0, 0.0);
    if (std::abs(glm::dot(glm::normalize(eye), s.view.up)) > 0.95) s.view.up = glm::dvec3(1.0, 0.0, 0.0);
    s.view.width = size;
    s.view.height = size;
    s.view.extent = 1.2 * glm::length(box.upper - box.lower);
    s.view.fov_y_degrees = 40.0;
    s.algorithm.preset = preset;
    s.algorithm.step = 0.37;
    s.algorithm.sampling = Sampling::regular;
    s.algorithm.sampling_origin = SamplingOrigin::entry;
    s.algorithm.fill_rule = FillRule::exact;  // the default of volume scan conversion presets
    if (preset == Preset::raycast_cellface) s.algorithm.sampling = Sampling::cell_face;
    if (preset == Preset::reference) s.algorithm.accumulator = Accumulator::float64;
    s.view.finalize();
    return s;
}

inline glm::dvec3 random_direction(std::mt19937 &rng) {
    std::normal_distribution<double> n(0.0, 1.0);
    glm::dvec3 d(n(rng), n(rng), n(rng));
    return glm::normalize(d);
}

}  // namespace dvr::test
