#include "software/scan_converter.h"

#include <algorithm>
#include <cmath>

namespace dvr {

namespace {

// floor and ceil of n / d for d > 0.
std::int64_t floor_div(std::int64_t n, std::int64_t d) { return n >= 0 ? n / d : -((-n + d - 1) / d); }
std::int64_t ceil_div(std::int64_t n, std::int64_t d) { return -floor_div(-n, d); }

// An edge from its upper end (smaller y) to its lower end, in either representation. Endpoints are
// ordered the same way whichever polygon the edge belongs to, so a shared edge is evaluated with
// the same operands, hence bit for bit the same crossings, in both.
struct FixedEdge {
    std::int64_t xt, yt, xb, yb;
    int row_begin, row_end;
};
struct FloatEdge {
    double xt, yt, xb, yb;
    int row_begin, row_end;
};

template <typename Edge>
bool upper_first(const Edge &e) {
    return e.yt < e.yb || (e.yt == e.yb && e.xt <= e.xb);
}

}  // namespace

glm::dvec2 ScanConverter::snap(const glm::dvec2 &p) const {
    if (rule_ == FillRule::exact) return p;
    return glm::dvec2(std::nearbyint(p.x * kSubpixelScale), std::nearbyint(p.y * kSubpixelScale)) /
           double(kSubpixelScale);
}

void ScanConverter::spans(const std::vector<glm::dvec2> &polygon, const PixelRect &clip,
                          std::vector<Span> &out) const {
    const size_t n = polygon.size();
    if (n < 3 || clip.x0 >= clip.x1 || clip.y0 >= clip.y1) return;

    bool snapped = rule_ == FillRule::top_left;
    for (const glm::dvec2 &p : polygon)
        if (!(std::abs(p.x) < kMaxSnappedCoordinate && std::abs(p.y) < kMaxSnappedCoordinate)) {
            // Beyond the fixed-point range (a cell projected far off screen): the polygon still
            // has to be clipped correctly, so fall back to unsnapped edges.
            snapped = false;
            if (!std::isfinite(p.x) || !std::isfinite(p.y)) return;
        }

    if (snapped) {
        const std::int64_t c = std::llround(center_ * kSubpixelScale);
        // Reused buffers: the scan converter runs once per polygon, millions of times a frame.
        thread_local std::vector<FixedEdge> table;
        table.clear();
        for (size_t v = 0; v < n; ++v) {
            const glm::dvec2 &a = polygon[v], &b = polygon[(v + 1) % n];
            FixedEdge e{std::llround(a.x * kSubpixelScale), std::llround(a.y * kSubpixelScale),
                        std::llround(b.x * kSubpixelScale), std::llround(b.y * kSubpixelScale), 0, 0};
            if (!upper_first(e)) {
                std::swap(e.xt, e.xb);
                std::swap(e.yt, e.yb);
            }
            if (e.yt == e.yb) continue;  // horizontal: covered by the rows rule
            e.row_begin = int(std::max<std::int64_t>(ceil_div(e.yt - c, kSubpixelScale), clip.y0));
            e.row_end = int(std::min<std::int64_t>(ceil_div(e.yb - c, kSubpixelScale), clip.y1));
            if (e.row_begin < e.row_end) table.push_back(e);
        }
        std::sort(table.begin(), table.end(),
                  [](const FixedEdge &l, const FixedEdge &r) { return l.row_begin < r.row_begin; });
        thread_local std::vector<const FixedEdge *> active;
        thread_local std::vector<std::int64_t> xs;
        active.clear();
        size_t next = 0;
        int row = table.empty() ? clip.y1 : table.front().row_begin;
        for (; row < clip.y1 && (next < table.size() || !active.empty()); ++row) {
            while (next < table.size() && table[next].row_begin <= row) active.push_back(&table[next++]);
            active.erase(std::remove_if(active.begin(), active.end(),
                                        [row](const FixedEdge *e) { return e->row_end <= row; }),
                         active.end());
            if (active.empty()) {
                if (next < table.size()) row = table[next].row_begin - 1;
                continue;
            }
            const std::int64_t yc = std::int64_t(row) * kSubpixelScale + c;
            xs.clear();
            for (const FixedEdge *e : active) {
                std::int64_t den = e->yb - e->yt;
                std::int64_t num = (e->xt - c) * den + (yc - e->yt) * (e->xb - e->xt);
                xs.push_back(ceil_div(num, kSubpixelScale * den));  // first pixel with centre >= x
            }
            std::sort(xs.begin(), xs.end());
            for (size_t k = 0; k + 1 < xs.size(); k += 2) {
                std::int64_t b = std::max<std::int64_t>(xs[k], clip.x0);
                std::int64_t e = std::min<std::int64_t>(xs[k + 1], clip.x1);
                if (b < e) out.push_back({row, int(b), int(e)});
            }
        }
        return;
    }

    const double c = center_;
    thread_local std::vector<FloatEdge> table;
    table.clear();
    for (size_t v = 0; v < n; ++v) {
        const glm::dvec2 &a = polygon[v], &b = polygon[(v + 1) % n];
        FloatEdge e{a.x, a.y, b.x, b.y, 0, 0};
        if (!upper_first(e)) {
            std::swap(e.xt, e.xb);
            std::swap(e.yt, e.yb);
        }
        if (e.yt == e.yb) continue;
        e.row_begin = int(std::clamp(std::ceil(e.yt - c), double(clip.y0), double(clip.y1)));
        e.row_end = int(std::clamp(std::ceil(e.yb - c), double(clip.y0), double(clip.y1)));
        if (e.row_begin < e.row_end) table.push_back(e);
    }
    std::sort(table.begin(), table.end(),
              [](const FloatEdge &l, const FloatEdge &r) { return l.row_begin < r.row_begin; });
    thread_local std::vector<const FloatEdge *> active;
    thread_local std::vector<double> xs;
    active.clear();
    size_t next = 0;
    int row = table.empty() ? clip.y1 : table.front().row_begin;
    for (; row < clip.y1 && (next < table.size() || !active.empty()); ++row) {
        while (next < table.size() && table[next].row_begin <= row) active.push_back(&table[next++]);
        active.erase(std::remove_if(active.begin(), active.end(),
                                    [row](const FloatEdge *e) { return e->row_end <= row; }),
                     active.end());
        if (active.empty()) {
            if (next < table.size()) row = table[next].row_begin - 1;
            continue;
        }
        const double yc = row + c;
        xs.clear();
        for (const FloatEdge *e : active) {
            double x = e->xt + (yc - e->yt) * (e->xb - e->xt) / (e->yb - e->yt);
            xs.push_back(std::ceil(x - c));
        }
        std::sort(xs.begin(), xs.end());
        for (size_t k = 0; k + 1 < xs.size(); k += 2) {
            double b = std::max(xs[k], double(clip.x0));
            double e = std::min(xs[k + 1], double(clip.x1));
            if (b < e) out.push_back({row, int(b), int(e)});
        }
    }
}

}  // namespace dvr
