// The opacity correction of regular samples from a table (`algorithm.opacity_correction_table`,
// docs/rendering-model.md (3)): alpha = 1 - (1 - o)^(L / unit) for one sample length L (the step),
// linearly interpolated between nodes over the unit-slab opacities where segment_alpha<float> calls
// log2 and exp2 (o in [1/32, 1/2]); elsewhere, and for any other length, segment_alpha<float>
// itself. The nodes are spaced so that the interpolation's error stays below 2^-24 of alpha
// (its bound h^2 / 8 max |alpha''| against alpha(1/32), the least alpha over the range), so the
// table is as close to the exact value as the float formula (measured in
// tests/core/opacity_correction_table_test.cpp).
#pragma once

#include "core/classification.h"

#include <algorithm>
#include <vector>

namespace dvr {

class OpacityCorrectionTable {
  public:
    static constexpr float kLowest = 1.0f / 32.0f, kHighest = 0.5f;
    // The table for samples of `length` (> 0, finite) under opacity unit length `unit` (> 0).
    OpacityCorrectionTable(float length, float unit);

    std::size_t nodes() const { return alpha_.size(); }

    // segment_alpha(opacity, length, unit) as the table gives it.
    float alpha(float opacity, float length) const {
        if (length == length_ && opacity >= kLowest && opacity <= kHighest) {
            const float u = (opacity - kLowest) * inverse_spacing_;
            const int k = std::min(int(u), last_);
            const float w = u - float(k);
            const float a0 = alpha_[std::size_t(k)], a1 = alpha_[std::size_t(k) + 1];
            return a0 + w * (a1 - a0);
        }
        return segment_alpha(opacity, length, unit_);
    }

  private:
    float length_, unit_;
    float inverse_spacing_ = 0.0f;
    int last_ = 0;  // the last interval's index
    std::vector<float> alpha_;
};

}  // namespace dvr
