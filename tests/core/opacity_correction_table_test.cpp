// The opacity correction table against the exact correction in double, beside the float formula it
// stands in for: over its range (unit-slab opacities 1/32 to 1/2) and for sample lengths of a
// hundredth to a thousand opacity units, the table within 2.5e-7 of the exact value relative to it
// (its interpolation is spaced for 2^-24 = 6e-8; the rest is float rounding of its nodes and its
// interpolation), the formula within the 2e-6 that core/classification.h states for it (measured
// here: 1.5e-6; log2 and exp2 in float); outside the range, or for another length, the table gives
// the formula's bits.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <random>

#include "core/opacity_correction_table.h"

namespace dvr {
namespace {

double exact_alpha(float opacity, float length, float unit) {
    const double p = double(length / unit);
    return -std::expm1(std::log1p(-double(opacity)) * p);
}

bool same_bits(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }

TEST(OpacityCorrectionTable, WithinTheFormulasRelativeErrorOfTheExactValue) {
    std::mt19937 rng(41);
    std::uniform_real_distribution<float> opacity(OpacityCorrectionTable::kLowest, OpacityCorrectionTable::kHighest);
    double worst_table = 0.0, worst_formula = 0.0;
    for (float length : {0.01f, 0.1f, 0.2f, 0.5f, 1.0f, 1.7f, 2.0f, 2.5f, 10.0f, 64.0f, 1000.0f}) {
        const float unit = 1.0f;
        const OpacityCorrectionTable table(length, unit);
        for (int k = 0; k < 200000; ++k) {
            float o = opacity(rng);
            if (k == 0) o = OpacityCorrectionTable::kLowest;
            if (k == 1) o = OpacityCorrectionTable::kHighest;
            const double exact = exact_alpha(o, length, unit);
            const double table_error = std::abs(table.alpha(o, length) - exact) / exact;
            const double formula_error = std::abs(segment_alpha(o, length, unit) - exact) / exact;
            worst_table = std::max(worst_table, table_error);
            worst_formula = std::max(worst_formula, formula_error);
            ASSERT_LE(table_error, 2.5e-7) << "length " << length << ", opacity " << o << ": "
                                           << table.alpha(o, length) << " against " << exact;
        }
    }
    EXPECT_LE(worst_formula, 2e-6);  // the float formula's own bound
    std::printf("worst relative error: table %.3g, formula %.3g\n", worst_table, worst_formula);
}

TEST(OpacityCorrectionTable, OutsideItsRangeAndForOtherLengthsTheFormulasBits) {
    const OpacityCorrectionTable table(0.2f, 1.0f);
    const float nan = std::numeric_limits<float>::quiet_NaN();
    for (float o : {0.0f, 1e-7f, 0.03f, std::nextafter(OpacityCorrectionTable::kLowest, 0.0f),
                    std::nextafter(OpacityCorrectionTable::kHighest, 1.0f), 0.7f, 0.999f, 1.0f, 2.0f, -0.5f, nan}) {
        EXPECT_TRUE(same_bits(table.alpha(o, 0.2f), segment_alpha(o, 0.2f, 1.0f))) << o;
    }
    for (float o : {0.05f, 0.3f}) {
        EXPECT_TRUE(same_bits(table.alpha(o, 0.1f), segment_alpha(o, 0.1f, 1.0f))) << o;  // another length
        EXPECT_TRUE(same_bits(table.alpha(o, 0.0f), 0.0f));
    }
}

TEST(OpacityCorrectionTable, NodesFollowTheCurvature) {
    // More nodes where alpha bends more against its least value (a long step, a short one), never
    // fewer than 64 or more than 65537.
    const std::size_t short_step = OpacityCorrectionTable(0.01f, 1.0f).nodes();
    const std::size_t step = OpacityCorrectionTable(0.2f, 1.0f).nodes();
    const std::size_t long_step = OpacityCorrectionTable(64.0f, 1.0f).nodes();
    EXPECT_GE(step, 65u);
    EXPECT_LE(long_step, 65537u);
    EXPECT_LT(step, long_step);
    EXPECT_GT(short_step, 65u);
    EXPECT_EQ(OpacityCorrectionTable(1.0f, 1.0f).nodes(), 65u);  // alpha = o: straight, the fewest
}

}  // namespace
}  // namespace dvr
