// Shear-warp's intermediate image and warp against the ideal shear-warp of the base algorithm.
#include "software/project.h"
#include "software/shear_warp_warp.h"
#include "test_scenes.h"

#include <gtest/gtest.h>

#include <cmath>

namespace dvr {
namespace {

RenderSpec shear_warp_spec(const Volume &volume, glm::dvec3 eye, int size) {
    RenderSpec s = test::base_spec(volume, Preset::shear_warp, Projection::orthographic, eye, size);
    s.algorithm.sampling = Sampling::object_slices;
    s.algorithm.interpolation = Interpolation::color;
    return s;
}

TEST(ShearWarp, WarpIsExactWhenPixelsAreTheIntermediateLattice) {
    // Viewing along -z with one pixel per grid point and pixel centres on the grid points: the
    // intermediate image is the final image, the warp resamples at its own pixels.
    Volume volume = test::random_volume({8, 8, 6}, {1, 1, 1}, {0, 0, 0}, 17);
    RenderSpec spec = shear_warp_spec(volume, {0, 0, 20}, 8);
    spec.view.up = {0, 1, 0};
    spec.view.extent = 8.0;
    // centre of the grid is at 3.5: pixel x covers [x - 0.5, x + 0.5] around grid point x
    spec.view.finalize();
    Frame ideal = project_volume_scan_conversion(spec, volume, {});
    Frame warped = render_shear_warp_intermediate(spec, volume);
    // Pixels at the right and top edge see grid points on the box boundary, which the half-open
    // rule of the ideal renderer excludes: compare the interior. 1e-6: the same samples in float.
    for (int y = 1; y < 7; ++y)
        for (int x = 0; x < 7; ++x)
            for (int c = 0; c < 4; ++c)
                EXPECT_NEAR(warped.image.at(x, y)[c], ideal.image.at(x, y)[c], 1e-6) << x << "," << y;
}

TEST(ShearWarp, WarpBlursObliqueViews) {
    // Oblique view, magnified (about 2.3 pixels per voxel): the warp interpolates the intermediate
    // image's rays bilinearly where the ideal shear-warp casts a ray per pixel, so the images differ
    // by more than float rounding and the warped one is smoother (lower total variation).
    Volume volume = test::random_volume({10, 10, 10}, {1, 1, 1}, {0, 0, 0}, 23);
    RenderSpec spec = shear_warp_spec(volume, {4, 3, 20}, 48);
    Frame ideal = project_volume_scan_conversion(spec, volume, {});
    Frame warped = render_shear_warp_intermediate(spec, volume);
    double max_diff = 0.0, tv_ideal = 0.0, tv_warped = 0.0;
    for (int y = 8; y < 40; ++y)
        for (int x = 8; x < 40; ++x) {
            max_diff = std::max(max_diff, double(std::abs(warped.image.at(x, y).a - ideal.image.at(x, y).a)));
            tv_ideal += std::abs(ideal.image.at(x + 1, y).a - ideal.image.at(x, y).a);
            tv_warped += std::abs(warped.image.at(x + 1, y).a - warped.image.at(x, y).a);
        }
    EXPECT_GT(max_diff, 1e-4);
    EXPECT_LT(tv_warped, tv_ideal);
}

}  // namespace
}  // namespace dvr
