#include "software/project.h"

#include <stdexcept>

#include "core/cancellation.h"
#include "core/brick_grid.h"
#include "core/cell_geometry.h"
#include "core/classification.h"
#include "core/error.h"
#include "core/progress.h"
#include "core/grid_projection.h"
#include "core/pixel_centre_culling.h"
#include "core/cell_shading.h"
#include "software/barycentric.h"
#include "software/cell_traversal.h"
#include "software/compositor.h"
#include "software/integrators.h"
#include "software/scan_converter.h"
#include "software/template_coverage.h"
#include "core/visibility_order.h"

#include <fmt/format.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <optional>
#include <type_traits>
#include <vector>

namespace dvr {

namespace {

// The margin of the bounding-box tests: the top-left rule covers pixels by the snapped corners,
// each moved by at most 1/512 pixel (half of a 1/256 step) per coordinate; four times that.
constexpr double kSnapMargin = 1.0 / 128.0;

struct GouraudValue {
    glm::dvec4 rgba{0.0};
    double t_front = 0.0, t_back = 0.0;
};

struct BandStats {
    std::int64_t fragments = 0;
    std::int64_t steps = 0;
    std::int64_t cells_visited = 0;  // orthographic: the cells whose first band this is
    ProjectOptions::ListingCounts listing;  // for the tests (ProjectOptions::listing_counts)
};

// Indices [begin, end) of t in [0, n) where an object spanning [c + t slope + lo, c + t slope + hi]
// may meet (low, high): a superset (one index wider on each side, for the rounding of the affine
// map against the grid projection's own sums); the caller tests each index exactly.
struct IndexRange {
    int begin = 0, end = 0;
};
IndexRange affine_candidates(double c, double slope, double lo, double hi, double low, double high, int n) {
    // c + t slope + lo < high and c + t slope + hi > low
    const double p = high - lo - c, q = low - hi - c;
    double t0, t1;
    if (slope > 0.0) {
        t0 = q / slope, t1 = p / slope;
    } else if (slope < 0.0) {
        t0 = p / slope, t1 = q / slope;
    } else {
        return 0.0 < p && 0.0 > q ? IndexRange{0, n} : IndexRange{0, 0};
    }
    t0 = std::floor(t0) - 1.0;
    t1 = std::ceil(t1) + 2.0;
    IndexRange r{0, n};
    if (t0 > 0.0) r.begin = t0 < double(n) ? int(t0) : n;  // NaN keeps the whole range
    if (t1 < double(n)) r.end = t1 > 0.0 ? int(t1) : 0;
    if (r.end < r.begin) r.end = r.begin;
    return r;
}

// The "integrator" of polygon scan conversion: colours come from the vertices.
struct PolygonShading {
    CellFaceRule rule;
    Polygonalization policy;
};

template <typename Acc, typename Integrator>
class VolumeScanConversion {
  public:
    VolumeScanConversion(const RenderSpec &spec, const Volume &volume, const Integrator &integrator,
                         const Classifier &classifier, const ProjectOptions &options)
        : spec_(spec), volume_(volume), view_(spec.view), integrator_(integrator), classifier_(classifier),
          options_(options), grid_(spec.view, volume), planes_(volume), traversal_(volume),
          scan_(spec.algorithm.fill_rule, spec.view.pixel_center), box_(volume.box(DataModel::cell)) {
        compositor_.observer = options.observer;
        compositor_.early_termination = spec.algorithm.early_termination;
        need_cells_ = options.observer && options.observer->needs_cells_entered();
        listed_ = grid_.orthographic() && !options.bin_orthographic;
        if constexpr (std::is_same_v<Integrator, CellFaceSampling>) {
            if (grid_.orthographic() && integrator.float_table()) make_point_steps();
        }
    }

    Frame render() {
        auto start = std::chrono::steady_clock::now();
        const int W = view_.width, H = view_.height;
        const int rows = std::max(1, options_.band_rows);
        const int bands = (H + rows - 1) / rows;

        Progress progress(fmt::format("render {}", to_string(spec_.algorithm.preset)));
        std::int64_t units = 0;
        {
            Progress::Phase phase(progress, "ordering and binning cells");
            order_ = cell_visibility_order(view_, volume_);
            decide_bricks();
            classify_cells();
            if (listed_) {
                // No bins: each band lists its cells from the grid projection's affine map.
                make_template();
                make_quick_coverage();
                make_centre_map();
                units = std::int64_t(bands) * std::int64_t(order_.axis[2].size());
            } else {
                if (grid_.orthographic()) make_template();
                bin_cells(bands, rows);
                // Progress counts (cell, band) pairs: the units the bands work through.
                for (const auto &slab : bins_.narrow)
                    for (const auto &bin : slab) units += std::int64_t(bin.size());
                for (const auto &slab : bins_.wide)
                    for (const auto &bin : slab) units += std::int64_t(bin.size());
            }
        }
        throw_if_cancelled();

        progress.set_total(units);
        Progress::Phase phase(progress, "compositing");
        Frame frame;
        frame.image = Image(W, H);
        std::vector<BandStats> stats(bands);
        tbb::parallel_for(tbb::blocked_range<int>(0, bands, 1), [&](const tbb::blocked_range<int> &r) {
            for (int b = r.begin(); b < r.end(); ++b) render_band(b, rows, frame.image, stats[b], progress);
        }, tbb::simple_partitioner());
        throw_if_cancelled();  // a cancelled band stopped part way: the image is not whole

        ProjectOptions::ListingCounts listing;
        for (const BandStats &s : stats) {
            frame.stats.fragments += s.fragments;
            frame.stats.steps += s.steps;
            if (listed_) cells_visited_ += s.cells_visited;
            listing.corner0 += s.listing.corner0;
            listing.all_corners += s.listing.all_corners;
        }
        if (options_.listing_counts) *options_.listing_counts = listing;
        frame.stats.cells_visited = cells_visited_;
        frame.stats.cells_skipped = cells_skipped_;
        frame.stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        return frame;
    }

  private:
    // The float path of the pre-integration table under an orthographic view: over a projected
    // polygon the front and back points are affine in the pixel position, so each pixel's come from
    // the polygon's first fragment's (exact) plus (x - x_first, y - y_first) times the change per
    // pixel of t and of the local point on each face. That change is the same for every cell (one
    // direction, one grid spacing): the ray origin moves by `shift` per pixel, t on a face of axis a
    // by -shift_a / d_a, and the point's coordinate b by shift_b + dt d_b, over the spacing. Its rounding (about 1e-16 of the image plane's
    // coordinates, 1e-14 world units per pixel) stays far below the float in which the segment is
    // evaluated; the face's own coordinate stays exactly its side.
    void make_point_steps() {
        const glm::dvec3 origin = view_.image_plane_point(0.0, 0.0);
        const glm::dvec3 shift_x = view_.image_plane_point(1.0, 0.0) - origin;
        const glm::dvec3 shift_y = view_.image_plane_point(0.0, 1.0) - origin;
        const glm::dvec3 d = view_.direction();
        for (int face = 0; face < kCellFaces; ++face) {
            const int a = face_axis(face);
            PointStep &step = point_steps_[face];
            step.dt_dx = d[a] != 0.0 ? -shift_x[a] / d[a] : 0.0;
            step.dt_dy = d[a] != 0.0 ? -shift_y[a] / d[a] : 0.0;
            for (int b = 0; b < 3; ++b) {
                step.dlocal_dx[b] = b == a ? 0.0 : (shift_x[b] + step.dt_dx * d[b]) / volume_.spacing[b];
                step.dlocal_dy[b] = b == a ? 0.0 : (shift_y[b] + step.dt_dy * d[b]) / volume_.spacing[b];
            }
        }
        stepped_points_ = true;
    }

    // Orthographic views: every cell's decomposition is the first cell's, translated.
    void make_template() {
        std::array<glm::dvec2, kCellCorners> corners;
        for (int c = 0; c < kCellCorners; ++c) {
            glm::dvec3 s = grid_(c & 1, (c >> 1) & 1, (c >> 2) & 1);
            corners[c] = {s.x, s.y};
        }
        CellBox box = cell_box(volume_, glm::ivec3(0));
        template_ = decompose_cell(corners, classify_faces(view_, box));
        // Which polygons may cover a centre: those within the rounding of a cell's offset from the
        // template (far below 1e-6 pixel), plus the snapping under top_left (volume scan
        // conversion under `exact` scan converts the positions given). A polygon holds a grid box
        // when it holds it grown by that margin (for polygon shading, which covers by triangles,
        // none is said to). Grid boxes of about a 256th of a pixel for cells up to 2 pixels across
        // and a 96th up to 4, so that few centres of a small cell fall in a box no polygon holds
        // alone (each such centre sends its cell to the exact test with all its corners: at 0.55
        // pixel, 256 rather than 96 boxes a pixel take 5 % fewer instructions); a 16th for larger
        // ones (cell_coverage takes up to 64 centres: the imide's cells, about 5 pixels across,
        // render in 4 to 5 % fewer instructions than with 32 x 32 boxes, and a finer grid costs
        // more to build than it saves). At most 256 x 256 bytes (a lookup per candidate centre
        // stays near the cache), and beyond 128 x 128 no more boxes than a 16th of the visible
        // cells, so that building it stays small beside the cells' work.
        constexpr bool shading = std::is_same_v<Integrator, PolygonShading>;
        const double margin = shading || spec_.algorithm.fill_rule == FillRule::top_left ? kSnapMargin + 1e-6 : 1e-6;
        const double inside_margin = shading ? -1.0 : margin;
        glm::dvec2 lo = corners[0], hi = corners[0];
        for (const glm::dvec2 &p : corners) lo = glm::min(lo, p), hi = glm::max(hi, p);
        const double extent = std::max(hi.x - lo.x, hi.y - lo.y);
        const int fine = int(std::ceil(extent * (extent <= 2.0 ? 256.0 : extent <= 4.0 ? 96.0 : 16.0)));
        const glm::dvec3 cells = glm::dvec3(volume_.cell_dims());
        const double visible = std::max(0.0, cells.x * cells.y * cells.z - double(cells_skipped_));
        const int grid = std::clamp(fine, 32, int(std::clamp(std::sqrt(visible / 16.0), 128.0, 256.0)));
        coverage_ = TemplateCoverage(template_, margin, inside_margin, grid);
    }

    bool transparent(const float (&v)[8]) const {
        const TransferFunction &tf = classifier_.transfer_function();
        if (classifier_.interpolation() == Interpolation::data) {
            float lo = v[0], hi = v[0];
            for (int n = 1; n < 8; ++n) {
                lo = std::min(lo, v[n]);
                hi = std::max(hi, v[n]);
            }
            return tf.transparent_over(lo, hi);
        }
        for (int n = 0; n < 8; ++n)
            if (tf.evaluate(v[n]).a > 0.0f) return false;
        return true;
    }

