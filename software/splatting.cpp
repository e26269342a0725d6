#include "software/splatting.h"

#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <utility>

#include "core/cancellation.h"
#include "core/classification.h"
#include "core/error.h"
#include "core/progress.h"
#include "software/compositor.h"
#include "software/integrators.h"
#include "software/scan_converter.h"
#include "software/splat_kernel.h"

namespace dvr {

namespace {

// Depths closer than this fraction of the smallest spacing are ties (docs/splatting.md).
constexpr double kTieTolerance = 1e-9;

glm::ivec3 voxel_of(const Volume &volume, std::uint32_t linear) {
    const std::uint64_t nx = std::uint64_t(volume.dims.x), ny = std::uint64_t(volume.dims.y);
    return {int(linear % nx), int((linear / nx) % ny), int(linear / (nx * ny))};
}

// A voxel with its sort key: the depth of its centre along d (voxel order) or its sheet's rank
// front to back (sheet order). Sorting by (key, linear) orders ties by k, then j, then i, because
// the linear index is (k ny + j) nx + i.
struct KeyedVoxel {
    double key;
    std::uint32_t linear;
    bool operator<(const KeyedVoxel &o) const { return key < o.key || (key == o.key && linear < o.linear); }
};

// Sorts by (key, linear); with chain_ties, every run of keys whose sorted neighbours are at most
// `tolerance` apart becomes one tie group, ordered by linear index alone.
void sort_voxels(std::vector<KeyedVoxel> &voxels, bool chain_ties, double tolerance) {
    tbb::parallel_sort(voxels.begin(), voxels.end());
    if (!chain_ties) return;
    auto by_index = [](const KeyedVoxel &a, const KeyedVoxel &b) { return a.linear < b.linear; };
    size_t group = 0;
    for (size_t n = 1; n <= voxels.size(); ++n) {
        if (n < voxels.size() && voxels[n].key - voxels[n - 1].key <= tolerance) continue;
        if (n - group > 1 && !std::is_sorted(voxels.begin() + group, voxels.begin() + n, by_index))
            std::sort(voxels.begin() + group, voxels.begin() + n, by_index);
        group = n;
    }
}

int sheet_axis(const View &view, const Volume &volume) {
    return ObjectSliceSampling::principal_axis(view.direction(), volume.spacing);
}

// The sheet (grid plane of the principal axis) of a voxel, counted front to back along d.
double sheet_rank(const View &view, const Volume &volume, int axis, const glm::ivec3 &voxel) {
    int index = voxel[axis];
    return view.direction()[axis] >= 0.0 ? double(index) : double(volume.dims[axis] - 1 - index);
}

// Where a voxel's kernel lands on the screen, and what one ray sees of it. The kernel of the voxel
// centred at c is the ellipsoid {c + S u : |u| <= R}, S = diag(spacing).
class SplatGeometry {
  public:
    SplatGeometry(const View &view, const Volume &volume, double radius)
        : view_(view),
          spacing_(volume.spacing),
          inv_spacing_(1.0 / volume.spacing),
          radius_(radius),
          radius2_(radius * radius) {
        orthographic_ = view.projection == Projection::orthographic;
        const glm::dvec3 sd = spacing_ * view.direction(), sr = spacing_ * view.right(),
                         su = spacing_ * view.upward();
        // The support of the ellipsoid in a unit direction n is R |S n|.
        extent_d_ = radius * glm::length(sd);
        const double scale = double(view.height) / view.view_height();  // pixels per world unit
        if (orthographic_) {
            half_x_ = radius * glm::length(sr) * scale;
            half_y_ = radius * glm::length(su) * scale;
        } else {
            focal_ = view.target_distance() * scale;
            // Screen x = W/2 + focal dot(v, r) / dot(v, d): x >= -1 is (r + (W/2 + 1) / focal d) . v >= 0.
            const double ax = (0.5 * view.width + 1.0) / focal_, ay = (0.5 * view.height + 1.0) / focal_;
            const glm::dvec3 d = view.direction(), r = view.right(), u = view.upward();
            frustum_ = {r + ax * d, ax * d - r, u + ay * d, ay * d - u};
            sd2_ = glm::dot(sd, sd);
            sr2_ = glm::dot(sr, sr);
            su2_ = glm::dot(su, su);
            srd_ = glm::dot(sr, sd);
            sud_ = glm::dot(su, sd);
        }
    }

