// Where the eye plane cuts the volume (docs/rendering-model.md (2): t_entry = max(0, box entry)), with pixel centres
// on grid planes: rays that run exactly on a face shared by two cells cut at t = 0, and on the
// volume's own faces. Each segment of such a ray must be composited once, by the cell that owns
// it under the fill rule, as for cells that are not cut. The oracle is a direct ray caster written
// here from the rendering model alone: its own ray set-up, box clipping, trilinear interpolation,
// transfer function and sample positions for each sampling pattern.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "software/project.h"
#include "test_scenes.h"

namespace dvr {
namespace {

// The scene: a 5x5x5 random volume on [0, 4]^3 and a 33x33 image of 0.25 world units per pixel
// centred on x = z = 2, so pixel columns 8, 12, 16, 20, 24 (and rows) lie exactly on grid planes.
constexpr int kSize = 33;
constexpr double kExtent = 8.25;  // 33 * 0.25: the pixel size is exactly 0.25

Volume scene_volume() { return test::random_volume({5, 5, 5}, {1.0, 1.0, 1.0}, {0.0, 0.0, 0.0}, 41); }

RenderSpec scene_spec(const Volume &volume, Preset preset, Projection projection, glm::dvec3 eye,
                      glm::dvec3 target) {
    RenderSpec s = test::base_spec(volume, Preset::raycast, projection, {0.0, 0.0, 10.0}, kSize);
    s.view.eye = eye;
    s.view.target = target;
    s.view.up = {0.0, 0.0, 1.0};
    s.view.extent = kExtent;
    s.view.fov_y_degrees = 70.0;
    s.view.finalize();
    s.algorithm.preset = preset;
    s.algorithm.interpolation = Interpolation::data;
    s.algorithm.step = 0.3;
    switch (preset) {
        case Preset::raycast_cellface:
            s.algorithm.sampling = Sampling::cell_face;
            s.algorithm.cell_face_rule = CellFaceRule::average_data;
            break;
        case Preset::volume_texture:
            s.algorithm.sampling = Sampling::slices;
            s.algorithm.sampling_origin = SamplingOrigin::eye;
            s.algorithm.opacity_correction = OpacityCorrection::per_ray;
            break;
        case Preset::shear_warp:
            s.algorithm.sampling = Sampling::object_slices;
            break;
        default:
            s.algorithm.sampling = Sampling::regular;
            s.algorithm.sampling_origin = SamplingOrigin::entry;
    }
    return s;
}

struct DirectRayCaster {
    const Volume &v;
    const RenderSpec &s;

