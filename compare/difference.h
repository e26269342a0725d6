// Data-level difference (paper §5): a metric layer of A minus the same layer of B, with statistics
// over the pixels where both are defined and counts of the pixels where only one is; and the
// Pearson correlation used by the cell-probe difference.
#pragma once

#include <cstdint>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "core/image.h"

namespace dvr {

// Statistics of one layer over its defined (non-NaN) pixels, or of a difference over the pixels
// where both layers are defined. Accumulated in double (BatchedSum), two passes (mean, then the
// squared deviations). standard_deviation is the population one (divided by count). With no
// defined pixel, average/minimum/maximum/standard_deviation are NaN (written as null).
struct LayerStatistics {
    std::int64_t count = 0;  // pixels the statistics are over
    double average = 0.0;
    double minimum = 0.0;
    double maximum = 0.0;
    double standard_deviation = 0.0;
    nlohmann::json to_json() const;
};

// A - B. `layer` is named "<A name> - <B name>" (or A's name when the names agree), NaN where
// either is NaN; its values are the double differences rounded to float, `statistics` use the
// double differences.
struct LayerDifference {
    Layer layer;
    LayerStatistics statistics;      // over the pixels where both are defined
    std::int64_t count_both = 0;     // == statistics.count
    std::int64_t count_only_a = 0;   // A defined, B NaN
    std::int64_t count_only_b = 0;   // B defined, A NaN
    std::int64_t count_neither = 0;  // both NaN
    nlohmann::json to_json() const;
};

// Statistics of one layer over its non-NaN pixels.
LayerStatistics layer_statistics(const Layer &layer);

// A - B for two layers of the same size (InputError naming both sizes otherwise).
LayerDifference difference(const Layer &a, const Layer &b);

// Pearson correlation coefficient. Pairs where either value is NaN are left out. The result is
// NaN, with `reason` saying why, when fewer than two pairs remain or either side is constant
// (zero variance); otherwise it is in [-1, 1] and reason is empty. Identical non-constant inputs
// give 1 to within rounding (the two variances and the covariance are then the same sums).
struct CorrelationResult {
    double value = 0.0;
    std::int64_t count = 0;  // pairs used
    std::string reason;      // empty when value is defined
    bool defined() const { return reason.empty(); }
    nlohmann::json to_json() const;
};

CorrelationResult pearson_correlation(const std::vector<double> &a, const std::vector<double> &b);
// Over the pixels where both layers are defined.
CorrelationResult pearson_correlation(const Layer &a, const Layer &b);
// The coefficient alone (NaN in the degenerate cases above). Sizes must match (InputError).
double correlation(const std::vector<double> &a, const std::vector<double> &b);

}  // namespace dvr