    double depth(const glm::dvec3 &c) const { return glm::dot(c - view_.eye, view_.direction()); }

    // The screen bounding box of the projected kernel; `whole` when the kernel reaches behind the
    // eye plane (perspective: its projection is unbounded). False when it lies wholly behind.
    struct ScreenBox {
        double x0 = 0.0, y0 = 0.0, x1 = 0.0, y1 = 0.0;
        bool whole = false;
    };
    bool screen_box(const glm::dvec3 &c, ScreenBox &box) const {
        const double b = depth(c);
        if (!(b + extent_d_ > 0.0)) return false;
        if (orthographic_) {
            ScreenPoint s = view_.project(c);
            box = {s.x - half_x_, s.y - half_y_, s.x + half_x_, s.y + half_y_, false};
            return true;
        }
        if (!(b - extent_d_ > 0.0)) {
            // Its projection is unbounded; it covers the whole image unless it lies outside the
            // view's frustum (one pixel wider on every side), the convex cone of inward planes
            // n . v >= 0 through the eye: outside one when n . v_c + R |S n| < 0.
            const glm::dvec3 v = c - view_.eye;
            for (const glm::dvec3 &n : frustum_)
                if (glm::dot(n, v) + radius_ * glm::length(spacing_ * n) < 0.0) return false;
            box.whole = true;
            return true;
        }
        // Screen x is W/2 + f dot(v, r) / dot(v, d) (v = p - eye): its extremes over the ellipsoid
        // lie on the planes through the eye with normal n = r - alpha d tangent to it, where
        // (n.v_c)^2 = R^2 |S n|^2, a quadratic in alpha; likewise y with u.
        const glm::dvec3 v = c - view_.eye;
        auto range = [&](double a, double s2, double sd) {
            double qa = b * b - radius2_ * sd2_;
            double qb = a * b - radius2_ * sd;
            double qc = a * a - radius2_ * s2;
            double root = std::sqrt(std::max(0.0, qb * qb - qa * qc));
            return std::pair<double, double>((qb - root) / qa, (qb + root) / qa);
        };
        auto [xl, xh] = range(glm::dot(v, view_.right()), sr2_, srd_);
        auto [yl, yh] = range(glm::dot(v, view_.upward()), su2_, sud_);
        box.x0 = 0.5 * view_.width + xl * focal_;
        box.x1 = 0.5 * view_.width + xh * focal_;
        box.y0 = 0.5 * view_.height - yh * focal_;
        box.y1 = 0.5 * view_.height - yl * focal_;
        box.whole = false;
        return true;
    }

    // Rows [begin, end) the box may cover (begin >= end: none, also when it misses the image).
    void rows(const ScreenBox &box, int &begin, int &end) const {
        if (box.whole) {
            begin = 0;
            end = view_.height;
            return;
        }
        if (box.x1 < -1.0 || box.x0 > view_.width + 1.0) {
            begin = end = 0;
            return;
        }
        begin = int(std::max(0.0, std::floor(box.y0 - 1.0)));
        end = int(std::min(double(view_.height), std::ceil(box.y1 + 1.0)));
    }

