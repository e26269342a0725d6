// Hand-built composite event streams for the metric collector tests: the steps of one pixel, with
// the accumulated RGBA computed exactly as the float32 compositor does (docs/rendering-model.md (5)), so a test knows
// every event's numbers independently of any renderer.
#pragma once

#include <glm/glm.hpp>
#include <vector>

#include "software/composite_event.h"

namespace dvr::testing {

struct StepSpec {
    glm::ivec3 cell{0};
    double t_front = 0.0;
    double t_back = 0.0;
    glm::vec4 sample{0.0f};  // (r, g, b, alpha), not premultiplied
    int empty_cells_before =
        0;  // cells entered, but holding no step, between the previous step's cell and this one
};

struct PixelStream {
    std::vector<CompositeEvent> events;
    glm::vec4 composite{0.0f};  // the pixel's accumulated RGBA after the last step
};

// The position of a step is its back point (a cell segment); cells_entered counts the distinct
// consecutive cells plus the empty ones declared in between.
inline PixelStream make_pixel_stream(int x, int y, double t_entry, const std::vector<StepSpec> &steps) {
    PixelStream out;
    int cells_entered = 0;
    bool first = true;
    glm::ivec3 previous{0};
    for (const StepSpec &s : steps) {
        cells_entered += s.empty_cells_before;
        if (first || s.cell != previous) ++cells_entered;
        first = false;
        previous = s.cell;
        CompositeEvent e;
        e.x = x;
        e.y = y;
        e.cell = s.cell;
        e.t = s.t_back;
        e.t_front = s.t_front;
        e.t_back = s.t_back;
        e.t_entry = t_entry;
        e.cells_entered = cells_entered;
        e.sample = s.sample;
        e.absolute = glm::vec4(glm::vec3(s.sample) * s.sample.w, s.sample.w);
        e.accumulated_before = out.composite;
        out.composite = out.composite + (1.0f - out.composite.w) * e.absolute;
        out.events.push_back(e);
    }
    return out;
}

// The slab: n equal steps of length L and sample (rgb, a), one cell each along +x, entering at t_entry.
inline PixelStream make_slab_stream(int x, int y, int n, double t_entry, double length, glm::vec4 sample) {
    std::vector<StepSpec> steps;
    for (int k = 0; k < n; ++k) {
        steps.push_back({glm::ivec3(k, 0, 0), t_entry + k * length, t_entry + (k + 1) * length, sample, 0});
    }
    return make_pixel_stream(x, y, t_entry, steps);
}

}  // namespace dvr::testing
