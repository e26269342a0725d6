// View: the camera of docs/rendering-model.md (2): eye, target, up, image size, orthographic
// (extent = view height in world units) or perspective (fov_y), pixel centres at +pixel_center.
// Rays carry t = distance from the eye plane (orthographic) or from the eye (perspective).
#pragma once

#include "core/volume.h"

#include <glm/glm.hpp>

#include <optional>

namespace dvr {

enum class Projection { orthographic, perspective };
const char *to_string(Projection projection);

struct Ray {
    glm::dvec3 origin{0.0};     // a point with t = 0
    glm::dvec3 direction{0.0};  // unit length
};

// Screen position of a world point: continuous pixel coordinates (x to the right, y down, pixel
// (x, y) covers [x, x+1) x [y, y+1)) and the ray parameter t of the point.
struct ScreenPoint {
    double x = 0.0;
    double y = 0.0;
    double t = 0.0;
    double view_depth = 0.0;  // dot(p - eye, d): > 0 in front of the eye plane
};

class View {
  public:
    Projection projection = Projection::orthographic;
    glm::dvec3 eye{0.0, 0.0, 1.0};
    glm::dvec3 target{0.0};
    glm::dvec3 up{0.0, 1.0, 0.0};
    int width = 256;
    int height = 256;
    double extent = 0.0;  // orthographic view height h; resolved from the volume when not given
    double fov_y_degrees = 30.0;
    double pixel_center = 0.5;

    // Computes the frame (d, r, u) and h; call after setting the fields above.
    void finalize();

    const glm::dvec3 &direction() const { return d_; }
    const glm::dvec3 &right() const { return r_; }
    const glm::dvec3 &upward() const { return u_; }
    double view_height() const { return h_; }
    double pixel_size() const { return h_ / height; }  // world units per pixel on the image plane
    double target_distance() const { return distance_; }

    // q for a continuous screen position (sx, sy) (pixel (x, y)'s centre is (x + c, y + c)).
    glm::dvec3 image_plane_point(double sx, double sy) const;
    // The ray through a continuous screen position.
    Ray ray_at(double sx, double sy) const;
    // The ray of pixel (x, y), through its centre.
    Ray pixel_ray(int x, int y) const { return ray_at(x + pixel_center, y + pixel_center); }
    // Projects a world point. For perspective, points with view_depth <= 0 do not project (the
    // returned x, y are meaningless); callers check view_depth.
    ScreenPoint project(const glm::dvec3 &p) const;

  private:
    glm::dvec3 d_{0.0, 0.0, -1.0}, r_{1.0, 0.0, 0.0}, u_{0.0, 1.0, 0.0};
    double h_ = 1.0;
    double distance_ = 1.0;
};

// Ray-box intersection: [t_entry, t_exit] with t_entry = max(0, box entry); nullopt if the ray
// misses the box or the segment is empty.
struct Interval {
    double t_entry = 0.0;
    double t_exit = 0.0;
};
std::optional<Interval> intersect_box(const Ray &ray, const Box &box);

}  // namespace dvr
