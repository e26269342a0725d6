// Contribution metrics of the paper's §5: which cells contribute to a pixel, and how much.
//   absolute contribution of cell i to a pixel, C_cell,i: the front-to-back composite of the cell's
//     steps on that pixel's ray, as if nothing were in front of the cell;
//   additive contribution: (1 - a_acc,old) C_cell,i, with a_acc,old the accumulated alpha in front of
//     the cell (at its first step). Over a pixel the additive contributions sum to its final colour.
// A cell *contributes* to a pixel when its absolute RGBA there is not zero in some channel, so whether
// a renderer skips transparent cells or emits their zero-alpha steps changes no contribution metric.
// Accumulators: a cell's composite is float64 over the steps' float32 RGBA; statistics are float64.
#pragma once

#include <array>
#include <cstdint>
#include <glm/glm.hpp>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/image.h"
#include "software/composite_event.h"

namespace dvr {

inline constexpr double kUndefined = std::numeric_limits<double>::quiet_NaN();

// ---- pixel probe --------------------------------------------------------------------------------

// One contributing cell of a probed pixel.
struct CellContribution {
    glm::ivec3 cell{0};
    double t_front = 0.0;                // the cell's part of the ray: t_front of its first step,
    double t_back = 0.0;                 // t_back of its last
    int steps = 0;                       // composite steps in the cell (1 for a cell segment or a splat)
    glm::dvec4 absolute{0.0};            // C_cell,i
    glm::dvec4 accumulated_before{0.0};  // the pixel's accumulated RGBA in front of the cell
    glm::dvec4 additive() const { return (1.0 - accumulated_before.w) * absolute; }
};

struct PixelProbeResult {
    glm::ivec2 pixel{0};
    int steps = 0;                // composite steps of the pixel, zero-alpha ones included
    int cells_with_steps = 0;     // cells holding at least one step (contributing or not)
    double t_entry = kUndefined;  // the ray's entry into the volume box; undefined without steps
    glm::dvec4 composite{0.0};    // the pixel's accumulated RGBA after its last step (float32, as composited)
    std::vector<CellContribution> contributions;  // the contributing cells, front to back

    glm::dvec4 additive_sum() const;  // sum of the additive contributions (float64)
    // {"pixel", "steps", "cells_with_steps", "t_entry", "composite", "additive_sum", "cells": [{"cell",
    //  "t_front", "t_back", "steps", "absolute", "additive", "accumulated_before"}]}
    nlohmann::json to_json() const;
    // Reads to_json()'s output back (e.g. from probes.json); to_json(from_json(j)) == j.
    static PixelProbeResult from_json(const nlohmann::json &json);
};

// probes.csv and probe.csv: a row per contributing cell of each probe, front to back: pixel_x,
// pixel_y, order, cell_i, cell_j, cell_k, t_front, t_back, steps, absolute_r..a, additive_r..a
// (numbers to 17 significant digits, so they read back exactly; nan where undefined).
std::string pixel_probe_csv(const std::vector<PixelProbeResult> &probes);

// The pixel probe for a list of pixels (all inside the image; the caller checks). Repeated pixels
// share one record.
class PixelProbe {
  public:
    PixelProbe(const std::vector<glm::ivec2> &pixels, int width, int height);

    // Records the step if its pixel is probed. Each probed pixel's record is touched by the thread
    // that delivers that pixel's events only.
    void on_step(const CompositeEvent &event) {
        const int slot = slot_of_pixel_[static_cast<std::size_t>(event.y) * width_ + event.x];
        if (slot >= 0) record(slots_[slot], event);
    }
    // After rendering: closes every pixel's last cell. Call once, before results().
    void finish();
    // One result per requested pixel, in request order.
    std::vector<PixelProbeResult> results() const;

  private:
    struct Slot {
        PixelProbeResult result;
        CellContribution open;  // the cell of the latest step, still collecting steps
        bool has_open = false;
    };
    void record(Slot &slot, const CompositeEvent &event);
    static void close(Slot &slot);

    int width_;
    std::vector<int> slot_of_pixel_;  // width * height, -1 where not probed
    std::vector<Slot> slots_;
    std::vector<int> request_slots_;  // slot of each requested pixel
};

// ---- one cell on every pixel (cell probe, data probe) ------------------------------------------

class CellContributionMap {
  public:
    CellContributionMap(const glm::ivec3 &cell, int width, int height);

    const glm::ivec3 &cell() const { return cell_; }
    int width() const { return width_; }
    int height() const { return height_; }