    // The box as the quad the scan converter fills, clamped to one pixel around the image (which
    // covers the same pixels, and keeps coordinates in the snapped range).
    std::vector<glm::dvec2> quad(const ScreenBox &box) const {
        const double W = view_.width, H = view_.height;
        double x0 = box.whole ? 0.0 : std::max(box.x0, -1.0), x1 = box.whole ? W : std::min(box.x1, W + 1.0);
        double y0 = box.whole ? 0.0 : std::max(box.y0, -1.0), y1 = box.whole ? H : std::min(box.y1, H + 1.0);
        return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
    }

    // What a ray sees of the kernel: in voxel units u(t) = u0 + t w, u0 = S^-1 (o - c), w = S^-1 d;
    // rho = distance of the line from the centre, t = the point nearest the centre in voxel units
    // (the kernel's maximum along the ray; the nearest point in world units when the spacing is
    // equal), [t_front, t_back] = the chord, cut at t = 0 (`clipped`, l0 = where the cut lies,
    // in voxel length from the nearest point). False when the ray misses the open ball or meets it
    // only behind t = 0.
    struct Crossing {
        double rho = 0.0, t = 0.0, t_front = 0.0, t_back = 0.0;
        double speed = 1.0;  // |w|: voxel length per world length along the ray
        double l0 = 0.0;
        bool clipped = false;
    };
    bool cross(const Ray &ray, const glm::dvec3 &c, Crossing &x) const {
        const glm::dvec3 u0 = (ray.origin - c) * inv_spacing_;
        const glm::dvec3 w = ray.direction * inv_spacing_;
        const double w2 = glm::dot(w, w);
        const glm::dvec3 perpendicular = glm::cross(u0, w);
        const double rho2 = glm::dot(perpendicular, perpendicular) / w2;
        if (!(rho2 < radius2_)) return false;
        const double speed = std::sqrt(w2);
        const double tc = -glm::dot(u0, w) / w2;
        const double a = std::sqrt(radius2_ - rho2);
        const double half = a / speed;
        x.t_back = tc + half;
        if (!(x.t_back > 0.0)) return false;
        x.rho = std::sqrt(rho2);
        x.speed = speed;
        x.clipped = tc - half < 0.0;
        x.t_front = x.clipped ? 0.0 : tc - half;
        x.l0 = x.clipped ? -tc * speed : -a;
        x.t = std::max(tc, x.t_front);
        return true;
    }

  private:
    const View &view_;
    glm::dvec3 spacing_, inv_spacing_;
    double radius_, radius2_;
    std::array<glm::dvec3, 4> frustum_{};  // perspective: inward normals of the frustum's sides
    bool orthographic_ = true;
    double extent_d_ = 0.0;
    double half_x_ = 0.0, half_y_ = 0.0;  // orthographic
    double focal_ = 0.0;                  // perspective: pixels per unit of dot(v, r) / dot(v, d)
    double sd2_ = 0.0, sr2_ = 0.0, su2_ = 0.0, srd_ = 0.0, sud_ = 0.0;
};

std::vector<KeyedVoxel> keyed_voxels(const View &view, const Volume &volume, SplatOrder order,
                                     const std::vector<std::uint32_t> &voxels) {
    std::vector<KeyedVoxel> keyed(voxels.size());
    const int axis = sheet_axis(view, volume);
    for (size_t n = 0; n < voxels.size(); ++n) {
        glm::ivec3 v = voxel_of(volume, voxels[n]);
        double key = order == SplatOrder::sheet
                         ? sheet_rank(view, volume, axis, v)
                         : glm::dot(volume.grid_point(v.x, v.y, v.z) - view.eye, view.direction());
        keyed[n] = {key, voxels[n]};
    }
    return keyed;
}

double tie_tolerance(const Volume &volume) {
    return kTieTolerance * std::min({volume.spacing.x, volume.spacing.y, volume.spacing.z});
}

struct BandStats {
    std::int64_t fragments = 0;
    std::int64_t steps = 0;
};

// Westover's sheet buffer at one pixel: the splats of the current sheet, added.
struct SheetPixel {
    double optical_depth = 0.0;       // sum of tau F over the finite-extinction splats
    glm::dvec3 emission{0.0};         // sum of rgb tau F
    double opaque_weight = 0.0;       // sum of F over opacity-1 splats (tau infinite)
    glm::dvec3 opaque_emission{0.0};  // sum of rgb F over them
    int splats = 0;
    double dominant = -1.0;  // largest tau F so far (infinite for opaque)
    glm::ivec3 dominant_voxel{0};
    double t = 0.0, t_front = 0.0, t_back = 0.0;  // the dominant splat's crossing
};

template <typename Acc>
class Splatting {
  public:
    Splatting(const RenderSpec &spec, const Volume &volume, const ProjectOptions &options)
        : volume_(volume),
          view_(spec.view),
          tf_(spec.transfer_function),
          options_(options),
          kernel_(spec.algorithm.kernel_radius, spec.algorithm.kernel_sigma),
          geometry_(spec.view, volume, spec.algorithm.kernel_radius),
          scan_(spec.algorithm.fill_rule, spec.view.pixel_center),
          box_(volume.box(DataModel::voxel)) {
        const AlgorithmSpec &alg = spec.algorithm;
        if (alg.footprint == Footprint::table) table_.emplace(kernel_, alg.footprint_table_size);
        compositor_.observer = options.observer;
        compositor_.early_termination = alg.early_termination;
        sheets_ = alg.splat_order == SplatOrder::sheet;
        axis_ = sheet_axis(view_, volume);
        unit_ = tf_.opacity_unit_length();
    }

