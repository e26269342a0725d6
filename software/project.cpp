#include "software/project.h"

#include <stdexcept>

#include "core/cancellation.h"
#include "core/brick_grid.h"
#include "core/cell_geometry.h"
#include "core/classification.h"
#include "core/error.h"
#include "core/progress.h"
#include "core/grid_projection.h"
#include "core/cell_shading.h"
#include "software/barycentric.h"
#include "software/cell_traversal.h"
#include "software/compositor.h"
#include "software/integrators.h"
#include "software/scan_converter.h"
#include "core/visibility_order.h"

#include <fmt/format.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <type_traits>
#include <vector>

namespace dvr {

namespace {

struct GouraudValue {
    glm::dvec4 rgba{0.0};
    double t_front = 0.0, t_back = 0.0;
};

struct BandStats {
    std::int64_t fragments = 0;
    std::int64_t steps = 0;
};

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
          options_(options), grid_(spec.view, volume), traversal_(volume),
          scan_(spec.algorithm.fill_rule, spec.view.pixel_center), box_(volume.box(DataModel::cell)) {
        compositor_.observer = options.observer;
        compositor_.early_termination = spec.algorithm.early_termination;
        need_cells_ = options.observer && options.observer->needs_cells_entered();
    }

    Frame render() {
        auto start = std::chrono::steady_clock::now();
        const int W = view_.width, H = view_.height;
        const int rows = std::max(1, options_.band_rows);
        const int bands = (H + rows - 1) / rows;

        Progress progress(fmt::format("render {}", to_string(spec_.algorithm.preset)));
        {
            Progress::Phase phase(progress, "ordering and binning cells");
            if (grid_.orthographic()) make_template();
            bin_cells(bands, rows);
        }
        throw_if_cancelled();

        // Progress counts (cell, band) pairs: the units the bands work through.
        std::int64_t units = 0;
        for (const auto &bin : bins_) units += std::int64_t(bin.size());
        progress.set_total(units);
        Progress::Phase phase(progress, "compositing");
        Frame frame;
        frame.image = Image(W, H);
        std::vector<BandStats> stats(bands);
        tbb::parallel_for(tbb::blocked_range<int>(0, bands, 1), [&](const tbb::blocked_range<int> &r) {
            for (int b = r.begin(); b < r.end(); ++b) render_band(b, rows, frame.image, stats[b], progress);
        }, tbb::simple_partitioner());
        throw_if_cancelled();  // a cancelled band stopped part way: the image is not whole

        for (const BandStats &s : stats) {
            frame.stats.fragments += s.fragments;
            frame.stats.steps += s.steps;
        }
        frame.stats.cells_visited = cells_visited_;
        frame.stats.cells_skipped = cells_skipped_;
        frame.stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        return frame;
    }

  private:
    // Orthographic views: every cell's decomposition is the first cell's, translated.
    void make_template() {
        std::array<glm::dvec2, kCellCorners> corners;
        for (int c = 0; c < kCellCorners; ++c) {
            glm::dvec3 s = grid_(c & 1, (c >> 1) & 1, (c >> 2) & 1);
            corners[c] = {s.x, s.y};
        }
        CellBox box = cell_box(volume_, glm::ivec3(0));
        template_ = decompose_cell(corners, classify_faces(view_, box));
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
        for (int n = 0; n < 8; ++n) v[n] = volume_.at(c.x + (n & 1), c.y + ((n >> 1) & 1), c.z + ((n >> 2) & 1));
    }

    // Rows [begin, end) a cell's projection may cover, or begin >= end if none. A cell wholly
    // behind the eye plane covers none; one reaching behind it under perspective ("near cell":
    // its projection is unbounded) covers the whole image. Orthographic projections of cut cells
    // stay bounded: they are binned as any cell and clipped at t = 0 per pixel.
    void cell_rows(const glm::ivec3 &c, int &begin, int &end, bool &near) const {
        double ymin = 1e300, ymax = -1e300;
        bool behind = true;
        near = false;
        for (int n = 0; n < kCellCorners; ++n) {
            glm::dvec3 s = grid_(c.x + (n & 1), c.y + ((n >> 1) & 1), c.z + ((n >> 2) & 1));
            if (!(s.z > 0.0)) near = true;
            else behind = false;
            ymin = std::min(ymin, s.y);
            ymax = std::max(ymax, s.y);
        }
        if (behind) {
            begin = end = 0;
            return;
        }
        if (near && !grid_.orthographic()) {
            begin = 0;
            end = view_.height;
            return;
        }
        // Rows whose centres may lie inside. The bounds come from the unsnapped corners, while
        // the top-left rule covers pixels by the snapped ones, each moved by at most 1/512 pixel
        // (half of a 1/256 step) per coordinate: a margin of 1/128 (four times that) keeps every
        // row the snapped polygon may cover, at the cost of at most one empty row per side.
        const double pc = view_.pixel_center, margin = 1.0 / 128.0;
        begin = int(std::clamp(std::ceil(ymin - pc - margin), 0.0, double(view_.height)));
        end = int(std::clamp(std::ceil(ymax - pc + margin), 0.0, double(view_.height)));
    }