    void load_corners(const glm::ivec3 &c, float (&v)[8]) const {
        // One index, then the corners' strides (volume_.at of each corner, without its index sums).
        const float *p = volume_.values.data() + volume_.index(c.x, c.y, c.z);
        const std::size_t row = std::size_t(volume_.dims.x), plane = row * std::size_t(volume_.dims.y);
        v[0] = p[0], v[1] = p[1], v[2] = p[row], v[3] = p[row + 1];
        v[4] = p[plane], v[5] = p[plane + 1], v[6] = p[plane + row], v[7] = p[plane + row + 1];
    }

    // Screen positions and view depths of cell c's corners (corner n at c + (n & 1, n >> 1 & 1, n >> 2)).
    void project_corners(const glm::ivec3 &c, std::array<glm::dvec3, kCellCorners> &s) const {
        for (int n = 0; n < kCellCorners; ++n) s[n] = grid_(c.x + (n & 1), c.y + ((n >> 1) & 1), c.z + ((n >> 2) & 1));
    }

    // The screen box of a cell's projected corners, and whether they all lie behind the eye plane
    // (view depth <= 0) or some do ("near").
    struct CornerBox {
        double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
        bool behind = true, near = false;
    };
    static CornerBox corner_box(const std::array<glm::dvec3, kCellCorners> &s) {
        CornerBox b;
        for (int n = 0; n < kCellCorners; ++n) {
            if (!(s[n].z > 0.0)) b.near = true;
            else b.behind = false;
            b.xmin = std::min(b.xmin, s[n].x);
            b.xmax = std::max(b.xmax, s[n].x);
            b.ymin = std::min(b.ymin, s[n].y);
            b.ymax = std::max(b.ymax, s[n].y);
        }
        return b;
    }

    // The box of the four corners n of a cell with n & 1 == side (the face at i or at i + 1).
    static CornerBox face_box(const std::array<glm::dvec3, kCellCorners> &s, int side) {
        const glm::dvec3 &a = s[side], &b = s[side + 2], &c = s[side + 4], &d = s[side + 6];
        CornerBox f;
        f.xmin = std::min(std::min(a.x, b.x), std::min(c.x, d.x));
        f.xmax = std::max(std::max(a.x, b.x), std::max(c.x, d.x));
        f.ymin = std::min(std::min(a.y, b.y), std::min(c.y, d.y));
        f.ymax = std::max(std::max(a.y, b.y), std::max(c.y, d.y));
        const bool ahead = (a.z > 0.0) | (b.z > 0.0) | (c.z > 0.0) | (d.z > 0.0);
        const bool all_ahead = (a.z > 0.0) & (b.z > 0.0) & (c.z > 0.0) & (d.z > 0.0);
        f.behind = !ahead;
        f.near = !all_ahead;
        return f;
    }
    static CornerBox joined(const CornerBox &p, const CornerBox &q) {
        return {std::min(p.xmin, q.xmin), std::max(p.xmax, q.xmax), std::min(p.ymin, q.ymin),
                std::max(p.ymax, q.ymax), p.behind && q.behind, p.near || q.near};
    }

    // The pixel centres a box may hold, each side rounded outwards by the margin (the snapping):
    // x in [x0, x1), y in [y0, y1), not clipped.
    struct CentreRange {
        double x0, x1, y0, y1;
    };
    // The corners of the cells of one row (j, k) of an orthographic view, visited in the row's
    // order. A cell that follows the one before it in that order takes the corners of their shared
    // face from it (the same bits, as the grid projection is a function of the grid index alone),
    // and the box of that face too (minima and maxima are exact, in any grouping).
    struct RowCorners {
        const GridProjection &grid;
        const glm::dvec3 *si;  // the grid projection's table entries along i, j (the row's) and k
        glm::dvec3 sj[2], sk[2];
        int fresh;  // the i offset of the corners not shared: 1 when i increases along the row
        CornerBox shared_face;

        RowCorners(const GridProjection &g, int j, int k, bool i_up)
            : grid(g), si(g.steps(0)), sj{g.steps(1)[j], g.steps(1)[j + 1]},
              sk{g.steps(2)[k], g.steps(2)[k + 1]}, fresh(i_up ? 1 : 0) {}

        // Cell i's corners into s, and their box; follows: s holds the corners of the cell before
        // i in the row's order.
        CornerBox project(int i, bool follows, std::array<glm::dvec3, kCellCorners> &s) {
            if (follows) {
                for (int n = 1 - fresh; n < kCellCorners; n += 2) s[n] = s[n ^ 1];
            } else {
                for (int n = 1 - fresh; n < kCellCorners; n += 2)
                    s[n] = grid.orthographic_point(si[i + (n & 1)], sj[(n >> 1) & 1], sk[n >> 2]);
                shared_face = face_box(s, 1 - fresh);
            }
            for (int n = fresh; n < kCellCorners; n += 2)
                s[n] = grid.orthographic_point(si[i + (n & 1)], sj[(n >> 1) & 1], sk[n >> 2]);
            const CornerBox fresh_face = face_box(s, fresh);
            const CornerBox box = joined(shared_face, fresh_face);
            shared_face = fresh_face;
            return box;
        }
    };

    CentreRange centre_range(const CornerBox &b) const {
        const double pc = view_.pixel_center, margin = kSnapMargin;
        return {std::ceil(b.xmin - pc - margin), std::ceil(b.xmax - pc + margin), std::ceil(b.ymin - pc - margin),
                std::ceil(b.ymax - pc + margin)};
    }

    // Rows [begin, end) a cell's projection may cover, or begin >= end if none, from its projected
    // corners. A cell wholly behind the eye plane covers none; one reaching behind it under
    // perspective ("near cell": its projection is unbounded) covers the whole image. Orthographic
    // projections of cut cells stay bounded: they are binned as any cell and clipped at t = 0 per pixel.
    void cell_rows(const CornerBox &b, int &begin, int &end) const {
        if (b.behind) {
            begin = end = 0;
            return;
        }
        if (b.near && !grid_.orthographic()) {
            begin = 0;
            end = view_.height;
            return;
        }
        // Rows whose centres may lie inside. The bounds come from the unsnapped corners, while
        // the top-left rule covers pixels by the snapped ones, each moved by at most 1/512 pixel
        // (half of a 1/256 step) per coordinate: a margin of 1/128 (four times that) keeps every
        // row the snapped polygon may cover, at the cost of at most one empty row per side.
        const double pc = view_.pixel_center, margin = kSnapMargin;
        begin = int(std::clamp(std::ceil(b.ymin - pc - margin), 0.0, double(view_.height)));
        end = int(std::clamp(std::ceil(b.ymax - pc + margin), 0.0, double(view_.height)));
    }
    void cell_rows(const std::array<glm::dvec3, kCellCorners> &s, int &begin, int &end) const {
        cell_rows(corner_box(s), begin, end);
    }

    // Whether a pixel centre's column may lie inside the corners' bounding box (the margin of
    // cell_rows: snapping moves a corner by at most 1/512 pixel).
    bool covers_a_column(const CornerBox &b) const {
        const double pc = view_.pixel_center, margin = kSnapMargin;
        return std::ceil(b.xmin - pc - margin) < std::ceil(b.xmax - pc + margin);
    }

    // The bricks' transparency (and, under data interpolation, opacity: no transparent cell), so
    // that the per-cell test runs only in bricks holding both kinds of cell.
    void decide_bricks() {
        tbb::parallel_for(tbb::blocked_range<int>(0, bricks_.slabs()), [&](const tbb::blocked_range<int> &r) {
            for (int bk = r.begin(); bk < r.end(); ++bk)
                bricks_.compute_slab(bk, classifier_.transfer_function(), classifier_.interpolation());
        });
    }

    // Whether cell (i, j, k) is transparent: by its brick where that decides, else by the bit
    // classify_cells set from its corners.
    bool transparent_cell(int i, int j, int k) const {
        if (bricks_.transparent_cell(i, j, k)) return true;
        if (bricks_.opaque_cell(i, j, k)) return false;
        const std::size_t bit = std::size_t(j) * std::size_t(volume_.cell_dims().x) + std::size_t(i);
        return (transparent_bits_[std::size_t(k) * words_per_plane_ + (bit >> 6)] >> (bit & 63)) & 1u;
    }

    // The per-cell transparency test, once per cell of the bricks that hold both kinds of cell, kept
    // as a bit per cell (each plane of cells padded to whole words, so the slabs of bricks decided
    // in parallel write different words): the bands, which may meet a cell more than once, then
    // test a bit instead of loading its corners. Also counts cells_skipped, the transparent cells
    // of the whole volume.
    void classify_cells() {
        const glm::ivec3 nb = bricks_.bricks(), cells = volume_.cell_dims();
        const int B = bricks_.brick_cells();
        words_per_plane_ = (std::size_t(std::max(cells.x, 0)) * std::size_t(std::max(cells.y, 0)) + 63) / 64;
        transparent_bits_.assign(words_per_plane_ * std::size_t(std::max(cells.z, 0)), 0);
        std::atomic<std::int64_t> skipped{0};
        tbb::parallel_for(tbb::blocked_range<int>(0, nb.z), [&](const tbb::blocked_range<int> &r) {
            std::int64_t local = 0;
            for (int bk = r.begin(); bk < r.end(); ++bk)
                for (int bj = 0; bj < nb.y; ++bj)
                    for (int bi = 0; bi < nb.x; ++bi) {
                        const glm::ivec3 lo(bi * B, bj * B, bk * B);
                        const glm::ivec3 hi = glm::min(lo + B, cells);
                        if (bricks_.transparent_brick(bi, bj, bk)) {
                            local += std::int64_t(hi.x - lo.x) * (hi.y - lo.y) * (hi.z - lo.z);
                            continue;
                        }
                        if (bricks_.opaque_brick(bi, bj, bk)) continue;
                        for (int k = lo.z; k < hi.z; ++k)
                            for (int j = lo.y; j < hi.y; ++j)
                                for (int i = lo.x; i < hi.x; ++i) {
                                    float v[8];
                                    load_corners({i, j, k}, v);
                                    if (!transparent(v)) continue;
                                    ++local;
                                    const std::size_t bit = std::size_t(j) * std::size_t(cells.x) + std::size_t(i);
                                    transparent_bits_[std::size_t(k) * words_per_plane_ + (bit >> 6)] |=
                                        std::uint64_t(1) << (bit & 63);
                                }
                    }
            skipped += local;
        });
        cells_skipped_ = skipped;
    }