    Frame render() {
        auto start = std::chrono::steady_clock::now();
        const int W = view_.width, H = view_.height;
        const int rows = std::max(1, options_.band_rows);
        const int bands = (H + rows - 1) / rows;

        Progress progress("render splatting");
        {
            Progress::Phase phase(progress, "sorting and binning splats");
            collect_and_sort();
            throw_if_cancelled();
            bin_splats(bands, rows);
            throw_if_cancelled();
        }

        // Progress counts (splat, band) pairs: the units the bands work through.
        std::int64_t units = 0;
        for (const auto &bin : bins_) units += std::int64_t(bin.size());
        progress.set_total(units);
        Progress::Phase phase(progress, "splatting");
        Frame frame;
        frame.image = Image(W, H);
        std::vector<BandStats> stats(bands);
        tbb::parallel_for(
            tbb::blocked_range<int>(0, bands, 1),
            [&](const tbb::blocked_range<int> &r) {
                for (int b = r.begin(); b < r.end(); ++b) render_band(b, rows, frame.image, stats[b], progress);
            },
            tbb::simple_partitioner());
        throw_if_cancelled();  // a cancelled band stopped part way: the image is not whole

        for (const BandStats &s : stats) {
            frame.stats.fragments += s.fragments;
            frame.stats.steps += s.steps;
        }
        frame.stats.cells_visited = std::int64_t(order_.size());
        frame.stats.cells_skipped = cells_skipped_;
        frame.stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        return frame;
    }

