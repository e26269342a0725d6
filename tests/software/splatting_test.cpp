// Splatting in the base algorithm (docs/splatting.md) against oracles written here: the analytic slab of a
// constant volume (Beer-Lambert, within the kernel's ripple), a direct per-pixel splat sum that
// visits every voxel with its own footprint geometry, order and compositing (voxel order and
// Westover's sheets), the splat order's tie rules, the events, and determinism.
#include "software/splatting.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <numbers>
#include <numeric>
#include <optional>
#include <tuple>

#include "software/render_software.h"
#include "software/splat_kernel.h"
#include "test_scenes.h"

namespace dvr {
namespace {

RenderSpec splat_spec(const Volume &volume, glm::dvec3 eye, Projection projection, int size = 32) {
    RenderSpec s = test::base_spec(volume, Preset::splatting, projection, eye, size);
    s.algorithm = preset_defaults(Preset::splatting);
    s.volume.data_model = DataModel::voxel;  // the preset's (render_software checks it)
    s.algorithm.footprint = Footprint::exact;
    s.view.finalize();
    return s;
}

TransferFunction constant_tf(double opacity, glm::dvec3 rgb = {0.8, 0.6, 0.4}) {
    return TransferFunction({{0.0, rgb, opacity}, {1.0, rgb, opacity}}, 1.0);
}

// The direct splat sum for one pixel: every voxel, its footprint from the ray's distance to the
// centre in voxel units (|u0|^2 - (u0 . w^)^2, not the renderer's cross product), the chord cut at
// t = 0, composited in double in its own order.
struct DirectSplatting {
    const Volume &v;
    const RenderSpec &s;
    SplatKernel kernel{s.algorithm.kernel_radius, s.algorithm.kernel_sigma};
    std::optional<FootprintTable> table;

    DirectSplatting(const Volume &volume, const RenderSpec &spec) : v(volume), s(spec) {
        if (s.algorithm.footprint == Footprint::table)
            table.emplace(kernel, s.algorithm.footprint_table_size);
    }

    double footprint(const Ray &ray, const glm::dvec3 &c) const {
        glm::dvec3 u0 = (ray.origin - c) / v.spacing, w = ray.direction / v.spacing;
        double speed = glm::length(w);
        double along = glm::dot(u0, w / speed);  // l of the ray's t = 0, l = 0 nearest the centre
        double rho = std::sqrt(std::max(0.0, glm::dot(u0, u0) - along * along));
        double R = kernel.radius();
        if (rho >= R) return 0.0;
        double a = std::sqrt(R * R - rho * rho);
        if (along >= a) return 0.0;
        double f = along > -a ? kernel.chord_integral(rho, along, a)
                   : table    ? (*table)(rho)
                              : kernel.footprint(rho);
        return f / speed;
    }

    struct Splat {
        double depth;
        glm::ivec3 voxel;
        double f;
    };
    std::vector<Splat> splats(int x, int y) const {
        Ray ray = s.view.pixel_ray(x, y);
        std::vector<Splat> out;
        for (int k = 0; k < v.dims.z; ++k)
            for (int j = 0; j < v.dims.y; ++j)
                for (int i = 0; i < v.dims.x; ++i) {
                    if (!(s.transfer_function.evaluate(double(v.at(i, j, k))).a > 0.0)) continue;
                    glm::dvec3 c = v.grid_point(i, j, k);
                    double f = footprint(ray, c);
                    if (f > 0.0) out.push_back({glm::dot(c - s.view.eye, s.view.direction()), {i, j, k}, f});
                }
        return out;
    }

    // Voxel order for views without ties: by depth alone.
    glm::dvec4 voxel_order(int x, int y) const {
        std::vector<Splat> all = splats(x, y);
        std::sort(all.begin(), all.end(), [](const Splat &a, const Splat &b) { return a.depth < b.depth; });
        glm::dvec4 acc(0.0);
        for (const Splat &sp : all) {
            glm::dvec4 c = s.transfer_function.evaluate(double(v.at(sp.voxel.x, sp.voxel.y, sp.voxel.z)));
            double alpha = 1.0 - std::pow(1.0 - c.a, sp.f / s.transfer_function.opacity_unit_length());
            acc += (1.0 - acc.a) * glm::dvec4(glm::dvec3(c) * alpha, alpha);
        }
        return acc;
    }

