// Orthographic bands list their cells from the grid projection's affine map instead of reading
// bins, and polygons that cannot cover a pixel centre are not scan converted: the same cells in the
// same order, the same fragments, so the same bits. The oracles are the binning path itself
// (ProjectOptions::bin_orthographic) and scan converting every polygon (cull_polygons false), over views that put the grid's axes on and off the screen's
// axes, cut the volume by the eye plane, leave parts of it off the image, and over bricks that are
// transparent, opaque and mixed; the images, fragments, steps and cell counts must agree exactly,
// for any band height and thread count.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cstring>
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
    for (int size : {6, 13, 37, 64})
        for (FillRule rule : {FillRule::exact, FillRule::top_left}) {
            int view = 0;
            for (RenderSpec spec : orthographic_views(volume, Preset::raycast)) {
                spec.view.width = size;
                spec.view.height = size - 3;
                spec.view.finalize();
                spec.algorithm.fill_rule = rule;
                RenderSpec cellface = test::base_spec(volume, Preset::raycast_cellface, Projection::orthographic,
                                                      spec.view.eye - spec.view.target, size);
                cellface.view = spec.view;
                cellface.algorithm.fill_rule = rule;
                RenderSpec table = cellface;
                table.algorithm.cell_face_rule = CellFaceRule::preintegrated_table;
                table.algorithm.preintegration_arithmetic = PreintegrationArithmetic::float32;
                RenderSpec coherent = spec;
                coherent.algorithm = preset_defaults(Preset::coherent_projection);
                coherent.algorithm.fill_rule = rule;
                const std::string what = fmt::format("size {} {} view {}", size, to_string(rule), view++);
                for (const RenderSpec *s : {&spec, &cellface, &table, &coherent}) {
                    const bool shading = s == &coherent;
                    auto render = [&](const ProjectOptions &options) {
                        return shading ? project_polygon_scan_conversion(*s, volume, options)
                                       : project_volume_scan_conversion(*s, volume, options);
                    };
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
                        expect_same(oracle, f, fmt::format("{} {}{} rows {}", what, s == &table ? "table " : "",
                                                           to_string(s->algorithm.preset), rows), false);
                        ++compared;
                        // One band of 16 rows or more: each cell counted once, so the counts compare.
                        if (rows == 16 && size == 6) fewer += f.stats.cells_visited < oracle.stats.cells_visited;
                    }
                }
            }
        }
    EXPECT_EQ(compared, 4 * 2 * 10 * 4 * 3);
    EXPECT_GE(drawn, 4 * 2 * 10 * 4 - 8);  // nearly every render draws something: not vacuous
    // Cells of about a tenth of a pixel: most cover no centre and are not visited, in most of the
    // 80 renders (a view from inside the volume or zoomed in has cells of a pixel or more).
    EXPECT_GE(fewer, 64);
}

}  // namespace
}  // namespace dvr
