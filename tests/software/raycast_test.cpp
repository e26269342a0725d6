// raycast in the base algorithm against an independent direct ray caster: a plain per-pixel loop
// over samples t_k = t_entry + k dt, with its own ray set-up, box clipping, trilinear interpolation
// and transfer function, written here from docs/rendering-model.md alone.
#include "software/project.h"
#include "core/volume_io.h"
#include "observer_bits.h"
#include "test_scenes.h"
#include "thread_counts.h"

#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <random>

namespace dvr {
namespace {

struct DirectRayCaster {
    const Volume &v;
    const RenderSpec &s;

    glm::dvec4 tf(double f) const {  // piecewise linear, constant beyond the ends
        const auto &p = s.transfer_function.points();
        if (f <= p.front().scalar) return {p.front().rgb, p.front().opacity};
        for (size_t n = 0; n + 1 < p.size(); ++n)
            if (f < p[n + 1].scalar) {
                double w = (f - p[n].scalar) / (p[n + 1].scalar - p[n].scalar);
                return glm::mix(glm::dvec4(p[n].rgb, p[n].opacity), glm::dvec4(p[n + 1].rgb, p[n + 1].opacity), w);
            }
        return {p.back().rgb, p.back().opacity};
    }
    double value(glm::dvec3 p) const {
        glm::dvec3 u = (p - v.origin) / v.spacing;
        glm::ivec3 c = glm::clamp(glm::ivec3(glm::floor(u)), glm::ivec3(0), v.dims - 2);
        glm::dvec3 w = glm::clamp(u - glm::dvec3(c), 0.0, 1.0);
        double r = 0.0;
        for (int n = 0; n < 8; ++n) {
            glm::ivec3 o(n & 1, (n >> 1) & 1, (n >> 2) & 1);
            double wt = (o.x ? w.x : 1 - w.x) * (o.y ? w.y : 1 - w.y) * (o.z ? w.z : 1 - w.z);
            r += wt * v.at(c.x + o.x, c.y + o.y, c.z + o.z);
        }
        return r;
    }
    glm::vec4 pixel(int x, int y) const {
        const View &view = s.view;
        glm::dvec3 d = glm::normalize(view.target - view.eye);
        glm::dvec3 r = glm::normalize(glm::cross(d, view.up)), u = glm::cross(r, d);
        double dist = glm::length(view.target - view.eye);
        double h = view.projection == Projection::orthographic ? view.extent
                                                              : 2 * dist * std::tan(glm::radians(view.fov_y_degrees) / 2);
        double ps = h / view.height;
        glm::dvec3 q = view.target + ((x + 0.5) - view.width / 2.0) * ps * r + (view.height / 2.0 - (y + 0.5)) * ps * u;
        glm::dvec3 o = view.projection == Projection::orthographic ? q - dist * d : view.eye;
        glm::dvec3 dir = view.projection == Projection::orthographic ? d : glm::normalize(q - view.eye);
        glm::dvec3 lo = v.origin, hi = v.origin + glm::dvec3(v.dims - 1) * v.spacing;
        double t0 = 0.0, t1 = 1e300;
        for (int a = 0; a < 3; ++a) {
            if (dir[a] == 0.0) {
                if (o[a] < lo[a] || o[a] > hi[a]) return glm::vec4(0.0f);
                continue;
            }
            double ta = (lo[a] - o[a]) / dir[a], tb = (hi[a] - o[a]) / dir[a];
            t0 = std::max(t0, std::min(ta, tb));
            t1 = std::min(t1, std::max(ta, tb));
        }
        glm::vec4 acc(0.0f);
        if (!(t1 > t0)) return acc;
        double dt = s.algorithm.step, unit = s.transfer_function.opacity_unit_length();
        for (int k = 0;; ++k) {
            double t = t0 + k * dt;
            if (!(t < t1)) break;
            glm::dvec4 c = tf(value(o + t * dir));
            double alpha = 1.0 - std::pow(1.0 - c.a, dt / unit);
            glm::vec4 col(glm::vec3(glm::dvec3(c) * alpha), float(alpha));
            acc += (1.0f - acc.a) * col;
        }
        return acc;
    }
};

void expect_matches_direct(const RenderSpec &spec, const Volume &volume, double tolerance) {
    Frame frame = project_volume_scan_conversion(spec, volume, {});
    DirectRayCaster direct{volume, spec};
    double worst = 0.0;
    for (int y = 0; y < spec.view.height; ++y)
        for (int x = 0; x < spec.view.width; ++x) {
            glm::vec4 a = frame.image.at(x, y), b = direct.pixel(x, y);
            for (int c = 0; c < 4; ++c) worst = std::max(worst, double(std::abs(a[c] - b[c])));
        }
    // 1e-5: both composite in float32 over at most a few hundred samples; the base interpolates
    // within each cell from its front and back points, the direct caster from global coordinates,
    // so sample values differ by rounding (~1e-7 relative), accumulated over the samples.
    EXPECT_LE(worst, tolerance) << "eye " << spec.view.eye.x << "," << spec.view.eye.y << "," << spec.view.eye.z;
}

TEST(Raycast, MatchesDirectRayCasterOrthographicRandomViews) {
    std::mt19937 rng(1234);
    Volume volume = test::random_volume({7, 6, 5}, {1.0, 0.8, 1.3}, {-2.0, 0.5, 1.0}, 7);
    for (int n = 0; n < 6; ++n) {
        RenderSpec spec = test::base_spec(volume, Preset::raycast, Projection::orthographic, 20.0 * test::random_direction(rng));
        expect_matches_direct(spec, volume, 1e-5);
    }
}

TEST(Raycast, MatchesDirectRayCasterPerspectiveRandomViews) {
    std::mt19937 rng(99);
    Volume volume = test::random_volume({6, 7, 8}, {1.0, 1.0, 0.7}, {0.0, 0.0, 0.0}, 11);
    for (int n = 0; n < 6; ++n) {
        RenderSpec spec = test::base_spec(volume, Preset::raycast, Projection::perspective, 15.0 * test::random_direction(rng));
        expect_matches_direct(spec, volume, 1e-5);
    }
}

TEST(Raycast, MatchesDirectRayCasterAxisAlignedViews) {
    // Axis-aligned views put pixel centres on cell faces and rays inside face planes: the ties the
    // half-open sample rule and the fill rule exist for.
    Volume volume = test::random_volume({5, 5, 5}, {1.0, 1.0, 1.0}, {0.0, 0.0, 0.0}, 3);
    for (glm::dvec3 eye : {glm::dvec3(0, 0, 10), glm::dvec3(0, 0, -10), glm::dvec3(10, 0, 0), glm::dvec3(0, -10, 0)}) {
        RenderSpec spec = test::base_spec(volume, Preset::raycast, Projection::orthographic, eye, 32);
        spec.view.extent = 8.0;  // 4 pixels per cell: pixel centres fall on grid lines
        spec.view.finalize();
        expect_matches_direct(spec, volume, 1e-5);
    }
}

TEST(Raycast, MatchesDirectRayCasterOnCtData) {
    VolumeSpec vs;
    vs.path = std::string(DVR_TEST_DATA_DIR) + "/ct_stent.nrrd";
    Volume volume = load_volume(vs);
    RenderSpec spec;
    spec.transfer_function = TransferFunction({{0, {0, 0, 0}, 0.0},
                                               {300, {0.9, 0.5, 0.3}, 0.0},
                                               {800, {0.9, 0.6, 0.4}, 0.05},
                                               {1400, {1.0, 1.0, 0.9}, 0.4},
                                               {2000, {1.0, 1.0, 1.0}, 0.9}},
                                              1.0);
    std::mt19937 rng(5);
    for (Projection p : {Projection::orthographic, Projection::perspective}) {
        spec.view.projection = p;
        spec.view.target = {63.5, 63.5, 127.5};
        spec.view.eye = spec.view.target + 420.0 * test::random_direction(rng);
        spec.view.up = {0, 1, 0};
        spec.view.width = spec.view.height = 40;
        spec.view.extent = 300;
        spec.view.fov_y_degrees = 40;
        spec.view.finalize();
        spec.algorithm.step = 0.5;
        spec.algorithm.fill_rule = FillRule::exact;
        expect_matches_direct(spec, volume, 1e-5);
    }
}

TEST(Raycast, SameBitsForAnyThreadCount) {
    std::mt19937 rng(77);
    Volume volume = test::random_volume({9, 8, 7}, {1, 1, 1}, {0, 0, 0}, 5);
    RenderSpec spec = test::base_spec(volume, Preset::raycast, Projection::perspective, 18.0 * test::random_direction(rng), 64);
    const test::ThreadCounts threads = test::thread_counts(spec.view.height);
    Frame a = project_volume_scan_conversion(spec, volume, threads.one);
    Frame b = project_volume_scan_conversion(spec, volume, threads.two);
    test::expect_same_bits(a.image, b.image);
}

TEST(Raycast, SameBitsWithAndWithoutAnObserver) {
    // Without an observer regular sampling's colours go straight to the compositor (no Step);
    // with one they take the integrator's general path. Both must give the same bits: for each
    // sampling origin, for slices (volume texture) and object-aligned slices (shear-warp's), under
    // both projections and both accumulators, with and without early termination.
    std::mt19937 rng(31);
    Volume volume = test::random_volume({9, 8, 7}, {1, 1, 1}, {0, 0, 0}, 29);
    struct Case {
        Preset preset;
        Sampling sampling;
        SamplingOrigin origin;
    };
    const Case cases[] = {{Preset::raycast, Sampling::regular, SamplingOrigin::entry},
                          {Preset::raycast, Sampling::regular, SamplingOrigin::eye},
                          {Preset::raycast, Sampling::regular, SamplingOrigin::midpoint},
                          {Preset::volume_texture, Sampling::slices, SamplingOrigin::eye},
                          {Preset::shear_warp, Sampling::object_slices, SamplingOrigin::eye}};
    for (const Case &k : cases)
        for (Projection projection : {Projection::orthographic, Projection::perspective})
            for (Accumulator accumulator : {Accumulator::float32, Accumulator::float64})
                for (std::optional<double> termination : {std::optional<double>{}, std::optional<double>{0.9}}) {
                    RenderSpec spec = test::base_spec(volume, k.preset, projection, 18.0 * test::random_direction(rng), 40);
                    spec.algorithm.sampling = k.sampling;
                    spec.algorithm.sampling_origin = k.origin;
                    spec.algorithm.accumulator = accumulator;
                    spec.algorithm.early_termination = termination;
                    test::expect_same_bits_with_an_observer(spec, volume, to_string(k.sampling));
                }
}

TEST(RaycastCellFace, SameBitsWithAndWithoutAnObserver) {
    // Without an observer each fragment's cell-face segment goes straight to the compositor (no
    // Fragment, no Step); with one it takes the integrator's general path. The same bits for each
    // rule under its interpolations, both projections and both accumulators.
    std::mt19937 rng(37);
    Volume volume = test::random_volume({9, 8, 7}, {1, 1, 1}, {0, 0, 0}, 41);
    struct Case {
        CellFaceRule rule;
        Interpolation interpolation;
    };
    const Case cases[] = {{CellFaceRule::average_data, Interpolation::data},
                          {CellFaceRule::average_color, Interpolation::color},
                          {CellFaceRule::average_color, Interpolation::data},
                          {CellFaceRule::preintegrated, Interpolation::data}};
    for (const Case &k : cases)
        for (Projection projection : {Projection::orthographic, Projection::perspective})
            for (Accumulator accumulator : {Accumulator::float32, Accumulator::float64}) {
                RenderSpec spec = test::base_spec(volume, Preset::raycast_cellface, projection,
                                                  18.0 * test::random_direction(rng), 40);
                spec.algorithm.cell_face_rule = k.rule;
                spec.algorithm.interpolation = k.interpolation;
                spec.algorithm.accumulator = accumulator;
                test::expect_same_bits_with_an_observer(spec, volume, to_string(k.rule));
            }
}

}  // namespace
}  // namespace dvr
