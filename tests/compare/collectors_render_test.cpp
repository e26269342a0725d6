// The collectors on a real rendering: the slab (a constant volume viewed along an axis with
// raycast), whose threshold metrics, pixel probe, cell probe and data probe are known by hand, and
// the same results for one thread and two.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "compare/collectors.h"
#include "core/generators.h"
#include "software/render_software.h"

namespace dvr {
namespace {

// A 9^3 constant volume (8 cells per axis, spacing 1, box [0, 8]^3), opacity 0.2 per unit length and
// colour (1, 0.5, 0.25) everywhere, raycast with step 0.25 from the entry, viewed along -z from z = 20
// through a 16x16 image of extent 8: pixel centres lie at x, y = 0.25, 0.75, ..., never on a cell edge.
// Image x runs along +x; image rows run down along -y.
RenderSpec slab_spec() {
    const nlohmann::json document = {
        {"volume", {{"generator", "constant"}, {"size", {9, 9, 9}}, {"value", 1.0}}},
        {"transfer_function",
         {{"points", {{0.0, 1.0, 0.5, 0.25, 0.2}, {2.0, 1.0, 0.5, 0.25, 0.2}}},
          {"opacity_unit_length", 1.0}}},
        {"view",
         {{"projection", "orthographic"},
          {"eye", {4.0, 4.0, 20.0}},
          {"target", {4.0, 4.0, 4.0}},
          {"up", {0.0, 1.0, 0.0}},
          {"width", 16},
          {"height", 16},
          {"extent", 8.0}}},
        {"algorithm", {{"preset", "raycast"}, {"step", 0.25}}},
        {"metrics",
         {{"threshold", {{{"condition", "a >= 0.5"}}, {{"condition", "a >= 0.99"}}}},
          {"pixel_probe", {{8, 8}}},
          {"cell_probe", {{3, 4, 5}}},
          {"data_probe", {{3, 4, 5}}}}}};
    return parse_spec(document, "slab.json", ".");
}

struct Rendered {
    Frame frame;
    std::unique_ptr<MetricCollection> collectors;
};

Rendered render(int threads) {
    RenderSpec spec = slab_spec();
    const Volume volume = generate_volume(spec.volume);
    resolve_with_volume(spec, volume);
    Rendered r;
    r.collectors = make_collectors(spec);
    r.frame = render_software(spec, volume, r.collectors.get(), threads);
    r.collectors->finish(r.frame);
    return r;
}

const Layer &layer(const Frame &frame, const std::string &name) {
    for (const Layer &l : frame.layers) {
        if (l.name == name) return l;
    }
    throw std::runtime_error("no layer " + name);
}

TEST(CollectorsOnTheSlab, ThresholdByHand) {
    const Rendered r = render(2);
    // Each sample stands for dt = 0.25: alpha_k = 1 - 0.8^0.25, and after k samples the accumulated
    // alpha is 1 - 0.8^(k/4): 0.488 after 12, 0.516 after 13. The 13th sample lies at volume distance
    // 12 * 0.25 = 3 (the first is at the entry), in the cell whose interval [3, 4) holds it: the 4th
    // cell entered. The ray enters the box at z = 8, 12 from the eye plane.
    const Layer &cells = layer(r.frame, "threshold0_cells");
    const Layer &eye = layer(r.frame, "threshold0_eye_distance");
    const Layer &volume = layer(r.frame, "threshold0_volume_distance");
    for (int y = 0; y < 16; ++y) {
        for (int x = 0; x < 16; ++x) {
            EXPECT_EQ(cells.at(x, y), 4.0f) << x << "," << y;
            // t is double, stored as float: exact for these quarter-unit positions unless the
            // renderer's entry carries rounding of the face plane (1e-5 covers it).
            EXPECT_NEAR(eye.at(x, y), 15.0, 1e-5) << x << "," << y;
            EXPECT_NEAR(volume.at(x, y), 3.0, 1e-5) << x << "," << y;
        }
    }
    // 32 samples accumulate 1 - 0.8^8 = 0.832 < 0.99: not reached anywhere.
    const Layer &never = layer(r.frame, "threshold1_cells");
    for (float v : never.values) EXPECT_TRUE(std::isnan(v));
    EXPECT_EQ(r.frame.probes["threshold"][1]["not_reached"], 256);
}

TEST(CollectorsOnTheSlab, PixelProbeByHand) {
    const Rendered r = render(2);
    ASSERT_EQ(r.collectors->pixel_probe_results().size(), 1u);
    const PixelProbeResult &probe = r.collectors->pixel_probe_results()[0];
    // Pixel (8, 8) sees the column of cells (4, 3, k), k = 7 down to 0, 4 samples each: a cell's own
    // composite is 1 - (1 - 0.2)^(4 * 0.25) = 0.2, and the n-th cell (from 0) has 1 - 0.8^n in front.
    ASSERT_EQ(probe.contributions.size(), 8u);
    EXPECT_EQ(probe.steps, 32);
    const glm::dvec3 rgb(1.0, 0.5, 0.25);
    for (int n = 0; n < 8; ++n) {
        const CellContribution &c = probe.contributions[n];
        EXPECT_EQ(c.cell, glm::ivec3(4, 3, 7 - n));
        EXPECT_EQ(c.steps, 4);
        EXPECT_NEAR(c.t_front, 12.0 + n, 1e-9);
        EXPECT_NEAR(c.t_back, 13.0 + n, 1e-9);
        // Float32 samples and accumulators: each alpha rounded to about 6e-8 relative, composited in
        // at most 32 steps: 1e-6.
        const double additive = std::pow(0.8, n) * 0.2;
        for (int ch = 0; ch < 3; ++ch) {
            EXPECT_NEAR(c.absolute[ch], rgb[ch] * 0.2, 1e-6);
            EXPECT_NEAR(c.additive()[ch], rgb[ch] * additive, 1e-6);
        }
        EXPECT_NEAR(c.absolute.w, 0.2, 1e-6);
        EXPECT_NEAR(c.additive().w, additive, 1e-6);
    }
    // The additive contributions sum to the rendered pixel (the float32 compositor's, 32 steps of
    // rounding at 6e-8 each: within 1e-5).
    const glm::vec4 pixel = r.frame.image.at(8, 8);
    for (int ch = 0; ch < 4; ++ch) EXPECT_NEAR(probe.additive_sum()[ch], pixel[ch], 1e-5);
    EXPECT_NEAR(pixel.w, 1.0 - std::pow(0.8, 8.0), 1e-5);
}

TEST(CollectorsOnTheSlab, CellAndDataProbeByHand) {
    const Rendered r = render(2);
    // Cell (3, 4, 5) spans x in [3, 4], y in [4, 5]: pixels x 6..7 (centres 3.25, 3.75) and rows 6..7
    // (centres y = 4.75, 4.25). Two cells lie in front of it: additive alpha 0.8^2 * 0.2 = 0.128 on
    // each of its pixels, absolute 0.2.
    ASSERT_EQ(r.collectors->cell_probe_results().size(), 1u);
    const CellProbeResult &probe = r.collectors->cell_probe_results()[0];
    EXPECT_EQ(probe.pixel_count, 4);
    EXPECT_NEAR(probe.absolute.channels[3].average, 0.2, 1e-6);
    EXPECT_NEAR(probe.additive.channels[3].average, 0.128, 1e-6);
    EXPECT_NEAR(probe.additive.channels[0].max, 0.128, 1e-6);
    EXPECT_NEAR(probe.additive.channels[2].min, 0.032, 1e-6);
    // Every pixel gets the same contribution: no deviation beyond float rounding.
    EXPECT_LT(probe.additive.channels[3].standard_deviation, 1e-6);
    EXPECT_NEAR(probe.spread.centroid.x, 7.0, 1e-6);
    EXPECT_NEAR(probe.spread.centroid.y, 7.0, 1e-6);
    EXPECT_NEAR(probe.spread.radius, std::sqrt(0.5), 1e-6);
    EXPECT_LT(probe.spread.coefficient_of_variation, 1e-5);
    EXPECT_EQ(probe.spread.lower, glm::ivec2(6, 6));
    EXPECT_EQ(probe.spread.upper, glm::ivec2(7, 7));

    const Layer &absolute = layer(r.frame, "data_probe0_absolute");
    const Layer &additive = layer(r.frame, "data_probe0_additive");
    const Layer &red = layer(r.frame, "data_probe0_additive_r");
    for (int y = 0; y < 16; ++y) {
        for (int x = 0; x < 16; ++x) {
            const bool covered = x >= 6 && x <= 7 && y >= 6 && y <= 7;
            if (covered) {
                EXPECT_NEAR(absolute.at(x, y), 0.2, 1e-6);
                EXPECT_NEAR(additive.at(x, y), 0.128, 1e-6);
                EXPECT_NEAR(red.at(x, y), 0.128, 1e-6);
            } else {
                EXPECT_TRUE(std::isnan(absolute.at(x, y))) << x << "," << y;
                EXPECT_TRUE(std::isnan(additive.at(x, y))) << x << "," << y;
            }
        }
    }
}

TEST(CollectorsOnTheSlab, SameBitsForOneAndTwoThreads) {
    const Rendered one = render(1), two = render(2);
    EXPECT_EQ(one.frame.probes.dump(), two.frame.probes.dump());
    ASSERT_EQ(one.frame.layers.size(), two.frame.layers.size());
    for (std::size_t l = 0; l < one.frame.layers.size(); ++l) {
        const auto &a = one.frame.layers[l].values, &b = two.frame.layers[l].values;
        ASSERT_EQ(a.size(), b.size());
        for (std::size_t p = 0; p < a.size(); ++p) {
            EXPECT_TRUE((std::isnan(a[p]) && std::isnan(b[p])) || a[p] == b[p]) << one.frame.layers[l].name;
        }
    }
}

// The slab seen from beside it: the image covers x in [8, 16] and the volume ends at x = 8, so no ray
// meets it. The probes say so in their entries (render and probe print the same on stderr).
TEST(CollectorsOnTheSlab, ProbesThatLightNothingSaySo) {
    RenderSpec spec = slab_spec();
    spec.view.eye.x = spec.view.target.x = 12.0;
    spec.view.finalize();
    const Volume volume = generate_volume(spec.volume);
    resolve_with_volume(spec, volume);
    const std::unique_ptr<MetricCollection> collectors = make_collectors(spec);
    Frame frame = render_software(spec, volume, collectors.get(), 1);
    collectors->finish(frame);
    EXPECT_EQ(frame.probes["pixel_probe"][0].value("warning", ""),
              "pixel (8, 8) has no contributing cell (its ray misses the volume or sees only transparent cells)");
    EXPECT_EQ(frame.probes["cell_probe"][0].value("warning", ""),
              "cell (3, 4, 5) lights no pixel of the image (it is transparent, hidden or outside the view)");
    EXPECT_EQ(frame.probes["data_probe"][0].value("warning", ""), frame.probes["cell_probe"][0]["warning"]);
    // Where the probes do light pixels (the slab seen whole), no warning.
    const Rendered seen = render(1);
    for (const char *kind : {"pixel_probe", "cell_probe", "data_probe"})
        EXPECT_FALSE(seen.frame.probes[kind][0].contains("warning")) << kind;
}

}  // namespace
}  // namespace dvr