    // Westover's sheets: per grid plane of the principal axis, the optical depths and emissions
    // add; the sheets composite front to back.
    glm::dvec4 sheets(int x, int y, int axis) const {
        std::map<int, std::pair<double, glm::dvec3>> sheet;  // sheet index -> (tau F, rgb tau F)
        for (const Splat &sp : splats(x, y)) {
            glm::dvec4 c = s.transfer_function.evaluate(double(v.at(sp.voxel.x, sp.voxel.y, sp.voxel.z)));
            double tau = -std::log(1.0 - c.a) / s.transfer_function.opacity_unit_length();
            auto &e = sheet[sp.voxel[axis]];
            e.first += tau * sp.f;
            e.second += glm::dvec3(c) * tau * sp.f;
        }
        std::vector<std::pair<int, std::pair<double, glm::dvec3>>> ordered(sheet.begin(), sheet.end());
        if (s.view.direction()[axis] < 0.0) std::reverse(ordered.begin(), ordered.end());
        glm::dvec4 acc(0.0);
        for (auto &[index, e] : ordered) {
            double alpha = 1.0 - std::exp(-e.first);
            glm::dvec3 rgb = e.first > 0.0 ? e.second / e.first : glm::dvec3(0.0);
            acc += (1.0 - acc.a) * glm::dvec4(rgb * alpha, alpha);
        }
        return acc;
    }
};

// Pixels whose ray enters and leaves the voxel box through the two faces of `axis`, at least
// `margin` voxels from the other faces: there the slab is the whole story.
std::vector<std::pair<glm::ivec2, double>> interior_pixels(const RenderSpec &s, const Volume &v, int axis,
                                                           double margin) {
    Box box = v.box(DataModel::voxel);
    std::vector<std::pair<glm::ivec2, double>> out;
    for (int y = 0; y < s.view.height; ++y)
        for (int x = 0; x < s.view.width; ++x) {
            Ray ray = s.view.pixel_ray(x, y);
            std::optional<Interval> iv = intersect_box(ray, box);
            if (!iv) continue;
            bool inside = true;
            for (double t : {iv->t_entry, iv->t_exit}) {
                glm::dvec3 p = ray.origin + t * ray.direction;
                for (int a = 0; a < 3; ++a)
                    if (a != axis && (p[a] < box.lower[a] + margin * v.spacing[a] ||
                                      p[a] > box.upper[a] - margin * v.spacing[a]))
                        inside = false;
            }
            if (inside) out.push_back({{x, y}, iv->t_exit - iv->t_entry});
        }
    return out;
}

// A constant volume splatted is the analytic slab alpha = 1 - (1 - o)^(L / unit) away from the
// border. The optical depth sum_v tau F_v = tau L (1 + e) with |e| <= the kernel's ripple (a line
// average of the lattice sum), so |alpha - alpha_slab| <= exp(-tau L (1 - r)) tau L r; float32
// compositing adds at most 2.5e-7 per step (two roundings and the colour's), 250 steps here.
void expect_slab(RenderSpec s, const Volume &v, int axis, double ripple, const char *what) {
    const double o = 0.05;
    s.transfer_function = constant_tf(o);
    Frame frame = render_splatting(s, v, {});
    std::vector<std::pair<glm::ivec2, double>> pixels =
        interior_pixels(s, v, axis, 2.0 * s.algorithm.kernel_radius + 1);
    ASSERT_GT(pixels.size(), 10u) << what;
    const double tau = -std::log(1.0 - o);
    double worst = 0.0;
    for (auto [p, L] : pixels) {
        double expected = 1.0 - std::pow(1.0 - o, L);
        double tolerance = std::exp(-tau * L * (1.0 - ripple)) * tau * L * ripple + 250 * 2.5e-7;
        glm::vec4 c = frame.image.at(p.x, p.y);
        EXPECT_NEAR(c.a, expected, tolerance) << what << " pixel " << p.x << "," << p.y;
        EXPECT_NEAR(c.r, 0.8 * c.a, 1e-5) << what;  // constant colour: C = rgb alpha
        // The relative error of the optical depth, for the record.
        worst = std::max(worst, std::abs(-std::log1p(-double(c.a)) / (tau * L) - 1.0));
    }
    ::testing::Test::RecordProperty(what, std::to_string(worst));
}

TEST(Splatting, ConstantVolumeIsTheAnalyticSlab) {
    Volume v = test::constant_volume({20, 20, 14}, 0.5f);
    // Along an axis; oblique; unequal spacing (ellipsoidal kernels); the footprint table; sheets.
    expect_slab(splat_spec(v, {0.0, 0.0, 100.0}, Projection::orthographic), v, 2, kDefaultKernelRipple,
                "axis");
    expect_slab(splat_spec(v, {25.0, -15.0, 100.0}, Projection::orthographic), v, 2, kDefaultKernelRipple,
                "oblique");
    {
        RenderSpec s = splat_spec(v, {25.0, -15.0, 100.0}, Projection::orthographic);
        s.algorithm.splat_order = SplatOrder::sheet;
        expect_slab(s, v, 2, kDefaultKernelRipple, "sheets");
    }
    {
        RenderSpec s = splat_spec(v, {20.0, 10.0, 100.0}, Projection::perspective);
        expect_slab(s, v, 2, kDefaultKernelRipple, "perspective");
    }
    {
        Volume u = v;
        u.spacing = {1.0, 1.5, 0.8};
        expect_slab(splat_spec(u, {25.0, -15.0, 100.0}, Projection::orthographic), u, 2, kDefaultKernelRipple,
                    "unequal spacing");
    }
    {
        // The table misses F by at most its bound per splat met (voxel units); a unit voxel length
        // of ray meets at most pi (R + 1)^2 splats, while the exact footprints it meets sum to 1
        // per unit length (the kernels sum to 1), so the relative error of the optical depth grows
        // by at most pi (R + 1)^2 times the bound (0.9% for 256 samples).
        RenderSpec s = splat_spec(v, {25.0, -15.0, 100.0}, Projection::orthographic);
        s.algorithm.footprint = Footprint::table;
        SplatKernel kernel(s.algorithm.kernel_radius, s.algorithm.kernel_sigma);
        FootprintTable table(kernel, s.algorithm.footprint_table_size);
        double extra = std::numbers::pi * std::pow(s.algorithm.kernel_radius + 1.0, 2) * table.error_bound();
        expect_slab(s, v, 2, kDefaultKernelRipple + extra, "table");
    }
}

// Records every event, per pixel (events of different pixels may arrive concurrently).
class Recorder : public CompositeObserver {
  public:
    void on_step(const CompositeEvent &e) override {
        std::lock_guard<std::mutex> lock(mutex_);
        events[{e.x, e.y}].push_back(e);
    }
    std::map<std::pair<int, int>, std::vector<CompositeEvent>> events;