    // Procedure project, step 1, under perspective (or when asked to bin): the cells in visibility order, binned per band.
    // Each slab of the outer axis is binned in parallel into its own bins (by the cell's index within
    // the slab), which the bands read slab after slab, in order.
    void bin_cells(int bands, int rows) {
        const auto &ok = order_.axis[2], &oj = order_.axis[1], &oi = order_.axis[0];
        const int nk = int(ok.size());
        const glm::ivec3 cells = volume_.cell_dims();
        bins_.wide_index = std::uint64_t(cells.x) * std::uint64_t(cells.y) > std::uint64_t(UINT32_MAX);
        auto bin = [&](auto &slabs) {
            slabs.resize(nk);
            std::atomic<std::int64_t> visited{0};
            tbb::parallel_for(tbb::blocked_range<int>(0, nk), [&](const tbb::blocked_range<int> &r) {
                std::int64_t v_local = 0;
                using Index = typename std::decay_t<decltype(slabs)>::value_type::value_type::value_type;
                for (int kk = r.begin(); kk < r.end(); ++kk) {
                    if (cancellation_requested()) break;
                    auto &slab = slabs[kk];
                    slab.resize(bands);
                    for (int j : oj)
                        for (int i : oi) {
                            glm::ivec3 c(i, j, ok[kk]);
                            if (transparent_cell(i, j, c.z)) continue;
                            std::array<glm::dvec3, kCellCorners> s;
                            project_corners(c, s);
                            int rb, re;
                            cell_rows(s, rb, re);
                            if (rb >= re) continue;
                            ++v_local;
                            const Index in_slab = Index(j) * Index(cells.x) + Index(i);
                            for (int b = rb / rows; b <= (re - 1) / rows; ++b) slab[b].push_back(in_slab);
                        }
                }
                visited += v_local;
            });
            cells_visited_ = visited;
        };
        if (bins_.wide_index) bin(bins_.wide);
        else bin(bins_.narrow);
    }

    // Orthographic: what cell_coverage found of one cell over the candidate centres of its box,
    // [x0, x0 + columns) x [y0, ...), bit (y - y0) * columns + (x - x0).
    struct CellCoverage {
        int x0 = 0, y0 = 0, columns = 0;
        std::uint32_t near = 0;  // the polygons that may cover one of the centres (centre_mask's mask)
        std::array<std::uint64_t, TemplateCoverage::kMaxPolygons> covered{};  // per polygon, the centres it covers
        std::uint64_t any = 0;   // the centres some polygon covers
        std::uint32_t drawn = 0;  // the polygons that cover a centre (covered[n] != 0)
    };

    // What drawing a cell's fragments needs of the cell beyond its polygons (render_cell's set-up):
    // its index, box, corner values and the transfer-function piece over their range (or kNoPiece).
    struct DrawnCell {
        glm::ivec3 c{0};
        CellBox box;
        const CellCorners *corners = nullptr;
        int tf_piece = TransferFunction::kNoPiece;
    };

    // What one band works with: its rows, its pixels' state and rays, its statistics.
    struct BandContext {
        PixelRect clip;
        std::vector<Ray> &rays;
        std::vector<PixelState<Acc>> &pixels;
        BandStats &stats;
        CellCorners corners;
        CellProjection projection;
        CellProjection covering;  // the polygons of projection that may cover a pixel centre
        // Orthographic: per mask of template polygons, a projection holding those polygons.
        std::vector<CellProjection> by_mask = std::vector<CellProjection>(std::size_t(1) << TemplateCoverage::kMaxPolygons);
        CellCoverage cell_coverage{};
    };

    // Orthographic views: the cells of a band, in visibility order, listed from the grid
    // projection's affine map: for each slab (k) the rows (j) and in each row the cells (i) whose
    // projection may reach the band's rows, each then tested exactly as bin_cells would bin it. The
    // same cells in the same order as binning gives, without bins; neighbouring cells of a row
    // share their projected corners. Under centre listing (make_centre_map) a slab lists only the
    // cells that the rays of the band's pixel centres pass near, in the same order. Inline
    // (forced): out of line, as GCC left it once cell listing took quick_coverage too, centre
    // listing's loop inside it ran 3 % more instructions (bench/specs/scale_ml128.json).
    [[gnu::always_inline]] void render_band_orthographic(int band, int rows, BandContext &ctx, Progress &progress) const {
        const auto &ok = order_.axis[2], &oj = order_.axis[1], &oi = order_.axis[0];
        const glm::ivec3 cells = volume_.cell_dims();
        if (cells.x <= 0 || cells.y <= 0 || cells.z <= 0) return;
        const int y0 = band * rows, y1 = std::min(view_.height, (band + 1) * rows);
        // The affine map of screen y, approximately (the exact test below decides).
        const glm::dvec3 base = grid_(0, 0, 0);
        const double ay[3] = {grid_(1, 0, 0).y - base.y, grid_(0, 1, 0).y - base.y, grid_(0, 0, 1).y - base.y};
        double cell_lo = 0.0, cell_hi = 0.0, magnitude = std::abs(base.y);
        for (int a = 0; a < 3; ++a) {
            cell_lo += std::min(0.0, ay[a]);
            cell_hi += std::max(0.0, ay[a]);
            magnitude += std::abs(ay[a]) * (cells[a] + 1);
        }
        // A cell may reach the band when ymin - pc - margin < y1 and ymax - pc + margin > y0; the
        // slack covers the rounding of the affine map against the grid projection's sums.
        const double pc = view_.pixel_center, slack = 1e-3 + 1e-9 * magnitude;
        const double low = y0 + pc - kSnapMargin - slack, high = y1 + pc + kSnapMargin + slack;
        // Extents of a row of cells along i, and of a slab's rows along j.
        const double row_lo = cell_lo + std::min(0.0, ay[0] * (cells.x - 1)),
                     row_hi = cell_hi + std::max(0.0, ay[0] * (cells.x - 1));
        const double slab_lo = row_lo + std::min(0.0, ay[1] * (cells.y - 1)),
                     slab_hi = row_hi + std::max(0.0, ay[1] * (cells.y - 1));
        const IndexRange kr = affine_candidates(base.y, ay[2], slab_lo, slab_hi, low, high, cells.z);
        if (centre_map_.usable) {
            list_by_centres(y0, y1, kr, ctx, progress);
            return;
        }
        const bool i_up = oi.front() <= oi.back(), j_up = oj.front() <= oj.back();
        std::array<glm::dvec3, kCellCorners> s;
        for (int k : ok) {
            progress.advance(1);
            if (k < kr.begin || k >= kr.end) continue;
            if (cancellation_requested()) return;  // render() throws Cancelled
            const IndexRange jr = affine_candidates(base.y + k * ay[2], ay[1], row_lo, row_hi, low, high, cells.y);
            for (int jn = 0; jn < jr.end - jr.begin; ++jn) {
                const int j = j_up ? jr.begin + jn : jr.end - 1 - jn;
                const IndexRange ir =
                    affine_candidates(base.y + k * ay[2] + j * ay[1], ay[0], cell_lo, cell_hi, low, high, cells.x);
                bool have_previous = false;  // s holds the corners of the previous cell of the row
                RowCorners row(grid_, j, k, i_up);
                for (int in = 0; in < ir.end - ir.begin; ++in) {
                    const int i = i_up ? ir.begin + in : ir.end - 1 - in;
                    const glm::ivec3 c(i, j, k);
                    if (bricks_.transparent_cell(i, j, k)) {
                        // On to the row's first cell past this brick, in the row's order.
                        const int shift = bricks_.shift();
                        const int next = i_up ? ((i >> shift) + 1) << shift : ((i >> shift) << shift) - 1;
                        in = i_up ? next - ir.begin - 1 : ir.end - 1 - next - 1;
                        have_previous = false;
                        continue;
                    }
                    if (transparent_cell(i, j, k)) {
                        have_previous = false;
                        continue;
                    }
                    if (quick_.usable) {
                        // The coverage from corner 0 where the template decides it (most cells a
                        // pixel across or smaller), without projecting the other corners (the
                        // count's rows come from the bounds about corner 0, or their y alone).
                        const glm::dvec3 s0 = grid_.orthographic_point(row.si[i], row.sj[0], row.sk[0]);
                        CellCoverage &coverage = ctx.cell_coverage;
                        if (quick_coverage(s0, y0, y1, coverage)) {
                            ++ctx.stats.listing.corner0;
                            have_previous = false;
                            if (quick_.ahead(s0) && first_listed_in(row, s0, i, y0, y1)) ++ctx.stats.cells_visited;
                            if (coverage.any == 0) continue;
                            load_corners(c, ctx.corners.values);
                            render_cell(c, s, ctx, &coverage);  // (s is not read where the coverage is known)
                            continue;
                        }
                    }
                    const CornerBox box = row.project(i, have_previous, s);
                    have_previous = true;
                    visit_listed_cell(c, s, box, y0, y1, Counting::first_band, ctx);
                }
            }
        }
    }

    // A listed cell of an orthographic band, its corners s and their box: one rounding of the box's
    // sides to pixel centres gives the rows, the columns and the candidate centres (the expressions
    // of cell_rows and covers_a_column), then the pixels its polygons cover (or, for polygon
    // shading, the polygons that may cover a centre) are found before the corner values are
    // loaded: most cells smaller than a pixel cover none. cells_visited counts the cell in its
    // first band under cell listing (every band reaching its rows lists it); centre listing counts
    // the cells it lists itself.
    enum class Counting { first_band, none };
    void visit_listed_cell(const glm::ivec3 &c, const std::array<glm::dvec3, kCellCorners> &s, const CornerBox &box,
                           int y0, int y1, Counting counting, BandContext &ctx) const {
        ++ctx.stats.listing.all_corners;
        if (box.behind) return;
        const CentreRange range = centre_range(box);
        const int rb = candidate_row(range.y0), re = candidate_row(range.y1);
        if (!(rb < re && rb < y1 && re > y0)) return;
        const bool counted = counting == Counting::first_band && rb >= y0;
        const bool columns = range.x0 < range.x1;
        if (counted) ++ctx.stats.cells_visited;
        if (!columns) return;
        CellCoverage &coverage = ctx.cell_coverage;
        const bool decided = options_.cull_polygons && cell_coverage(range, s, ctx.clip, coverage);
        if (decided && (std::is_same_v<Integrator, PolygonShading> ? coverage.near : coverage.any) == 0) return;
        load_corners(c, ctx.corners.values);
        render_cell(c, s, ctx, decided ? &coverage : nullptr);
    }

    // A row side of centre_range clamped to the image's rows.
    int candidate_row(double side) const { return int(std::clamp(side, 0.0, double(view_.height))); }

    // Whether cell listing counts cell i of `row` (ahead of the eye plane, corner 0 at s0, finite)
    // in the band of rows [y0, y1), as visit_listed_cell would: its candidate rows begin in the
    // band. centre_range's y sides, ceil((y - pc) -+ margin) clamped to the image's rows, are
    // monotone in y: where both ends of the bounds quick_coverage keeps about s0 for the corners'
    // least (greatest) y give one row, that is the row; else it comes from the y of the corners
    // (the sums of the grid projection, so the same sides). Clamped to integers first, ceil is a
    // truncation and a comparison (small_ceil), not std::ceil's emulation.
    bool first_listed_in(const RowCorners &row, const glm::dvec3 &s0, int i, int y0, int y1) const {
        const double pc = view_.pixel_center, margin = kSnapMargin, h = view_.height;
        auto first_row = [&](double ymin) { return small_ceil(std::clamp((ymin - pc) - margin, 0.0, h)); };
        auto end_row = [&](double ymax) { return small_ceil(std::clamp((ymax - pc) + margin, 0.0, h)); };
        const QuickCoverage &q = quick_;
        int rb = first_row(s0.y + q.box_lo.y), re = end_row(s0.y + q.box_hi.y);
        if (rb != first_row(s0.y + (q.box_lo.y + 2.0 * q.screen_slack)) ||
            re != end_row(s0.y + (q.box_hi.y - 2.0 * q.screen_slack))) {
            double ymin = 1e300, ymax = -1e300;
            for (int n = 0; n < kCellCorners; ++n) {
                const double y = grid_.orthographic_y(row.si[i + (n & 1)], row.sj[(n >> 1) & 1], row.sk[n >> 2]);
                ymin = std::min(ymin, y);
                ymax = std::max(ymax, y);
            }
            rb = first_row(ymin), re = end_row(ymax);
        }
        return rb < re && rb < y1 && re > y0 && rb >= y0;
    }