  private:
    // The voxels to splat (opacity > 0, footprint on the screen and in front of the eye plane), in
    // the splat order. Gathered per k slice in parallel, concatenated in k order, then sorted.
    void collect_and_sort() {
        const int nk = volume_.dims.z;
        std::vector<std::vector<KeyedVoxel>> slices(nk);
        std::atomic<std::int64_t> skipped{0};
        tbb::parallel_for(tbb::blocked_range<int>(0, nk), [&](const tbb::blocked_range<int> &r) {
            std::int64_t local = 0;
            for (int k = r.begin(); k < r.end(); ++k) {
                if (cancellation_requested()) break;
                for (int j = 0; j < volume_.dims.y; ++j)
                    for (int i = 0; i < volume_.dims.x; ++i) {
                        std::uint32_t linear = std::uint32_t(volume_.index(i, j, k));
                        const double f = volume_.values[linear];
                        if (tf_.transparent_over(f, f)) {  // opacity 0 at f
                            ++local;
                            continue;
                        }
                        glm::dvec3 c = volume_.grid_point(i, j, k);
                        SplatGeometry::ScreenBox box;
                        if (!geometry_.screen_box(c, box)) continue;
                        int rb, re;
                        geometry_.rows(box, rb, re);
                        if (rb >= re) continue;
                        double key =
                            sheets_ ? sheet_rank(view_, volume_, axis_, {i, j, k}) : geometry_.depth(c);
                        slices[k].push_back({key, linear});
                    }
            }
            skipped += local;
        });
        cells_skipped_ = skipped;
        if (cancellation_requested()) return;
        std::vector<KeyedVoxel> all;
        size_t total = 0;
        for (auto &s : slices) total += s.size();
        all.reserve(total);
        for (auto &s : slices) all.insert(all.end(), s.begin(), s.end());
        sort_voxels(all, !sheets_, tie_tolerance(volume_));
        order_.resize(all.size());
        for (size_t n = 0; n < all.size(); ++n) order_[n] = all[n].linear;
    }

    // Each band's splats, in the global order: chunks of the order binned in parallel, then
    // concatenated in chunk order.
    void bin_splats(int bands, int rows) {
        const size_t chunk = 1 << 14;
        const size_t chunks = (order_.size() + chunk - 1) / chunk;
        std::vector<std::vector<std::vector<std::uint32_t>>> chunk_bins(chunks);
        tbb::parallel_for(tbb::blocked_range<size_t>(0, chunks), [&](const tbb::blocked_range<size_t> &r) {
            for (size_t ch = r.begin(); ch < r.end(); ++ch) {
                auto &bins = chunk_bins[ch];
                bins.resize(bands);
                if (cancellation_requested()) continue;
                for (size_t n = ch * chunk; n < std::min(order_.size(), (ch + 1) * chunk); ++n) {
                    glm::ivec3 v = voxel_of(volume_, order_[n]);
                    SplatGeometry::ScreenBox box;
                    geometry_.screen_box(volume_.grid_point(v.x, v.y, v.z), box);
                    int rb, re;
                    geometry_.rows(box, rb, re);
                    for (int b = rb / rows; b <= (re - 1) / rows; ++b) bins[b].push_back(order_[n]);
                }
            }
        });
        bins_.assign(bands, {});
        for (int b = 0; b < bands; ++b) {
            size_t total = 0;
            for (auto &cb : chunk_bins) total += cb[b].size();
            bins_[b].reserve(total);
            for (auto &cb : chunk_bins) bins_[b].insert(bins_[b].end(), cb[b].begin(), cb[b].end());
        }
    }

    // The world-length footprint of the kernel along a ray.
    double footprint(const SplatGeometry::Crossing &x) const {
        double f;
        if (x.clipped) {
            f = kernel_.chord_integral(x.rho, x.l0, kernel_.radius());
        } else {
            f = table_ ? (*table_)(x.rho) : kernel_.footprint(x.rho);
        }
        return f / x.speed;
    }

    void enter(PixelState<Acc> &px, const Ray &ray, double t) const {
        if (px.has_entry) return;
        std::optional<Interval> iv = intersect_box(ray, box_);
        px.t_entry = iv ? std::min(iv->t_entry, t) : t;
        px.has_entry = true;
    }

