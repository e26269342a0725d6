// The base algorithm of the paper (§4): procedure *project* visits the cells in exact front-to-back
// visibility order and, for each cell, procedure *composite sub-volume* decomposes it into projected
// polygons (core/cell_geometry.h), scan converts them (software/scan_converter.h) and lets the
// integrator of the spec's sampling pattern integrate between the front and back points at every
// covered pixel; the compositor accumulates front to back and emits one event per step.
//
// Work is split into horizontal bands of the image, each rendered by one task from its own list of
// cells in visibility order, so every pixel sees the same sequence of operations for any number of
// threads: the result is the same bits. Orthographic bands list their cells from the grid
// projection's affine map as they go (memory independent of the volume's size); perspective bands
// read bins of 4 bytes per (visible cell, band) made before compositing.
#pragma once

#include "core/frame.h"
#include "core/spec.h"
#include "core/volume.h"
#include "core/cell_geometry.h"
#include "core/classification.h"
#include "core/cell_walk.h"
#include "software/composite_event.h"

#include <functional>
#include <vector>

namespace dvr {

// How orthographic bands list their cells (the same fragments in the same order either way):
// cell by cell over the band's strip of the grid, or by the rays of the band's pixel centres, which
// visits only the cells those rays pass near (cells smaller than a pixel mostly cover no centre).
// `automatic` takes the one that visits fewer cells for the work of listing them; `always` lists by
// centres wherever the view allows (a slab not seen nearly edge on).
enum class CentreListing { automatic, never, always };

struct ProjectOptions {
    CompositeObserver *observer = nullptr;  // nullptr: no events (nothing is computed for them)
    int threads = 0;                        // 0: all cores
    int band_rows = 16;                     // rows per band (a task)
    // Orthographic views list each band's cells from the grid projection's affine map; true bins
    // them as perspective views are binned (the same cells in the same order: tests compare the two).
    bool bin_orthographic = false;
    // Polygons that cannot cover a pixel centre are not scan converted; false scan converts every
    // polygon of every cell (the same bits: tests compare the two).
    bool cull_polygons = true;
    CentreListing centre_listing = CentreListing::automatic;
    // Under either listing a cell's coverage comes from its corner 0 and the template's grid where
    // those decide it (most cells a pixel across or smaller); false tests every listed cell with
    // all its corners (the same bits: tests compare the two).
    bool quick_coverage = true;
    // Tests: where not null, receives how the listed cells' coverage was decided.
    struct ListingCounts {
        std::int64_t corner0 = 0;      // from corner 0 (quick_coverage)
        std::int64_t all_corners = 0;  // from all the corners
    };
    ListingCounts *listing_counts = nullptr;
};

// Volume scan conversion of the cell model: presets raycast, raycast_cellface, volume_texture,
// shear_warp and reference.
Frame project_volume_scan_conversion(const RenderSpec &spec, const Volume &volume, const ProjectOptions &options);

// Polygon scan conversion of the cell model (coherent projection): the same cells and projected
// polygons, shaded only at their vertices (core/cell_shading.h) and Gouraud-interpolated over the
// triangles of spec.algorithm.polygonalization. With metrics.vertex_records, the frame keeps the
// per-vertex records.
Frame project_polygon_scan_conversion(const RenderSpec &spec, const Volume &volume, const ProjectOptions &options);

}  // namespace dvr
