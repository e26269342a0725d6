// Orthographic bands list their cells from the grid projection's affine map instead of reading
// bins, and polygons that cannot cover a pixel centre are not scan converted: the same cells in the
// same order, the same fragments, so the same bits. The oracles are the binning path itself
// (ProjectOptions::bin_orthographic) and scan converting every polygon (cull_polygons false), over views that put the grid's axes on and off the screen's
// axes, cut the volume by the eye plane, leave parts of it off the image, and over bricks that are
// transparent, opaque and mixed; the images, fragments, steps and cell counts must agree exactly,
// for any band height and thread count.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <array>
#include <cstring>
#include <initializer_list>
#include <random>
#include <utility>

#include "software/project.h"
#include "test_scenes.h"

namespace dvr {
namespace {

// Random values, with a zero block (transparent bricks) and a block of high values (opaque bricks).
Volume blocky_volume() {
    Volume v = test::random_volume({29, 23, 19}, {1.0, 0.8, 1.3}, {-2.0, 1.0, 0.5}, 11);
    for (int k = 0; k < 19; ++k)
        for (int j = 0; j < 23; ++j)
            for (int i = 0; i < 29; ++i) {
                float &f = v.values[v.index(i, j, k)];
                if (i < 10 && j < 12) f = 0.0f;                         // opacity 0 under ramp_tf
                else if (i >= 17 && k >= 9) f = 0.65f + 0.3f * f;       // opacity > 0 everywhere
            }
    v.update_range();
    return v;
}

// same_cells: the cell counts too (centre listing visits other cells, and counts them per band).
void expect_same(const Frame &a, const Frame &b, const std::string &what, bool same_cells = true) {
    ASSERT_EQ(a.image.pixels.size(), b.image.pixels.size()) << what;
    EXPECT_EQ(0, std::memcmp(a.image.pixels.data(), b.image.pixels.data(), a.image.pixels.size() * sizeof a.image.pixels[0]))
        << what;
    EXPECT_EQ(a.stats.fragments, b.stats.fragments) << what;
    EXPECT_EQ(a.stats.steps, b.stats.steps) << what;
    if (same_cells) { EXPECT_EQ(a.stats.cells_visited, b.stats.cells_visited) << what; }
    EXPECT_EQ(a.stats.cells_skipped, b.stats.cells_skipped) << what;
}

std::vector<RenderSpec> orthographic_views(const Volume &volume, Preset preset) {
    std::vector<RenderSpec> specs;
    std::mt19937 rng(21);
    std::vector<glm::dvec3> eyes = {{0.0, 0.0, 40.0}, {0.0, 0.0, -40.0}, {40.0, 0.0, 0.0}, {-30.0, 25.0, -10.0}};
    for (int n = 0; n < 4; ++n) eyes.push_back(40.0 * test::random_direction(rng));
    for (const glm::dvec3 &eye : eyes) {
        RenderSpec s = test::base_spec(volume, preset, Projection::orthographic, eye, 37);
        s.view.height = 29;
        s.view.finalize();
        specs.push_back(s);
    }
    // Zoomed in (parts of the volume off the image) and the eye inside the volume (cut cells).
    RenderSpec zoomed = test::base_spec(volume, preset, Projection::orthographic, 40.0 * test::random_direction(rng), 31);
    zoomed.view.extent *= 0.35;
    zoomed.view.target += glm::dvec3(4.0, -3.0, 1.0);
    zoomed.view.finalize();
    specs.push_back(zoomed);
    RenderSpec inside = test::base_spec(volume, preset, Projection::orthographic, 3.0 * test::random_direction(rng), 33);
    inside.view.finalize();
    specs.push_back(inside);
    return specs;
}

// One of orthographic_views at size x (size - 3) pixels under `rule`, for the four integrators the
// listings serve: regular sampling, cell-face sampling, the pre-integration table's float path
// (whose fragments step from the first of their polygon) and coherent projection (shading).
struct ListingSpecs {
    RenderSpec regular, cellface, table, coherent;
    std::array<const RenderSpec *, 4> all() const { return {&regular, &cellface, &table, &coherent}; }
};
ListingSpecs listing_specs(const Volume &volume, const RenderSpec &view, int size, FillRule rule) {
    ListingSpecs l;
    l.regular = view;
    l.regular.view.width = size;
    l.regular.view.height = size - 3;
    l.regular.view.finalize();
    l.regular.algorithm.fill_rule = rule;
    l.cellface = test::base_spec(volume, Preset::raycast_cellface, Projection::orthographic,
                                 l.regular.view.eye - l.regular.view.target, size);
    l.cellface.view = l.regular.view;
    l.cellface.algorithm.fill_rule = rule;
    l.table = l.cellface;
    l.table.algorithm.cell_face_rule = CellFaceRule::preintegrated_table;
    l.table.algorithm.preintegration_arithmetic = PreintegrationArithmetic::float32;
    l.coherent = l.regular;
    l.coherent.algorithm = preset_defaults(Preset::coherent_projection);
    l.coherent.algorithm.fill_rule = rule;
    return l;
}

// visit(spec, size, name) for each of listing_specs' specs over orthographic_views, at each size and
// under both fill rules.
template <typename Visit>
void for_each_listing_spec(const Volume &volume, std::initializer_list<int> sizes, Visit &&visit) {
    for (int size : sizes)
        for (FillRule rule : {FillRule::exact, FillRule::top_left}) {
            int view = 0;
            for (const RenderSpec &view_spec : orthographic_views(volume, Preset::raycast)) {
                const ListingSpecs specs = listing_specs(volume, view_spec, size, rule);
                for (const RenderSpec *s : specs.all())
                    visit(*s, size,
                          fmt::format("size {} {} view {} {}{}", size, to_string(rule), view,
                                      s == &specs.table ? "table " : "", to_string(s->algorithm.preset)));
                ++view;
            }
        }
}

// A listing's frame of spec s: volume or polygon scan conversion, by its preset.
Frame render_listed(const RenderSpec &s, const Volume &volume, const ProjectOptions &options) {
    return s.algorithm.preset == Preset::coherent_projection
               ? project_polygon_scan_conversion(s, volume, options)
               : project_volume_scan_conversion(s, volume, options);
}

TEST(BandListing, OrthographicBandsListTheCellsBinningGives) {
    const Volume volume = blocky_volume();
    int covered = 0;
    for (Preset preset : {Preset::raycast, Preset::raycast_cellface}) {
        int view = 0;
        for (const RenderSpec &spec : orthographic_views(volume, preset)) {
            ProjectOptions bins;
            bins.threads = 1;
            bins.bin_orthographic = true;
            const Frame oracle = project_volume_scan_conversion(spec, volume, bins);
            for (int rows : {1, 5, 16, 64})
                for (int threads : {1, 2}) {
                    ProjectOptions listed;
                    listed.threads = threads;
                    listed.band_rows = rows;
                    listed.centre_listing = CentreListing::never;
                    expect_same(oracle, project_volume_scan_conversion(spec, volume, listed),
                                fmt::format("{} view {} rows {} threads {}", to_string(preset), view, rows, threads));
                }
            covered += oracle.stats.fragments > 0;
            EXPECT_GT(oracle.stats.cells_skipped, 0);  // the transparent block
            ++view;
        }
    }
    EXPECT_GE(covered, 18);  // every view draws something: the comparison is not vacuous
}

TEST(BandListing, CoherentProjectionListsTheSameCellsToo) {
    const Volume volume = blocky_volume();
    for (const RenderSpec &base : orthographic_views(volume, Preset::raycast)) {
        RenderSpec spec = base;
        spec.algorithm = preset_defaults(Preset::coherent_projection);
        ProjectOptions bins;
        bins.bin_orthographic = true;
        const Frame oracle = project_polygon_scan_conversion(spec, volume, bins);
        for (int rows : {3, 16}) {
            ProjectOptions listed;
            listed.band_rows = rows;
            listed.centre_listing = CentreListing::never;
            expect_same(oracle, project_polygon_scan_conversion(spec, volume, listed), fmt::format("rows {}", rows));
        }
    }
}

// Under early termination the listings against binning as the oracle: the same image and counts
// for cell and centre listing, at several band heights and thread counts, on views where rays
// through the opaque block terminate (a pixel's fragments after it are dropped uncounted, so a
// listing that visited cells in another order than binning would show here); for the regular and
// cell-face integrators and coherent projection.
TEST(BandListing, EarlyTerminationGivesTheBitsOfBinning) {
    const Volume volume = blocky_volume();
    int terminating = 0, views = 0;
    for (Preset preset : {Preset::raycast, Preset::raycast_cellface, Preset::coherent_projection}) {
        int view = 0;
        for (RenderSpec spec : orthographic_views(volume, preset == Preset::coherent_projection ? Preset::raycast : preset)) {
            if (preset == Preset::coherent_projection) spec.algorithm = preset_defaults(Preset::coherent_projection);
            const bool shading = preset == Preset::coherent_projection;
            auto render = [&](const RenderSpec &s, const ProjectOptions &options) {
                return shading ? project_polygon_scan_conversion(s, volume, options)
                               : project_volume_scan_conversion(s, volume, options);
            };
            ProjectOptions bins;
            bins.threads = 1;
            bins.bin_orthographic = true;
            const Frame full = render(spec, bins);
            spec.algorithm.early_termination = 0.6;
            const Frame oracle = render(spec, bins);
            for (CentreListing listing : {CentreListing::never, CentreListing::always})
                for (auto [rows, threads] : {std::pair{1, 2}, std::pair{7, 1}, std::pair{64, 2}}) {
                    ProjectOptions listed;
                    listed.threads = threads;
                    listed.band_rows = rows;
                    listed.centre_listing = listing;
                    expect_same(oracle, render(spec, listed),
                                fmt::format("{} view {} {} rows {} threads {}", to_string(preset), view,
                                            listing == CentreListing::never ? "cells" : "centres", rows, threads),
                                listing == CentreListing::never);
                }
            terminating += oracle.stats.fragments < full.stats.fragments;
            ++views;
            ++view;
        }
    }
    // Every view terminates rays at 0.6 (fewer fragments than without): the comparison is not vacuous.
    EXPECT_EQ(terminating, views);
    EXPECT_EQ(views, 30);
}

// Culling polygons that cover no pixel centre, against scan converting them all, on cells of a few
// pixels down to a tenth of one (where most polygons cover none), under both fill rules and both
// projections.
TEST(BandListing, CulledPolygonsCoverNoPixelCentre) {
    const Volume volume = blocky_volume();
    int views = 0;
    for (Projection projection : {Projection::orthographic, Projection::perspective})
        for (FillRule rule : {FillRule::exact, FillRule::top_left})
            for (int size : {96, 24, 5}) {
                std::mt19937 rng(size);
                RenderSpec spec = test::base_spec(volume, Preset::raycast, projection, 40.0 * test::random_direction(rng), size);
                spec.algorithm.fill_rule = rule;
                ProjectOptions all;
                all.cull_polygons = false;
                all.bin_orthographic = true;
                ProjectOptions culled;
                culled.band_rows = 7;
                const Frame oracle = project_volume_scan_conversion(spec, volume, all);
                const std::string what = fmt::format("{} {} size {}", projection == Projection::orthographic ? "orthographic" : "perspective", to_string(rule), size);
                culled.centre_listing = CentreListing::never;
                expect_same(oracle, project_volume_scan_conversion(spec, volume, culled), what);
                culled.centre_listing = CentreListing::always;
                expect_same(oracle, project_volume_scan_conversion(spec, volume, culled), what + " by centres", false);
                views += oracle.stats.fragments > 0;
            }
    EXPECT_EQ(views, 12);
}

// Listing by the rays of the pixel centres visits only the cells those rays pass near: the
// same fragments in the same order at every pixel as listing every cell of the band's strip, so the
// same bits, over cells of a tenth of a pixel to several pixels across (the views above at image
// sizes 6 to 64), under both fill rules, for the regular and cell-face integrators, the
// pre-integration table's float path (whose fragments step from the first of their polygon) and
// coherent projection, at several band heights, on 2 threads against cell listing on 1.
TEST(BandListing, CentreListingGivesTheFragmentsOfCellListing) {
    const Volume volume = blocky_volume();
    int drawn = 0, fewer = 0, compared = 0;
    for_each_listing_spec(
        volume, {6, 13, 37, 64}, [&](const RenderSpec &s, int size, const std::string &what) {
            auto render = [&](const ProjectOptions &options) { return render_listed(s, volume, options); };
            // The oracle at the same band height: the table's float path steps each
            // fragment from its polygon's first in the band, so its bits depend on the
            // bands (never on the threads).
            for (int rows : {1, 5, 16}) {
                ProjectOptions cells;
                cells.centre_listing = CentreListing::never;
                cells.band_rows = rows;
                cells.threads = 1;
                const Frame oracle = render(cells);
                drawn += rows == 16 && oracle.stats.fragments > 0;
                ProjectOptions centres = cells;
                centres.centre_listing = CentreListing::always;
                centres.threads = 2;
                const Frame f = render(centres);
                expect_same(oracle, f, fmt::format("{} rows {}", what, rows), false);
                ++compared;
                // One band of 16 rows or more: each cell counted once, so the counts compare.
                if (rows == 16 && size == 6) fewer += f.stats.cells_visited < oracle.stats.cells_visited;
            }
        });
    EXPECT_EQ(compared, 4 * 2 * 10 * 4 * 3);
    EXPECT_GE(drawn, 4 * 2 * 10 * 4 - 8);  // nearly every render draws something: not vacuous
    // Cells of about a tenth of a pixel: most cover no centre and are not visited, in most of the
    // 80 renders (a view from inside the volume or zoomed in has cells of a pixel or more).
    EXPECT_GE(fewer, 64);
}

// A listed cell's coverage from its corner 0 and the template's grid (quick_coverage), against
// testing every listed cell with all its corners: the same image, fragments, steps and cell counts
// under cell and centre listing, over cells of a fifth of a pixel to a few pixels across, under
// both fill rules, for the regular and cell-face integrators, the pre-integration table's float
// path and coherent projection, at two band heights and thread counts. Most cells of a pixel or
// less must take the quick path, or the comparison would say little.
TEST(BandListing, CoverageFromCornerZeroGivesTheBitsOfAllCorners) {
    const Volume volume = blocky_volume();
    std::int64_t quick = 0, tested = 0;
    int compared = 0;
    for_each_listing_spec(volume, {6, 24, 64}, [&](const RenderSpec &s, int size, const std::string &what) {
        const bool shading = s.algorithm.preset == Preset::coherent_projection;
        auto render = [&](const ProjectOptions &options) { return render_listed(s, volume, options); };
        for (CentreListing listing : {CentreListing::never, CentreListing::always})
            for (auto [rows, threads] : {std::pair{5, 2}, std::pair{16, 1}}) {
                ProjectOptions all;
                all.centre_listing = listing;
                all.band_rows = rows;
                all.threads = threads;
                all.quick_coverage = false;
                ProjectOptions::ListingCounts counts{-1, -1};
                ProjectOptions corner0 = all;
                corner0.quick_coverage = true;
                corner0.listing_counts = &counts;
                const Frame oracle = render(all);
                const Frame f = render(corner0);
                expect_same(oracle, f,
                            fmt::format("{} {} rows {}", what,
                                        listing == CentreListing::never ? "cells" : "centres", rows));
                ++compared;
                ASSERT_GE(counts.corner0, 0);  // the counts are written
                if (!shading && size <= 24) {
                    quick += counts.corner0;
                    tested += counts.all_corners;
                }
            }
    });
    EXPECT_EQ(compared, 3 * 2 * 10 * 4 * 4);
    // Cells of a pixel or less (sizes 6 and 24 against a grid of 28 x 22 x 18 cells): most take the
    // quick path (measured: 2 654 517 cells from corner 0 against 199 941 from all corners).
    EXPECT_GT(quick, 4 * tested) << quick << " from corner 0, " << tested << " from all corners";
}

}  // namespace
}  // namespace dvr
