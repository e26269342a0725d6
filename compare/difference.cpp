#include "compare/difference.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include "compare/batched_sum.h"
#include "core/error.h"

namespace dvr {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// JSON has no NaN: a NaN figure is written as null.
nlohmann::json number_or_null(double v) {
    return std::isnan(v) ? nlohmann::json(nullptr) : nlohmann::json(v);
}

// Statistics of the non-NaN values of `values` (two passes, double).
LayerStatistics statistics_of(const std::vector<double> &values) {
    LayerStatistics s;
    BatchedSum sum;
    double lo = std::numeric_limits<double>::infinity();
    double hi = -std::numeric_limits<double>::infinity();
    for (double v : values) {
        if (std::isnan(v)) continue;
        ++s.count;
        sum.add(v);
        lo = std::min(lo, v);
        hi = std::max(hi, v);
    }
    if (s.count == 0) {
        s.average = s.minimum = s.maximum = s.standard_deviation = kNaN;
        return s;
    }
    s.average = sum.total() / static_cast<double>(s.count);
    s.minimum = lo;
    s.maximum = hi;
    BatchedSum squares;
    for (double v : values) {
        if (std::isnan(v)) continue;
        const double d = v - s.average;
        squares.add(d * d);
    }
    s.standard_deviation = std::sqrt(squares.total() / static_cast<double>(s.count));
    return s;
}

void require_same_size(const Layer &a, const Layer &b, const char *where) {
    if (a.width != b.width || a.height != b.height) {
        throw_input_error(where, "layer sizes differ: A \"{}\" is {}x{}, B \"{}\" is {}x{}", a.name, a.width,
                          a.height, b.name, b.width, b.height);
    }
}

}  // namespace

nlohmann::json LayerStatistics::to_json() const {
    return {{"count", count},
            {"average", number_or_null(average)},
            {"minimum", number_or_null(minimum)},
            {"maximum", number_or_null(maximum)},
            {"standard_deviation", number_or_null(standard_deviation)}};
}

nlohmann::json LayerDifference::to_json() const {
    return {{"name", layer.name},           {"statistics", statistics.to_json()},
            {"count_both", count_both},     {"count_only_a", count_only_a},
            {"count_only_b", count_only_b}, {"count_neither", count_neither}};
}

nlohmann::json CorrelationResult::to_json() const {
    nlohmann::json j = {{"value", number_or_null(value)}, {"count", count}};
    if (!reason.empty()) j["reason"] = reason;
    return j;
}

LayerStatistics layer_statistics(const Layer &layer) {
    std::vector<double> values(layer.values.begin(), layer.values.end());
    return statistics_of(values);
}

LayerDifference difference(const Layer &a, const Layer &b) {
    require_same_size(a, b, "difference");
    LayerDifference out;
    out.layer = Layer(a.name == b.name ? a.name : a.name + " - " + b.name, a.width, a.height);
    std::vector<double> d(a.values.size(), kNaN);
    for (std::size_t i = 0; i < a.values.size(); ++i) {
        const bool has_a = !std::isnan(a.values[i]);
        const bool has_b = !std::isnan(b.values[i]);
        if (has_a && has_b) {
            d[i] = static_cast<double>(a.values[i]) - static_cast<double>(b.values[i]);
            ++out.count_both;
        } else if (has_a) {
            ++out.count_only_a;
        } else if (has_b) {
            ++out.count_only_b;
        } else {
            ++out.count_neither;
        }
        out.layer.values[i] = static_cast<float>(d[i]);
    }
    out.statistics = statistics_of(d);
    return out;
}

CorrelationResult pearson_correlation(const std::vector<double> &a, const std::vector<double> &b) {
    if (a.size() != b.size()) {
        throw_input_error("correlation", "the two series differ in length: A has {} values, B has {}",
                          a.size(), b.size());
    }
    CorrelationResult r;
    BatchedSum sum_a, sum_b;
    for (std::size_t i = 0; i < a.size(); ++i) {
        if (std::isnan(a[i]) || std::isnan(b[i])) continue;
        ++r.count;
        sum_a.add(a[i]);
        sum_b.add(b[i]);
    }
    r.value = kNaN;
    if (r.count < 2) {
        r.reason = fmt::format("fewer than two pairs where both are defined ({})", r.count);
        return r;
    }
    const double n = static_cast<double>(r.count);
    const double mean_a = sum_a.total() / n;
    const double mean_b = sum_b.total() / n;
    BatchedSum saa, sbb, sab;
    for (std::size_t i = 0; i < a.size(); ++i) {
        if (std::isnan(a[i]) || std::isnan(b[i])) continue;
        const double da = a[i] - mean_a;
        const double db = b[i] - mean_b;
        saa.add(da * da);
        sbb.add(db * db);
        sab.add(da * db);
    }
    const double var_a = saa.total();
    const double var_b = sbb.total();
    if (var_a == 0.0 && var_b == 0.0) {
        r.reason = "both A and B are constant";
    } else if (var_a == 0.0) {
        r.reason = "A is constant";
    } else if (var_b == 0.0) {
        r.reason = "B is constant";
    }
    if (!r.reason.empty()) return r;
    // sqrt of each variance separately: sqrt(var_a * var_b) could overflow or underflow.
    r.value = std::clamp(sab.total() / (std::sqrt(var_a) * std::sqrt(var_b)), -1.0, 1.0);
    return r;
}

CorrelationResult pearson_correlation(const Layer &a, const Layer &b) {
    require_same_size(a, b, "correlation");
    return pearson_correlation(std::vector<double>(a.values.begin(), a.values.end()),
                               std::vector<double>(b.values.begin(), b.values.end()));
}

double correlation(const std::vector<double> &a, const std::vector<double> &b) {
    return pearson_correlation(a, b).value;
}

}  // namespace dvr
