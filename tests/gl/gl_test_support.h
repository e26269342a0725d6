// Shared by the gl tests: whether any GL context can be created (tests skip only when none can),
// a small hand-built scene, and an independent CPU evaluation of the ray caster and of texture
// slicing (double precision; its own trilinear, transfer function and ray set-up) to test against.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <glm/glm.hpp>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/image.h"
#include "core/spec.h"
#include "core/volume.h"
#include "gl/context.h"

namespace dvr::gl::testing {

// "" when an EGL or an OSMesa context can be created, else why neither can.
inline const std::string &no_context_reason() {
    static const std::string reason = [] {
        std::string why;
        for (GlContextKind kind : {GlContextKind::egl, GlContextKind::osmesa}) {
            try {
                GlContext::create(kind, 4, 4);
                return std::string();
            } catch (const std::exception &e) {
                why += std::string(why.empty() ? "" : "; ") + e.what();
            }
        }
        return why;
    }();
    return reason;
}

// An EGL context, or an OSMesa one where EGL cannot be made; null when neither can.
inline std::unique_ptr<GlContext> some_context(int width = 32, int height = 28) {
    for (GlContextKind kind : {GlContextKind::egl, GlContextKind::osmesa}) {
        try {
            return GlContext::create(kind, width, height);
        } catch (const std::exception &) {
        }
    }
    return nullptr;
}

// The same image, bit for bit (size and every channel's bits).
inline bool same_bits(const Image &a, const Image &b) {
    return a.width == b.width && a.height == b.height && a.pixels.size() == b.pixels.size() &&
           std::memcmp(a.pixels.data(), b.pixels.data(), a.pixels.size() * sizeof(a.pixels[0])) == 0;
}

#define DVR_REQUIRE_SOME_GL_CONTEXT()                                                         \
    do {                                                                                      \
        if (!::dvr::gl::testing::no_context_reason().empty())                                 \
            GTEST_SKIP() << "no OpenGL context: " << ::dvr::gl::testing::no_context_reason(); \
    } while (0)

// A 6 x 5 x 7 grid with unequal spacing and an off-centre origin; smooth values in about [0, 1]
// with a deterministic ripple, so trilinear interpolation and every TF segment are exercised.
inline Volume small_volume() {
    Volume v;
    v.dims = {6, 5, 7};
    v.spacing = {1.0, 1.25, 0.8};
    v.origin = {-2.5, -2.5, -2.4};
    v.source = "small test volume";
    for (int k = 0; k < v.dims.z; ++k)
        for (int j = 0; j < v.dims.y; ++j)
            for (int i = 0; i < v.dims.x; ++i) {
                double f = 0.5 + 0.35 * std::sin(1.3 * i + 0.7 * j) * std::cos(0.9 * k) +
                           0.1 * std::sin(12.9898 * i + 78.233 * j + 37.719 * k);
                v.values.push_back(static_cast<float>(f));
            }
    v.update_range();
    return v;
}

// Five control points with a step at 0.6, opacity unit length 1.5.
inline TransferFunction small_transfer_function() {
    return TransferFunction({{0.0, {0.0, 0.0, 0.0}, 0.0},
                             {0.3, {1.0, 0.5, 0.2}, 0.1},
                             {0.6, {0.2, 0.8, 1.0}, 0.6},
                             {0.6, {1.0, 1.0, 0.0}, 0.3},
                             {1.0, {1.0, 1.0, 1.0}, 0.9}},
                            1.5);
}

inline RenderSpec small_spec(Preset preset, Projection projection, int width = 32, int height = 28) {
    RenderSpec spec;
    spec.transfer_function = small_transfer_function();
    spec.volume.data_model = DataModel::cell;
    spec.view.projection = projection;
    spec.view.eye = {7.0, 5.0, 11.0};
    spec.view.target = {0.1, -0.2, 0.05};
    spec.view.up = {0.0, 1.0, 0.0};
    spec.view.width = width;
    spec.view.height = height;
    spec.view.extent = 9.0;
    spec.view.fov_y_degrees = 35.0;
    spec.view.finalize();
    spec.algorithm.preset = preset;
    spec.algorithm.step = 0.37;
    if (preset == Preset::volume_texture) {
        spec.algorithm.interpolation = Interpolation::color;
        spec.algorithm.sampling = Sampling::slices;
        spec.algorithm.sampling_origin = SamplingOrigin::eye;
    } else {
        spec.algorithm.interpolation = Interpolation::data;
        spec.algorithm.sampling = Sampling::regular;
        spec.algorithm.sampling_origin = SamplingOrigin::entry;
    }
    spec.backend.name = BackendName::gl;
    return spec;
}

// ---- the independent CPU evaluation --------------------------------------------------------

// The transfer function in double: piecewise linear, constant beyond the ends, the later point
// of a step holding at its scalar.
inline glm::dvec4 oracle_tf(const TransferFunction &tf, double f) {
    const auto &p = tf.points();
    std::size_t i = 0;
    while (i < p.size() && p[i].scalar <= f) ++i;  // i = first point with scalar > f
    if (i == 0) return glm::dvec4(p.front().rgb, p.front().opacity);
    if (i == p.size()) return glm::dvec4(p.back().rgb, p.back().opacity);
    const auto &a = p[i - 1], &b = p[i];
    double w = (f - a.scalar) / (b.scalar - a.scalar);
    return glm::dvec4(a.rgb, a.opacity) * (1.0 - w) + glm::dvec4(b.rgb, b.opacity) * w;
}

// Trilinear interpolation of any per-grid-point quantity at world position p, clamped to the
// grid (the texel-centre mapping with clamp-to-edge of the GL path).
template <typename Value, typename PointValue>
Value oracle_trilinear(const Volume &v, const glm::dvec3 &p, PointValue point_value) {
    glm::dvec3 g = (p - v.origin) / v.spacing;
    int i0[3];
    double w[3];
    for (int a = 0; a < 3; ++a) {
        double c = std::clamp(g[a], 0.0, double(v.dims[a] - 1));
        i0[a] = std::min(int(std::floor(c)), std::max(v.dims[a] - 2, 0));
        w[a] = v.dims[a] > 1 ? c - i0[a] : 0.0;
    }
    Value sum{};
    for (int c = 0; c < 8; ++c) {
        int i = std::min(i0[0] + (c & 1), v.dims.x - 1), j = std::min(i0[1] + ((c >> 1) & 1), v.dims.y - 1),
            k = std::min(i0[2] + ((c >> 2) & 1), v.dims.z - 1);
        double weight =
            ((c & 1) ? w[0] : 1 - w[0]) * ((c & 2) ? w[1] : 1 - w[1]) * ((c & 4) ? w[2] : 1 - w[2]);
        sum += point_value(i, j, k) * weight;
    }
    return sum;
}

// Associated RGBA of one sample standing for a segment of length L (docs/rendering-model.md (3), (4)).
inline glm::dvec4 oracle_sample(const RenderSpec &spec, const Volume &v, const glm::dvec3 &p, double L) {
    const TransferFunction &tf = spec.transfer_function;
    glm::dvec3 rgb;
    double o;
    if (spec.algorithm.interpolation == Interpolation::data) {
        double f = oracle_trilinear<double>(v, p, [&](int i, int j, int k) { return double(v.at(i, j, k)); });
        glm::dvec4 c = oracle_tf(tf, f);
        rgb = glm::dvec3(c);
        o = c.a;
    } else {
        bool associated = spec.algorithm.color_interpolation == ColorInterpolation::associated;
        glm::dvec4 s = oracle_trilinear<glm::dvec4>(v, p, [&](int i, int j, int k) {
            glm::dvec4 c = oracle_tf(tf, double(v.at(i, j, k)));
            return associated ? glm::dvec4(glm::dvec3(c) * c.a, c.a) : c;
        });
        o = s.a;
        rgb = associated ? (o > 0 ? glm::dvec3(s) / o : glm::dvec3(0.0)) : glm::dvec3(s);
    }
    double alpha = (L <= 0 || o <= 0) ? 0.0
                   : o >= 1           ? 1.0
                                      : 1.0 - std::pow(1.0 - o, L / tf.opacity_unit_length());
    return glm::dvec4(rgb * alpha, alpha);
}

struct OracleRay {
    glm::dvec3 origin, direction;
};
// The pixel's ray from eye, target, up alone (docs/rendering-model.md (2)).
inline OracleRay oracle_ray(const View &view, int x, int y) {
    glm::dvec3 d = glm::normalize(view.target - view.eye);
    glm::dvec3 r = glm::normalize(glm::cross(d, view.up));
    glm::dvec3 u = glm::cross(r, d);
    double D = glm::length(view.target - view.eye);
    double h = view.projection == Projection::perspective
                   ? 2 * D * std::tan(glm::radians(view.fov_y_degrees) / 2)
                   : view.extent;
    double s = h / view.height;
    glm::dvec3 q = view.target + ((x + view.pixel_center) - view.width / 2.0) * s * r +
                   (view.height / 2.0 - (y + view.pixel_center)) * s * u;
    if (view.projection == Projection::perspective) return {view.eye, glm::normalize(q - view.eye)};
    return {q - D * d, d};
}

inline std::optional<std::pair<double, double>> oracle_box(const OracleRay &ray, const Box &box) {
    double t0 = -1e300, t1 = 1e300;
    for (int a = 0; a < 3; ++a) {
        if (ray.direction[a] == 0.0) {
            if (ray.origin[a] < box.lower[a] || ray.origin[a] > box.upper[a]) return std::nullopt;
            continue;
        }
        double ta = (box.lower[a] - ray.origin[a]) / ray.direction[a];
        double tb = (box.upper[a] - ray.origin[a]) / ray.direction[a];
        t0 = std::max(t0, std::min(ta, tb));
        t1 = std::min(t1, std::max(ta, tb));
    }
    t0 = std::max(t0, 0.0);
    if (!(t1 > t0)) return std::nullopt;
    return std::make_pair(t0, t1);
}

// One sample of a pixel: its associated RGBA and whether float rounding on the GPU may take it
// or not (the sample lies within `ambiguity` of where the rule changes).
struct OracleSample {
    glm::dvec4 rgba;
    bool optional = false;
};

// Every result the pixel may have: compositing front to back, with and without each optional
// sample (at most 2^4 combinations; more optional samples than that fail the test).
inline std::vector<glm::dvec4> oracle_composite(const std::vector<OracleSample> &samples,
                                                std::optional<double> early_termination) {
    std::vector<int> optional;
    for (int i = 0; i < int(samples.size()); ++i)
        if (samples[i].optional) optional.push_back(i);
    std::vector<glm::dvec4> results;
    int combinations = 1 << std::min<int>(optional.size(), 4);
    for (int m = 0; m < combinations; ++m) {
        glm::dvec4 acc(0.0);
        int bit = 0;
        for (int i = 0; i < int(samples.size()); ++i) {
            if (samples[i].optional && !(m & (1 << bit++))) continue;
            if (early_termination && acc.a >= *early_termination) break;
            const glm::dvec4 &c = samples[i].rgba;
            acc += (1.0 - acc.a) * c;
        }
        results.push_back(acc);
    }
    return results;
}

// Ray caster: t_k = t_0 + k*step, t_entry <= t_k < t_exit; a sample within 1e-4 of t_exit is
// optional (the GPU computes t in float: about 1e-6 relative error at these distances).
inline std::vector<glm::dvec4> oracle_raycast(const RenderSpec &spec, const Volume &v, int x, int y) {
    OracleRay ray = oracle_ray(spec.view, x, y);
    std::vector<OracleSample> samples;
    if (auto hit = oracle_box(ray, v.box(DataModel::cell))) {
        auto [t_entry, t_exit] = *hit;
        const SamplingOrigin origin = spec.algorithm.sampling_origin;
        const double step = spec.algorithm.step;
        double t0 = origin == SamplingOrigin::eye ? 0.0 : t_entry;
        if (origin == SamplingOrigin::midpoint) {
            // The midpoint rule: samples from half a step after the entry, the last one standing
            // for the rest of the ray (its length depends on which sample is last: each choice the
            // GPU's rounding may make near the exit is composited on its own).
            t0 += 0.5 * std::min(step, t_exit - t_entry);
            std::vector<double> certain, near_exit;
            for (long k = 0;; ++k) {
                double t = t0 + k * step;
                if (t >= t_exit + 1e-4) break;
                (std::abs(t - t_exit) < 1e-4 ? near_exit : certain).push_back(t);
            }
            std::vector<glm::dvec4> results;
            for (size_t extra = 0; extra <= near_exit.size(); ++extra) {
                std::vector<double> ts = certain;
                ts.insert(ts.end(), near_exit.begin(), near_exit.begin() + extra);
                std::vector<OracleSample> chosen;
                for (size_t n = 0; n < ts.size(); ++n) {
                    const double length = n + 1 < ts.size() ? step : t_exit - std::max(ts[n] - 0.5 * step, t_entry);
                    chosen.push_back({oracle_sample(spec, v, ray.origin + ts[n] * ray.direction, length), false});
                }
                for (const glm::dvec4 &r : oracle_composite(chosen, spec.algorithm.early_termination))
                    results.push_back(r);
            }
            return results;
        }
        for (long k = std::max(0L, long(std::ceil((t_entry - t0) / step)) - 1);; ++k) {
            double t = t0 + k * step;
            if (t < t_entry - 1e-4) continue;
            if (t >= t_exit + 1e-4) break;
            bool optional = std::abs(t - t_exit) < 1e-4 || (t0 == 0.0 && std::abs(t - t_entry) < 1e-4);
            if (t < t_entry && !optional) continue;
            samples.push_back({oracle_sample(spec, v, ray.origin + t * ray.direction, step), optional});
        }
    }
    return oracle_composite(samples, spec.algorithm.early_termination);
}

// Distance from p to the surface of the box (p inside or outside).
inline double distance_to_box_surface(const glm::dvec3 &p, const Box &box) {
    bool inside = true;
    double inside_distance = 1e300;
    glm::dvec3 outside(0.0);
    for (int a = 0; a < 3; ++a) {
        if (p[a] < box.lower[a] || p[a] > box.upper[a]) inside = false;
        inside_distance =
            std::min({inside_distance, std::abs(p[a] - box.lower[a]), std::abs(p[a] - box.upper[a])});
        outside[a] = std::max({box.lower[a] - p[a], 0.0, p[a] - box.upper[a]});
    }
    return inside ? inside_distance : glm::length(outside);
}

// Texture slicing: planes at view depth k*step; along the pixel's ray the sample is at
// t = k*step (orthographic) or k*step / cos(theta) (perspective), standing for step or
// step / cos(theta) (per_ray). Coverage is decided by the rasterizer on vertices snapped to
// 1/256 pixel: a sample within 0.02 pixels of the box surface (in world units at its depth)
// may be drawn or not, and is optional.
inline std::vector<glm::dvec4> oracle_slicing(const RenderSpec &spec, const Volume &v, int x, int y) {
    const View &view = spec.view;
    OracleRay ray = oracle_ray(view, x, y);
    glm::dvec3 d = glm::normalize(view.target - view.eye);
    double cos_theta = glm::dot(ray.direction, d), step = spec.algorithm.step;
    double D = glm::length(view.target - view.eye);
    bool perspective = view.projection == Projection::perspective;
    Box box = v.box(DataModel::cell);
    // Rays that miss the box by less than the ambiguity may still be drawn: search a grown box.
    Box grown = box;
    double margin = 0.05 * view.pixel_size() * (perspective ? 4.0 : 1.0);
    grown.lower -= margin;
    grown.upper += margin;
    std::vector<OracleSample> samples;
    auto hit = oracle_box(ray, box);
    if (auto search = oracle_box(ray, grown)) {
        double t_scale = perspective ? 1.0 / cos_theta : 1.0;
        double L = perspective && spec.algorithm.opacity_correction == OpacityCorrection::per_ray
                       ? step / cos_theta
                       : step;
        long k_min = perspective ? 1 : 0;
        for (long k = std::max(k_min, long(std::floor(search->first / t_scale / step)) - 1);; ++k) {
            double z = k * step, t = z * t_scale;
            if (t > search->second) break;
            glm::dvec3 p = ray.origin + t * ray.direction;
            double pixel_world = view.pixel_size() * (perspective ? z / D : 1.0);
            bool optional = distance_to_box_surface(p, box) < 0.02 * pixel_world;
            bool inside = hit && t >= hit->first && t < hit->second;
            if (inside || optional) samples.push_back({oracle_sample(spec, v, p, L), optional});
        }
    }
    return oracle_composite(samples, std::nullopt);
}

// The largest channel difference between the image pixel and the nearest oracle result.
inline double oracle_difference(const glm::vec4 &pixel, const std::vector<glm::dvec4> &candidates) {
    double best = 1e300;
    for (const glm::dvec4 &c : candidates) {
        double m = 0;
        for (int ch = 0; ch < 4; ++ch) m = std::max(m, std::abs(double(pixel[ch]) - c[ch]));
        best = std::min(best, m);
    }
    return best;
}

}  // namespace dvr::gl::testing
