#include "core/view.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace dvr {

const char *to_string(Projection projection) {
    return projection == Projection::orthographic ? "orthographic" : "perspective";
}

void View::finalize() {
    d_ = glm::normalize(target - eye);
    r_ = glm::normalize(glm::cross(d_, up));
    u_ = glm::cross(r_, d_);
    distance_ = glm::length(target - eye);
    if (projection == Projection::perspective)
        h_ = 2.0 * distance_ * std::tan(glm::radians(fov_y_degrees) * 0.5);
    else
        h_ = extent;
}

glm::dvec3 View::image_plane_point(double sx, double sy) const {
    double s = h_ / height;
    return target + (sx - 0.5 * width) * s * r_ + (0.5 * height - sy) * s * u_;
}

Ray View::ray_at(double sx, double sy) const {
    glm::dvec3 q = image_plane_point(sx, sy);
    if (projection == Projection::orthographic) return Ray{q - distance_ * d_, d_};
    return Ray{eye, glm::normalize(q - eye)};
}

ScreenPoint View::project(const glm::dvec3 &p) const {
    glm::dvec3 v = p - eye;
    double z = glm::dot(v, d_);
    double scale = height / h_;
    ScreenPoint s;
    s.view_depth = z;
    if (projection == Projection::orthographic) {
        glm::dvec3 w = p - target;
        s.x = 0.5 * width + glm::dot(w, r_) * scale;
        s.y = 0.5 * height - glm::dot(w, u_) * scale;
        s.t = z;
    } else {
        // The image plane passes through the target, distance_ from the eye.
        double f = distance_ / z;
        s.x = 0.5 * width + glm::dot(v, r_) * f * scale;
        s.y = 0.5 * height - glm::dot(v, u_) * f * scale;
        s.t = glm::length(v);
    }
    return s;
}

std::optional<Interval> intersect_box(const Ray &ray, const Box &box) {
    double t0 = -std::numeric_limits<double>::infinity();
    double t1 = std::numeric_limits<double>::infinity();
    for (int a = 0; a < 3; ++a) {
        double o = ray.origin[a], dir = ray.direction[a];
        if (dir == 0.0) {
            if (o < box.lower[a] || o > box.upper[a]) return std::nullopt;
            continue;
        }
        // Division, not a reciprocal: the same operations as a cell's face plane (face_t), so the
        // entry t equals the first cell's front t bit for bit.
        double ta = (box.lower[a] - o) / dir, tb = (box.upper[a] - o) / dir;
        if (ta > tb) std::swap(ta, tb);
        t0 = std::max(t0, ta);
        t1 = std::min(t1, tb);
    }
    t0 = std::max(t0, 0.0);
    if (!(t1 > t0)) return std::nullopt;
    return Interval{t0, t1};
}

}  // namespace dvr
