// GridProjection: the screen positions of grid points, a function of the grid index alone, so a
// grid point shared by neighbouring cells gets the same bits from each (and the software base and
// the GL path get the same bits too). Orthographic: an affine map evaluated in one fixed order;
// perspective: the view's projection of the grid point.
#pragma once

#include "core/view.h"
#include "core/volume.h"

#include <glm/glm.hpp>

#include <cstddef>
#include <vector>

namespace dvr {

class GridProjection {
  public:
    GridProjection(const View &view, const Volume &volume) : view_(&view), volume_(&volume) {
        orthographic_ = view.projection == Projection::orthographic;
        if (orthographic_) {
            ScreenPoint o = view.project(volume.origin);
            base_ = {o.x, o.y, o.view_depth};
            for (int a = 0; a < 3; ++a) {
                glm::dvec3 p = volume.origin;
                p[a] += volume.spacing[a];
                ScreenPoint s = view.project(p);
                axis_[a] = glm::dvec3(s.x, s.y, s.view_depth) - base_;
                // double(n) * axis_[a] for every grid index: the products the map would form.
                steps_[a].resize(static_cast<std::size_t>(volume.dims[a]) + 1);
                for (int n = 0; n <= volume.dims[a]; ++n) steps_[a][n] = double(n) * axis_[a];
            }
        }
    }
    bool orthographic() const { return orthographic_; }
    // Screen position (x, y) and view depth dot(p - eye, d) (z) of grid point (i, j, k). A cell
    // with a corner at depth <= 0 reaches behind the eye plane (orthographic views too).
    glm::dvec3 operator()(int i, int j, int k) const {
        if (orthographic_) {
            if (in_table(0, i) && in_table(1, j) && in_table(2, k)) return orthographic_point(i, j, k);
            return base_ + ((double(i) * axis_[0] + double(j) * axis_[1]) + double(k) * axis_[2]);
        }
        ScreenPoint s = view_->project(volume_->grid_point(i, j, k));
        return {s.x, s.y, s.view_depth};
    }
    // The same for an orthographic view and a grid point of the volume (0 <= i <= dims.x, ...),
    // with no test: the cell walk's inner loop, four times per cell.
    glm::dvec3 orthographic_point(int i, int j, int k) const {
        return orthographic_point(steps_[0][std::size_t(i)], steps_[1][std::size_t(j)], steps_[2][std::size_t(k)]);
    }
    // The same from the table entries of the three indices (a row of cells fetches those of j and
    // k once), in the same order of additions.
    glm::dvec3 orthographic_point(const glm::dvec3 &si, const glm::dvec3 &sj, const glm::dvec3 &sk) const {
        return base_ + ((si + sj) + sk);
    }
    // Its screen y alone (the same sums, so the same bits).
    double orthographic_y(const glm::dvec3 &si, const glm::dvec3 &sj, const glm::dvec3 &sk) const {
        return base_.y + ((si.y + sj.y) + sk.y);
    }
    // Orthographic: the table of axis a, steps(a)[n] = n * (the screen step of one grid spacing).
    const glm::dvec3 *steps(int a) const { return steps_[a].data(); }

  private:
    bool in_table(int a, int n) const { return n >= 0 && static_cast<std::size_t>(n) < steps_[a].size(); }

    const View *view_;
    const Volume *volume_;
    bool orthographic_ = true;
    glm::dvec3 base_{0.0};
    glm::dvec3 axis_[3]{};
    std::vector<glm::dvec3> steps_[3];  // orthographic: steps_[a][n] = n * axis_[a]
};

}  // namespace dvr