    // Centre listing: under an orthographic view the ray of pixel centre q is, in the grid's index
    // space, the line where base + u a0 + v a1 + w a2 = q on screen (a_n the screen step of grid
    // axis n): (u, v) = (u, v)(q) + w (du, dv), affine in q. A cell can cover q (by the scan
    // converter, whose polygons lie within the snapping margin of the cell's projection) only when
    // that line meets the cell's cube grown in u and v by that margin, and the slack for the
    // rounding of the affine map against the grid projection's sums, carried into index units. A
    // band marks, slab by slab, the cells of [w, w + 1] each of its centres' lines meets, then
    // visits the marked cells in visibility order, each tested exactly as cell listing tests it:
    // the same fragments in the same order at every pixel, while a cell smaller than a pixel that
    // covers no centre is never visited.
    struct CentreMap {
        bool usable = false;
        // (u, v) of centre (x + pc, y + pc) at w = k: u0 + x ux + y uy + k du, likewise v.
        double u0 = 0, ux = 0, uy = 0, du = 0, v0 = 0, vx = 0, vy = 0, dv = 0;
        double eu = 0, ev = 0;   // the margin, in cells of u and v
        double inverse_dv = 0;  // 1 / dv, 0 when v hardly changes over a slab
    };

    // quick_coverage's bounds (make_quick_coverage; usable where cull_polygons and the template's
    // grid decide coverage): the box of a cell's corners less its corner 0 (the template's, grown
    // by the rounding of the grid projection's sums), and the range of their depths likewise.
    struct QuickCoverage {
        bool usable = false;
        glm::dvec2 box_lo{0.0}, box_hi{0.0};
        double screen_slack = 0;  // what box_lo and box_hi were grown by
        double depth_lo = 0, depth_hi = 0, depth_slack = 0;
        // Whether a cell whose corner 0 is s0 lies wholly in front of the eye plane.
        bool ahead(const glm::dvec3 &s0) const { return s0.z + depth_lo > depth_slack; }
    };

    // A listed cell's test from its corner 0 (s0, exact) alone, under either listing. Its corners
    // lie in the template's box translated by s0 (to within the rounding of the grid projection's
    // sums, which the box allows for), so its candidate centres are among that box's; where each
    // of them lies outside every polygon or in a grid box that one polygon holds alone (most
    // centres of a cell smaller than a pixel), TemplateCoverage alone gives what cell_coverage
    // would: the same pixels per polygon, in the same order (a candidate more covers nothing).
    // Returns false where it cannot (a centre that a polygon's edge passes near, more than 16
    // candidates, a cell reaching the eye plane, polygon shading with a centre near a polygon):
    // the caller then tests the cell with all its corners. A cell wholly behind the eye plane is
    // decided covering nothing, as cell listing skips it.
    bool quick_coverage(const glm::dvec3 &s0, int y0, int y1, CellCoverage &out) const {
        const QuickCoverage &m = quick_;
        out.near = out.any = 0;
        out.drawn = 0;
        if (s0.z + m.depth_hi < -m.depth_slack) return true;
        if (!m.ahead(s0)) return false;
        if (!(std::abs(s0.x) < 1e15 && std::abs(s0.y) < 1e15)) return false;  // NaN too
        // The first centre at or right of (below) each side: ceil of the side clamped to the band's
        // bounds (integers, so the clamp commutes with ceil, and the clamp keeps small_ceil's range).
        auto first_centre = [](double side, int lo, int hi) {
            return small_ceil(std::clamp(side, double(lo), double(hi)));
        };
        const double pc = view_.pixel_center, margin = kSnapMargin;
        const int x0 = first_centre(s0.x + m.box_lo.x - pc - margin, 0, view_.width);
        const int x1 = first_centre(s0.x + m.box_hi.x - pc + margin, 0, view_.width);
        const int yb = first_centre(s0.y + m.box_lo.y - pc - margin, y0, y1);
        const int ye = first_centre(s0.y + m.box_hi.y - pc + margin, y0, y1);
        if (!(x0 < x1 && yb < ye)) return true;
        if ((x1 - x0) * (ye - yb) > 16) return false;
        // The offset and the lookups of cell_coverage, the same expressions.
        const glm::dvec2 offset = glm::dvec2(s0.x, s0.y) - template_.corners[0];
        out.x0 = x0;
        out.y0 = yb;
        out.columns = x1 - x0;
        out.covered.fill(0);
        int at = 0;
        for (int y = yb; y < ye; ++y)
            for (int x = x0; x < x1; ++x, ++at) {
                const TemplateCoverage::Centre e = coverage_.centre(glm::dvec2(x + pc, y + pc) - offset);
                if (e.near == 0) continue;
                if (e.inside < 0) return false;
                out.near |= e.near;
                out.covered[std::size_t(e.inside)] |= std::uint64_t(1) << at;
                out.drawn |= std::uint32_t(1) << e.inside;
                out.any |= std::uint64_t(1) << at;
            }
        return true;
    }

    // Lists by centres (centre_map_.usable) where that visits fewer cells than listing the cells:
    // an orthographic band marks about (the projected area of a cell, in pixels) cells per cell of
    // its strip, cheap beside the exact test of each listed cell, which then runs about once per
    // covering cell instead of once per cell. `automatic` weighs the marks against the cells
    // saved, transparent cells counting for little under cell listing (skipped by their brick or
    // bit); `always` lists by centres wherever the map is well conditioned (tests).
    void make_centre_map() {
        if (!listed_ || options_.centre_listing == CentreListing::never) return;
        const glm::ivec3 cells = volume_.cell_dims();
        if (cells.x <= 0 || cells.y <= 0 || cells.z <= 0) return;
        const glm::dvec3 base = grid_(0, 0, 0);
        const glm::dvec3 a0 = grid_(1, 0, 0) - base, a1 = grid_(0, 1, 0) - base, a2 = grid_(0, 0, 1) - base;
        const double det = a0.x * a1.y - a1.x * a0.y;
        const double d12 = a1.x * a2.y - a2.x * a1.y, d20 = a2.x * a0.y - a0.x * a2.y;
        // The projected area of a cell (the sum of its three faces'), and the cells a ray crosses
        // per slab, area / |det|: a slab seen nearly edge on (many cells per ray) keeps cell listing.
        const double area = std::abs(det) + std::abs(d12) + std::abs(d20);
        if (!(std::abs(det) * 16.0 >= area && area > 0.0 && std::isfinite(area))) return;
        if (options_.centre_listing == CentreListing::automatic) {
            const double all = double(cells.x) * double(cells.y) * double(cells.z);
            const double visible = all - double(cells_skipped_);
            // Cost per cell listed about 8 marks; listed cells: about min(1, area) per visible cell.
            if (!(area / 8.0 * all + std::min(1.0, area) * visible < visible)) return;
        }
        CentreMap m;
        const double pc = view_.pixel_center;
        m.ux = a1.y / det, m.uy = -a1.x / det, m.du = d12 / det;
        m.vx = -a0.y / det, m.vy = a0.x / det, m.dv = d20 / det;
        m.u0 = m.ux * (pc - base.x) + m.uy * (pc - base.y);
        m.v0 = m.vx * (pc - base.x) + m.vy * (pc - base.y);
        const double magnitude = projection_magnitude().x;
        // The screen margin (as render_band_orthographic's), and 1e-6 cells for the rounding of
        // the index coordinates themselves (about 1e-16 of the grid's size).
        const double margin = kSnapMargin + 1e-3 + 1e-9 * magnitude;
        m.eu = margin * (std::abs(m.ux) + std::abs(m.uy)) + 1e-6;
        m.ev = margin * (std::abs(m.vx) + std::abs(m.vy)) + 1e-6;
        m.inverse_dv = std::abs(m.dv) > 1e-9 ? 1.0 / m.dv : 0.0;
        if (!(std::isfinite(m.u0) && std::isfinite(m.v0) && std::isfinite(m.eu) && std::isfinite(m.ev))) return;
        m.usable = true;
        centre_map_ = m;
    }

    // The magnitudes of the grid projection's sums on screen (x) and in depth (y): what their
    // rounding is measured against.
    glm::dvec2 projection_magnitude() const {
        const glm::ivec3 cells = volume_.cell_dims();
        const glm::dvec3 base = grid_(0, 0, 0);
        const glm::dvec3 steps[3] = {grid_(1, 0, 0) - base, grid_(0, 1, 0) - base, grid_(0, 0, 1) - base};
        glm::dvec2 magnitude(std::abs(base.x) + std::abs(base.y), std::abs(base.z));
        for (int a = 0; a < 3; ++a) {
            magnitude.x += (std::abs(steps[a].x) + std::abs(steps[a].y)) * (cells[a] + 1);
            magnitude.y += std::abs(steps[a].z) * (cells[a] + 1);
        }
        return magnitude;
    }

    // quick_coverage's bounds, for either listing, where the template's grid decides coverage.
    void make_quick_coverage() {
        if (!listed_ || !options_.quick_coverage || !options_.cull_polygons || !coverage_.usable()) return;
        const glm::ivec3 cells = volume_.cell_dims();
        if (cells.x <= 0 || cells.y <= 0 || cells.z <= 0) return;
        QuickCoverage q;
        const glm::dvec3 base = grid_(0, 0, 0);
        const glm::dvec3 steps[3] = {grid_(1, 0, 0) - base, grid_(0, 1, 0) - base, grid_(0, 0, 1) - base};
        for (int a = 0; a < 3; ++a) {
            q.depth_lo += std::min(0.0, steps[a].z);
            q.depth_hi += std::max(0.0, steps[a].z);
        }
        const glm::dvec2 magnitude = projection_magnitude();
        const glm::dvec2 t0 = template_.corners[0];
        for (const glm::dvec2 &t : template_.corners) q.box_lo = glm::min(q.box_lo, t - t0), q.box_hi = glm::max(q.box_hi, t - t0);
        // A corner is base + ((si + sj) + sk), corner 0 plus the template's offset to within a few
        // roundings of those sums' magnitude; 1e-9 of it is far more.
        q.screen_slack = 1e-9 * magnitude.x + 1e-12;
        q.box_lo -= q.screen_slack;
        q.box_hi += q.screen_slack;
        q.depth_slack = 1e-9 * magnitude.y + 1e-12;
        q.usable = std::isfinite(magnitude.x) && std::isfinite(magnitude.y);
        quick_ = q;
    }

