#include "software/scan_converter.h"

#include <algorithm>
#include <cmath>

namespace dvr {

namespace {

// floor and ceil of n / d for d > 0.
std::int64_t floor_div(std::int64_t n, std::int64_t d) { return n >= 0 ? n / d : -((-n + d - 1) / d); }
std::int64_t ceil_div(std::int64_t n, std::int64_t d) { return -floor_div(-n, d); }

// An edge from its upper end (smaller y) to its lower end. Endpoints are ordered the same way
// whichever polygon the edge belongs to, so a shared edge is evaluated with the same operands,
// hence bit for bit the same crossings, in both. Under top_left a vertex inside the fixed-point
// range is snapped, and an edge with both ends inside it is evaluated exactly in integers; an edge
// reaching beyond the range (a cell projected far off screen) is evaluated in double from the same
// snapped position of its in-range end. The choice is the edge's own, never its polygon's, so two
// polygons sharing an edge evaluate it the same way, and the row ranges of the edges meeting at a
// vertex start and end at that vertex's one position.
struct Edge {
    double xt, yt, xb, yb;            // the positions the rows and float crossings use
    std::int64_t ixt, iyt, ixb, iyb;  // units of 2^-8 pixel, when fixed
    bool fixed;
    int row_begin, row_end;
};

struct Vertex {
    glm::dvec2 p;          // snapped where it is in range under top_left
    std::int64_t ix, iy;   // valid when in_range
    bool in_range;
};

template <typename AnEdge>
bool upper_first(const AnEdge &e) { return e.yt < e.yb || (e.yt == e.yb && e.xt <= e.xb); }

// An edge of the exact rule: the vertices as given (nothing is snapped, so nothing is fixed).
struct FloatEdge {
    double xt, yt, xb, yb;
};

// Polygons of at most this many vertices (the projected cell faces: at most 6) take the small path:
// per row, the crossings of the edges active on it (row_begin <= row < row_end) sorted by
// insertion. That is the set the active edge table holds, crossed by the same expression and
// sorted the same, so the spans are the same; only the table's sort and upkeep go.
constexpr size_t kSmallPolygon = 8;

template <typename Crossing>
void small_polygon_spans(const std::vector<Edge> &edges, const PixelRect &clip, Crossing &&crossing,
                         std::vector<Span> &out) {
    int first = clip.y1, last = clip.y0;
    for (const Edge &e : edges) {
        first = std::min(first, e.row_begin);
        last = std::max(last, e.row_end);
    }
    for (int row = first; row < last; ++row) {
        std::int64_t xs[kSmallPolygon];
        int m = 0;
        for (const Edge &e : edges) {
            if (e.row_begin > row || e.row_end <= row) continue;
            const std::int64_t x = crossing(e, row);
            int at = m++;
            for (; at > 0 && x < xs[at - 1]; --at) xs[at] = xs[at - 1];
            xs[at] = x;
        }
        for (int k = 0; k + 1 < m; k += 2) {
            std::int64_t b = std::max<std::int64_t>(xs[k], clip.x0);
            std::int64_t e = std::min<std::int64_t>(xs[k + 1], clip.x1);
            if (b < e) out.push_back({row, int(b), int(e)});
        }
    }
}

// A vertex as the rule rasterizes it.
Vertex rasterized_vertex(const glm::dvec2 &p, bool snapping) {
    Vertex q;
    q.in_range = snapping && std::abs(p.x) < kMaxSnappedCoordinate && std::abs(p.y) < kMaxSnappedCoordinate;
    if (q.in_range) {
        q.ix = std::llround(p.x * kSubpixelScale);
        q.iy = std::llround(p.y * kSubpixelScale);
        q.p = glm::dvec2(double(q.ix), double(q.iy)) / double(kSubpixelScale);  // exact
    } else {
        q.ix = q.iy = 0;
        q.p = p;
    }
    return q;
}

// The edge from a to b with its upper end first (row ranges not set); false when it is horizontal
// (covered by the rows rule).
bool oriented_edge(const Vertex &a, const Vertex &b, Edge &e) {
    e = Edge{a.p.x, a.p.y, b.p.x, b.p.y, a.ix, a.iy, b.ix, b.iy, a.in_range && b.in_range, 0, 0};
    if (!upper_first(e)) {
        std::swap(e.xt, e.xb);
        std::swap(e.yt, e.yb);
        std::swap(e.ixt, e.ixb);
        std::swap(e.iyt, e.iyb);
    }
    return e.yt != e.yb;
}

// A float edge's crossing of the row whose centre is at height yc, less the pixel centre offset c:
// the first pixel whose centre is at or right of the edge is ceil of it.
template <typename AnEdge>
double float_crossing(const AnEdge &e, double yc, double c) {
    const double x = e.xt + (yc - e.yt) * (e.xb - e.xt) / (e.yb - e.yt);
    return x - c;
}

// A fixed edge's crossing of the row whose centre is at yc (units of 2^-8 pixel): the first pixel
// whose centre is at or right of the edge is ceil(num / (kSubpixelScale den)), den > 0.
void fixed_crossing(const Edge &e, std::int64_t yc, std::int64_t ic, std::int64_t &num, std::int64_t &den) {
    den = e.iyb - e.iyt;
    num = (e.ixt - ic) * den + (yc - e.iyt) * (e.ixb - e.ixt);
}

// The edges of a small polygon under the exact rule: the vertices as given, each edge upper end
// first as oriented_edge orders it (so the same operands and the same crossings as spans()), the
// horizontal ones left out (the rows rule covers them). Returns their count.
int exact_edges(const glm::dvec2 *polygon, std::size_t n, FloatEdge (&edges)[ScanConverter::kMaxDirectVertices]) {
    int count = 0;
    for (std::size_t v = 0; v < n; ++v) {
        const glm::dvec2 &a = polygon[v], &b = polygon[v + 1 < n ? v + 1 : 0];
        if (a.y == b.y) continue;
        const FloatEdge e{a.x, a.y, b.x, b.y};
        edges[count++] = upper_first(e) ? e : FloatEdge{b.x, b.y, a.x, a.y};
    }
    return count;
}

// The edges of a small polygon under top_left, every vertex in the fixed-point range (so every
// edge fixed), horizontal ones left out. Returns their count.
int snapped_edges(const glm::dvec2 *polygon, std::size_t n, Edge (&edges)[ScanConverter::kMaxDirectVertices]) {
    int count = 0;
    const Vertex first = rasterized_vertex(polygon[0], true);
    Vertex a = first;
    for (std::size_t v = 0; v < n; ++v) {
        const Vertex b = v + 1 < n ? rasterized_vertex(polygon[v + 1], true) : first;
        if (oriented_edge(a, b, edges[count])) ++count;
        a = b;
    }
    return count;
}

// Whether an edge is active on the row whose centre is at row + c (row in units of 2^-8 pixel, ic
// the centre's offset in them, for a fixed edge): yt - c <= row < yb - c, as spans()'s row ranges.
bool active_on_row(const FloatEdge &e, double row, double c) { return e.yt - c <= row && row < e.yb - c; }
bool active_on_row(const Edge &e, std::int64_t row, std::int64_t ic) { return e.iyt - ic <= row && row < e.iyb - ic; }

}  // namespace

int polygon_row_crossings(const std::vector<glm::dvec2> &polygon, double y, RowCrossing (&out)[2]) {
    const std::size_t n = polygon.size();
    for (bool closed : {false, true}) {
        int found = 0;
        for (std::size_t k = 0; k < n && found < 2; ++k) {
            const glm::dvec2 &a = polygon[k], &b = polygon[(k + 1) % n];
            if (a.y == b.y) continue;
            const double lo = std::min(a.y, b.y), hi = std::max(a.y, b.y);
            if (y < lo || y > hi || (!closed && y == hi)) continue;
            double w = (y - a.y) / (b.y - a.y);
            out[found++] = {k, w, a.x + w * (b.x - a.x)};
        }
        if (found == 2) return 2;
    }
    return 0;
}

glm::dvec2 ScanConverter::snap(const glm::dvec2 &p) const {
    if (rule_ == FillRule::exact) return p;
    return glm::dvec2(std::nearbyint(p.x * kSubpixelScale), std::nearbyint(p.y * kSubpixelScale)) /
           double(kSubpixelScale);
}

void ScanConverter::spans(const std::vector<glm::dvec2> &polygon, const PixelRect &clip,
                          std::vector<Span> &out) const {
    const size_t n = polygon.size();
    if (n < 3 || clip.x0 >= clip.x1 || clip.y0 >= clip.y1) return;
    for (const glm::dvec2 &p : polygon)
        if (!std::isfinite(p.x) || !std::isfinite(p.y)) return;

    const bool snapping = rule_ == FillRule::top_left;
    // Reused buffers: the scan converter runs once per polygon, millions of times a frame.
    thread_local std::vector<Vertex> vertices;
    vertices.resize(n);
    for (size_t v = 0; v < n; ++v) vertices[v] = rasterized_vertex(polygon[v], snapping);

    const double c = center_;
    const std::int64_t ic = std::llround(center_ * kSubpixelScale);
    thread_local std::vector<Edge> table;
    table.clear();
    for (size_t v = 0; v < n; ++v) {
        Edge e;
        if (!oriented_edge(vertices[v], vertices[(v + 1) % n], e)) continue;  // horizontal
        // Rows whose centre y satisfies yt <= y < yb. For a snapped vertex ceil(y - c) in double
        // is exact (y has 8 fractional bits and |y| < 2^22), so it equals the integer form that a
        // fixed edge uses and edges meeting there agree.
        if (e.fixed) {
            e.row_begin = int(std::clamp<std::int64_t>(ceil_div(e.iyt - ic, kSubpixelScale), clip.y0, clip.y1));
            e.row_end = int(std::clamp<std::int64_t>(ceil_div(e.iyb - ic, kSubpixelScale), clip.y0, clip.y1));
        } else {
            e.row_begin = int(std::clamp(std::ceil(e.yt - c), double(clip.y0), double(clip.y1)));
            e.row_end = int(std::clamp(std::ceil(e.yb - c), double(clip.y0), double(clip.y1)));
        }
        if (e.row_begin < e.row_end) table.push_back(e);
    }
    // Crossings are clamped to one pixel beyond the clip: the order, hence the clipped spans, is
    // unchanged, and a float crossing far off screen fits the integer.
    const double lo = double(clip.x0) - 1.0, hi = double(clip.x1) + 1.0;
    auto crossing = [&](const Edge &e, int row) -> std::int64_t {
        if (e.fixed) {
            std::int64_t num, den;
            fixed_crossing(e, std::int64_t(row) * kSubpixelScale + ic, ic, num, den);
            std::int64_t x = ceil_div(num, kSubpixelScale * den);  // first pixel with centre >= x
            return std::clamp<std::int64_t>(x, std::int64_t(lo), std::int64_t(hi));
        }
        return std::int64_t(std::clamp(std::ceil(float_crossing(e, row + c, c)), lo, hi));
    };
    if (n <= kSmallPolygon) {
        small_polygon_spans(table, clip, crossing, out);
        return;
    }
    std::sort(table.begin(), table.end(), [](const Edge &l, const Edge &r) { return l.row_begin < r.row_begin; });
    thread_local std::vector<const Edge *> active;
    thread_local std::vector<std::int64_t> xs;
    active.clear();
    size_t next = 0;
    int row = table.empty() ? clip.y1 : table.front().row_begin;
    for (; row < clip.y1 && (next < table.size() || !active.empty()); ++row) {
        while (next < table.size() && table[next].row_begin <= row) active.push_back(&table[next++]);
        active.erase(std::remove_if(active.begin(), active.end(), [row](const Edge *e) { return e->row_end <= row; }),
                     active.end());
        if (active.empty()) {
            if (next < table.size()) row = table[next].row_begin - 1;
            continue;
        }
        xs.clear();
        for (const Edge *e : active) xs.push_back(crossing(*e, row));
        std::sort(xs.begin(), xs.end());
        for (size_t k = 0; k + 1 < xs.size(); k += 2) {
            std::int64_t b = std::max<std::int64_t>(xs[k], clip.x0);
            std::int64_t e = std::min<std::int64_t>(xs[k + 1], clip.x1);
            if (b < e) out.push_back({row, int(b), int(e)});
        }
    }
}

// Why this gives spans()'s pixels. Inside the clip, spans()'s clamping of rows and crossings
// changes no comparison with a pixel of the clip, so on row r an edge is active when its clamped
// row range holds r, that is (as ceil(v) <= r exactly when v <= r for an integer r) when
// yt - c <= r < yb - c, or iyt - ic <= 256 r < iyb - ic for a fixed edge; and a crossing's pixel
// ceil(v) is at or left of pixel x exactly when v <= x (num <= 256 x den for a fixed edge, den > 0).
// A row's active edges are even in number (each is a change of side of the row's centre line
// around the closed outline), and spans() covers [xs[0], xs[1]), [xs[2], xs[3]), ... of the sorted
// crossings: pixel x is covered exactly when an odd number of crossings are at or left of it. A
// covered centre lies within the vertex box, up to the snapping (1/512 pixel) and a few ulps of
// the crossings: the margin of 1/128 keeps it among the candidates.
bool ScanConverter::covered_centres(const glm::dvec2 *polygon, std::size_t n, const PixelRect &clip,
                                    CentreCoverage &out) const {
    if (n > kMaxDirectVertices) return false;
    if (n < 3 || clip.x0 >= clip.x1 || clip.y0 >= clip.y1) {
        out = CentreCoverage{clip.x0, clip.y0, 0, 0, 0};
        return true;
    }
    double xmin = polygon[0].x, xmax = xmin, ymin = polygon[0].y, ymax = ymin;
    for (std::size_t v = 0; v < n; ++v) {
        const glm::dvec2 &p = polygon[v];
        // NaN and infinities fail too: spans() handles them.
        if (!(std::abs(p.x) < kMaxDirectCoordinate && std::abs(p.y) < kMaxDirectCoordinate)) return false;
        xmin = std::min(xmin, p.x);
        xmax = std::max(xmax, p.x);
        ymin = std::min(ymin, p.y);
        ymax = std::max(ymax, p.y);
    }
    const double c = center_, m = 1.0 / 128.0;
    const int x0 = std::max(small_ceil(xmin - c - m), clip.x0), x1 = std::min(small_ceil(xmax - c + m), clip.x1);
    const int y0 = std::max(small_ceil(ymin - c - m), clip.y0), y1 = std::min(small_ceil(ymax - c + m), clip.y1);
    if (x0 >= x1 || y0 >= y1) {
        out = CentreCoverage{x0, y0, 0, 0, 0};
        return true;
    }
    const int columns = x1 - x0, rows = y1 - y0;
    if (columns * rows > kMaxDirectCentres) return false;

    std::uint32_t bits = 0;
    if (rule_ != FillRule::top_left) {
        // The exact rule: no edge is fixed, so the edges go without the fixed-point fields.
        FloatEdge edges[kMaxDirectVertices];
        const int count = exact_edges(polygon, n, edges);
        for (int r = y0; r < y1; ++r) {
            const double row = r, yc = row + c;
            double xs[kMaxDirectVertices];
            int active = 0;
            for (int k = 0; k < count; ++k)
                if (active_on_row(edges[k], row, c)) xs[active++] = float_crossing(edges[k], yc, c);
            if (active == 0) continue;
            for (int x = x0; x < x1; ++x) {
                const double at = x;
                unsigned left = 0;
                for (int k = 0; k < active; ++k) left += xs[k] <= at;
                bits |= std::uint32_t(left & 1u) << ((r - y0) * columns + (x - x0));
            }
        }
        out = CentreCoverage{x0, y0, columns, rows, bits};
        return true;
    }
    // top_left: every vertex is in the fixed-point range, so every edge is fixed.
    Edge edges[kMaxDirectVertices];
    const int count = snapped_edges(polygon, n, edges);
    const std::int64_t ic = std::llround(c * kSubpixelScale);
    for (int r = y0; r < y1; ++r) {
        const std::int64_t row = std::int64_t(r) * kSubpixelScale, yc = row + ic;
        std::int64_t nums[kMaxDirectVertices], dens[kMaxDirectVertices];
        int active = 0;
        for (int k = 0; k < count; ++k)
            if (active_on_row(edges[k], row, ic)) {
                fixed_crossing(edges[k], yc, ic, nums[active], dens[active]);
                ++active;
            }
        if (active == 0) continue;
        for (int x = x0; x < x1; ++x) {
            const std::int64_t at = std::int64_t(x) * kSubpixelScale;
            unsigned left = 0;
            for (int k = 0; k < active; ++k) left += nums[k] <= at * dens[k];
            bits |= std::uint32_t(left & 1u) << ((r - y0) * columns + (x - x0));
        }
    }
    out = CentreCoverage{x0, y0, columns, rows, bits};
    return true;
}

// covered_centres() for one pixel, without its box: the parity of the crossings at or left of the
// centre is spans()'s rule at every pixel (see above), so the box, which only narrows the
// candidates, is not needed for one. The same edges, crossings and comparisons as covered_centres().
bool ScanConverter::covers_centre(const glm::dvec2 *polygon, std::size_t n, int x, int y, bool &covered) const {
    if (n > kMaxDirectVertices) return false;
    for (std::size_t v = 0; v < n; ++v)
        if (!(std::abs(polygon[v].x) < kMaxDirectCoordinate && std::abs(polygon[v].y) < kMaxDirectCoordinate))
            return false;
    covered = false;
    if (n < 3) return true;
    const double c = center_;
    unsigned left = 0;
    if (rule_ != FillRule::top_left) {
        FloatEdge edges[kMaxDirectVertices];
        const int count = exact_edges(polygon, n, edges);
        const double row = y, yc = row + c, at = x;
        for (int k = 0; k < count; ++k)
            if (active_on_row(edges[k], row, c)) left += float_crossing(edges[k], yc, c) <= at;
    } else {
        Edge edges[kMaxDirectVertices];
        const int count = snapped_edges(polygon, n, edges);
        const std::int64_t ic = std::llround(c * kSubpixelScale);
        const std::int64_t row = std::int64_t(y) * kSubpixelScale, yc = row + ic, at = std::int64_t(x) * kSubpixelScale;
        for (int k = 0; k < count; ++k) {
            if (!active_on_row(edges[k], row, ic)) continue;
            std::int64_t num, den;
            fixed_crossing(edges[k], yc, ic, num, den);
            left += num <= at * den;
        }
    }
    covered = (left & 1u) != 0;
    return true;
}

}  // namespace dvr
