// Table 1 of the paper in the base algorithm: what makes each simulated algorithm the algorithm it
// is. Orthographic 3D-texture slicing is ray casting with samples shared from the eye plane;
// shear-warp samples lie on the grid planes of the principal axis, which follows d in voxel units;
// perspective slicing takes samples dt / cos(theta) apart along a ray, and its opacity correction
// (per_ray or none) is exactly the closed form of a constant slab either way.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "software/integrators.h"
#include "software/project.h"
#include "test_scenes.h"

namespace dvr {
namespace {

RenderSpec with_preset(RenderSpec spec, Preset preset) {
    spec.algorithm.preset = preset;
    switch (preset) {
        case Preset::volume_texture:
            spec.algorithm.sampling = Sampling::slices;
            spec.algorithm.sampling_origin = SamplingOrigin::eye;
            break;
        case Preset::shear_warp:
            spec.algorithm.sampling = Sampling::object_slices;
            break;
        default:
            spec.algorithm.sampling = Sampling::regular;
    }
    return spec;
}

double max_difference(const Image &a, const Image &b) {
    double worst = 0.0;
    for (size_t n = 0; n < a.pixels.size(); ++n)
        for (int c = 0; c < 4; ++c)
            worst = std::max(worst, double(std::abs(a.pixels[n][c] - b.pixels[n][c])));
    return worst;
}

TEST(Table1, OrthographicVolumeTextureIsRaycastSampledFromTheEye) {
    std::mt19937 rng(11);
    Volume volume = test::random_volume({7, 6, 8}, {1.0, 0.8, 1.1}, {-1.0, 0.0, 2.0}, 23);
    for (int n = 0; n < 4; ++n) {
        RenderSpec base = test::base_spec(volume, Preset::raycast, Projection::orthographic,
                                          20.0 * test::random_direction(rng), 32);
        base.algorithm.step = 0.23;
        for (Interpolation interpolation : {Interpolation::data, Interpolation::color}) {
            base.algorithm.interpolation = interpolation;
            RenderSpec slices = with_preset(base, Preset::volume_texture);
            RenderSpec ray = with_preset(base, Preset::raycast);
            ray.algorithm.sampling_origin = SamplingOrigin::eye;  // t_0 = 0, as the slices
            Frame a = project_volume_scan_conversion(slices, volume, {});
            Frame b = project_volume_scan_conversion(ray, volume, {});
            // Float precision: both take the samples t = k dt (k integer) in [t_entry, t_exit) and
            // composite in float32; 1e-6 allows a different rounding of a sample's interpolation.
            EXPECT_LE(max_difference(a.image, b.image), 1e-6)
                << "view " << n << " " << to_string(interpolation);
            EXPECT_EQ(a.stats.steps, b.stats.steps);
            // Not vacuous: sampling from the volume entry instead takes other samples.
            ray.algorithm.sampling_origin = SamplingOrigin::entry;
            Frame c = project_volume_scan_conversion(ray, volume, {});
            EXPECT_GT(max_difference(a.image, c.image), 1e-3) << "view " << n;
        }
    }
}

TEST(Table1, PerspectiveVolumeTextureSlicesArePlanesNotShells) {
    // Under perspective the slices are planes perpendicular to d: ray casting from the eye takes
    // samples on spheres around it instead, so the two differ (except along the centre line).
    std::mt19937 rng(12);
    Volume volume = test::random_volume({7, 6, 8}, {1.0, 0.8, 1.1}, {-1.0, 0.0, 2.0}, 29);
    RenderSpec base = test::base_spec(volume, Preset::raycast, Projection::perspective,
                                      14.0 * test::random_direction(rng), 32);
    base.algorithm.step = 0.23;
    RenderSpec ray = with_preset(base, Preset::raycast);
    ray.algorithm.sampling_origin = SamplingOrigin::eye;
    Frame a = project_volume_scan_conversion(with_preset(base, Preset::volume_texture), volume, {});
    Frame b = project_volume_scan_conversion(ray, volume, {});
    EXPECT_GT(max_difference(a.image, b.image), 1e-3);
}

// Each shear-warp sample of a rendering: on a grid plane of the principal axis, standing for
// s_a / |d_a|, and a pixel's samples are exactly the crossings of those planes in [t_entry, t_exit).
void check_object_slices(const RenderSpec &spec, const Volume &volume, int axis, int *samples) {
    test::EventRecorder events(spec.view.width, spec.view.height);
    ProjectOptions options;
    options.observer = &events;
    project_volume_scan_conversion(spec, volume, options);
    Box box = volume.box(DataModel::cell);
    *samples = 0;
    for (int y = 0; y < spec.view.height; ++y)
        for (int x = 0; x < spec.view.width; ++x) {
            Ray ray = spec.view.pixel_ray(x, y);
            for (const CompositeEvent &e : events.at(x, y)) {
                ++*samples;
                double coordinate = ray.origin[axis] + e.t * ray.direction[axis];
                double index = (coordinate - volume.origin[axis]) / volume.spacing[axis];
                // 1e-9 world units: t is the plane's own t, so the point is on it to rounding
                // (1e-15 relative of coordinates of size ~10).
                ASSERT_NEAR(coordinate, volume.origin[axis] + std::round(index) * volume.spacing[axis], 1e-9)
                    << "pixel " << x << "," << y << " axis " << axis;
                double length = volume.spacing[axis] / std::abs(ray.direction[axis]);
                // 1e-6 relative: the step's length is held in float32.
                ASSERT_NEAR(e.t_back - e.t_front, length, 1e-6 * length);
            }
            // The crossings, counted here with the same plane positions origin + m s (docs/rendering-model.md (1)).
            test::RaySegment seg = test::ray_box(ray, box);
            int expected = 0;
            if (seg.hit && ray.direction[axis] != 0.0)
                for (int m = 0; m < volume.dims[axis]; ++m) {
                    double t = (volume.origin[axis] + m * volume.spacing[axis] - ray.origin[axis]) /
                               ray.direction[axis];
                    expected += t >= seg.t_entry && t < seg.t_exit;
                }
            ASSERT_EQ(int(events.at(x, y).size()), expected) << "pixel " << x << "," << y;
        }
}

TEST(Table1, ShearWarpSamplesLieOnThePrincipalAxisPlanes) {
    std::mt19937 rng(13);
    Volume volume = test::random_volume({6, 7, 5}, {1.0, 0.6, 1.4}, {0.5, -1.0, 0.0}, 31);
    for (int n = 0; n < 6; ++n) {
        Projection projection = n < 3 ? Projection::orthographic : Projection::perspective;
        RenderSpec spec = with_preset(
            test::base_spec(volume, Preset::shear_warp, projection, 16.0 * test::random_direction(rng), 24),
            Preset::shear_warp);
        int axis = ObjectSliceSampling::principal_axis(spec.view.direction(), volume.spacing);
        int samples = 0;
        check_object_slices(spec, volume, axis, &samples);
        EXPECT_GT(samples, 200) << "view " << n;
    }
}

TEST(Table1, ShearWarpPrincipalAxisFollowsDInVoxelUnits) {
    // Spacing (1, 0.5, 1): d ~ (1, 0.45, 0.2) is (1, 0.9, 0.2) in voxel units (axis x); d ~ (1,
    // 0.55, 0.2) is (1, 1.1, 0.2) (axis y), although x is still d's largest world component.
    Volume volume = test::random_volume({6, 9, 5}, {1.0, 0.5, 1.0}, {0.0, 0.0, 0.0}, 37);
    struct Case {
        glm::dvec3 d;
        int axis;
    };
    for (Case c : {Case{{1.0, 0.45, 0.2}, 0}, Case{{1.0, 0.55, 0.2}, 1}, Case{{-1.0, -0.45, 0.2}, 0},
                   Case{{-1.0, 0.55, -0.2}, 1}})
        for (Projection projection : {Projection::orthographic, Projection::perspective}) {
            RenderSpec spec = with_preset(
                test::base_spec(volume, Preset::shear_warp, projection, -16.0 * glm::normalize(c.d), 24),
                Preset::shear_warp);
            ASSERT_EQ(ObjectSliceSampling::principal_axis(spec.view.direction(), volume.spacing), c.axis);
            int samples = 0;
            check_object_slices(spec, volume, c.axis, &samples);
            EXPECT_GT(samples, 200);
            // Not vacuous: the samples are not all on the other axis' planes.
            test::EventRecorder events(spec.view.width, spec.view.height);
            ProjectOptions options;
            options.observer = &events;
            project_volume_scan_conversion(spec, volume, options);
            int other = 1 - c.axis, off = 0;
            for (int y = 0; y < 24; ++y)
                for (int x = 0; x < 24; ++x) {
                    Ray ray = spec.view.pixel_ray(x, y);
                    for (const CompositeEvent &e : events.at(x, y)) {
                        double index =
                            (ray.origin[other] + e.t * ray.direction[other] - volume.origin[other]) /
                            volume.spacing[other];
                        off += std::abs(index - std::round(index)) > 1e-6;
                    }
                }
            EXPECT_GT(off, samples / 2);
        }
}

TEST(Table1, PrincipalAxisTiesGoXThenYThenZ) {
    const glm::dvec3 one(1.0);
    EXPECT_EQ(ObjectSliceSampling::principal_axis({1, 1, 1}, one), 0);
    EXPECT_EQ(ObjectSliceSampling::principal_axis({0, -1, 1}, one), 1);
    EXPECT_EQ(ObjectSliceSampling::principal_axis({0.5, -1, 1}, one), 1);
    EXPECT_EQ(ObjectSliceSampling::principal_axis({0.1, 0.2, -0.3}, one), 2);
    EXPECT_EQ(ObjectSliceSampling::principal_axis({0.2, 0.1, 0.3}, {0.1, 1.0, 1.0}), 0);
    EXPECT_EQ(ObjectSliceSampling::principal_axis({1.0, 0.5, 0.0}, {2.0, 1.0, 1.0}),
              0);  // a tie in voxel units
}

TEST(Table1, PerspectiveSlicesOpacityCorrectionIsTheCosineFactor) {
    // A constant slab under perspective slices: the samples along a ray are t_k = k dt / cos(theta)
    // (cos(theta) = dot(ray, d)) in [t_entry, t_exit). per_ray gives each the length dt / cos(theta):
    // alpha = 1 - (1 - o)^(n dt / (cos(theta) unit)); none keeps dt: 1 - (1 - o)^(n dt / unit).
    Volume volume = test::constant_volume({6, 5, 7}, 0.4f);
    volume.spacing = {1.0, 0.9, 1.2};
    const glm::dvec3 rgb(0.3, 0.8, 0.5);
    const double o = 0.25, unit = 1.3, dt = 0.21;
    std::mt19937 rng(14);
    Box box = volume.box(DataModel::cell);
    for (int n = 0; n < 3; ++n) {
        RenderSpec spec = test::base_spec(volume, Preset::volume_texture, Projection::perspective,
                                          12.0 * test::random_direction(rng), 32);
        spec = with_preset(spec, Preset::volume_texture);
        spec.view.fov_y_degrees = 60.0;  // wide: cos(theta) down to ~0.82 at the corners
        spec.view.finalize();
        spec.transfer_function = test::constant_tf(rgb, o, unit);
        spec.algorithm.step = dt;
        spec.algorithm.interpolation = Interpolation::color;
        RenderSpec none = spec;
        spec.algorithm.opacity_correction = OpacityCorrection::per_ray;
        none.algorithm.opacity_correction = OpacityCorrection::none;
        Frame per_ray = project_volume_scan_conversion(spec, volume, {});
        Frame fixed = project_volume_scan_conversion(none, volume, {});
        double largest_difference = 0.0;
        int checked = 0;
        for (int y = 0; y < 32; ++y)
            for (int x = 0; x < 32; ++x) {
                Ray ray = spec.view.pixel_ray(x, y);
                double dt_ray = dt / glm::dot(ray.direction, spec.view.direction());
                test::RaySegment seg = test::ray_box(ray, box);
                // 1e-9: far above rounding, far below the sample spacing.
                test::SampleCount k = test::count_regular_samples(0.0, dt_ray, seg.t_entry, seg.t_exit, 1e-9);
                if (k.ambiguous) continue;
                ++checked;
                double a_per_ray = 1.0 - std::pow(1.0 - o, k.n * dt_ray / unit);
                double a_none = 1.0 - std::pow(1.0 - o, k.n * dt / unit);
                glm::vec4 p = per_ray.image.at(x, y), q = fixed.image.at(x, y);
                // 1e-5: float32 compositing of at most ~60 samples (60 * 2^-24 < 4e-6).
                ASSERT_NEAR(p.a, a_per_ray, 1e-5) << "pixel " << x << "," << y;
                ASSERT_NEAR(q.a, a_none, 1e-5) << "pixel " << x << "," << y;
                for (int c = 0; c < 3; ++c) {
                    ASSERT_NEAR(p[c], rgb[c] * a_per_ray, 1e-5);
                    ASSERT_NEAR(q[c], rgb[c] * a_none, 1e-5);
                }
                largest_difference = std::max(largest_difference, double(p.a - q.a));
            }
        EXPECT_GT(checked, 1000);
        EXPECT_GT(largest_difference, 0.01) << "the cosine factor shows off the centre";
    }
}

TEST(Table1, EveryAlgorithmGivesTheSameBitsForAnyThreadCount) {
    // Bands of rows, each from its own list of cells in visibility order: 1 thread with the whole
    // image as one band and 2 threads with 3-row bands (which cut cells' projections at other
    // rows) give the same image and the same events.
    std::mt19937 rng(15);
    Volume volume = test::random_volume({8, 7, 9}, {1.0, 0.9, 1.1}, {0.0, 0.0, 0.0}, 41);
    for (Projection projection : {Projection::orthographic, Projection::perspective}) {
        RenderSpec base =
            test::base_spec(volume, Preset::raycast, projection, 16.0 * test::random_direction(rng), 40);
        for (Preset preset : {Preset::raycast, Preset::raycast_cellface, Preset::volume_texture,
                              Preset::shear_warp, Preset::reference, Preset::coherent_projection}) {
            RenderSpec spec = with_preset(base, preset);
            if (preset == Preset::raycast_cellface) spec.algorithm.sampling = Sampling::cell_face;
            if (preset == Preset::reference) spec.algorithm.accumulator = Accumulator::float64;
            if (preset == Preset::coherent_projection) {
                spec.algorithm.scan_conversion = ScanConversion::polygon;
                spec.algorithm.sampling = Sampling::cell_face;
                spec.algorithm.fill_rule = FillRule::top_left;
            }
            Image images[2];
            std::int64_t steps[2];
            std::vector<test::EventRecorder> events(2, test::EventRecorder(40, 40));
            for (int threads : {1, 2}) {
                ProjectOptions options;
                options.threads = threads;
                options.band_rows = threads == 1 ? 40 : 3;
                options.observer = &events[threads - 1];
                Frame f = preset == Preset::coherent_projection
                              ? project_polygon_scan_conversion(spec, volume, options)
                              : project_volume_scan_conversion(spec, volume, options);
                images[threads - 1] = f.image;
                steps[threads - 1] = f.stats.steps;
            }
            EXPECT_EQ(steps[0], steps[1]) << to_string(preset);
            EXPECT_GT(steps[0], 0) << to_string(preset);
            for (int y = 0; y < 40; ++y)
                for (int x = 0; x < 40; ++x) {
                    const auto &a = events[0].at(x, y), &b = events[1].at(x, y);
                    ASSERT_EQ(a.size(), b.size()) << to_string(preset) << " pixel " << x << "," << y;
                    for (size_t n = 0; n < a.size(); ++n) {
                        ASSERT_EQ(a[n].cell, b[n].cell) << to_string(preset);
                        ASSERT_EQ(a[n].t, b[n].t) << to_string(preset);
                        ASSERT_EQ(a[n].absolute, b[n].absolute) << to_string(preset);
                    }
                }
            for (size_t n = 0; n < images[0].pixels.size(); ++n)
                ASSERT_EQ(images[0].pixels[n], images[1].pixels[n]) << to_string(preset) << " pixel " << n;
        }
    }
}

}  // namespace
}  // namespace dvr