    // A band's cells by centre listing (make_centre_map), slabs in kr only.
    void list_by_centres(int y0, int y1, const IndexRange &kr, BandContext &ctx, Progress &progress) const {
        const auto &ok = order_.axis[2], &oj = order_.axis[1], &oi = order_.axis[0];
        const glm::ivec3 cells = volume_.cell_dims();
        const CentreMap &m = centre_map_;
        const bool i_up = oi.front() <= oi.back(), j_up = oj.front() <= oj.back();
        const int step = i_up ? 1 : -1;
        const double ni = cells.x, nj = cells.y;
        // The marks of a slab: a bit per cell, and per row of cells the first and last marked
        // (cleared as they are visited).
        const std::size_t words = (std::size_t(cells.x) + 63) / 64;
        thread_local std::vector<std::uint64_t> marks;
        thread_local std::vector<int> row_first, row_last;
        marks.assign(words * std::size_t(cells.y), 0);
        row_first.assign(std::size_t(cells.y), cells.x);
        row_last.assign(std::size_t(cells.y), -1);
        // The line's extent over a slab, from its point at w = k.
        const double u_lo = std::min(0.0, m.du), u_hi = std::max(0.0, m.du);
        const double v_lo = std::min(0.0, m.dv), v_hi = std::max(0.0, m.dv);
        std::array<glm::dvec3, kCellCorners> s;
        for (int k : ok) {
            progress.advance(1);
            if (k < kr.begin || k >= kr.end) continue;
            if (cancellation_requested()) return;  // render() throws Cancelled
            int j_first = cells.y, j_last = -1;
            for (int y = y0; y < y1; ++y) {
                const double ur = m.u0 + y * m.uy + k * m.du, vr = m.v0 + y * m.vy + k * m.dv;
                // The row's centres whose line may meet the slab's cells (a superset).
                const IndexRange xu = affine_candidates(ur, m.ux, u_lo, u_hi, -m.eu, ni + m.eu, view_.width);
                const IndexRange xv = affine_candidates(vr, m.vx, v_lo, v_hi, -m.ev, nj + m.ev, view_.width);
                const int xe = std::min(xu.end, xv.end);
                for (int x = std::max(xu.begin, xv.begin); x < xe; ++x) {
                    const double ua = ur + x * m.ux, va = vr + x * m.vx;
                    const double jl = std::min(va, va + m.dv) - m.ev, jh = std::max(va, va + m.dv) + m.ev;
                    if (!(jh >= 0.0 && jl < nj)) continue;
                    // Cells j meeting [jl, jh] (floors of non-negative values by truncation).
                    const int j0 = int(std::max(jl, 0.0)), j1 = int(std::min(jh, nj - 1.0));
                    for (int j = j0; j <= j1; ++j) {
                        // u over the part of the line with v in [j - ev, j + 1 + ev].
                        double lo = ua + u_lo, hi = ua + u_hi;
                        if (j0 != j1 && m.inverse_dv != 0.0) {
                            const double t0 = std::clamp((j - m.ev - va) * m.inverse_dv, 0.0, 1.0);
                            const double t1 = std::clamp((j + 1 + m.ev - va) * m.inverse_dv, 0.0, 1.0);
                            const double p = ua + t0 * m.du, q = ua + t1 * m.du;
                            lo = std::min(p, q), hi = std::max(p, q);
                        }
                        const double il = lo - m.eu, ih = hi + m.eu;
                        if (!(ih >= 0.0 && il < ni)) continue;
                        const int i0 = int(std::max(il, 0.0)), i1 = int(std::min(ih, ni - 1.0));
                        std::uint64_t *row = marks.data() + std::size_t(j) * words;
                        for (int i = i0; i <= i1; ++i) row[i >> 6] |= std::uint64_t(1) << (i & 63);
                        row_first[std::size_t(j)] = std::min(row_first[std::size_t(j)], i0);
                        row_last[std::size_t(j)] = std::max(row_last[std::size_t(j)], i1);
                        j_first = std::min(j_first, j);
                        j_last = std::max(j_last, j);
                    }
                }
            }
            for (int jn = 0; jn <= j_last - j_first; ++jn) {
                const int j = j_up ? j_first + jn : j_last - jn;
                if (row_last[std::size_t(j)] < 0) continue;
                const int w0 = row_first[std::size_t(j)] >> 6, w1 = row_last[std::size_t(j)] >> 6;
                row_first[std::size_t(j)] = cells.x;
                row_last[std::size_t(j)] = -1;
                std::uint64_t *row = marks.data() + std::size_t(j) * words;
                RowCorners corners(grid_, j, k, i_up);
                int previous = -2;  // the cell whose corners s holds (-2: none)
                for (int wn = 0; wn <= w1 - w0; ++wn) {
                    const int w = i_up ? w0 + wn : w1 - wn;
                    std::uint64_t bits = row[w];
                    row[w] = 0;
                    while (bits != 0) {
                        const int b = i_up ? std::countr_zero(bits) : 63 - std::countl_zero(bits);
                        bits &= ~(std::uint64_t(1) << b);
                        const int i = w * 64 + b;
                        if (transparent_cell(i, j, k)) continue;
                        ++ctx.stats.cells_visited;
                        const glm::ivec3 c(i, j, k);
                        CellCoverage &coverage = ctx.cell_coverage;
                        if (quick_.usable &&
                            quick_coverage(grid_.orthographic_point(corners.si[i], corners.sj[0], corners.sk[0]), y0, y1,
                                           coverage)) {
                            ++ctx.stats.listing.corner0;
                            if (coverage.any == 0) continue;
                            load_corners(c, ctx.corners.values);
                            render_cell(c, s, ctx, &coverage);  // (s is not read where the coverage is known)
                            continue;
                        }
                        // The corners of the face shared with the previous cell of the row are
                        // reused when that cell was the one before in the row's order, as cell
                        // listing reuses them.
                        const CornerBox box = corners.project(i, previous == i - step, s);
                        previous = i;
                        visit_listed_cell(c, s, box, y0, y1, Counting::none, ctx);
                    }
                }
            }
        }
    }

    void render_band(int band, int rows, Image &image, BandStats &stats, Progress &progress) const {
        const int W = view_.width;
        const PixelRect clip{0, band * rows, W, std::min(view_.height, (band + 1) * rows)};
        std::vector<PixelState<Acc>> pixels(size_t(W) * (clip.y1 - clip.y0));
        // Each pixel's ray, made once per band instead of once per fragment (the same bits).
        thread_local std::vector<Ray> rays;
        if constexpr (!std::is_same_v<Integrator, PolygonShading>) {
            rays.resize(pixels.size());
            for (int y = clip.y0; y < clip.y1; ++y)
                for (int x = 0; x < W; ++x) rays[size_t(y - clip.y0) * W + x] = view_.pixel_ray(x, y);
        }
        BandContext ctx{clip, rays, pixels, stats, {}, {}, {}};
        if (listed_) {
            render_band_orthographic(band, rows, ctx, progress);
        } else {
            auto render_bins = [&](const auto &slabs) {
                const glm::ivec3 cells = volume_.cell_dims();
                // Progress in batches of cells: one atomic add per batch, not per cell.
                constexpr std::int64_t kProgressBatch = 64;
                std::int64_t pending = 0;
                std::array<glm::dvec3, kCellCorners> s;
                for (size_t kk = 0; kk < slabs.size(); ++kk) {
                    if (slabs[kk].empty()) continue;
                    const int k = order_.axis[2][kk];
                    for (const auto in_slab : slabs[kk][band]) {
                        if (cancellation_requested()) return;  // render() throws Cancelled
                        if (++pending == kProgressBatch) {
                            progress.advance(pending);
                            pending = 0;
                        }
                        const glm::ivec3 c(int(in_slab % std::uint64_t(cells.x)), int(in_slab / std::uint64_t(cells.x)), k);
                        load_corners(c, ctx.corners.values);
                        project_corners(c, s);
                        render_cell(c, s, ctx);
                    }
                }
                progress.advance(pending);
            };
            if (bins_.wide_index) render_bins(bins_.wide);
            else render_bins(bins_.narrow);
        }
        if (cancellation_requested()) return;

        for (int y = clip.y0; y < clip.y1; ++y)
            for (int x = 0; x < W; ++x)
                image.at(x, y) = glm::vec4(pixels[size_t(y - clip.y0) * W + x].accumulated);
    }

