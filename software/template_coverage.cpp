#include "software/template_coverage.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <utility>

namespace dvr {

namespace {

// What the tests below need of one polygon, made once per polygon instead of once per grid box:
// the same values, so the same answers.
struct PreparedPolygon {
    std::vector<glm::dvec2> p;
    glm::dvec2 lo{0.0}, hi{0.0};
    double orientation = 0.0;  // +1 or -1; 0: too thin for a sure orientation
    bool convex = false;       // every turn the same way (only where oriented)
    double scale = 0.0;        // the largest |coordinate| of a vertex
};

PreparedPolygon prepare(std::vector<glm::dvec2> vertices) {
    PreparedPolygon q;
    q.p = std::move(vertices);
    const std::vector<glm::dvec2> &p = q.p;
    const size_t n = p.size();
    if (n == 0) return q;
    q.lo = q.hi = p[0];
    for (const glm::dvec2 &v : p) {
        q.lo = glm::min(q.lo, v);
        q.hi = glm::max(q.hi, v);
        q.scale = std::max({q.scale, std::abs(v.x), std::abs(v.y)});
    }
    double area2 = 0.0;
    for (size_t k = 1; k + 1 < n; ++k) {
        const glm::dvec2 a = p[k] - p[0], b = p[k + 1] - p[0];
        area2 += a.x * b.y - a.y * b.x;
    }
    const double extent = std::max(q.hi.x - q.lo.x, q.hi.y - q.lo.y);
    if (!(std::abs(area2) > 1e-9 * extent * extent)) return q;
    q.orientation = area2 > 0.0 ? 1.0 : -1.0;
    q.convex = true;
    for (size_t k = 0; k < n; ++k) {
        const glm::dvec2 a = p[(k + 1) % n] - p[k], b = p[(k + 2) % n] - p[(k + 1) % n];
        if (q.orientation * (a.x * b.y - a.y * b.x) < 0.0) q.convex = false;
    }
    return q;
}

// Whether convex polygon p meets the closed box [lo, hi]: no separating axis among the box's axes
// and the polygon's edge normals. A polygon too thin for a sure orientation is judged by the box
// axes alone (conservative).
bool meets(const PreparedPolygon &q, const glm::dvec2 &lo, const glm::dvec2 &hi) {
    if (q.hi.x < lo.x || q.lo.x > hi.x || q.hi.y < lo.y || q.lo.y > hi.y) return false;
    if (q.orientation == 0.0) return true;
    const std::vector<glm::dvec2> &p = q.p;
    const size_t n = p.size();
    const glm::dvec2 corners[4] = {lo, {hi.x, lo.y}, hi, {lo.x, hi.y}};
    for (size_t k = 0; k < n; ++k) {
        const glm::dvec2 &a = p[k], &b = p[(k + 1) % n];
        const glm::dvec2 v = q.orientation * glm::dvec2(b.y - a.y, a.x - b.x);  // outward
        bool all_outside = true;
        for (const glm::dvec2 &c : corners) all_outside = all_outside && glm::dot(v, c - a) > 0.0;
        if (all_outside) return false;
    }
    return true;
}

// Whether convex polygon p holds the closed box [lo, hi] strictly inside: every corner of the box
// on the inner side of every edge, by more than the rounding of the test itself. A polygon too
// thin for a sure orientation, or not convex, holds nothing.
bool holds(const PreparedPolygon &q, const glm::dvec2 &lo, const glm::dvec2 &hi) {
    const std::vector<glm::dvec2> &p = q.p;
    const size_t n = p.size();
    if (n < 3) return false;
    if (!(q.lo.x < lo.x && hi.x < q.hi.x && q.lo.y < lo.y && hi.y < q.hi.y)) return false;
    if (q.orientation == 0.0 || !q.convex) return false;
    const glm::dvec2 corners[4] = {lo, {hi.x, lo.y}, hi, {lo.x, hi.y}};
    for (size_t k = 0; k < n; ++k) {
        const glm::dvec2 &a = p[k], &b = p[(k + 1) % n];
        const glm::dvec2 v = q.orientation * glm::dvec2(b.y - a.y, a.x - b.x);  // outward
        if (v.x == 0.0 && v.y == 0.0) continue;                                 // a repeated vertex
        const double slack = 1e-12 * (std::abs(v.x) + std::abs(v.y)) * (q.scale + 1.0);
        for (const glm::dvec2 &c : corners)
            if (!(glm::dot(v, c - a) < -slack)) return false;
    }
    return true;
}

}  // namespace

TemplateCoverage::TemplateCoverage(const CellProjection &t, double margin, double inside_margin, int grid) {
    const int count = int(t.polygons.size());
    if (count == 0 || count > kMaxPolygons || grid < 1) return;
    std::vector<std::vector<glm::dvec2>> polygons(count);
    glm::dvec2 lo(INFINITY), hi(-INFINITY);
    for (int n = 0; n < count; ++n) {
        for (int id : t.polygons[n].vertices) polygons[n].push_back(t.vertex(id));
        for (const glm::dvec2 &v : polygons[n]) {
            if (!std::isfinite(v.x) || !std::isfinite(v.y)) return;
            lo = glm::min(lo, v);
            hi = glm::max(hi, v);
        }
    }
    if (!(lo.x <= hi.x && lo.y <= hi.y)) return;
    origin_ = lo - margin;
    step_ = glm::max((hi - lo + 2.0 * margin) / double(grid), glm::dvec2(1e-300));
    inverse_step_ = 1.0 / step_;
    grid_ = grid;
    std::vector<PreparedPolygon> prepared;
    for (std::vector<glm::dvec2> &p : polygons) prepared.push_back(prepare(std::move(p)));
    entries_.assign(std::size_t(grid) * grid, 0);
    // Rows of boxes in parallel (each entry its own, so the same entries for any thread count).
    tbb::parallel_for(tbb::blocked_range<int>(0, grid, 8), [&](const tbb::blocked_range<int> &rows) {
        for (int gy = rows.begin(); gy < rows.end(); ++gy)
            for (int gx = 0; gx < grid; ++gx) {
                const glm::dvec2 g0 = origin_ + step_ * glm::dvec2(gx, gy),
                                 g1 = origin_ + step_ * glm::dvec2(gx + 1, gy + 1);
                // The grid box grown by the margin: a polygon within margin of a centre in the box meets it.
                const glm::dvec2 b0 = g0 - margin, b1 = g1 + margin;
                std::uint32_t mask = 0;
                int inside = -1;
                for (int n = 0; n < count; ++n) {
                    if (prepared[n].p.size() < 3 || !meets(prepared[n], b0, b1)) continue;
                    mask |= std::uint32_t(1) << n;
                    if (inside_margin >= 0.0 && inside < 0 &&
                        holds(prepared[n], g0 - inside_margin, g1 + inside_margin))
                        inside = n;
                }
                // Only a polygon alone near the box: then no other polygon covers a centre there, whether
                // or not the decomposition's polygons overlap.
                if (inside >= 0 && mask != std::uint32_t(1) << inside) inside = -1;
                entries_[std::size_t(gy) * grid + gx] =
                    inside >= 0 ? std::uint8_t(kHeld | inside) : std::uint8_t(mask);
            }
    });
    usable_ = true;
}

}  // namespace dvr
