// The compositor (docs/rendering-model.md (5)): front-to-back "over" of associated colours into a pixel's state, in the
// accumulator's precision, emitting one CompositeEvent per step to the observer when there is one.
// The per-pixel state is something a brick could start from (not only zero), as the distributed
// design needs.
#pragma once

#include "core/check.h"
#include "software/composite_event.h"

#include <glm/glm.hpp>

#include <optional>

namespace dvr {

// One composite step: the ray interval it stands for, its position, its sample and its associated
// colour C = rgb * alpha.
struct Step {
    double t = 0.0, t_front = 0.0, t_back = 0.0;
    glm::vec4 sample{0.0f};  // (r, g, b, alpha), not premultiplied; see sample_from_color
    glm::dvec4 color{0.0};   // associated
    // The sample is color / alpha (0 where alpha is 0), made only for an observer: a segment's
    // three divisions are then not paid per fragment when nothing looks at them.
    bool sample_from_color = false;

    glm::vec4 observed_sample() const {
        if (!sample_from_color) return sample;
        const glm::dvec3 rgb = color.a > 0.0 ? glm::dvec3(color) / color.a : glm::dvec3(0.0);
        return glm::vec4(glm::vec3(rgb), float(color.a));
    }
};

template <typename Acc>
struct PixelState {
    glm::vec<4, Acc> accumulated{Acc(0)};
    double t_entry = 0.0;
    double t_exit = 0.0;  // the ray's exit from the volume box (with t_entry, on the first fragment)
    glm::ivec3 last_cell{-1};
    int cells_entered = 0;  // maintained only when an observer needs it
    bool has_entry = false;
    bool terminated = false;
};

struct Compositor {
    CompositeObserver *observer = nullptr;
    std::optional<double> early_termination;

    // Composites one step; returns false when the pixel has terminated (early termination).
    template <typename Acc>
    bool composite(PixelState<Acc> &px, int x, int y, const glm::ivec3 &cell, const Step &step) const {
        // A step's opacity is a probability, and "over" keeps the accumulated one in [0, 1] and
        // never lowers it (front-to-back order is what makes the early-termination test valid).
        glm::vec<4, Acc> before = px.accumulated;
        glm::vec<4, Acc> color = over(px, step.color);
        if (observer) {
            CompositeEvent e;
            e.x = x;
            e.y = y;
            e.cell = cell;
            e.t = step.t;
            e.t_front = step.t_front;
            e.t_back = step.t_back;
            e.t_entry = px.t_entry;
            e.cells_entered = px.cells_entered;
            e.sample = step.observed_sample();
            e.absolute = glm::vec4(color);
            e.accumulated_before = glm::vec4(before);
            observer->on_step(e);
        }
        return !terminates(px);
    }

    // composite() of a step no observer looks at: the same sums, the same bits.
    template <typename Acc>
    bool composite_unobserved(PixelState<Acc> &px, const glm::dvec4 &c) const {
        over(px, c);
        return !terminates(px);
    }

  private:
    // "over" of the associated colour c into the pixel; returns c in the accumulator's precision.
    template <typename Acc>
    static glm::vec<4, Acc> over(PixelState<Acc> &px, const glm::dvec4 &c) {
        DVR_DCHECK_IN_RANGE(c.a, 0.0, 1.0);
        const glm::vec<4, Acc> before = px.accumulated;
        const glm::vec<4, Acc> color(c);
        px.accumulated = before + (Acc(1) - before.a) * color;
        DVR_DCHECK_GE(px.accumulated.a, before.a);
        DVR_DCHECK_LE(px.accumulated.a, Acc(1));
        return color;
    }
    template <typename Acc>
    bool terminates(PixelState<Acc> &px) const {
        if (early_termination && px.accumulated.a >= Acc(*early_termination)) {
            px.terminated = true;
            return true;
        }
        return false;
    }
};

}  // namespace dvr