    // Procedure composite sub-volume for one cell (its corner values in ctx.corners, its projected
    // corners in s): decompose it into projected polygons and scan convert them. `known`:
    // cell_coverage's answer when the caller has it (orthographic views).
    void render_cell(const glm::ivec3 &c, const std::array<glm::dvec3, kCellCorners> &s, BandContext &ctx,
                     const CellCoverage *known = nullptr) const {
        const PixelRect &clip = ctx.clip;
        CellCorners &corners = ctx.corners;
        CellProjection &projection = ctx.projection;
        // What drawing needs of the cell beyond its polygons, made once it may draw: a cell smaller
        // than a pixel often covers no centre.
        DrawnCell cell;
        cell.c = c;
        cell.corners = &corners;
        bool set = false;
        auto set_up = [&] {
            if (set) return;
            set = true;
            if (classifier_.interpolation() == Interpolation::color) classifier_.classify_corners(corners);
            cell.box = planes_.box(c);
            if (classifier_.interpolation() == Interpolation::data) {
                float lo = corners.values[0], hi = corners.values[0];
                for (int n = 1; n < 8; ++n) {
                    lo = std::min(lo, corners.values[n]);
                    hi = std::max(hi, corners.values[n]);
                }
                // The pieces over the corner range: one piece holds (tf_piece), or the
                // pre-integration table searches its segments' ends among those between.
                corners.pieces = classifier_.transfer_function().float_pieces(lo, hi);
                if (corners.pieces.first == corners.pieces.last) cell.tf_piece = corners.pieces.first;
            }
        };

        if constexpr (!std::is_same_v<Integrator, PolygonShading>) {
            if (known) {
                // The pixels of each polygon, in the polygons' order and each one's rows from top
                // to bottom, as its spans give them (a cut orthographic cell is drawn as any other).
                if (known->any == 0) return;
                set_up();
                // The polygons that draw, in their order (no anchor to make for one that draws nothing).
                for (std::uint32_t drawn = known->drawn; drawn != 0; drawn &= drawn - 1) {
                    const std::size_t n = std::size_t(std::countr_zero(drawn));
                    PointAnchor anchor;
                    // Row by row (up to 64 centres, a row of `columns` bits each), each row's bits
                    // in increasing x.
                    const int columns = known->columns;
                    const std::uint64_t row_bits = ~std::uint64_t(0) >> (64 - columns);
                    std::uint64_t bits = known->covered[n];
                    for (int y = known->y0; bits != 0; ++y, bits = columns < 64 ? bits >> columns : 0)
                        for (std::uint64_t row = bits & row_bits; row != 0; row &= row - 1)
                            polygon_fragment(template_.polygons[n], known->x0 + std::countr_zero(row), y, cell, ctx,
                                             anchor);
                }
                return;
            }
        }

        // The corners' box, once for the tests below (near: a corner at or behind the eye plane).
        const CornerBox bounds = corner_box(s);
        std::array<glm::dvec2, kCellCorners> cs;
        for (int n = 0; n < kCellCorners; ++n) cs[n] = {s[n].x, s[n].y};
        if (bounds.near) {
            // Polygon projection cannot draw a cell cut by the eye plane (its vertex colours
            // would need clipping): coherent projection leaves it out. Volume scan conversion
            // scan converts an orthographic cut cell as any other, clipping each fragment at
            // t = 0 (so it keeps the fill rule); under perspective its projection is unbounded
            // and each ray is clipped against the cell instead.
            if constexpr (std::is_same_v<Integrator, PolygonShading>) return;
            if (!grid_.orthographic()) {
                if constexpr (!std::is_same_v<Integrator, PolygonShading>) {
                    set_up();
                    render_near_cell(cell, ctx);
                }
                return;
            }
        }
        // No pixel centre inside the corners' bounding box: nothing to scan convert.
        if (!covers_a_column(bounds)) return;
        // Only the polygons that may cover a pixel centre of the band are scan converted: a cell
        // smaller than a pixel has one or two such polygons of its up to seven, or none.
        const CellProjection *covering = &projection;
        if (grid_.orthographic()) {
            const glm::dvec2 offset = cs[0] - template_.corners[0];
            std::uint32_t mask = known ? known->near : 0;
            CellProjection *target = &projection;
            const bool masked = known || (options_.cull_polygons && centre_mask(bounds, s[0], clip, mask));
            if (masked) {
                if (mask == 0) return;
                if constexpr (!std::is_same_v<Integrator, PolygonShading>) {
                    // The mask's template polygons, in their order, translated vertex by vertex
                    // as they are scan converted (the same positions as the translated template).
                    set_up();
                    auto vertex = [&](int id) {
                        return id < kCellCorners ? cs[id] : template_.crossings[id - kCellCorners] + offset;
                    };
                    for (std::uint32_t bits = mask; bits != 0; bits &= bits - 1)
                        scan_polygon(template_.polygons[std::countr_zero(bits)], vertex, cell, ctx);
                    return;
                }
                // The template's polygons of the mask, in their order (made once per band and mask).
                CellProjection &entry = ctx.by_mask[mask];
                if (entry.polygons.empty()) {
                    entry.faces = template_.faces;
                    entry.front_face_count = template_.front_face_count;
                    for (size_t n = 0; n < template_.polygons.size(); ++n)
                        if (mask >> n & 1) entry.polygons.push_back(template_.polygons[n]);
                }
                target = &entry;
            } else if (projection.polygons.empty()) {
                projection.polygons = template_.polygons;  // same ids, same faces
            }
            target->corners = cs;
            target->crossings.resize(template_.crossings.size());
            for (size_t n = 0; n < template_.crossings.size(); ++n)
                target->crossings[n] = template_.crossings[n] + offset;
            covering = target;
            if (!masked && options_.cull_polygons && culling_pays(bounds, clip)) {
                if (!select_covering_polygons(projection, clip, ctx.covering)) return;
                if (ctx.covering.polygons.size() < projection.polygons.size()) covering = &ctx.covering;
            }
        } else {
            set_up();
            projection = decompose_cell(cs, classify_faces(view_, cell.box));
            if (options_.cull_polygons && culling_pays(bounds, clip)) {
                if (!select_covering_polygons(projection, clip, ctx.covering)) return;
                if (ctx.covering.polygons.size() < projection.polygons.size()) covering = &ctx.covering;
            }
        }

        set_up();
        if constexpr (std::is_same_v<Integrator, PolygonShading>) {
            polygon_scan_conversion(c, cell.box, corners, *covering, clip, ctx.pixels, ctx.stats);
        } else {
            volume_scan_conversion(cell, *covering, ctx);
        }
    }

    // Orthographic: the template polygons that may cover a pixel centre of clip in the cell whose
    // projected corners have the box `box` and corner 0 at `corner0`, one lookup per centre in the
    // box; false (mask undecided) when the box holds more than 16 centres or the template has too
    // many polygons to tell apart.
    bool centre_mask(const CornerBox &box, const glm::dvec3 &corner0, const PixelRect &clip, std::uint32_t &mask) const {
        if (!coverage_.usable()) return false;
        const glm::dvec2 offset = glm::dvec2(corner0.x, corner0.y) - template_.corners[0];
        const glm::dvec2 lo(box.xmin, box.ymin), hi(box.xmax, box.ymax);
        const double pc = view_.pixel_center, m = kSnapMargin;
        const double x0 = std::max(std::ceil(lo.x - pc - m), double(clip.x0));
        const double x1 = std::min(std::ceil(hi.x - pc + m), double(clip.x1));
        const double y0 = std::max(std::ceil(lo.y - pc - m), double(clip.y0));
        const double y1 = std::min(std::ceil(hi.y - pc + m), double(clip.y1));
        if (!(x0 < x1 && y0 < y1)) {
            mask = 0;
            return x0 >= x1 || y0 >= y1;  // NaN: undecided
        }
        if ((x1 - x0) * (y1 - y0) > 16.0) return false;
        mask = 0;
        for (double y = y0; y < y1; ++y)
            for (double x = x0; x < x1; ++x) mask |= coverage_.at(glm::dvec2(x + pc, y + pc) - offset);
        return true;
    }

    // Orthographic: the pixels of clip each polygon of the cell covers, the same as its spans, over
    // the candidate centres of its box; false (undecided) where the box holds more than
    // kCellCoverageCentres of them, the template has too many polygons to tell apart or a side is
    // NaN. A centre in a grid box that one polygon holds alone is that polygon's (it covers it, no
    // other may); elsewhere each polygon that may cover it is tested there by the scan converter.
    // Up to 64 centres for volume scan conversion: for a cell a few pixels across (the imide's,
    // about 20) one lookup per centre and a test of the few centres near an edge cost less than
    // scan converting each of its polygons. Polygon shading reads only the polygons near (no
    // polygon is said to hold a centre, so each would be tested): up to 16, and no tests.
    static constexpr int kCellCoverageCentres = std::is_same_v<Integrator, PolygonShading> ? 16 : 64;
    bool cell_coverage(const CentreRange &range, const std::array<glm::dvec3, kCellCorners> &s, const PixelRect &clip,
                       CellCoverage &out) const {
        if (!coverage_.usable()) return false;
        const glm::dvec2 offset = glm::dvec2(s[0].x, s[0].y) - template_.corners[0];
        const double pc = view_.pixel_center;
        const double x0 = std::max(range.x0, double(clip.x0)), x1 = std::min(range.x1, double(clip.x1));
        const double y0 = std::max(range.y0, double(clip.y0)), y1 = std::min(range.y1, double(clip.y1));
        out.near = out.any = 0;
        out.drawn = 0;
        if (!(x0 < x1 && y0 < y1)) return x0 >= x1 || y0 >= y1;  // NaN: undecided
        if ((x1 - x0) * (y1 - y0) > double(kCellCoverageCentres)) return false;
        out.x0 = int(x0);
        out.y0 = int(y0);
        out.columns = int(x1 - x0);
        out.covered.fill(0);
        int at = 0;
        for (double y = y0; y < y1; ++y)
            for (double x = x0; x < x1; ++x, ++at) {
                const TemplateCoverage::Centre e = coverage_.centre(glm::dvec2(x + pc, y + pc) - offset);
                out.near |= e.near;
                if constexpr (std::is_same_v<Integrator, PolygonShading>) continue;
                if (e.inside >= 0) {
                    out.covered[std::size_t(e.inside)] |= std::uint64_t(1) << at;
                    continue;
                }
                for (std::uint32_t bits = e.near; bits != 0; bits &= bits - 1) {
                    const int n = std::countr_zero(bits);
                    if (covers_centre(template_.polygons[std::size_t(n)], s, offset, int(x), int(y)))
                        out.covered[std::size_t(n)] |= std::uint64_t(1) << at;
                }
            }
        for (std::size_t n = 0; n < out.covered.size(); ++n) {
            out.any |= out.covered[n];
            if (out.covered[n] != 0) out.drawn |= std::uint32_t(1) << n;
        }
        return true;
    }

    // Whether the scan converter covers pixel (x, y) by template polygon `poly` translated to the
    // cell whose projected corners are s: its spans clipped to that one pixel.
    bool covers_centre(const ProjectedPolygon &poly, const std::array<glm::dvec3, kCellCorners> &s,
                       const glm::dvec2 &offset, int x, int y) const {
        auto vertex = [&](int id) {
            return id < kCellCorners ? glm::dvec2(s[id].x, s[id].y) : template_.crossings[id - kCellCorners] + offset;
        };
        const PixelRect pixel{x, y, x + 1, y + 1};
        const std::size_t n = poly.vertices.size();
        if (n <= ScanConverter::kMaxDirectVertices) {
            glm::dvec2 points[ScanConverter::kMaxDirectVertices];
            for (std::size_t k = 0; k < n; ++k) points[k] = vertex(poly.vertices[k]);
            bool covered = false;
            if (scan_.covers_centre(points, n, x, y, covered)) return covered;
        }
        thread_local std::vector<glm::dvec2> polygon;
        thread_local std::vector<Span> spans;
        polygon.clear();
        for (int id : poly.vertices) polygon.push_back(vertex(id));
        spans.clear();
        scan_.spans(polygon, pixel, spans);
        return !spans.empty();
    }

    // Whether testing a cell's polygons for a pixel centre (select_covering_polygons) pays before
    // scan converting them: not where the box of its corners (`bounds`) holds more than kCullingCentres
    // candidate centres in clip, as then almost every polygon covers one and scan converting
    // one that covers none costs about what its test does (the imide at 256 x 256, cells of
    // about 20 pixels: 8 % fewer instructions without the tests). Either way the same bits: a
    // polygon that covers no centre gives no fragment.
    static constexpr double kCullingCentres = 16.0;
    bool culling_pays(const CornerBox &bounds, const PixelRect &clip) const {
        const CentreRange r = centre_range(bounds);
        const double x0 = std::max(r.x0, double(clip.x0)), x1 = std::min(r.x1, double(clip.x1));
        const double y0 = std::max(r.y0, double(clip.y0)), y1 = std::min(r.y1, double(clip.y1));
        return !(x0 < x1 && y0 < y1) || (x1 - x0) * (y1 - y0) <= kCullingCentres;  // NaN: test
    }

