// Barycentric weights of a screen triangle for Gouraud interpolation (the plane equations of the
// colours), safe for slivers: a triangle whose area is within the rounding of its own area
// computation has no meaningful plane, so it is interpolated along its longest edge instead of
// dividing by a noise-sized (or zero) area.
#pragma once

#include <glm/glm.hpp>

#include <algorithm>
#include <cmath>

namespace dvr {

class Barycentric {
  public:
    Barycentric(const glm::dvec2 &p0, const glm::dvec2 &p1, const glm::dvec2 &p2) : p_{p0, p1, p2} {
        area_ = (p1.x - p0.x) * (p2.y - p0.y) - (p1.y - p0.y) * (p2.x - p0.x);
        double longest2 = 0.0, magnitude = 0.0;
        for (int k = 0; k < 3; ++k) {
            glm::dvec2 e = p_[(k + 1) % 3] - p_[k];
            if (glm::dot(e, e) > longest2) {
                longest2 = glm::dot(e, e);
                edge_ = k;
            }
            magnitude = std::max({magnitude, std::abs(p_[k].x), std::abs(p_[k].y)});
        }
        const double longest = std::sqrt(longest2);
        // Each coordinate difference carries a rounding of up to eps M (M the largest coordinate,
        // the differences themselves at most L, the longest edge), so the doubled area computed
        // from them is uncertain by about 4 eps M L; the numerators of the weights likewise. Below
        // 2^-30 M L (about 2^22 times that uncertainty) the weights would be wrong in the 6th digit
        // or worse: such a triangle is thinner than 2^-30 M, narrower than any pixel centre can
        // resolve, and is treated as the segment of its longest edge.
        degenerate_ = !(std::abs(area_) > std::ldexp(1.0, -30) * (magnitude + longest) * longest);
    }

    bool degenerate() const { return degenerate_; }

    // Weights of p0, p1, p2 at q (summing to 1; outside [0, 1] outside the triangle).
    glm::dvec3 weights(const glm::dvec2 &q) const {
        if (degenerate_) {
            glm::dvec3 w(0.0);
            const glm::dvec2 &a = p_[edge_], &b = p_[(edge_ + 1) % 3];
            const glm::dvec2 ab = b - a;
            const double l2 = glm::dot(ab, ab);
            const double s = l2 > 0.0 ? std::clamp(glm::dot(q - a, ab) / l2, 0.0, 1.0) : 0.0;
            w[edge_] = 1.0 - s;
            w[(edge_ + 1) % 3] = s;
            return w;
        }
        const glm::dvec2 &p0 = p_[0], &p1 = p_[1], &p2 = p_[2];
        double w1 = ((q.x - p0.x) * (p2.y - p0.y) - (q.y - p0.y) * (p2.x - p0.x)) / area_;
        double w2 = ((p1.x - p0.x) * (q.y - p0.y) - (p1.y - p0.y) * (q.x - p0.x)) / area_;
        return {1.0 - w1 - w2, w1, w2};
    }

  private:
    glm::dvec2 p_[3];
    double area_ = 0.0;
    int edge_ = 0;
    bool degenerate_ = false;
};

}  // namespace dvr
