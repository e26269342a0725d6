// The scene of the convergence study, shared by bench/convergence_bench.cpp (which prints the table
// of docs/convergence.md) and tests/software/convergence_test.cpp (which asserts its orders), so the
// two measure the same thing: the Marschner-Lobb field (f_M = 2, alpha = 0.25) resampled with n
// points per axis on the world box [0, 4]^3, a transfer function linear in every channel, an oblique
// orthographic view, data interpolation (average_data where a cell-face rule applies), the exact
// fill rule; the reference at tolerance 1e-8 with a float64 accumulator.
#pragma once

#include "core/generators.h"
#include "core/spec.h"

#include <cmath>

namespace dvr::convergence {

constexpr double kBoxSize = 4.0;

inline Volume smooth_field(int n) {
    VolumeSpec vs;
    vs.generator = "marschner_lobb";
    vs.size = glm::ivec3(n);
    vs.spacing = glm::dvec3(kBoxSize / (n - 1));  // the same world box for every grid
    vs.f_m = 2.0;
    vs.alpha = 0.25;
    return generate_volume(vs);
}

inline TransferFunction smooth_tf() {
    return TransferFunction({{0.0, {0.2, 0.4, 0.9}, 0.02}, {1.0, {1.0, 0.7, 0.2}, 0.5}}, 1.0);
}

inline RenderSpec scene(Preset preset, int size = 24) {
    RenderSpec s;
    s.transfer_function = smooth_tf();
    s.view.projection = Projection::orthographic;
    glm::dvec3 centre(0.5 * kBoxSize);
    s.view.target = centre;
    s.view.eye = centre + 12.0 * glm::normalize(glm::dvec3(0.48, 0.36, 0.8));
    s.view.up = {0.0, 1.0, 0.0};
    s.view.width = s.view.height = size;
    s.view.extent = 1.05 * std::sqrt(3.0) * kBoxSize;
    s.view.finalize();
    s.algorithm = preset_defaults(preset);
    s.algorithm.interpolation = Interpolation::data;
    s.algorithm.cell_face_rule = CellFaceRule::average_data;
    s.algorithm.fill_rule = FillRule::exact;
    if (preset == Preset::reference) {
        s.algorithm.tolerance = 1e-8;
        s.algorithm.accumulator = Accumulator::float64;
    }
    return s;
}

}  // namespace dvr::convergence