    // Copies into `out` the polygons of `projection` that may cover a pixel centre inside clip, in
    // their order, with the vertices they use; false when there are none. When every polygon
    // qualifies `out` holds only the count (projection itself is used).
    bool select_covering_polygons(const CellProjection &projection, const PixelRect &clip, CellProjection &out) const {
        thread_local std::vector<int> chosen;
        chosen.clear();
        // A centre within kSnapMargin of the closed polygon (the snapped polygon, each vertex moved
        // by at most 1/512 pixel per coordinate, lies inside the polygon grown by that square),
        // tested centre by centre when its box holds at most four; the scan converter takes the
        // doubles given, so no margin for float positions.
        const PixelCentreCulling culling({clip.x0, clip.y0, clip.x1, clip.y1}, view_.pixel_center, {0.0, 4.0});
        for (int n = 0; n < int(projection.polygons.size()); ++n) {
            const ProjectedPolygon &poly = projection.polygons[n];
            glm::dvec2 points[8];
            const int count = int(poly.vertices.size());
            if (count > 8) {
                chosen.push_back(n);
                continue;
            }
            for (int k = 0; k < count; ++k) points[k] = projection.vertex(poly.vertices[k]);
            if (culling.polygon_may_cover(points, std::size_t(count))) chosen.push_back(n);
        }
        if (chosen.empty()) return false;
        if (chosen.size() == projection.polygons.size()) {
            out.polygons.resize(chosen.size());
            return true;
        }
        out.corners = projection.corners;
        out.faces = projection.faces;
        out.front_face_count = projection.front_face_count;
        out.crossings = projection.crossings;
        out.polygons.resize(chosen.size());
        for (size_t n = 0; n < chosen.size(); ++n) out.polygons[n] = projection.polygons[chosen[n]];
        return true;
    }

    // Procedure composite sub-volume: scan convert each projected polygon and integrate between the
    // front and back points at every covered pixel.
    void volume_scan_conversion(const DrawnCell &cell, const CellProjection &projection, BandContext &ctx) const {
        auto vertex = [&](int id) { return projection.vertex(id); };
        for (const ProjectedPolygon &poly : projection.polygons) scan_polygon(poly, vertex, cell, ctx);
    }

    // stepped_points_: a projected polygon's first fragment's front and back points (exact), from
    // which its other fragments' step.
    struct PointAnchor {
        FrontBack points;
        int x = 0, y = 0;
        bool set = false;
    };

    // The fragment of projected polygon `poly` at covered pixel (x, y): its front and back points,
    // integrated and composited. `anchor`: the polygon's, shared by the calls for its pixels.
    // Out of line (forced): inlined into render_cell's loop over the polygons that draw, it made
    // the MRI head's table path 19 % slower for 6 % fewer instructions (docs/speed.md).
    [[gnu::noinline]] void polygon_fragment(const ProjectedPolygon &poly, int x, int y, const DrawnCell &cell,
                                            BandContext &ctx, PointAnchor &anchor) const {
        const CellBox &box = cell.box;
        BandStats &stats = ctx.stats;
        const size_t at = size_t(y - ctx.clip.y0) * view_.width + x;
        PixelState<Acc> &px = ctx.pixels[at];
        if (px.terminated) return;
        const Ray &ray = ctx.rays[at];
        FrontBack fb;
        if (stepped_points_) {
            if (!anchor.set) {
                anchor.points = front_back(ray, poly.front_face, poly.back_face, box);
                anchor.x = x, anchor.y = y, anchor.set = true;
            }
            const PointStep &front = point_steps_[std::size_t(poly.front_face)];
            const PointStep &back = point_steps_[std::size_t(poly.back_face)];
            const FrontBack &a = anchor.points;
            const double kx = double(x - anchor.x), ky = double(y - anchor.y);
            fb.t_front = a.t_front + kx * front.dt_dx + ky * front.dt_dy;
            fb.t_back = a.t_back + kx * back.dt_dx + ky * back.dt_dy;
            fb.local_front = glm::clamp(a.local_front + kx * front.dlocal_dx + ky * front.dlocal_dy, 0.0, 1.0);
            fb.local_back = glm::clamp(a.local_back + kx * back.dlocal_dx + ky * back.dlocal_dy, 0.0, 1.0);
        } else {
            fb = front_back(ray, poly.front_face, poly.back_face, box);
        }
        if (!(fb.t_front >= 0.0)) {
            // An orthographic cell cut by the eye plane: only t >= 0 counts.
            if (!(fb.t_back > 0.0)) return;
            fb.t_front = 0.0;
            fb.local_front = local_point(ray, 0.0, box);
        }
        if constexpr (std::is_same_v<Integrator, CellFaceSampling>) {
            if (!compositor_.observer) {
                // No observer: composite_fragment's step without a Fragment or a Step, the same
                // segment and the same sums, so the same bits.
                ++stats.fragments;
                const double length = fb.t_back - fb.t_front;
                if (!(length > 0.0)) return;
                const glm::dvec4 color = integrator_.segment_color(*cell.corners, fb, length, cell.tf_piece);
                if ((++stats.steps & 4095) == 0 && cancellation_requested()) return;
                compositor_.composite_unobserved(px, color);
                return;
            }
        }
        composite_fragment(x, y, ray, fb, cell, px, stats);
    }

    // One projected polygon of volume_scan_conversion, its vertex positions given by vertex(id).
    template <typename VertexPosition>
    void scan_polygon(const ProjectedPolygon &poly, VertexPosition &&vertex, const DrawnCell &cell,
                      BandContext &ctx) const {
        const PixelRect &clip = ctx.clip;
        PointAnchor anchor;
        auto fragment = [&](int x, int y) { polygon_fragment(poly, x, y, cell, ctx, anchor); };
        // A polygon with few candidate centres (a cell about a pixel across or smaller): its
        // centres tested directly, the same pixels in the same order as its spans.
        const std::size_t n = poly.vertices.size();
        if (n <= ScanConverter::kMaxDirectVertices) {
            glm::dvec2 points[ScanConverter::kMaxDirectVertices];
            for (std::size_t k = 0; k < n; ++k) points[k] = vertex(poly.vertices[k]);
            CentreCoverage covered;
            if (scan_.covered_centres(points, n, clip, covered)) {
                for (std::uint32_t bits = covered.bits; bits != 0; bits &= bits - 1) {
                    const CentreOffset at = centre_offset(std::countr_zero(bits), covered.columns);
                    fragment(covered.x0 + at.column, covered.y0 + at.row);
                }
                return;
            }
        }
        thread_local std::vector<Span> spans;
        thread_local std::vector<glm::dvec2> polygon;
        polygon.clear();
        for (int id : poly.vertices) polygon.push_back(vertex(id));
        spans.clear();
        scan_.spans(polygon, clip, spans);
        for (const Span &s : spans)
            for (int x = s.x_begin; x < s.x_end; ++x) fragment(x, s.y);
    }

    // Polygon scan conversion (coherent projection, docs/rendering-model.md (9)): the vertex colours of each projected
    // polygon, Gouraud-interpolated in screen space over the triangles of the polygonalization
    // policy (or over the whole polygon, scanline by scanline, for `quad`).
    void polygon_scan_conversion(const glm::ivec3 &c, const CellBox &box, const CellCorners &corners,
                                 const CellProjection &projection, const PixelRect &clip,
                                 std::vector<PixelState<Acc>> &pixels, BandStats &stats) const {
        const PolygonShading &shading = integrator_;
        std::vector<ShadedPolygon> shaded =
            shade_cell(projection, view_, box, corners, classifier_, shading.rule);
        for (const ShadedPolygon &sp : shaded) {
            auto shade_pixel = [&](int x, int y, const GouraudValue &g) {
                PixelState<Acc> &px = pixels[size_t(y - clip.y0) * view_.width + x];
                if (px.terminated) return;
                ++stats.fragments;
                if (!px.has_entry) {
                    std::optional<Interval> iv = intersect_box(view_.pixel_ray(x, y), box_);
                    px.t_entry = iv ? std::min(iv->t_entry, g.t_front) : g.t_front;
                    px.has_entry = true;
                }
                if (need_cells_) {
                    Ray ray = view_.pixel_ray(x, y);
                    if (px.cells_entered == 0) {
                        px.last_cell = traversal_.cell_at(ray, px.t_entry);
                        px.cells_entered = 1;
                    }
                    px.cells_entered += traversal_.cells_between(ray, px.last_cell, c);
                    px.last_cell = c;
                }
                ++stats.steps;
                compositor_.composite(px, x, y, c, segment_step(g.t_front, g.t_back, glm::clamp(g.rgba, 0.0, 1.0)));
            };
            if (shading.policy == Polygonalization::quad) {
                gouraud_polygon(sp, clip, shade_pixel);
                continue;
            }
            for (const std::array<int, 3> &tri : triangulate(sp, shading.policy))
                gouraud_triangle(sp.vertices[tri[0]], sp.vertices[tri[1]], sp.vertices[tri[2]], clip, shade_pixel);
        }
    }

    template <typename Shade>
    void gouraud_triangle(const ShadedVertex &a, const ShadedVertex &b, const ShadedVertex &c,
                          const PixelRect &clip, Shade &&shade) const {
        // Coverage by the fill rule (snapped under top_left); the colours interpolated from the
        // unsnapped positions, as llvmpipe's plane equations do.
        glm::dvec2 p0 = a.screen, p1 = b.screen, p2 = c.screen;
        const Barycentric plane(p0, p1, p2);
        thread_local std::vector<Span> spans;
        thread_local std::vector<glm::dvec2> triangle(3);
        triangle[0] = p0;
        triangle[1] = p1;
        triangle[2] = p2;
        spans.clear();
        scan_.spans(triangle, clip, spans);
        const double pc = view_.pixel_center;
        for (const Span &s : spans)
            for (int x = s.x_begin; x < s.x_end; ++x) {
                const glm::dvec3 w = plane.weights(glm::dvec2(x + pc, s.y + pc));
                const double w0 = w[0], w1 = w[1], w2 = w[2];
                GouraudValue g;
                g.rgba = w0 * a.rgba + w1 * b.rgba + w2 * c.rgba;
                g.t_front = w0 * a.t_front + w1 * b.t_front + w2 * c.t_front;
                g.t_back = w0 * a.t_back + w1 * b.t_back + w2 * c.t_back;
                shade(x, s.y, g);
            }
    }

