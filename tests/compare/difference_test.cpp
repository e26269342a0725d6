#include "compare/difference.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <random>

#include "core/error.h"

namespace dvr {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

Layer make_layer(const std::string &name, int w, int h, std::vector<float> values) {
    Layer layer(name, w, h);
    layer.values = std::move(values);
    return layer;
}

TEST(Difference, StatisticsOverPixelsWhereBothAreDefined) {
    const Layer a = make_layer("cells", 3, 2, {1.0f, kNaN, 3.0f, kNaN, 5.0f, 7.0f});
    const Layer b = make_layer("cells", 3, 2, {0.5f, 2.0f, kNaN, kNaN, 1.0f, 7.0f});
    const LayerDifference d = difference(a, b);
    EXPECT_EQ(d.layer.name, "cells");
    EXPECT_EQ(d.layer.width, 3);
    EXPECT_EQ(d.layer.height, 2);
    EXPECT_EQ(d.count_both, 3);
    EXPECT_EQ(d.count_only_a, 1);   // index 2
    EXPECT_EQ(d.count_only_b, 1);   // index 1
    EXPECT_EQ(d.count_neither, 1);  // index 3
    EXPECT_EQ(d.statistics.count, 3);
    EXPECT_EQ(d.layer.values[0], 0.5f);
    EXPECT_TRUE(std::isnan(d.layer.values[1]));
    EXPECT_TRUE(std::isnan(d.layer.values[2]));
    EXPECT_TRUE(std::isnan(d.layer.values[3]));
    EXPECT_EQ(d.layer.values[4], 4.0f);
    EXPECT_EQ(d.layer.values[5], 0.0f);
    // Differences 0.5, 4, 0: mean 1.5, population variance ((-1)^2 + 2.5^2 + (-1.5)^2) / 3.
    // All inputs are exact binary fractions; only the final sqrt and divisions round.
    EXPECT_DOUBLE_EQ(d.statistics.average, 1.5);
    EXPECT_EQ(d.statistics.minimum, 0.0);
    EXPECT_EQ(d.statistics.maximum, 4.0);
    EXPECT_DOUBLE_EQ(d.statistics.standard_deviation, std::sqrt(9.5 / 3.0));

    const nlohmann::json j = d.to_json();
    EXPECT_EQ(j["count_only_a"].get<int>(), 1);
    EXPECT_EQ(j["count_only_b"].get<int>(), 1);
    EXPECT_DOUBLE_EQ(j["statistics"]["average"].get<double>(), 1.5);
}

TEST(Difference, NamesBothLayersWhenTheyDiffer) {
    const Layer a = make_layer("cells_a", 1, 1, {2.0f});
    const Layer b = make_layer("cells_b", 1, 1, {3.0f});
    EXPECT_EQ(difference(a, b).layer.name, "cells_a - cells_b");
    EXPECT_EQ(difference(a, b).layer.values[0], -1.0f);
}

TEST(Difference, NothingDefinedGivesNaNStatisticsWrittenAsNull) {
    const Layer a = make_layer("x", 2, 1, {kNaN, 1.0f});
    const Layer b = make_layer("x", 2, 1, {2.0f, kNaN});
    const LayerDifference d = difference(a, b);
    EXPECT_EQ(d.count_both, 0);
    EXPECT_TRUE(std::isnan(d.statistics.average));
    EXPECT_TRUE(std::isnan(d.statistics.standard_deviation));
    const nlohmann::json j = d.statistics.to_json();
    EXPECT_TRUE(j["average"].is_null());
    EXPECT_TRUE(j["minimum"].is_null());
    EXPECT_EQ(j["count"].get<int>(), 0);
}

TEST(Difference, LayerStatisticsSkipNaN) {
    const Layer a = make_layer("x", 4, 1, {kNaN, 2.0f, 4.0f, kNaN});
    const LayerStatistics s = layer_statistics(a);
    EXPECT_EQ(s.count, 2);
    EXPECT_EQ(s.average, 3.0);
    EXPECT_EQ(s.minimum, 2.0);
    EXPECT_EQ(s.maximum, 4.0);
    EXPECT_EQ(s.standard_deviation, 1.0);
}

TEST(Difference, MismatchedSizesNameBothSizes) {
    const Layer a("cells", 3, 4), b("cells", 4, 3);
    try {
        difference(a, b);
        FAIL() << "expected InputError";
    } catch (const InputError &e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("3x4"), std::string::npos) << what;
        EXPECT_NE(what.find("4x3"), std::string::npos) << what;
    }
    EXPECT_THROW(pearson_correlation(a, b), InputError);
}