    void render_band(int band, int rows, Image &image, BandStats &stats, Progress &progress) const {
        const int W = view_.width;
        const PixelRect clip{0, band * rows, W, std::min(view_.height, (band + 1) * rows)};
        const size_t count = size_t(W) * size_t(clip.y1 - clip.y0);
        std::vector<PixelState<Acc>> pixels(count);
        std::vector<Ray> rays(count);
        for (int y = clip.y0; y < clip.y1; ++y)
            for (int x = 0; x < W; ++x) rays[size_t(y - clip.y0) * W + x] = view_.pixel_ray(x, y);
        std::vector<SheetPixel> sheet(sheets_ ? count : 0);
        std::vector<std::uint32_t> touched;
        int current_sheet = -1;
        std::vector<Span> spans;
        // Progress in batches of splats: one atomic add per batch, not per splat.
        constexpr std::int64_t kProgressBatch = 256;
        std::int64_t pending = 0;

        for (std::uint32_t linear : bins_[band]) {
            if (cancellation_requested()) return;  // render() throws Cancelled
            if (++pending == kProgressBatch) {
                progress.advance(pending);
                pending = 0;
            }
            const glm::ivec3 v = voxel_of(volume_, linear);
            const glm::dvec3 c = volume_.grid_point(v.x, v.y, v.z);
            const glm::dvec4 classified = tf_.evaluate(double(volume_.values[linear]));
            const glm::dvec3 rgb(classified);
            const double opacity = classified.a;
            SplatGeometry::ScreenBox box;
            geometry_.screen_box(c, box);
            if (sheets_ && v[axis_] != current_sheet) {
                flush_sheet(clip, touched, sheet, pixels, rays, stats);
                current_sheet = v[axis_];
            }
            spans.clear();
            scan_.spans(geometry_.quad(box), clip, spans);
            for (const Span &s : spans)
                for (int x = s.x_begin; x < s.x_end; ++x) {
                    const size_t p = size_t(s.y - clip.y0) * W + x;
                    PixelState<Acc> &px = pixels[p];
                    if (px.terminated) continue;
                    ++stats.fragments;
                    SplatGeometry::Crossing crossing;
                    if (!geometry_.cross(rays[p], c, crossing)) continue;
                    const double f = footprint(crossing);
                    if (sheets_) {
                        accumulate(sheet[p], p, touched, v, rgb, opacity, f, crossing);
                        continue;
                    }
                    const double alpha = segment_alpha(opacity, f, unit_);
                    Step step;
                    step.t = crossing.t;
                    step.t_front = crossing.t_front;
                    step.t_back = crossing.t_back;
                    step.sample = glm::vec4(glm::vec3(rgb), float(alpha));
                    step.color = glm::dvec4(rgb * alpha, alpha);
                    enter(px, rays[p], step.t);
                    ++px.cells_entered;
                    ++stats.steps;
                    compositor_.composite(px, x, s.y, v, step);
                }
        }
        if (sheets_) flush_sheet(clip, touched, sheet, pixels, rays, stats);
        progress.advance(pending);

        for (int y = clip.y0; y < clip.y1; ++y)
            for (int x = 0; x < W; ++x)
                image.at(x, y) = glm::vec4(pixels[size_t(y - clip.y0) * W + x].accumulated);
    }

    void accumulate(SheetPixel &sp, size_t p, std::vector<std::uint32_t> &touched, const glm::ivec3 &v,
                    const glm::dvec3 &rgb, double opacity, double f, const SplatGeometry::Crossing &x) const {
        if (sp.splats == 0) touched.push_back(std::uint32_t(p));
        ++sp.splats;
        double weight;
        if (opacity >= 1.0) {
            sp.opaque_weight += f;
            sp.opaque_emission += rgb * f;
            weight = f > 0.0 ? std::numeric_limits<double>::infinity() : 0.0;
        } else {
            weight = extinction(opacity, unit_) * f;
            sp.optical_depth += weight;
            sp.emission += rgb * weight;
        }
        if (weight > sp.dominant) {
            sp.dominant = weight;
            sp.dominant_voxel = v;
            sp.t = x.t;
            sp.t_front = x.t_front;
            sp.t_back = x.t_back;
        }
    }

