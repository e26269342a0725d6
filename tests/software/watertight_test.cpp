// Watertightness of the cell meshes that volume and polygon scan conversion draw: random small
// grids with unequal spacing under random orthographic and perspective views, every cell decomposed
// (corners from GridProjection, as the renderer computes them) and every projected polygon scan
// converted under both fill rules. Within a cell a pixel is covered at most once; over the grid, a
// pixel is covered once per cell its ray crosses, and the front/back chain of those polygons is
// contiguous bit for bit from the volume entry to the exit. Axis-aligned views with pixel centres
// exactly on grid lines (the tie case) cover each pixel once per layer of cells. Finally the events
// of real renderings arrive in front-to-back order per pixel, the eye inside the volume too.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "core/cell_geometry.h"
#include "core/grid_projection.h"
#include "software/project.h"
#include "software/scan_converter.h"
#include "test_scenes.h"

namespace dvr {
namespace {

struct ProjectedCell {
    glm::ivec3 cell;
    CellBox box;
    CellProjection projection;
};

// Every cell of the grid decomposed as the renderer does: shared corners from GridProjection.
std::vector<ProjectedCell> project_cells(const View &view, const Volume &volume) {
    GridProjection grid(view, volume);
    std::vector<ProjectedCell> cells;
    glm::ivec3 n = volume.cell_dims();
    for (int k = 0; k < n.z; ++k)
        for (int j = 0; j < n.y; ++j)
            for (int i = 0; i < n.x; ++i) {
                ProjectedCell pc;
                pc.cell = {i, j, k};
                pc.box = cell_box(volume, pc.cell);
                std::array<glm::dvec2, kCellCorners> corners;
                for (int c = 0; c < kCellCorners; ++c) {
                    glm::dvec3 s = grid(i + (c & 1), j + ((c >> 1) & 1), k + ((c >> 2) & 1));
                    EXPECT_GT(s.z, 0.0) << "the views here keep every corner in front of the eye";
                    corners[c] = {s.x, s.y};
                }
                pc.projection = decompose_cell(corners, classify_faces(view, pc.box));
                cells.push_back(std::move(pc));
            }
    return cells;
}

double distance_to_segment(const glm::dvec2 &p, const glm::dvec2 &a, const glm::dvec2 &b) {
    glm::dvec2 ab = b - a;
    double len2 = glm::dot(ab, ab);
    double w = len2 > 0.0 ? std::clamp(glm::dot(p - a, ab) / len2, 0.0, 1.0) : 0.0;
    return glm::length(p - (a + w * ab));
}

// Distance from a screen point to the nearest projected cell edge of the grid (every polygon edge
// lies on one).
double distance_to_projected_edges(const glm::dvec2 &p, const std::vector<ProjectedCell> &cells) {
    double d = 1e300;
    for (const ProjectedCell &pc : cells)
        for (int c = 0; c < kCellCorners; ++c)
            for (int bit = 0; bit < 3; ++bit)
                if (!(c & (1 << bit)))
                    d = std::min(d, distance_to_segment(p, pc.projection.corners[c],
                                                        pc.projection.corners[c | (1 << bit)]));
    return d;
}

struct Covering {
    int cell = 0;  // index into the cell list
    FrontBack front_back;
};

// Per pixel: the polygons covering it (at most one per cell is asserted on the way).
std::vector<std::vector<Covering>> coverage(const View &view, const std::vector<ProjectedCell> &cells,
                                            FillRule rule) {
    const int W = view.width, H = view.height;
    ScanConverter scan(rule, view.pixel_center);
    std::vector<std::vector<Covering>> out(size_t(W) * H);
    std::vector<int> within(size_t(W) * H);
    std::vector<Span> spans;
    for (size_t n = 0; n < cells.size(); ++n) {
        const ProjectedCell &pc = cells[n];
        std::fill(within.begin(), within.end(), 0);
        for (const ProjectedPolygon &poly : pc.projection.polygons) {
            std::vector<glm::dvec2> pts;
            for (int id : poly.vertices) pts.push_back(pc.projection.vertex(id));
            spans.clear();
            scan.spans(pts, PixelRect{0, 0, W, H}, spans);
            for (const Span &s : spans)
                for (int x = s.x_begin; x < s.x_end; ++x) {
                    size_t p = size_t(s.y) * W + x;
                    ++within[p];
                    out[p].push_back({int(n), front_back(view.pixel_ray(x, s.y), poly.front_face,
                                                         poly.back_face, pc.box)});
                }
        }
        for (size_t p = 0; p < within.size(); ++p)
            EXPECT_LE(within[p], 1) << "cell " << n << " pixel " << p % W << "," << p / W << " covered twice";
    }
    return out;
}

struct WatertightStats {
    int checked = 0, skipped = 0, crossed = 0;
};

// (b): away from projected edges (margin in pixels), a pixel is covered once per cell its ray
// crosses with positive length (an independent slab test per cell), and the sorted front/back
// chain runs contiguously, bit for bit, from the volume entry to its exit.
void check_watertight(const View &view, const Volume &volume, FillRule rule, double margin,
                      WatertightStats &stats) {
    std::vector<ProjectedCell> cells = project_cells(view, volume);
    std::vector<std::vector<Covering>> cover = coverage(view, cells, rule);
    Box box = volume.box(DataModel::cell);
    for (int y = 0; y < view.height; ++y)
        for (int x = 0; x < view.width; ++x) {
            glm::dvec2 centre(x + view.pixel_center, y + view.pixel_center);
            if (distance_to_projected_edges(centre, cells) <= margin) {
                ++stats.skipped;
                continue;
            }
            ++stats.checked;
            Ray ray = view.pixel_ray(x, y);
            int crossed = 0;
            for (const ProjectedCell &pc : cells)
                crossed += test::ray_box(ray, pc.box.lower(), pc.box.upper()).length() > 0.0;
            std::vector<Covering> chain = cover[size_t(y) * view.width + x];
            ASSERT_EQ(int(chain.size()), crossed) << "pixel " << x << "," << y << " rule " << to_string(rule);
            if (chain.empty()) continue;
            ++stats.crossed;
            std::sort(chain.begin(), chain.end(), [](const Covering &a, const Covering &b) {
                return a.front_back.t_front < b.front_back.t_front;
            });
            test::RaySegment seg = test::ray_box(ray, box);
            // Bit for bit: face planes come from grid indices, t from one division per plane.
            EXPECT_EQ(chain.front().front_back.t_front, seg.t_entry) << "pixel " << x << "," << y;
            EXPECT_EQ(chain.back().front_back.t_back, seg.t_exit) << "pixel " << x << "," << y;
            for (size_t n = 0; n + 1 < chain.size(); ++n)
                ASSERT_EQ(chain[n].front_back.t_back, chain[n + 1].front_back.t_front)
                    << "pixel " << x << "," << y << " link " << n << " rule " << to_string(rule);
            for (const Covering &c : chain) EXPECT_GT(c.front_back.t_back, c.front_back.t_front);
        }
}

Volume random_grid(std::mt19937 &rng) {
    std::uniform_real_distribution<double> s(0.5, 1.5), o(-3.0, 3.0);
    return test::random_volume({4, 3, 5}, {s(rng), s(rng), s(rng)}, {o(rng), o(rng), o(rng)}, rng());
}

TEST(Watertight, RandomOrthographicViewsCoverEachCrossedCellOnce) {
    std::mt19937 rng(4242);
    for (int n = 0; n < 8; ++n) {
        Volume volume = random_grid(rng);
        RenderSpec spec = test::base_spec(volume, Preset::raycast, Projection::orthographic,
                                          20.0 * test::random_direction(rng), 32);
        // exact: edges unsnapped, so only pixel centres within rounding (1e-7 px) of an edge are
        // ambiguous; top_left snaps vertices to 1/256 px (moving an edge by at most 2^-8.5 px), so
        // pixels within 1/128 px of an edge may go either way.
        WatertightStats exact;
        check_watertight(spec.view, volume, FillRule::exact, 1e-7, exact);
        WatertightStats snapped;
        check_watertight(spec.view, volume, FillRule::top_left, 1.0 / 128.0, snapped);
        EXPECT_LE(exact.skipped, 2);
        EXPECT_GT(exact.crossed, 60) << "the grid covers part of the 32x32 image";
        EXPECT_GT(snapped.checked, 900);
    }
}

TEST(Watertight, RandomPerspectiveViewsCoverEachCrossedCellOnce) {
    std::mt19937 rng(777);
    std::uniform_real_distribution<double> distance(9.0, 20.0);
    for (int n = 0; n < 8; ++n) {
        Volume volume = random_grid(rng);
        double d = distance(rng);
        RenderSpec spec = test::base_spec(volume, Preset::raycast, Projection::perspective,
                                          d * test::random_direction(rng), 32);
        // A field of view that the grid fills: its bounding sphere seen from d.
        Box box = volume.box(DataModel::cell);
        spec.view.fov_y_degrees = 2.0 * glm::degrees(std::atan(0.6 * glm::length(box.upper - box.lower) / d));
        spec.view.finalize();
        WatertightStats exact;
        check_watertight(spec.view, volume, FillRule::exact, 1e-7, exact);
        WatertightStats snapped;
        check_watertight(spec.view, volume, FillRule::top_left, 1.0 / 128.0, snapped);
        EXPECT_LE(exact.skipped, 2);
        EXPECT_GT(exact.crossed, 60);
        EXPECT_GT(snapped.checked, 900);
    }
}

TEST(Watertight, PixelCentresOnGridLinesAreCoveredOncePerLayer) {
    // (c) Axis-aligned views, 1/8 world unit per pixel, the target placed so that every pixel
    // centre is a multiple of 1/8 on both screen axes: one column and row of centres in every
    // 4 to 8 lies exactly on grid lines (spacing 0.5, 1, 0.75), and the silhouette passes through
    // centres too. All of it is exact in binary floating point. Each layer of cells (cells with
    // one index along the view axis) must cover each pixel exactly once inside the footprint,
    // by the top-left rule on its boundary, and nothing outside.
    Volume volume = test::random_volume({4, 3, 5}, {0.5, 1.0, 0.75}, {0.0, 0.0, 0.0}, 9);
    Box box = volume.box(DataModel::cell);
    const glm::dvec3 target(0.6875, 1.0625, 1.5625);  // = 1/16 mod 1/8: centres at target ± 15.5/8
    for (int axis = 0; axis < 3; ++axis)
        for (double side : {1.0, -1.0})
            for (FillRule rule : {FillRule::exact, FillRule::top_left}) {
                View view;
                view.projection = Projection::orthographic;
                view.target = target;
                view.eye = target;
                view.eye[axis] += 10.0 * side;
                view.up = axis == 1 ? glm::dvec3(0, 0, 1) : glm::dvec3(0, 1, 0);
                view.width = view.height = 32;
                view.extent = 4.0;
                view.finalize();
                std::vector<ProjectedCell> cells = project_cells(view, volume);
                std::vector<std::vector<Covering>> cover = coverage(view, cells, rule);
                // The footprint: the projected box, an axis-aligned screen rectangle.
                glm::dvec2 lo(1e300), hi(-1e300);
                for (int c = 0; c < 8; ++c) {
                    glm::dvec3 p((c & 1) ? box.upper.x : box.lower.x, (c & 2) ? box.upper.y : box.lower.y,
                                 (c & 4) ? box.upper.z : box.lower.z);
                    ScreenPoint s = view.project(p);
                    lo = glm::min(lo, glm::dvec2(s.x, s.y));
                    hi = glm::max(hi, glm::dvec2(s.x, s.y));
                }
                const int layers = volume.cell_dims()[axis];
                int on_grid_lines = 0;
                for (int y = 0; y < 32; ++y)
                    for (int x = 0; x < 32; ++x) {
                        double cx = x + 0.5, cy = y + 0.5;
                        // Top-left for a rectangle: the left and top edges are inside, right and bottom not.
                        bool inside = lo.x <= cx && cx < hi.x && lo.y <= cy && cy < hi.y;
                        std::vector<int> per_layer(layers, 0);
                        for (const Covering &c : cover[size_t(y) * 32 + x])
                            ++per_layer[cells[c.cell].cell[axis]];
                        for (int l = 0; l < layers; ++l)
                            ASSERT_EQ(per_layer[l], inside ? 1 : 0)
                                << "axis " << axis << " side " << side << " rule " << to_string(rule)
                                << " pixel " << x << "," << y << " layer " << l;
                        glm::dvec3 q = view.image_plane_point(cx, cy);
                        for (int a = 0; a < 3; ++a)
                            if (a != axis && inside && std::fmod(q[a], volume.spacing[a]) == 0.0)
                                ++on_grid_lines;
                    }
                EXPECT_GT(on_grid_lines, 40) << "the tie case is exercised";
            }
}

// (d) The events of one pixel arrive front to back: sample positions strictly increase; for
// cell segments (raycast_cellface) they also chain, each front point the previous back point.
void check_event_order(const RenderSpec &spec, const Volume &volume, bool chained, int *pixels_with_events) {
    test::EventRecorder events(spec.view.width, spec.view.height);
    ProjectOptions options;
    options.observer = &events;
    project_volume_scan_conversion(spec, volume, options);
    Box box = volume.box(DataModel::cell);
    *pixels_with_events = 0;
    for (int y = 0; y < spec.view.height; ++y)
        for (int x = 0; x < spec.view.width; ++x) {
            const std::vector<CompositeEvent> &e = events.at(x, y);
            if (e.empty()) continue;
            ++*pixels_with_events;
            for (size_t n = 1; n < e.size(); ++n) {
                ASSERT_GT(e[n].t, e[n - 1].t)
                    << to_string(spec.algorithm.preset) << " pixel " << x << "," << y << " step " << n;
                ASSERT_GE(e[n].t_front, e[n - 1].t_front) << "pixel " << x << "," << y;
                if (chained) {
                    ASSERT_EQ(e[n].t_front, e[n - 1].t_back) << "pixel " << x << "," << y << " step " << n;
                }
            }
            if (chained) {
                test::RaySegment seg = test::ray_box(spec.view.pixel_ray(x, y), box);
                EXPECT_EQ(e.front().t_front, seg.t_entry) << "pixel " << x << "," << y;
                EXPECT_EQ(e.back().t_back, seg.t_exit) << "pixel " << x << "," << y;
            }
        }
}

TEST(Watertight, EventsArriveFrontToBackForRandomViews) {
    std::mt19937 rng(31337);
    // Random values in (0, 1): with ramp_tf no cell is transparent, so cell segments chain.
    Volume volume = test::random_volume({6, 5, 7}, {1.0, 0.7, 1.2}, {-1.0, 2.0, 0.5}, 17);
    Box box = volume.box(DataModel::cell);
    glm::dvec3 centre = 0.5 * (box.lower + box.upper), half = 0.5 * (box.upper - box.lower);
    std::uniform_real_distribution<double> u(-0.8, 0.8);
    for (int n = 0; n < 9; ++n) {
        Projection projection = n < 3 ? Projection::orthographic : Projection::perspective;
        glm::dvec3 eye = 18.0 * test::random_direction(rng);
        RenderSpec base = test::base_spec(volume, Preset::raycast, projection, eye, 24);
        if (n >= 6) {
            // The eye inside the volume box, looking at a random point.
            base.view.eye = centre + glm::dvec3(u(rng), u(rng), u(rng)) * half;
            base.view.target = base.view.eye + test::random_direction(rng);
            base.view.fov_y_degrees = 80.0;
            base.view.finalize();
            ASSERT_GT(test::ray_box(base.view.pixel_ray(12, 12), box).t_exit, 0.0);
        }
        for (Preset preset :
             {Preset::raycast, Preset::raycast_cellface, Preset::volume_texture, Preset::shear_warp}) {
            RenderSpec spec = base;
            spec.algorithm.preset = preset;
            spec.algorithm.sampling = preset == Preset::raycast_cellface ? Sampling::cell_face
                                      : preset == Preset::volume_texture ? Sampling::slices
                                      : preset == Preset::shear_warp     ? Sampling::object_slices
                                                                         : Sampling::regular;
            spec.algorithm.sampling_origin =
                preset == Preset::volume_texture ? SamplingOrigin::eye : SamplingOrigin::entry;
            int pixels = 0;
            check_event_order(spec, volume, preset == Preset::raycast_cellface, &pixels);
            // With the eye inside, shear-warp may have no sample at all: a ray that starts in the last
            // slab of the principal axis and leaves through a side face crosses no grid plane of it.
            if (!(n >= 6 && preset == Preset::shear_warp)) {
                EXPECT_GT(pixels, n >= 6 ? 500 : 60) << to_string(preset) << " view " << n;
            }
        }
    }
}

}  // namespace
}  // namespace dvr