    // Procedure project, step 1: the cells in visibility order, binned per band. The outer axis is
    // split into chunks binned in parallel, then concatenated in order.
    void bin_cells(int bands, int rows) {
        order_ = cell_visibility_order(view_, volume_);
        const auto &ok = order_.axis[2], &oj = order_.axis[1], &oi = order_.axis[0];
        const int nk = int(ok.size());
        std::vector<std::vector<std::vector<std::uint32_t>>> chunk_bins(nk);
        std::atomic<std::int64_t> visited{0}, skipped{0};
        // The transparency test once per brick of 8^3 cells; the cells of a brick it cannot skip
        // are tested one by one as before (the same cells skipped, the same bins).
        BrickGrid bricks(volume_);
        tbb::parallel_for(tbb::blocked_range<int>(0, bricks.slabs()), [&](const tbb::blocked_range<int> &r) {
            for (int bk = r.begin(); bk < r.end(); ++bk)
                bricks.compute_slab(bk, classifier_.transfer_function(), classifier_.interpolation());
        });
        tbb::parallel_for(tbb::blocked_range<int>(0, nk), [&](const tbb::blocked_range<int> &r) {
            std::int64_t v_local = 0, s_local = 0;
            for (int kk = r.begin(); kk < r.end(); ++kk) {
                if (cancellation_requested()) break;
                auto &bins = chunk_bins[kk];
                bins.resize(bands);
                for (int j : oj)
                    for (int i : oi) {
                        glm::ivec3 c(i, j, ok[kk]);
                        if (bricks.transparent_cell(i, j, c.z)) {
                            ++s_local;
                            continue;
                        }
                        float v[8];
                        load_corners(c, v);
                        if (transparent(v)) {
                            ++s_local;
                            continue;
                        }
                        int rb, re;
                        bool near;
                        cell_rows(c, rb, re, near);
                        if (rb >= re) continue;
                        ++v_local;
                        std::uint32_t linear = std::uint32_t(volume_.index(i, j, c.z));
                        for (int b = rb / rows; b <= (re - 1) / rows; ++b) bins[b].push_back(linear);
                    }
            }
            visited += v_local;
            skipped += s_local;
        });
        cells_visited_ = visited;
        cells_skipped_ = skipped;
        bins_.assign(bands, {});
        if (cancellation_requested()) return;
        for (int b = 0; b < bands; ++b) {
            size_t total = 0;
            for (auto &cb : chunk_bins) total += cb.empty() ? 0 : cb[b].size();
            bins_[b].reserve(total);
            for (auto &cb : chunk_bins)
                if (!cb.empty()) bins_[b].insert(bins_[b].end(), cb[b].begin(), cb[b].end());
        }
    }

    glm::ivec3 cell_of(std::uint32_t linear) const {
        int nx = volume_.dims.x, ny = volume_.dims.y;
        int i = int(linear % nx), j = int((linear / nx) % ny), k = int(linear / (std::uint64_t(nx) * ny));
        return {i, j, k};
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
        CellCorners corners;
        CellProjection projection;
        // Progress in batches of cells: one atomic add per batch, not per cell.
        constexpr std::int64_t kProgressBatch = 64;
        std::int64_t pending = 0;
        const bool data_interpolation = classifier_.interpolation() == Interpolation::data;

        for (std::uint32_t linear : bins_[band]) {
            if (cancellation_requested()) return;  // render() throws Cancelled
            if (++pending == kProgressBatch) {
                progress.advance(pending);
                pending = 0;
            }
            glm::ivec3 c = cell_of(linear);
            load_corners(c, corners.values);
            if (classifier_.interpolation() == Interpolation::color) classifier_.classify_corners(corners);
            CellBox box = cell_box(volume_, c);
            int tf_piece = TransferFunction::kNoPiece;
            if (data_interpolation) {
                float lo = corners.values[0], hi = corners.values[0];
                for (int n = 1; n < 8; ++n) {
                    lo = std::min(lo, corners.values[n]);
                    hi = std::max(hi, corners.values[n]);
                }
                tf_piece = classifier_.transfer_function().float_piece(lo, hi);
            }

            bool near = false;
            std::array<glm::dvec2, kCellCorners> cs;
            for (int n = 0; n < kCellCorners; ++n) {
                glm::dvec3 s = grid_(c.x + (n & 1), c.y + ((n >> 1) & 1), c.z + ((n >> 2) & 1));
                if (!(s.z > 0.0)) near = true;
                cs[n] = {s.x, s.y};
            }
            if (near) {
                // Polygon projection cannot draw a cell cut by the eye plane (its vertex colours
                // would need clipping): coherent projection leaves it out. Volume scan conversion
                // scan converts an orthographic cut cell as any other, clipping each fragment at
                // t = 0 (so it keeps the fill rule); under perspective its projection is unbounded
                // and each ray is clipped against the cell instead.
                if constexpr (std::is_same_v<Integrator, PolygonShading>) continue;
                if (!grid_.orthographic()) {
                    if constexpr (!std::is_same_v<Integrator, PolygonShading>)
                        render_near_cell(c, box, corners, tf_piece, clip, rays, pixels, stats);
                    continue;
                }
            }
            // No pixel centre inside the corners' bounding box: nothing to scan convert.
            {
                double xmin = cs[0].x, xmax = cs[0].x;
                for (const glm::dvec2 &p : cs) {
                    xmin = std::min(xmin, p.x);
                    xmax = std::max(xmax, p.x);
                }
                // The margin of cell_rows: snapping moves a corner by at most 1/512 pixel.
                const double pc = view_.pixel_center, margin = 1.0 / 128.0;
                if (std::ceil(xmin - pc - margin) >= std::ceil(xmax - pc + margin)) continue;
            }
            if (grid_.orthographic()) {
                projection.corners = cs;
                if (projection.polygons.empty()) projection.polygons = template_.polygons;  // same ids, same faces
                projection.crossings.resize(template_.crossings.size());
                glm::dvec2 offset = cs[0] - template_.corners[0];
                for (size_t n = 0; n < template_.crossings.size(); ++n)
                    projection.crossings[n] = template_.crossings[n] + offset;
            } else {
                projection = decompose_cell(cs, classify_faces(view_, box));
            }

            if constexpr (std::is_same_v<Integrator, PolygonShading>) {
                polygon_scan_conversion(c, box, corners, projection, clip, pixels, stats);
            } else {
                volume_scan_conversion(c, box, corners, tf_piece, projection, clip, rays, pixels, stats);
            }
        }
        progress.advance(pending);

        for (int y = clip.y0; y < clip.y1; ++y)
            for (int x = 0; x < W; ++x)
                image.at(x, y) = glm::vec4(pixels[size_t(y - clip.y0) * W + x].accumulated);
    }

