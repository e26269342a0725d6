// Scenes for the software tests: hand-built volumes, transfer functions and views, so the tests do
// not depend on the spec parser or the loaders.
#pragma once

#include "core/spec.h"
#include "core/view.h"
#include "core/volume.h"
#include "software/composite_event.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace dvr::test {

inline Volume random_volume(glm::ivec3 dims, glm::dvec3 spacing, glm::dvec3 origin, unsigned seed) {
    Volume v;
    v.dims = dims;
    v.spacing = spacing;
    v.origin = origin;
    v.source = "random";
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    v.values.resize(v.point_count());
    for (float &f : v.values) f = u(rng);
    v.update_range();
    return v;
}

inline Volume constant_volume(glm::ivec3 dims, float value) {
    Volume v;
    v.dims = dims;
    v.values.assign(v.point_count(), value);
    v.source = "constant";
    v.update_range();
    return v;
}

inline TransferFunction ramp_tf(double unit = 1.0) {
    return TransferFunction({{0.0, {0.1, 0.2, 0.9}, 0.0},
                             {0.3, {0.2, 0.8, 0.3}, 0.05},
                             {0.6, {0.9, 0.5, 0.1}, 0.3},
                             {1.0, {1.0, 1.0, 0.8}, 0.6}},
                            unit);
}

// A spec for the base algorithm with the given preset's axes set by hand.
inline RenderSpec base_spec(const Volume &volume, Preset preset, Projection projection, glm::dvec3 eye,
                            int size = 48) {
    RenderSpec s;
    s.transfer_function = ramp_tf();
    s.view.projection = projection;
    Box box = volume.box(DataModel::cell);
    glm::dvec3 centre = 0.5 * (box.lower + box.upper);
    s.view.eye = centre + eye;
    s.view.target = centre;
    s.view.up = glm::dvec3(0.0, 1.0, 0.0);
    if (std::abs(glm::dot(glm::normalize(eye), s.view.up)) > 0.95) s.view.up = glm::dvec3(1.0, 0.0, 0.0);
    s.view.width = size;
    s.view.height = size;
    s.view.extent = 1.2 * glm::length(box.upper - box.lower);
    s.view.fov_y_degrees = 40.0;
    s.algorithm.preset = preset;
    s.algorithm.step = 0.37;
    s.algorithm.sampling = Sampling::regular;
    s.algorithm.sampling_origin = SamplingOrigin::entry;
    s.algorithm.fill_rule = FillRule::exact;  // the default of volume scan conversion presets
    if (preset == Preset::raycast_cellface) s.algorithm.sampling = Sampling::cell_face;
    if (preset == Preset::reference) s.algorithm.accumulator = Accumulator::float64;
    s.view.finalize();
    return s;
}

inline glm::dvec3 random_direction(std::mt19937 &rng) {
    std::normal_distribution<double> n(0.0, 1.0);
    glm::dvec3 d(n(rng), n(rng), n(rng));
    return glm::normalize(d);
}

// ---- oracles shared by the closed-form, Table 1 and convergence tests ----------------------------

// A transfer function with the same colour and opacity at every scalar.
inline TransferFunction constant_tf(glm::dvec3 rgb, double opacity, double unit = 1.0) {
    return TransferFunction({{0.0, rgb, opacity}, {1.0, rgb, opacity}}, unit);
}

// A ray's segment inside a closed box, by a slab test written here (not dvr::intersect_box):
// t_entry = max(0, entry), as docs/rendering-model.md (2) cuts a box at the eye plane. hit is false when the segment
// is empty.
struct RaySegment {
    double t_entry = 0.0, t_exit = 0.0;
    bool hit = false;
    double length() const { return hit ? t_exit - t_entry : 0.0; }
};
inline RaySegment ray_box(const Ray &ray, const glm::dvec3 &lower, const glm::dvec3 &upper) {
    double t0 = 0.0, t1 = std::numeric_limits<double>::infinity();
    for (int a = 0; a < 3; ++a) {
        if (ray.direction[a] == 0.0) {
            if (ray.origin[a] < lower[a] || ray.origin[a] > upper[a]) return {};
            continue;
        }
        double ta = (lower[a] - ray.origin[a]) / ray.direction[a];
        double tb = (upper[a] - ray.origin[a]) / ray.direction[a];
        t0 = std::max(t0, std::min(ta, tb));
        t1 = std::min(t1, std::max(ta, tb));
    }
    RaySegment s;
    s.t_entry = t0;
    s.t_exit = t1;
    s.hit = t1 > t0;
    return s;
}
inline RaySegment ray_box(const Ray &ray, const Box &box) { return ray_box(ray, box.lower, box.upper); }

// The regular samples t_k = t0 + k dt (k any integer) with t_entry <= t_k < t_exit (docs/rendering-model.md (6)).
// ambiguous: a sample lies within `eps` of either end (other than exactly at t_entry, as the first
// sample is when t0 = t_entry), where the renderer's rounding of t_entry, t_exit or t_k may put it
// on the other side.
struct SampleCount {
    int n = 0;
    bool ambiguous = false;
};
inline SampleCount count_regular_samples(double t0, double dt, double t_entry, double t_exit, double eps) {
    SampleCount c;
    if (!(t_exit > t_entry)) return c;
    double k = std::floor((t_entry - t0) / dt) - 1.0;
    for (;; k += 1.0) {
        double t = t0 + k * dt;
        if ((t != t_entry && std::abs(t - t_entry) <= eps) || std::abs(t - t_exit) <= eps) c.ambiguous = true;
        if (t >= t_exit + eps) break;
        if (t >= t_entry && t < t_exit) ++c.n;
    }
    return c;
}

// Records every composite event per pixel. Events of one pixel arrive on one thread, different
// pixels may arrive concurrently: each pixel has its own list.
class EventRecorder : public CompositeObserver {
  public:
    EventRecorder(int width, int height) : width_(width), events_(std::size_t(width) * height) {}
    void on_step(const CompositeEvent &e) override { events_[std::size_t(e.y) * width_ + e.x].push_back(e); }
    const std::vector<CompositeEvent> &at(int x, int y) const { return events_[std::size_t(y) * width_ + x]; }

  private:
    int width_;
    std::vector<std::vector<CompositeEvent>> events_;
};

}  // namespace dvr::test
