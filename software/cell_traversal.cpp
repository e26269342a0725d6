#include "software/cell_traversal.h"

#include <algorithm>
#include <cmath>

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
    // The crossings of each axis's planes between the two cells (indices lo+1 .. hi), each axis's in
    // increasing t, merged: the sorted list of all crossings without building or sorting it (this
    // runs once per fragment when a threshold metric is asked for). Along one axis t is monotonic in
    // the plane index in floating point too (every operation of the formula is), so the merge visits
    // the sorted list's values in its order and gives the same count.
    struct Planes {
        int axis, m, last, step;  // the next plane index, the last one, +1 or -1 (0: none left)
        double t;                 // the next plane's crossing
    };
    // The common case: the next cell along one axis (one plane, one crossing).
    const glm::ivec3 delta = glm::abs(to - from);
    if (delta.x + delta.y + delta.z == 1) {
        const int a = delta.x ? 0 : delta.y ? 1 : 2;
        return ray.direction[a] != 0.0 ? 1 : 0;
    }
    auto crossing = [&](int axis, int m) {
        return (v.origin[axis] + m * v.spacing[axis] - ray.origin[axis]) / ray.direction[axis];
    };
    Planes planes[3];
    int axes = 0;
    for (int a = 0; a < 3; ++a) {
        const int lo = std::min(from[a], to[a]), hi = std::max(from[a], to[a]);
        if (lo == hi || ray.direction[a] == 0.0) continue;
        // t grows with the plane index where the direction is positive and falls where negative.
        planes[axes++] = ray.direction[a] > 0.0 ? Planes{a, lo + 1, hi, 1, crossing(a, lo + 1)}
                                                : Planes{a, hi, lo + 1, -1, crossing(a, hi)};
    }
    // Crossings closer than this along the ray are one point (an edge or a vertex).
    const double min_spacing = std::min({v.spacing.x, v.spacing.y, v.spacing.z});
    const double tolerance = 1e-9 * min_spacing;
    if (axes == 1) {
        // One axis's planes only (a ray parallel to the other two axes, or a run along one row):
        // consecutive crossings are s / |d| >= s >= min_spacing apart exactly, and each crossing's
        // four roundings move it by less than 4e-15 (|o| + |m s| + |origin|) / |d|. Below this bound
        // every computed gap exceeds the tolerance, so each plane is one distinct crossing.
        const Planes &p = planes[0];
        const int a = p.axis;
        const double magnitude = std::abs(v.origin[a]) + std::max(std::abs(double(p.m)), std::abs(double(p.last))) * v.spacing[a] +
                                 std::abs(ray.origin[a]);
        if (magnitude * 1e-14 < 0.5 * v.spacing[a]) return std::abs(p.last - p.m) + 1;
    }
    int distinct = 0, live = axes;
    double previous = 0.0;
    while (live > 0) {
        Planes *next = nullptr;
        for (int n = 0; n < axes; ++n)
            if (planes[n].step != 0 && (!next || planes[n].t < next->t)) next = &planes[n];
        if (distinct == 0 || next->t - previous > tolerance) ++distinct;
        previous = next->t;
        if (next->m == next->last) {
            next->step = 0;
            --live;
        } else {
            next->m += next->step;
            next->t = crossing(next->axis, next->m);
        }
    }
    return distinct;
}

}  // namespace dvr