    // Procedure composite sub-volume: scan convert each projected polygon and integrate between the
    // front and back points at every covered pixel.
    void volume_scan_conversion(const glm::ivec3 &c, const CellBox &box, const CellCorners &corners, int tf_piece,
                                const CellProjection &projection, const PixelRect &clip,
                                const std::vector<Ray> &rays, std::vector<PixelState<Acc>> &pixels,
                                BandStats &stats) const {
        const int W = view_.width;
        thread_local std::vector<Span> spans;
        thread_local std::vector<glm::dvec2> polygon;
        {
            for (const ProjectedPolygon &poly : projection.polygons) {
                polygon.clear();
                for (int id : poly.vertices) polygon.push_back(projection.vertex(id));
                spans.clear();
                scan_.spans(polygon, clip, spans);
                for (const Span &s : spans)
                    for (int x = s.x_begin; x < s.x_end; ++x) {
                        const size_t at = size_t(s.y - clip.y0) * W + x;
                        PixelState<Acc> &px = pixels[at];
                        if (px.terminated) continue;
                        const Ray &ray = rays[at];
                        FrontBack fb = front_back(ray, poly.front_face, poly.back_face, box);
                        if (!(fb.t_front >= 0.0)) {
                            // An orthographic cell cut by the eye plane: only t >= 0 counts.
                            if (!(fb.t_back > 0.0)) continue;
                            fb.t_front = 0.0;
                            fb.local_front = local_point(ray, 0.0, box);
                        }
                        composite_fragment(x, s.y, ray, fb, c, box, corners, tf_piece, px, stats);
                    }
            }
        }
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
    void render_near_cell(const glm::ivec3 &c, const CellBox &box, const CellCorners &corners, int tf_piece,
                          const PixelRect &clip, const std::vector<Ray> &rays,
                          std::vector<PixelState<Acc>> &pixels, BandStats &stats) const {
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
                composite_fragment(x, y, ray, fb, c, box, corners, tf_piece, px, stats);
            }
    }

    void composite_fragment(int x, int y, const Ray &ray, const FrontBack &fb, const glm::ivec3 &c,
                            const CellBox &box, const CellCorners &corners, int tf_piece, PixelState<Acc> &px,
                            BandStats &stats) const {
        ++stats.fragments;
        if (!px.has_entry) {
            std::optional<Interval> iv = intersect_box(ray, box_);
            px.t_entry = iv ? std::min(iv->t_entry, fb.t_front) : fb.t_front;
            px.has_entry = true;
        }
        Fragment f;
        f.x = x;
        f.y = y;
        f.ray = ray;
        f.t_entry = px.t_entry;
        f.front_back = fb;
        f.cell = c;
        f.box = &box;
        f.corners = &corners;
        f.tf_piece = tf_piece;
        if (need_cells_) {
            if (px.cells_entered == 0) {
                px.last_cell = traversal_.cell_at(ray, px.t_entry);
                px.cells_entered = 1;
            }
            px.cells_entered += traversal_.cells_between(ray, px.last_cell, c);
            px.last_cell = c;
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
    CellTraversal traversal_;
    ScanConverter scan_;
    Box box_;
    Compositor compositor_;
    bool need_cells_ = false;
    CellProjection template_;
    VisibilityOrder order_;
    std::vector<std::vector<std::uint32_t>> bins_;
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
                CellFaceSampling integrator(classifier, alg);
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
