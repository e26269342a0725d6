#include "compare/threshold_metrics.h"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <utility>

namespace dvr {

namespace {
constexpr float kNotReached = std::numeric_limits<float>::quiet_NaN();
}

ThresholdMetric::ThresholdMetric(int index, Condition condition, ThresholdOn on, int width, int height)
    : index_(index),
      condition_(std::move(condition)),
      on_(on),
      width_(width),
      cells_(fmt::format("threshold{}_cells", index), width, height, kNotReached),
      eye_distance_(fmt::format("threshold{}_eye_distance", index), width, height, kNotReached),
      volume_distance_(fmt::format("threshold{}_volume_distance", index), width, height, kNotReached) {}

std::int64_t ThresholdMetric::reached_count() const {
    std::int64_t count = 0;
    for (float v : cells_.values) count += std::isnan(v) ? 0 : 1;
    return count;
}

nlohmann::json ThresholdMetric::summary() const {
    const std::int64_t reached = reached_count();
    return {{"index", index_},
            {"condition", condition_.to_string()},
            {"on", to_string(on_)},
            {"reached", reached},
            {"not_reached", static_cast<std::int64_t>(cells_.values.size()) - reached},
            {"layers", {cells_.name, eye_distance_.name, volume_distance_.name}}};
}

}  // namespace dvr