TEST(Correlation, IdenticalIsOneAndNegatedIsMinusOne) {
    std::mt19937 rng(5);
    std::normal_distribution<double> g(3.0, 2.0);
    std::vector<double> x(1000);
    for (double &v : x) v = g(rng);
    std::vector<double> negated(x.size()), affine(x.size());
    for (std::size_t i = 0; i < x.size(); ++i) {
        negated[i] = -x[i];
        affine[i] = 0.5 * x[i] + 7.0;
    }
    // Identical: covariance and both variances are the same sums, so r is 1 up to the rounding
    // of one division and two square roots (a few ulps).
    EXPECT_NEAR(correlation(x, x), 1.0, 1e-12);
    // Negation is exact in floating point: the same sums with the sign flipped.
    EXPECT_NEAR(correlation(x, negated), -1.0, 1e-12);
    // An affine map rounds each value once (relative 1e-16); r stays 1 to ~1e-15.
    EXPECT_NEAR(correlation(x, affine), 1.0, 1e-12);
}

TEST(Correlation, KnownValue) {
    // dx = -2..2, dy = (-2, 0, 1, 0, 1): sxy = 6, sxx = 10, syy = 6, r = 6 / sqrt(60).
    const std::vector<double> x = {1, 2, 3, 4, 5}, y = {2, 4, 5, 4, 5};
    EXPECT_NEAR(correlation(x, y), 6.0 / std::sqrt(60.0), 1e-15);  // a few ulps of rounding
}

TEST(Correlation, DegenerateCasesAreNaNWithAReason) {
    const std::vector<double> constant(10, 4.0);
    std::vector<double> ramp(10);
    for (std::size_t i = 0; i < ramp.size(); ++i) ramp[i] = static_cast<double>(i);

    CorrelationResult r = pearson_correlation(constant, ramp);
    EXPECT_TRUE(std::isnan(r.value));
    EXPECT_FALSE(r.defined());
    EXPECT_EQ(r.reason, "A is constant");
    r = pearson_correlation(ramp, constant);
    EXPECT_EQ(r.reason, "B is constant");
    r = pearson_correlation(constant, constant);
    EXPECT_EQ(r.reason, "both A and B are constant");
    EXPECT_TRUE(std::isnan(correlation(constant, constant)));

    r = pearson_correlation(std::vector<double>{1.0}, std::vector<double>{2.0});
    EXPECT_TRUE(std::isnan(r.value));
    EXPECT_NE(r.reason.find("fewer than two"), std::string::npos);
    r = pearson_correlation(std::vector<double>{}, std::vector<double>{});
    EXPECT_EQ(r.count, 0);
    EXPECT_FALSE(r.defined());

    const nlohmann::json j = pearson_correlation(constant, ramp).to_json();
    EXPECT_TRUE(j["value"].is_null());
    EXPECT_EQ(j["reason"].get<std::string>(), "A is constant");

    EXPECT_THROW(correlation(ramp, std::vector<double>(3, 1.0)), InputError);
}

TEST(Correlation, PairsWithNaNAreLeftOut) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    // Without the NaN pairs: (1,2), (2,4), (3,6): r = 1.
    const std::vector<double> x = {1, nan, 2, 100, 3}, y = {2, 50, 4, nan, 6};
    const CorrelationResult r = pearson_correlation(x, y);
    EXPECT_EQ(r.count, 3);
    EXPECT_NEAR(r.value, 1.0, 1e-12);  // exact small integers; rounding of sqrt only

    const Layer la = make_layer("p", 5, 1, {1, kNaN, 2, 100, 3});
    const Layer lb = make_layer("p", 5, 1, {-2, 50, -4, kNaN, -6});
    const CorrelationResult rl = pearson_correlation(la, lb);
    EXPECT_EQ(rl.count, 3);
    EXPECT_NEAR(rl.value, -1.0, 1e-12);
}

}  // namespace
}  // namespace dvr
