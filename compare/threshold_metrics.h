// ThresholdMetric: the paper's threshold-based metrics (§5; docs/rendering-model.md (11) and "Metrics") for
// one condition: per pixel, at the first composite step after which the condition holds, the number of
// cells entered, the eye distance and the volume distance. Pixels that never reach it stay NaN.
#pragma once

#include <cmath>
#include <cstdint>
#include <glm/glm.hpp>
#include <nlohmann/json.hpp>
#include <vector>

#include "core/condition.h"
#include "core/image.h"
#include "core/spec.h"
#include "software/composite_event.h"

namespace dvr {

// The accumulated associated RGBA after a step, computed as the float32 compositor does it
// (docs/rendering-model.md (5)): C_acc,new = C_acc,old + (1 - a_acc,old) C_i.
inline glm::vec4 accumulated_after(const CompositeEvent &event) {
    return event.accumulated_before + (1.0f - event.accumulated_before.w) * event.absolute;
}

// What a threshold condition tests after a step: the accumulated RGBA (`on: accumulated`) or the
// step's own sample RGBA, not premultiplied (`on: sample`).
inline glm::vec4 tested_rgba(const CompositeEvent &event, ThresholdOn on) {
    return on == ThresholdOn::accumulated ? accumulated_after(event) : event.sample;
}

class ThresholdMetric {
  public:
    // index N names the layers threshold<N>_cells, threshold<N>_eye_distance, threshold<N>_volume_distance.
    ThresholdMetric(int index, Condition condition, ThresholdOn on, int width, int height);

    // One composite step of pixel (event.x, event.y), inside the image. Events of one pixel arrive in
    // front-to-back order on one thread; different pixels may arrive concurrently (each pixel only
    // touches its own layer elements, so no lock is needed and the result does not depend on threads).
    void on_step(const CompositeEvent &event) {
        const std::size_t p = static_cast<std::size_t>(event.y) * width_ + event.x;
        if (!std::isnan(cells_.values[p])) return;  // reached at an earlier step
        if (!condition_(tested_rgba(event, on_))) return;
        cells_.values[p] = static_cast<float>(event.cells_entered);
        eye_distance_.values[p] = static_cast<float>(event.t);
        volume_distance_.values[p] = static_cast<float>(event.t - event.t_entry);
    }

    int index() const { return index_; }
    const Condition &condition() const { return condition_; }
    ThresholdOn on() const { return on_; }
    bool reached(int x, int y) const { return !std::isnan(cells_.at(x, y)); }
    std::int64_t reached_count() const;

    // NaN where not reached. Cells is exact in float up to 2^24 cells; the distances are rounded
    // from double to float once.
    const Layer &cells() const { return cells_; }
    const Layer &eye_distance() const { return eye_distance_; }
    const Layer &volume_distance() const { return volume_distance_; }

    // {"index", "condition", "on", "reached", "not_reached", "layers": [names]}
    nlohmann::json summary() const;

  private:
    int index_;
    Condition condition_;
    ThresholdOn on_;
    int width_;
    Layer cells_, eye_distance_, volume_distance_;
};

}  // namespace dvr