    glm::dvec4 tf(double f) const {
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

    glm::dvec4 pixel(int x, int y) const {
        const View &view = s.view;
        glm::dvec3 d = glm::normalize(view.target - view.eye);
        glm::dvec3 r = glm::normalize(glm::cross(d, view.up)), u = glm::cross(r, d);
        double dist = glm::length(view.target - view.eye);
        bool ortho = view.projection == Projection::orthographic;
        double h = ortho ? view.extent : 2 * dist * std::tan(glm::radians(view.fov_y_degrees) / 2);
        double ps = h / view.height;
        glm::dvec3 q = view.target + ((x + 0.5) - view.width / 2.0) * ps * r + (view.height / 2.0 - (y + 0.5)) * ps * u;
        glm::dvec3 o = ortho ? q - dist * d : view.eye;
        glm::dvec3 dir = ortho ? d : glm::normalize(q - view.eye);
        glm::dvec3 lo = v.origin, hi = v.origin + glm::dvec3(v.dims - 1) * v.spacing;
        double t0 = 0.0, t1 = 1e300;
        for (int a = 0; a < 3; ++a) {
            if (dir[a] == 0.0) {
                // A ray in a plane of the box's faces belongs to the box when the box lies on the
                // side the top-left rule gives a pixel centre on that plane's image (a left or top
                // edge). Moving along +a moves the image by (r_a, -u_a) (y down): the +a side owns
                // the centre when that points right, or straight down.
                bool plus_owns = r[a] > 0.0 || (r[a] == 0.0 && -u[a] > 0.0);
                if (o[a] < lo[a] || o[a] > hi[a]) return glm::dvec4(0.0);
                if (o[a] == lo[a] && !plus_owns) return glm::dvec4(0.0);
                if (o[a] == hi[a] && plus_owns) return glm::dvec4(0.0);
                continue;
            }
            double ta = (lo[a] - o[a]) / dir[a], tb = (hi[a] - o[a]) / dir[a];
            t0 = std::max(t0, std::min(ta, tb));
            t1 = std::min(t1, std::max(ta, tb));
        }
        glm::dvec4 acc(0.0);
        if (!(t1 > t0)) return acc;
        const double unit = s.transfer_function.opacity_unit_length();
        auto composite = [&](double f, double length) {
            glm::dvec4 c = tf(f);
            double alpha = 1.0 - std::pow(1.0 - c.a, length / unit);
            acc += (1.0 - acc.a) * glm::dvec4(glm::dvec3(c) * alpha, alpha);
        };
        auto f_at = [&](double t) { return value(o + t * dir); };
        const double dt = s.algorithm.step;
        switch (s.algorithm.preset) {
            case Preset::raycast:
                for (int k = 0; t0 + k * dt < t1; ++k) composite(f_at(t0 + k * dt), dt);
                break;
            case Preset::volume_texture: {
                // Planes perpendicular to d at k dt from the eye (plane); dt / cos(theta) apart
                // along this ray, and per-ray opacity correction to that length.
                double dr = ortho ? dt : dt / glm::dot(dir, d);
                for (double k = std::ceil(t0 / dr); k * dr < t1; k += 1.0)
                    if (k * dr >= t0) composite(f_at(k * dr), dr);
                break;
            }
            case Preset::shear_warp: {
                glm::dvec3 dv = glm::abs(d) / v.spacing;
                int axis = dv.x >= dv.y && dv.x >= dv.z ? 0 : dv.y >= dv.z ? 1 : 2;
                if (dir[axis] == 0.0) break;
                std::vector<double> ts;
                for (int m = 0; m < v.dims[axis]; ++m) {
                    double t = (v.origin[axis] + m * v.spacing[axis] - o[axis]) / dir[axis];
                    if (t >= t0 && t < t1) ts.push_back(t);
                }
                std::sort(ts.begin(), ts.end());
                for (double t : ts) composite(f_at(t), v.spacing[axis] / std::abs(dir[axis]));
                break;
            }
            case Preset::raycast_cellface: {
                // One segment between consecutive grid-plane crossings; average_data classifies
                // the mean of the end values.
                std::vector<double> ts{t0, t1};
                for (int a = 0; a < 3; ++a) {
                    if (dir[a] == 0.0) continue;
                    for (int m = 0; m < v.dims[a]; ++m) {
                        double t = (v.origin[a] + m * v.spacing[a] - o[a]) / dir[a];
                        if (t > t0 && t < t1) ts.push_back(t);
                    }
                }
                std::sort(ts.begin(), ts.end());
                for (size_t n = 0; n + 1 < ts.size(); ++n) {
                    // Crossings of two planes at one point differ by rounding: no segment there.
                    if (ts[n + 1] - ts[n] <= 1e-12) continue;
                    composite(0.5 * (f_at(ts[n]) + f_at(ts[n + 1])), ts[n + 1] - ts[n]);
                }
                break;
            }
            default:
                ADD_FAILURE() << "no oracle for " << to_string(s.algorithm.preset);
        }
        return acc;
    }
};

struct Worst {
    double difference = 0.0;
    int x = -1, y = -1;
    int covered = 0;
};

Worst compare_with_direct(const RenderSpec &spec, const Volume &volume) {
    Frame frame = project_volume_scan_conversion(spec, volume, {});
    DirectRayCaster direct{volume, spec};
    Worst w;
    for (int y = 0; y < spec.view.height; ++y)
        for (int x = 0; x < spec.view.width; ++x) {
            glm::dvec4 a(frame.image.at(x, y)), b = direct.pixel(x, y);
            w.covered += b.a > 0.0;
            for (int c = 0; c < 4; ++c)
                if (!(std::abs(a[c] - b[c]) <= w.difference)) {
                    w.difference = std::abs(a[c] - b[c]);
                    w.x = x;
                    w.y = y;
                }
        }
    return w;
}

constexpr Preset kPresets[] = {Preset::raycast, Preset::raycast_cellface, Preset::volume_texture,
                               Preset::shear_warp};

// 1e-5: the base composites in float32 over at most ~20 steps (20 * 2^-24 < 2e-6) and interpolates
// within each cell from its front and back points, the oracle in double from global coordinates;
// a segment counted twice differs by up to 0.5.
constexpr double kTolerance = 1e-5;

TEST(EyePlane, OrthographicEyePlaneOnGridPlanesAndThroughCells) {
    Volume volume = scene_volume();
    // Along +y: the eye plane y = eye.y; x and z of every fourth pixel centre on a grid plane.
    // y = 0: on the near face; y = 2: on an interior grid plane; 1.3: through the cells; -1: in
    // front of the volume (no cut, the control).
    for (double eye_y : {0.0, 2.0, 1.3, -1.0})
        for (Preset preset : kPresets) {
            RenderSpec spec = scene_spec(volume, preset, Projection::orthographic, {2.0, eye_y, 2.0},
                                         {2.0, eye_y + 5.0, 2.0});
            Worst w = compare_with_direct(spec, volume);
            EXPECT_LE(w.difference, kTolerance)
                << to_string(preset) << " eye y " << eye_y << " pixel " << w.x << "," << w.y;
            EXPECT_EQ(w.covered, 16 * 16) << to_string(preset) << " eye y " << eye_y
                                          << ": columns 8..23 by rows 8..23 (top-left rule)";
        }
}

TEST(EyePlane, OrthographicObliqueEyePlaneThroughTheVolume) {
    // A generic direction: the eye plane cuts cells obliquely, through their faces and edges.
    // (Directions with small rational slopes would also put samples exactly where a ray crosses a
    // grid edge, a tie of another kind: there the neighbouring cells' front and back t come from
    // different face planes, with different rounding.)
    Volume volume = scene_volume();
    for (Preset preset : kPresets) {
        RenderSpec spec = scene_spec(volume, preset, Projection::orthographic, {1.0, 1.5, 2.0}, {4.3, 5.6, 2.7});
        Worst w = compare_with_direct(spec, volume);
        EXPECT_LE(w.difference, kTolerance) << to_string(preset) << " pixel " << w.x << "," << w.y;
        EXPECT_GT(w.covered, 200) << to_string(preset);
    }
}

TEST(EyePlane, PerspectiveEyeOnGridPlanes) {
    // The eye at x = z = 2 (on grid planes): the centre column and row of rays lie in those planes,
    // running on faces shared by the cells cut by the eye plane. y = 2 puts the eye on a grid point.
    Volume volume = scene_volume();
    for (double eye_y : {0.0, 1.3, 2.0})
        for (Preset preset : kPresets) {
            RenderSpec spec = scene_spec(volume, preset, Projection::perspective, {2.0, eye_y, 2.0},
                                         {2.0, eye_y + 5.0, 2.0});
            Worst w = compare_with_direct(spec, volume);
            EXPECT_LE(w.difference, kTolerance)
                << to_string(preset) << " eye y " << eye_y << " pixel " << w.x << "," << w.y;
            EXPECT_EQ(w.covered, kSize * kSize) << to_string(preset) << ": the eye is inside the box";
        }
}

}  // namespace
}  // namespace dvr