    // Composites the sheet buffer's touched pixels over the image, one step each, and clears them.
    // A sheet's position along a ray is where the ray crosses its grid plane.
    void flush_sheet(const PixelRect &clip, std::vector<std::uint32_t> &touched,
                     std::vector<SheetPixel> &sheet, std::vector<PixelState<Acc>> &pixels,
                     const std::vector<Ray> &rays, BandStats &stats) const {
        const int W = view_.width;
        const double s = volume_.spacing[axis_];
        for (std::uint32_t p : touched) {
            SheetPixel &sp = sheet[p];
            PixelState<Acc> &px = pixels[p];
            const Ray &ray = rays[p];
            glm::dvec3 rgb(0.0);
            double alpha;
            if (sp.opaque_weight > 0.0) {
                alpha = 1.0;
                rgb = sp.opaque_emission / sp.opaque_weight;
            } else {
                alpha = -std::expm1(-sp.optical_depth);
                if (sp.optical_depth > 0.0) rgb = sp.emission / sp.optical_depth;
            }
            Step step;
            const double dir = ray.direction[axis_];
            if (dir != 0.0) {
                double plane = volume_.origin[axis_] + double(sp.dominant_voxel[axis_]) * s;
                step.t = (plane - ray.origin[axis_]) / dir;
                step.t_front = std::max(0.0, step.t - 0.5 * s / std::abs(dir));
                step.t_back = step.t + 0.5 * s / std::abs(dir);
                step.t = std::max(step.t, step.t_front);
            } else {
                step.t = sp.t;
                step.t_front = sp.t_front;
                step.t_back = sp.t_back;
            }
            step.sample = glm::vec4(glm::vec3(rgb), float(alpha));
            step.color = glm::dvec4(rgb * alpha, alpha);
            const int x = int(p % size_t(W)), y = clip.y0 + int(p / size_t(W));
            if (!px.terminated) {
                enter(px, ray, step.t);
                px.cells_entered += sp.splats;
                ++stats.steps;
                compositor_.composite(px, x, y, sp.dominant_voxel, step);
            }
            sp = SheetPixel{};
        }
        touched.clear();
    }

    const Volume &volume_;
    const View &view_;
    const TransferFunction &tf_;
    ProjectOptions options_;
    SplatKernel kernel_;
    std::optional<FootprintTable> table_;
    SplatGeometry geometry_;
    ScanConverter scan_;
    Box box_;
    Compositor compositor_;
    bool sheets_ = false;
    int axis_ = 2;
    double unit_ = 1.0;
    std::vector<std::uint32_t> order_;
    std::vector<std::vector<std::uint32_t>> bins_;
    std::int64_t cells_skipped_ = 0;
};

}  // namespace

std::vector<std::uint32_t> splat_order(const View &view, const Volume &volume, SplatOrder order,
                                       std::vector<std::uint32_t> voxels) {
    std::vector<KeyedVoxel> keyed = keyed_voxels(view, volume, order, voxels);
    sort_voxels(keyed, order == SplatOrder::voxel, tie_tolerance(volume));
    for (size_t n = 0; n < keyed.size(); ++n) voxels[n] = keyed[n].linear;
    return voxels;
}

Frame render_splatting(const RenderSpec &spec, const Volume &volume, const ProjectOptions &options) {
    if (volume.dims.x < 1 || volume.dims.y < 1 || volume.dims.z < 1)
        throw_input_error(volume.source, "splatting needs at least one voxel, got {}x{}x{}", volume.dims.x,
                          volume.dims.y, volume.dims.z);
    if (volume.point_count() > std::numeric_limits<std::uint32_t>::max())
        throw_input_error(volume.source, "splatting takes at most 2^32 - 1 voxels, got {}",
                          volume.point_count());
    auto body = [&]() -> Frame {
        if (spec.algorithm.accumulator == Accumulator::float64)
            return Splatting<double>(spec, volume, options).render();
        return Splatting<float>(spec, volume, options).render();
    };
    if (options.threads > 0) {
        tbb::task_arena arena(options.threads);
        return arena.execute(body);
    }
    return body();
}

}  // namespace dvr