    // One step that lies in cell() (the caller checks event.cell == cell()). A cell's steps on one
    // ray are consecutive (cells are convex), so they composite here front to back.
    void on_step(const CompositeEvent &event) {
        Entry &entry = entries_[static_cast<std::size_t>(event.y) * width_ + event.x];
        if (entry.steps == 0) entry.alpha_before = event.accumulated_before.w;
        entry.absolute += (1.0 - entry.absolute.w) * glm::dvec4(event.absolute);
        ++entry.steps;
    }

    bool contributes(int x, int y) const;
    glm::dvec4 absolute(int x, int y) const { return entry(x, y).absolute; }
    glm::dvec4 additive(int x, int y) const {
        return (1.0 - entry(x, y).alpha_before) * entry(x, y).absolute;
    }
    int steps(int x, int y) const { return entry(x, y).steps; }
    std::int64_t contributing_pixel_count() const;

  private:
    struct Entry {
        glm::dvec4 absolute{0.0};
        double alpha_before = 0.0;  // a_acc,old at the cell's first step on this pixel
        int steps = 0;
    };
    const Entry &entry(int x, int y) const { return entries_[static_cast<std::size_t>(y) * width_ + x]; }

    glm::ivec3 cell_;
    int width_, height_;
    std::vector<Entry> entries_;  // width * height
};

// ---- cell probe ---------------------------------------------------------------------------------

// Statistics of one channel over the pixels a cell contributes to. The standard deviation is the
// population one (divided by the pixel count), from a second pass about the average; float64, pixels
// in row-major order, so the result is the same for any thread count. Undefined (NaN, JSON null)
// when the cell contributes to no pixel.
struct ChannelStatistics {
    double average = kUndefined;
    double min = kUndefined;
    double max = kUndefined;
    double standard_deviation = kUndefined;
};
struct RgbaStatistics {
    std::array<ChannelStatistics, 4> channels;  // r, g, b, a
    nlohmann::json to_json() const;             // {"r": {"average", "min", "max", "standard_deviation"}, ...}
};

// The spread of a cell's contribution over the pixels, weighted by its additive alpha w(x, y) (the
// opacity the cell actually adds to each pixel). Pixel (x, y)'s position is its centre (x + 0.5, y + 0.5)
// in pixel units.
//   centroid: sum w p / sum w;
//   radius: sqrt(sum w |p - centroid|^2 / sum w), the weighted RMS distance from the centroid (0 for
//     one pixel);
//   coefficient_of_variation: the population standard deviation of w over the contributing pixels
//     divided by its average (0: the cell adds the same opacity everywhere it contributes);
//   lower, upper: the bounding rectangle of the contributing pixels, inclusive.
// Centroid and radius are undefined when sum w = 0, the coefficient when the average is 0.
struct ContributionSpread {
    double total_additive_alpha = 0.0;  // sum w
    glm::dvec2 centroid{kUndefined};
    double radius = kUndefined;
    double coefficient_of_variation = kUndefined;
    glm::ivec2 lower{0}, upper{-1};
};

struct CellProbeResult {
    glm::ivec3 cell{0};
    std::int64_t pixel_count = 0;  // pixels the cell contributes to
    RgbaStatistics absolute;
    RgbaStatistics additive;
    ContributionSpread spread;
    nlohmann::json to_json() const;
    // Reads to_json()'s output back; to_json(from_json(j)) == j.
    static CellProbeResult from_json(const nlohmann::json &json);
};

CellProbeResult cell_probe(const CellContributionMap &map);

// ---- data probe ---------------------------------------------------------------------------------

// The data probe of cell number `index`: the cell's contribution on every pixel, NaN where it does not
// contribute. Layers, in order: data_probe<N>_absolute and data_probe<N>_additive (the alpha channel:
// opacity is what the paper's probes show and is defined for any transfer function colour), then
// data_probe<N>_absolute_<r|g|b|a> and data_probe<N>_additive_<r|g|b|a>.
std::vector<Layer> data_probe_layers(const CellContributionMap &map, int index);

// "" when a cell probe lights enough pixels; otherwise the warning its files and stderr carry: it
// lights no pixel, or fewer than one in a thousand of the image's (probably not the cell meant).
std::string few_pixels_warning(const glm::ivec3 &cell, std::int64_t pixels, std::int64_t image_pixels);

// "" when a pixel probe has a contributing cell; otherwise the warning its files and stderr carry.
std::string no_contribution_warning(const PixelProbeResult &probe);

}  // namespace dvr