    // Scanline Gouraud over a whole convex polygon: attributes interpolated along the two edges a
    // row crosses, then along the span (the result depends on the polygon's orientation on screen,
    // the classic artefact of quad shading).
    template <typename Shade>
    void gouraud_polygon(const ShadedPolygon &sp, const PixelRect &clip, Shade &&shade) const {
        const size_t n = sp.vertices.size();
        // Coverage by the fill rule; the edge crossings and colours from the unsnapped positions.
        thread_local std::vector<glm::dvec2> p;
        thread_local std::vector<Span> spans;
        p.resize(n);
        for (size_t k = 0; k < n; ++k) p[k] = sp.vertices[k].screen;
        spans.clear();
        scan_.spans(p, clip, spans);
        const double pc = view_.pixel_center;
        for (const Span &s : spans) {
            double yc = s.y + pc;
            // the edge crossings of this row, with their interpolated attributes
            RowCrossing crossing[2];
            if (polygon_row_crossings(p, yc, crossing) < 2) continue;
            GouraudValue side[2];
            double xs[2];
            for (int f = 0; f < 2; ++f) {
                const double w = crossing[f].weight;
                const ShadedVertex &a = sp.vertices[crossing[f].edge], &b = sp.vertices[(crossing[f].edge + 1) % n];
                xs[f] = crossing[f].x;
                side[f].rgba = a.rgba + w * (b.rgba - a.rgba);
                side[f].t_front = a.t_front + w * (b.t_front - a.t_front);
                side[f].t_back = a.t_back + w * (b.t_back - a.t_back);
            }
            if (xs[1] < xs[0]) {
                std::swap(xs[0], xs[1]);
                std::swap(side[0], side[1]);
            }
            double width = xs[1] - xs[0];
            for (int x = s.x_begin; x < s.x_end; ++x) {
                double w = width > 0.0 ? std::clamp((x + pc - xs[0]) / width, 0.0, 1.0) : 0.0;
                GouraudValue g;
                g.rgba = side[0].rgba + w * (side[1].rgba - side[0].rgba);
                g.t_front = side[0].t_front + w * (side[1].t_front - side[0].t_front);
                g.t_back = side[0].t_back + w * (side[1].t_back - side[0].t_back);
                shade(x, s.y, g);
            }
        }
    }

    // A cell reaching behind the eye plane (perspective): its projection is unbounded, so each
    // pixel's ray is clipped against the cell's box directly.
    void render_near_cell(const DrawnCell &cell, BandContext &ctx) const {
        const CellBox &box = cell.box;
        const PixelRect &clip = ctx.clip;
        const std::vector<Ray> &rays = ctx.rays;
        std::vector<PixelState<Acc>> &pixels = ctx.pixels;
        Box b{box.lower(), box.upper()};
        for (int y = clip.y0; y < clip.y1; ++y)
            for (int x = clip.x0; x < clip.x1; ++x) {
                const size_t at = size_t(y - clip.y0) * view_.width + x;
                PixelState<Acc> &px = pixels[at];
                if (px.terminated) continue;
                const Ray &ray = rays[at];
                // A ray on a face plane belongs to one of the two cells sharing it, as the fill
                // rule gives it to one of two projected polygons sharing an edge.
                if (!owns_ray_on_face_planes(view_, ray, box)) continue;
                std::optional<Interval> iv = intersect_box(ray, b);
                if (!iv) continue;
                FrontBack fb;
                fb.t_front = iv->t_entry;
                fb.t_back = iv->t_exit;
                fb.local_front = local_point(ray, fb.t_front, box);
                fb.local_back = local_point(ray, fb.t_back, box);
                composite_fragment(x, y, ray, fb, cell, px, ctx.stats);
            }
    }

    void composite_fragment(int x, int y, const Ray &ray, const FrontBack &fb, const DrawnCell &cell,
                            PixelState<Acc> &px, BandStats &stats) const {
        const glm::ivec3 &c = cell.c;
        ++stats.fragments;
        if (!px.has_entry) {
            std::optional<Interval> iv = intersect_box(ray, box_);
            px.t_entry = iv ? std::min(iv->t_entry, fb.t_front) : fb.t_front;
            px.t_exit = iv ? std::max(iv->t_exit, fb.t_back) : fb.t_back;
            px.has_entry = true;
        }
        Fragment f(ray, fb);
        f.x = x;
        f.y = y;
        f.t_entry = px.t_entry;
        f.t_exit = px.t_exit;
        f.cell = c;
        f.box = &cell.box;
        f.corners = cell.corners;
        f.tf_piece = cell.tf_piece;
        if (need_cells_) {
            if (px.cells_entered == 0) {
                px.last_cell = traversal_.cell_at(ray, px.t_entry);
                px.cells_entered = 1;
            }
            px.cells_entered += traversal_.cells_between(ray, px.last_cell, c);
            px.last_cell = c;
        }
        if constexpr (std::is_same_v<Integrator, RegularSampling> || std::is_same_v<Integrator, ObjectSliceSampling>) {
            if (!compositor_.observer) {
                // No observer: each sample's colour straight to the compositor, without a Step (the
                // same colour, the same sums, so the same bits), its opacity corrected by `alpha`:
                // one loop for the table and one for the formula, so that neither tests per sample
                // which it is.
                auto composite_samples = [&](auto &&alpha) {
                    integrator_.for_each_sample(f, [&](double, double, double, const Sample<float> &s, float length) {
                        if ((++stats.steps & 4095) == 0 && cancellation_requested()) return false;
                        return compositor_.composite_unobserved(px, sample_color(s, alpha(s.opacity, length)));
                    });
                };
                if constexpr (std::is_same_v<Integrator, RegularSampling>) {
                    if (const OpacityCorrectionTable *table = integrator_.table()) {
                        composite_samples([table](float o, float length) { return table->alpha(o, length); });
                        return;
                    }
                }
                const float unit = integrator_.unit();
                composite_samples([unit](float o, float length) { return segment_alpha(o, length, unit); });
                return;
            }
        }
        integrator_.integrate(f, [&](const Step &step) {
            // A fragment may hold millions of samples (a tiny step): poll the flag every 4096.
            if ((++stats.steps & 4095) == 0 && cancellation_requested()) return false;
            return compositor_.composite(px, x, y, c, step);
        });
    }

    const RenderSpec &spec_;
    const Volume &volume_;
    const View &view_;
    const Integrator &integrator_;
    const Classifier &classifier_;
    ProjectOptions options_;
    GridProjection grid_;
    GridPlanes planes_;  // cell_box's planes, evaluated once per grid line
    CellTraversal traversal_;
    ScanConverter scan_;
    Box box_;
    Compositor compositor_;
    bool need_cells_ = false;
    bool listed_ = false;  // orthographic: bands list their cells (no bins)
    CentreMap centre_map_;  // usable: the bands list their cells by pixel centres
    QuickCoverage quick_;   // usable: a listed cell's coverage from its corner 0 where it can
    // make_point_steps: the change per pixel along a span of t and the local point on each face.
    struct PointStep {
        double dt_dx = 0.0, dt_dy = 0.0;
        glm::dvec3 dlocal_dx{0.0}, dlocal_dy{0.0};
    };
    std::array<PointStep, kCellFaces> point_steps_{};
    bool stepped_points_ = false;
    CellProjection template_;
    TemplateCoverage coverage_;  // orthographic: which template polygons may cover a centre where
    VisibilityOrder order_;
    BrickGrid bricks_{volume_};
    std::vector<std::uint64_t> transparent_bits_;  // classify_cells: a bit per cell of undecided bricks
    std::size_t words_per_plane_ = 0;
    // Perspective: per slab of the outer axis (in visibility order), per band, the cells' indices
    // within the slab; 64-bit where a slab holds more than 2^32 cells.
    struct Bins {
        bool wide_index = false;
        std::vector<std::vector<std::vector<std::uint32_t>>> narrow;
        std::vector<std::vector<std::vector<std::uint64_t>>> wide;
    } bins_;
    std::int64_t cells_visited_ = 0, cells_skipped_ = 0;
};

template <typename Acc, typename Integrator>
Frame run(const RenderSpec &spec, const Volume &volume, const Integrator &integrator, const Classifier &classifier,
          const ProjectOptions &options) {
    VolumeScanConversion<Acc, Integrator> renderer(spec, volume, integrator, classifier, options);
    return renderer.render();
}

template <typename Integrator>
Frame run_with_accumulator(const RenderSpec &spec, const Volume &volume, const Integrator &integrator,
                           const Classifier &classifier, const ProjectOptions &options) {
    if (spec.algorithm.accumulator == Accumulator::float64)
        return run<double>(spec, volume, integrator, classifier, options);
    return run<float>(spec, volume, integrator, classifier, options);
}

}  // namespace

Frame project_polygon_scan_conversion(const RenderSpec &spec, const Volume &volume, const ProjectOptions &options) {
    const AlgorithmSpec &alg = spec.algorithm;
    Classifier classifier(spec.transfer_function, alg.interpolation, alg.color_interpolation);
    PolygonShading shading{alg.cell_face_rule, alg.polygonalization};
    auto body = [&]() -> Frame {
        Frame frame = run_with_accumulator(spec, volume, shading, classifier, options);
        if (spec.metrics.vertex_records) frame.vertex_records = coherent_projection_vertex_records(spec, volume);
        return frame;
    };
    if (options.threads > 0) {
        tbb::task_arena arena(options.threads);
        return arena.execute(body);
    }
    return body();
}

Frame project_volume_scan_conversion(const RenderSpec &spec, const Volume &volume, const ProjectOptions &options) {
    const AlgorithmSpec &alg = spec.algorithm;
    Classifier classifier(spec.transfer_function, alg.interpolation, alg.color_interpolation);
    auto body = [&]() -> Frame {
        if (alg.preset == Preset::reference) {
            Box b = volume.box(DataModel::cell);
            ReferenceIntegration integrator(classifier, alg.tolerance, glm::length(b.upper - b.lower));
            return run_with_accumulator(spec, volume, integrator, classifier, options);
        }
        switch (alg.sampling) {
            case Sampling::regular:
            case Sampling::slices: {
                RegularSampling integrator(classifier, spec.view, alg);
                return run_with_accumulator(spec, volume, integrator, classifier, options);
            }
            case Sampling::cell_face: {
                std::optional<PreintegrationTable> table;
                if (alg.cell_face_rule == CellFaceRule::preintegrated_table) {
                    // Over the volume's scalars and the control points' (beyond them the transfer
                    // function is constant): every segment's ends lie inside.
                    const TransferFunction &tf = spec.transfer_function;
                    double lo = 0.0, hi = 0.0;
                    if (!volume.values.empty()) {
                        auto [a, b] = std::minmax_element(volume.values.begin(), volume.values.end());
                        lo = *a;
                        hi = *b;
                    }
                    if (!tf.points().empty()) {
                        lo = std::min(lo, tf.points().front().scalar);
                        hi = std::max(hi, tf.points().back().scalar);
                    }
                    table.emplace(tf, lo, hi, alg.preintegration_table_size);
                }
                CellFaceSampling integrator(classifier, alg, table ? &*table : nullptr);
                return run_with_accumulator(spec, volume, integrator, classifier, options);
            }
            case Sampling::object_slices: {
                int axis = ObjectSliceSampling::principal_axis(spec.view.direction(), volume.spacing);
                ObjectSliceSampling integrator(classifier, axis, volume.spacing);
                return run_with_accumulator(spec, volume, integrator, classifier, options);
            }
            case Sampling::splat:
                break;
        }
        // The capability table (core/backend_capabilities.h) refuses such a spec before it gets here.
        throw std::logic_error(fmt::format("volume scan conversion does not take sampling {}", to_string(alg.sampling)));
    };
    if (options.threads > 0) {
        tbb::task_arena arena(options.threads);
        return arena.execute(body);
    }
    return body();
}

}  // namespace dvr
