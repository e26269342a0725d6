// Analytic count of the cells a ray has entered (docs/rendering-model.md (11)): from the volume entry up to a given
// cell, empty cells included, whether or not they were projected. Crossings of several grid planes
// at one point (a ray through an edge or a vertex) enter one cell, not several.
#pragma once

#include "core/view.h"
#include "core/volume.h"

#include <glm/glm.hpp>

namespace dvr {

class CellTraversal {
  public:
    CellTraversal(const Volume &volume) : volume_(&volume) {}

    // The cell the ray is in just after t (clamped to the grid).
    glm::ivec3 cell_at(const Ray &ray, double t) const;
    // The number of distinct cells entered going from cell `from` to cell `to` along the ray
    // (0 when equal): the number of distinct plane-crossing parameters between them.
    int cells_between(const Ray &ray, const glm::ivec3 &from, const glm::ivec3 &to) const;

  private:
    const Volume *volume_;
};

}  // namespace dvr
