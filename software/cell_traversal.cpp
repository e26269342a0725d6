#include "software/cell_traversal.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace dvr {

glm::ivec3 CellTraversal::cell_at(const Ray &ray, double t) const {
    const Volume &v = *volume_;
    glm::ivec3 cells = v.cell_dims();
    glm::dvec3 p = ray.origin + t * ray.direction;
    glm::ivec3 c;
    for (int a = 0; a < 3; ++a) {
        double u = (p[a] - v.origin[a]) / v.spacing[a];
        double fl = std::floor(u);
        // On a plane, the cell the ray goes into.
        if (u == fl && ray.direction[a] < 0.0) fl -= 1.0;
        c[a] = int(std::clamp(fl, 0.0, double(cells[a] - 1)));
    }
    return c;
}

int CellTraversal::cells_between(const Ray &ray, const glm::ivec3 &from, const glm::ivec3 &to) const {
    const Volume &v = *volume_;
    std::vector<double> ts;
    for (int a = 0; a < 3; ++a) {
        int lo = std::min(from[a], to[a]), hi = std::max(from[a], to[a]);
        if (lo == hi || ray.direction[a] == 0.0) continue;
        // Planes between the two cells: indices lo+1 .. hi.
        for (int m = lo + 1; m <= hi; ++m)
            ts.push_back((v.origin[a] + m * v.spacing[a] - ray.origin[a]) / ray.direction[a]);
    }
    if (ts.empty()) return 0;
    std::sort(ts.begin(), ts.end());
    // Crossings closer than this along the ray are one point (an edge or a vertex).
    double min_spacing = std::min({v.spacing.x, v.spacing.y, v.spacing.z});
    double tolerance = 1e-9 * min_spacing;
    int distinct = 1;
    for (size_t n = 1; n < ts.size(); ++n)
        if (ts[n] - ts[n - 1] > tolerance) ++distinct;
    return distinct;
}

}  // namespace dvr
