// The cell-face rule preintegrated_table against the exact rule preintegrated on whole images, and
// its bits for any thread count.
#include "software/project.h"
#include "observer_bits.h"
#include "test_scenes.h"
#include "thread_counts.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace dvr {
namespace {

Frame render(RenderSpec spec, const Volume &volume, CellFaceRule rule, const ProjectOptions &options = {},
             PreintegrationArithmetic arithmetic = PreintegrationArithmetic::float64) {
    spec.algorithm.cell_face_rule = rule;
    spec.algorithm.preintegration_arithmetic = arithmetic;
    return project_volume_scan_conversion(spec, volume, options);
}

TEST(PreintegratedTable, ImagesWithinTheirBoundOfTheExactRule) {
    // Each segment's alpha is exact and its colour within 1.1e-5 of the exact rule's (ramp_tf over
    // random segments as in tests/core/preintegration_table_test.cpp, measured at the default size);
    // over a pixel the errors add, each weighted by the transmittance before it, so a ray through
    // at most 9 + 8 + 7 cells is within 24 * 1.1e-5 = 2.6e-4. Measured: 5.5e-6. Bound: 2.6e-4.
    std::mt19937 rng(5);
    Volume volume = test::random_volume({9, 8, 7}, {1, 1, 1}, {0, 0, 0}, 13);
    double worst = 0.0;
    for (Projection projection : {Projection::orthographic, Projection::perspective})
        for (int view = 0; view < 3; ++view) {
            RenderSpec spec = test::base_spec(volume, Preset::raycast_cellface, projection,
                                              18.0 * test::random_direction(rng), 40);
            Frame exact = render(spec, volume, CellFaceRule::preintegrated);
            Frame fast = render(spec, volume, CellFaceRule::preintegrated_table);
            ASSERT_EQ(exact.stats.fragments, fast.stats.fragments);
            for (size_t n = 0; n < exact.image.pixels.size(); ++n)
                for (int c = 0; c < 4; ++c)
                    worst = std::max(worst, double(std::abs(exact.image.pixels[n][c] - fast.image.pixels[n][c])));
        }
    EXPECT_LT(worst, 2.6e-4);
    EXPECT_GT(worst, 0.0);  // the table was used: not the exact rule again
}

TEST(PreintegratedTable, FloatArithmeticWithinItsBoundOfTheDoubleAndTheExactRule) {
    // preintegration_arithmetic float32: each segment within 3e-6 per channel of the double path
    // (tests/core/preintegration_table_test.cpp); over a ray through at most 9 + 8 + 7 cells the
    // differences add, each weighted by the transmittance before it: 24 * 3e-6 = 7.2e-5, plus the
    // compositing's float rounding (24 steps of a few ulps of 1, 1e-5 in all). Bound 8.2e-5 against
    // the double path; against the exact rule that plus the double path's 2.6e-4.
    std::mt19937 rng(9);
    Volume volume = test::random_volume({9, 8, 7}, {1, 1, 1}, {0, 0, 0}, 17);
    double worst_double = 0.0, worst_exact = 0.0;
    for (Projection projection : {Projection::orthographic, Projection::perspective})
        for (int view = 0; view < 3; ++view) {
            RenderSpec spec = test::base_spec(volume, Preset::raycast_cellface, projection,
                                              18.0 * test::random_direction(rng), 40);
            Frame exact = render(spec, volume, CellFaceRule::preintegrated);
            Frame table = render(spec, volume, CellFaceRule::preintegrated_table);
            Frame fast = render(spec, volume, CellFaceRule::preintegrated_table, {}, PreintegrationArithmetic::float32);
            ASSERT_EQ(table.stats.fragments, fast.stats.fragments);
            for (size_t n = 0; n < fast.image.pixels.size(); ++n)
                for (int c = 0; c < 4; ++c) {
                    const double f = fast.image.pixels[n][c];
                    worst_double = std::max(worst_double, std::abs(f - double(table.image.pixels[n][c])));
                    worst_exact = std::max(worst_exact, std::abs(f - double(exact.image.pixels[n][c])));
                }
        }
    EXPECT_LT(worst_double, 8.2e-5);
    EXPECT_LT(worst_exact, 2.6e-4 + 8.2e-5);
    EXPECT_GT(worst_double, 0.0);  // the float path was taken
}

TEST(PreintegratedTable, SameBitsWithAndWithoutAnObserver) {
    // Without an observer the table's segments go straight to the compositor (no Fragment, no
    // Step); with one they take the integrator's general path. Both must give the same bits, in
    // double and in float, under both projections.
    std::mt19937 rng(21);
    Volume volume = test::random_volume({9, 8, 7}, {1, 1, 1}, {0, 0, 0}, 23);
    for (Projection projection : {Projection::orthographic, Projection::perspective})
        for (PreintegrationArithmetic arithmetic : {PreintegrationArithmetic::float64, PreintegrationArithmetic::float32}) {
            RenderSpec spec = test::base_spec(volume, Preset::raycast_cellface, projection,
                                              18.0 * test::random_direction(rng), 40);
            spec.algorithm.cell_face_rule = CellFaceRule::preintegrated_table;
            spec.algorithm.preintegration_arithmetic = arithmetic;
            test::expect_same_bits_with_an_observer(spec, volume, to_string(arithmetic));
        }
}

TEST(PreintegratedTable, SameBitsForAnyThreadCount) {
    std::mt19937 rng(78);
    Volume volume = test::random_volume({9, 8, 7}, {1, 1, 1}, {0, 0, 0}, 6);
    RenderSpec spec = test::base_spec(volume, Preset::raycast_cellface, Projection::perspective,
                                      18.0 * test::random_direction(rng), 64);
    const test::ThreadCounts threads = test::thread_counts(spec.view.height);
    for (PreintegrationArithmetic arithmetic : {PreintegrationArithmetic::float64, PreintegrationArithmetic::float32}) {
        Frame a = render(spec, volume, CellFaceRule::preintegrated_table, threads.one, arithmetic);
        Frame b = render(spec, volume, CellFaceRule::preintegrated_table, threads.two, arithmetic);
        test::expect_same_bits(a.image, b.image, to_string(arithmetic));
    }
}

}  // namespace
}  // namespace dvr
