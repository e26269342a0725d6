// `algorithm.opacity_correction_table` (the fast path of regular sampling's opacity correction)
// against the formula it stands in for, on whole renders: within a stated bound of the formula's
// image, the same bits with and without an observer (the metrics' path and the direct one), and for
// one thread and two.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "observer_bits.h"
#include "software/project.h"
#include "test_scenes.h"
#include "thread_counts.h"

namespace dvr {
namespace {

using namespace test;

TEST(OpacityCorrectionTableRender, WithinTheBoundOfTheFormulaAndTheSameBitsEitherWay) {
    const Volume volume = random_volume({9, 8, 7}, {1.0, 1.1, 0.9}, {-2.0, 0.5, 1.0}, 61);
    int compared = 0;
    for (const glm::dvec3 eye : {glm::dvec3(3.0, 5.0, 20.0), glm::dvec3(-17.0, 4.0, -6.0)})
        for (SamplingOrigin origin : {SamplingOrigin::entry, SamplingOrigin::midpoint})
            for (double step : {0.13, 0.37, 1.9}) {
                RenderSpec formula = base_spec(volume, Preset::raycast, Projection::orthographic, eye);
                formula.algorithm.sampling_origin = origin;
                formula.algorithm.step = step;
                RenderSpec table = formula;
                table.algorithm.opacity_correction_table = true;
                const Frame a = project_volume_scan_conversion(formula, volume, {});
                const Frame b = project_volume_scan_conversion(table, volume, {});
                // Each sample's alpha within 2.2e-6 of the formula's relative to it (2.5e-7 for the
                // table, 2e-6 for the formula, against the exact value: tests/core/
                // opacity_correction_table_test.cpp); a channel of the composite moves by at most the
                // sum of its samples' alpha changes, and a ray's alphas sum to at most its optical
                // depth: under 0.92 per unit (opacity 0.6) over a chord of at most 14.1 plus a step,
                // so 3.3e-5 (measured: under 4e-7).
                double worst = 0.0;
                bool differs = false;
                for (std::size_t p = 0; p < a.image.pixels.size(); ++p)
                    for (int c = 0; c < 4; ++c) {
                        worst = std::max(worst, double(std::abs(a.image.pixels[p][c] - b.image.pixels[p][c])));
                        differs = differs || a.image.pixels[p][c] != b.image.pixels[p][c];
                    }
                EXPECT_LE(worst, 3.3e-5) << "step " << step;
                compared += differs ? 1 : 0;
                const std::string what = "table, step " + std::to_string(step);
                expect_same_bits_with_an_observer(table, volume, what);
                const ThreadCounts t = thread_counts(table.view.height);
                expect_same_bits(project_volume_scan_conversion(table, volume, t.one).image,
                                 project_volume_scan_conversion(table, volume, t.two).image, what);
            }
    EXPECT_GT(compared, 0);  // the table is used: some images differ from the formula's
}

}  // namespace
}  // namespace dvr