  private:
    std::mutex mutex_;
};

// The axis of the largest |d| component in voxel units, ties x, y, z.
int principal_axis(const RenderSpec &s, const Volume &v) {
    glm::dvec3 d = glm::abs(s.view.direction() / v.spacing);
    return d.x >= d.y && d.x >= d.z ? 0 : d.y >= d.z ? 1 : 2;
}

void expect_matches_direct(const RenderSpec &s, const Volume &v, bool sheets, const char *what) {
    Frame frame = render_splatting(s, v, {});
    DirectSplatting direct(v, s);
    int axis = principal_axis(s, v);
    int nonzero = 0;
    for (int y = 0; y < s.view.height; ++y)
        for (int x = 0; x < s.view.width; ++x) {
            glm::dvec4 want = sheets ? direct.sheets(x, y, axis) : direct.voxel_order(x, y);
            glm::vec4 got = frame.image.at(x, y);
            if (want.a > 0.0) ++nonzero;
            // float64 accumulator: both sides compute in double (they differ by the footprint's
            // rounding, two formulas for rho, ~1e-12); the image is float, 6e-8 relative.
            for (int c = 0; c < 4; ++c)
                ASSERT_NEAR(got[c], want[c], 1e-6) << what << " pixel " << x << "," << y << " channel " << c;
        }
    EXPECT_GT(nonzero, s.view.width * s.view.height / 4) << what;
}

// Voxels below 0.25 are made transparent (skipped), the rest follow the ramp transfer function.
Volume sparse_random_volume(glm::ivec3 dims, glm::dvec3 spacing, unsigned seed) {
    Volume v = test::random_volume(dims, spacing, glm::dvec3(0.3, -0.2, 0.1), seed);
    for (float &f : v.values)
        if (f < 0.25f) f = 0.0f;
    v.update_range();
    return v;
}

RenderSpec exact_spec(const Volume &v, glm::dvec3 eye, Projection projection) {
    RenderSpec s = splat_spec(v, eye, projection, 28);
    s.algorithm.accumulator = Accumulator::float64;
    // Unsnapped quads: with top_left, the snapped bounding box can lose pixel centres within
    // 1/512 pixel of its edge, where F is small but not 0; the direct sum has no quads.
    s.algorithm.fill_rule = FillRule::exact;
    return s;
}

TEST(Splatting, MatchesTheDirectSplatSum) {
    Volume v = sparse_random_volume({8, 7, 6}, {1.0, 1.0, 1.0}, 11);
    expect_matches_direct(exact_spec(v, {13.0, 7.0, 30.0}, Projection::orthographic), v, false,
                          "orthographic");
    expect_matches_direct(exact_spec(v, {-9.0, 14.0, -25.0}, Projection::perspective), v, false,
                          "perspective");
    {
        RenderSpec s = exact_spec(v, {13.0, 7.0, 30.0}, Projection::orthographic);
        s.algorithm.footprint = Footprint::table;
        expect_matches_direct(s, v, false, "table");
    }
    {
        Volume u = sparse_random_volume({8, 7, 6}, {0.7, 1.3, 1.1}, 12);
        // (13, 7, 30) would tie voxels here: 0.7 * 13 = 1.3 * 7.
        expect_matches_direct(exact_spec(u, {12.1, 7.3, 30.0}, Projection::orthographic), u, false,
                              "unequal");
        expect_matches_direct(exact_spec(u, {-9.0, 14.0, -25.0}, Projection::perspective), u, false,
                              "unequal perspective");
    }
    {
        // The eye inside the volume: kernels around it are cut at t = 0 (perspective: their
        // projection is unbounded, so they cover the whole image); orthographic: the eye plane
        // cuts the volume.
        RenderSpec s = exact_spec(v, {0.31, 0.27, 0.9}, Projection::perspective);
        s.view.fov_y_degrees = 90.0;
        s.view.finalize();
        expect_matches_direct(s, v, false, "eye inside");
        // A narrow view from inside: most kernels cut by the eye plane lie outside the frustum
        // and are culled; those inside it cover the whole image.
        Volume big = sparse_random_volume({12, 12, 12}, {1.0, 0.9, 1.1}, 13);
        RenderSpec n = exact_spec(big, {0.31, 0.27, 0.9}, Projection::perspective);
        n.view.fov_y_degrees = 30.0;
        n.view.finalize();
        expect_matches_direct(n, big, false, "eye inside, narrow");
        expect_matches_direct(exact_spec(v, {0.31, 0.27, 0.9}, Projection::orthographic), v, false,
                              "eye plane cuts");
    }
    {
        RenderSpec s = exact_spec(v, {13.0, -7.0, 30.0}, Projection::orthographic);
        s.algorithm.splat_order = SplatOrder::sheet;
        expect_matches_direct(s, v, true, "sheets z");
        RenderSpec t = exact_spec(v, {-30.0, 7.0, 13.0}, Projection::orthographic);
        t.algorithm.splat_order = SplatOrder::sheet;
        expect_matches_direct(t, v, true, "sheets x, back to front in index");
    }
}

// Ray-centre distance in voxel units, written from the rendering model.
double voxel_distance(const Ray &ray, const glm::dvec3 &c, const glm::dvec3 &spacing) {
    glm::dvec3 p = ray.origin + glm::dot(c - ray.origin, ray.direction) * ray.direction;
    return glm::length((p - c) / spacing);
}

TEST(Splatting, OpaqueVoxelGivesAlphaOneInsideItsFootprint) {
    Volume v = test::constant_volume({5, 5, 5}, 0.0f);
    v.values[v.index(2, 2, 2)] = 1.0f;
    v.update_range();
    RenderSpec s = splat_spec(v, {3.0, 2.0, 20.0}, Projection::orthographic, 40);  // top_left, the default
    s.transfer_function = TransferFunction({{0.0, {0.2, 0.4, 0.6}, 0.0},
                                            {0.5, {0.2, 0.4, 0.6}, 0.0},
                                            {0.5, {0.2, 0.4, 0.6}, 1.0},
                                            {1.0, {0.2, 0.4, 0.6}, 1.0}},
                                           1.0);
    for (Footprint footprint : {Footprint::exact, Footprint::table}) {
        s.algorithm.footprint = footprint;
        Frame frame = render_splatting(s, v, {});
        EXPECT_EQ(frame.stats.cells_visited, 1);
        EXPECT_EQ(frame.stats.cells_skipped, 124);
        int inside = 0;
        for (int y = 0; y < s.view.height; ++y)
            for (int x = 0; x < s.view.width; ++x) {
                double rho = voxel_distance(s.view.pixel_ray(x, y), v.grid_point(2, 2, 2), v.spacing);
                glm::vec4 c = frame.image.at(x, y);
                // 0.01 voxel of room at the rim: the snapped quad may lose centres within 1/512
                // pixel of its edge (here 1/512 pixel is 0.0008 voxel).
                if (rho < 2.0 - 0.01) {
                    ++inside;
                    EXPECT_EQ(c.a, 1.0f) << x << "," << y;
                    EXPECT_EQ(c.g, 0.4f);
                } else if (rho > 2.0 + 0.01) {
                    EXPECT_EQ(c.a, 0.0f) << x << "," << y;
                }
            }
        // About pi R^2 / pixel area of pixels: the whole disc.
        double pixel = s.view.pixel_size();
        EXPECT_NEAR(inside, std::numbers::pi * 4.0 / (pixel * pixel),
                    0.1 * std::numbers::pi * 4.0 / (pixel * pixel));
    }
}

std::vector<std::uint32_t> all_voxels(const Volume &v) {
    std::vector<std::uint32_t> all(v.point_count());
    std::iota(all.begin(), all.end(), 0u);
    std::reverse(all.begin(), all.end());  // any input order gives the same result
    return all;
}

View view_along(const Volume &v, glm::dvec3 d) {
    View view;
    Box box = v.box(DataModel::voxel);
    view.target = 0.5 * (box.lower + box.upper);
    view.eye = view.target - 100.0 * glm::normalize(d);
    view.up = std::abs(glm::normalize(d).y) > 0.9 ? glm::dvec3(1.0, 0.0, 0.0) : glm::dvec3(0.0, 1.0, 0.0);
    view.extent = 10.0;
    view.finalize();
    return view;
}

// The expected order from a key of (i, j, k), then k, j, i.
std::vector<std::uint32_t> order_by(const Volume &v, auto key) {
    std::vector<std::tuple<double, int, int, int, std::uint32_t>> keyed;
    for (int k = 0; k < v.dims.z; ++k)
        for (int j = 0; j < v.dims.y; ++j)
            for (int i = 0; i < v.dims.x; ++i)
                keyed.push_back({key(i, j, k), k, j, i, std::uint32_t(v.index(i, j, k))});
    std::sort(keyed.begin(), keyed.end());
    std::vector<std::uint32_t> out;
    for (auto &e : keyed) out.push_back(std::get<4>(e));
    return out;
}

TEST(Splatting, SplatOrderBreaksTiesByKThenJThenI) {
    Volume v = test::constant_volume({4, 3, 5}, 1.0f);
    std::vector<std::uint32_t> all = all_voxels(v);
    auto order = [&](glm::dvec3 d, SplatOrder o = SplatOrder::voxel) {
        return splat_order(view_along(v, d), v, o, all);
    };
    // Along +z every slice is one tie group: plain index order. Along -z slices go back to front
    // in k, in index order inside.
    EXPECT_EQ(order({0, 0, 1}), order_by(v, [](int, int, int k) { return double(k); }));
    EXPECT_EQ(order({0, 0, -1}), order_by(v, [](int, int, int k) { return -double(k); }));
    // Along (1, 1, 0) the depth is (i + j) / sqrt 2 up to rounding: ties of equal i + j broken by
    // k, j, i; a z component of 1e-12 (a depth step of 1e-12 per k) is still a tie...
    auto diagonal = order_by(v, [](int i, int j, int) { return double(i + j); });
    EXPECT_EQ(order({1, 1, 0}), diagonal);
    EXPECT_EQ(order({1, 1, -1e-12}), diagonal);
    // ... a z component of -1e-6 is not: k then goes back to front.
    EXPECT_EQ(order({1, 1, -1e-6}),
              order_by(v, [](int i, int j, int k) { return double(i + j) - 1e-7 * k; }));
    // Unequal spacing: the tolerance is 1e-9 of the smallest spacing, and depth is in world units.
    Volume u = v;
    u.spacing = {0.5, 2.0, 1.0};
    EXPECT_EQ(splat_order(view_along(u, {0, 1, 0}), u, SplatOrder::voxel, all),
              order_by(u, [](int, int j, int) { return double(j); }));
    // Sheets: the principal axis is y here (|d_y| largest), front to back is j descending; inside
    // a sheet, index order.
    EXPECT_EQ(order({0.3, -1.0, 0.2}, SplatOrder::sheet),
              order_by(v, [](int, int j, int) { return -double(j); }));
    // Ties between axes go to x, then y.
    EXPECT_EQ(order({-1.0, 1.0, 1.0}, SplatOrder::sheet),
              order_by(v, [](int i, int, int) { return -double(i); }));
    EXPECT_EQ(order({0.5, 1.0, -1.0}, SplatOrder::sheet),
              order_by(v, [](int, int j, int) { return double(j); }));
}

TEST(Splatting, EventsCountSplatsAndFollowTheOrder) {
    Volume v = sparse_random_volume({7, 6, 5}, {1.0, 1.0, 1.0}, 21);
    for (SplatOrder so : {SplatOrder::voxel, SplatOrder::sheet}) {
        RenderSpec s = splat_spec(v, {11.0, 6.0, 27.0}, Projection::orthographic, 24);
        s.algorithm.splat_order = so;
        Recorder recorder;
        ProjectOptions options;
        options.observer = &recorder;
        Frame frame = render_splatting(s, v, options);

        std::vector<std::uint32_t> voxels;
        for (std::uint32_t n = 0; n < v.point_count(); ++n)
            if (v.values[n] > 0.0f) voxels.push_back(n);
        std::vector<std::uint32_t> order = splat_order(s.view, v, so, voxels);
        std::map<std::uint32_t, size_t> rank;
        for (size_t n = 0; n < order.size(); ++n) rank[order[n]] = n;

        std::int64_t steps = 0;
        for (auto &[pixel, events] : recorder.events) {
            steps += std::int64_t(events.size());
            glm::vec4 acc(0.0f);
            int previous_count = 0;
            for (size_t n = 0; n < events.size(); ++n) {
                const CompositeEvent &e = events[n];
                std::uint32_t linear = std::uint32_t(v.index(e.cell.x, e.cell.y, e.cell.z));
                if (so == SplatOrder::voxel) {
                    // One event per splat: cells_entered counts them, 1, 2, 3, ...
                    EXPECT_EQ(e.cells_entered, int(n) + 1);
                    if (n > 0) {
                        const CompositeEvent &p = events[n - 1];
                        EXPECT_LT(rank.at(std::uint32_t(v.index(p.cell.x, p.cell.y, p.cell.z))),
                                  rank.at(linear));
                        // Orthographic: t is the centre's depth, computed another way (rounding).
                        EXPECT_GE(e.t, p.t - 1e-12);
                    }
                } else {
                    // One event per sheet: cells_entered grows by the sheet's splats.
                    EXPECT_GT(e.cells_entered, previous_count);
                    if (n > 0) {
                        EXPECT_GT(e.t, events[n - 1].t);
                    }
                }
                previous_count = e.cells_entered;
                EXPECT_LE(e.t_front, e.t);
                EXPECT_LE(e.t, e.t_back);
                EXPECT_LE(e.t_entry, e.t);
                // accumulated_before chains: each event's "before" is the previous "after".
                for (int c = 0; c < 4; ++c) EXPECT_EQ(e.accumulated_before[c], acc[c]);
                acc = acc + (1.0f - acc.a) * e.absolute;
            }
            glm::vec4 image = frame.image.at(pixel.first, pixel.second);
            for (int c = 0; c < 4; ++c) EXPECT_EQ(image[c], acc[c]);
        }
        EXPECT_EQ(steps, frame.stats.steps);
        EXPECT_GT(steps, 0);
        EXPECT_EQ(frame.stats.cells_visited + frame.stats.cells_skipped, std::int64_t(v.point_count()));
        EXPECT_EQ(frame.stats.cells_visited, std::int64_t(voxels.size()));
        EXPECT_GE(frame.stats.fragments, so == SplatOrder::voxel ? frame.stats.steps : 0);
    }
}

TEST(Splatting, EarlyTerminationStopsThePixel) {
    Volume v = test::constant_volume({10, 10, 10}, 0.5f);
    RenderSpec s = splat_spec(v, {0.0, 0.0, 40.0}, Projection::orthographic, 16);
    s.transfer_function = constant_tf(0.5);
    s.algorithm.early_termination = 0.9;
    Recorder recorder;
    ProjectOptions options;
    options.observer = &recorder;
    Frame frame = render_splatting(s, v, options);
    for (auto &[pixel, events] : recorder.events) {
        for (size_t n = 0; n + 1 < events.size(); ++n) {
            glm::vec4 after =
                events[n].accumulated_before + (1.0f - events[n].accumulated_before.a) * events[n].absolute;
            EXPECT_LT(after.a, 0.9f);
        }
    }
    EXPECT_GE(frame.image.at(8, 8).a, 0.9f);
    EXPECT_LT(frame.image.at(8, 8).a, 0.99f);
}

void expect_same_bits(const Frame &a, const Frame &b, const char *what) {
    ASSERT_EQ(a.image.pixels.size(), b.image.pixels.size());
    for (size_t n = 0; n < a.image.pixels.size(); ++n)
        for (int c = 0; c < 4; ++c) ASSERT_EQ(a.image.pixels[n][c], b.image.pixels[n][c]) << what << " " << n;
    EXPECT_EQ(a.stats.steps, b.stats.steps) << what;
    EXPECT_EQ(a.stats.fragments, b.stats.fragments) << what;
    EXPECT_EQ(a.stats.cells_visited, b.stats.cells_visited) << what;
}

TEST(Splatting, SameBitsForAnyThreadCountAndBandHeight) {
    Volume v = sparse_random_volume({12, 10, 9}, {1.0, 0.8, 1.2}, 31);
    for (Projection p : {Projection::orthographic, Projection::perspective})
        for (SplatOrder so : {SplatOrder::voxel, SplatOrder::sheet}) {
            RenderSpec s = splat_spec(v, {17.0, -9.0, 30.0}, p, 40);
            s.algorithm.footprint = Footprint::table;
            s.algorithm.splat_order = so;
            ProjectOptions one, two, thin;
            one.threads = 1;
            two.threads = 2;
            thin.threads = 2;
            thin.band_rows = 3;
            Frame a = render_splatting(s, v, one);
            expect_same_bits(a, render_splatting(s, v, two), "2 threads");
            Frame c = render_splatting(s, v, thin);
            for (size_t n = 0; n < a.image.pixels.size(); ++n)
                for (int ch = 0; ch < 4; ++ch)
                    ASSERT_EQ(a.image.pixels[n][ch], c.image.pixels[n][ch]) << "3 rows";
            EXPECT_EQ(a.stats.steps, c.stats.steps);
        }
}

TEST(Splatting, SoftwareBackendDispatchesThePreset) {
    Volume v = sparse_random_volume({6, 5, 4}, {1.0, 1.0, 1.0}, 41);
    RenderSpec s = splat_spec(v, {7.0, 3.0, 20.0}, Projection::orthographic, 16);
    expect_same_bits(render_software(s, v, nullptr, 1), render_splatting(s, v, {}), "render_software");
}

}  // namespace
}  // namespace dvr
