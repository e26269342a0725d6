// Contribution metrics on hand-built event streams: the pixel probe's cells front to back, absolute
// contribution = the cell's own composite, additive contributions summing to the pixel's colour; the
// cell probe's statistics and spread against direct computation; the data probe's layers; the same
// results whatever threads deliver the pixels.
#include "compare/contribution_metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>
#include <thread>

#include "compare/collectors.h"
#include "composite_stream.h"

namespace dvr {
namespace {

using testing::make_pixel_stream;
using testing::PixelStream;
using testing::StepSpec;

// A ray through `cells` cells along +x with `steps_per_cell[c]` regular samples of dt each; cells in
// `transparent` have zero-alpha samples. Colours and alphas from a fixed seed.
std::vector<StepSpec> regular_ray(const std::vector<int> &steps_per_cell, const std::vector<int> &transparent,
                                  double t_entry, double dt, unsigned seed,
                                  glm::ivec3 first_cell = glm::ivec3(0, 1, 2)) {
    std::mt19937 random(seed);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    std::vector<StepSpec> steps;
    double t = t_entry;
    for (std::size_t c = 0; c < steps_per_cell.size(); ++c) {
        const bool clear =
            std::find(transparent.begin(), transparent.end(), static_cast<int>(c)) != transparent.end();
        for (int k = 0; k < steps_per_cell[c]; ++k) {
            const glm::vec4 sample(unit(random), unit(random), unit(random),
                                   clear ? 0.0f : 0.3f * unit(random));
            steps.push_back({first_cell + glm::ivec3(static_cast<int>(c), 0, 0), t, t + dt, sample, 0});
            t += dt;
        }
    }
    return steps;
}

// Oracle for one cell: C = sum_k prod_{j<k} (1 - a_j) c_k over the cell's events, in double (the
// product form, not the collector's running update).
glm::dvec4 own_composite(const std::vector<CompositeEvent> &events) {
    glm::dvec4 sum(0.0);
    double transmittance = 1.0;
    for (const CompositeEvent &e : events) {
        sum += transmittance * glm::dvec4(e.absolute);
        transmittance *= 1.0 - e.absolute.w;
    }
    return sum;
}

// The events of each consecutive run of one cell.
std::vector<std::vector<CompositeEvent>> runs_by_cell(const std::vector<CompositeEvent> &events) {
    std::vector<std::vector<CompositeEvent>> runs;
    for (const CompositeEvent &e : events) {
        if (runs.empty() || runs.back().back().cell != e.cell) runs.emplace_back();
        runs.back().push_back(e);
    }
    return runs;
}

TEST(PixelProbe, CellsFrontToBackWithOwnAndAdditiveContributions) {
    const std::vector<int> steps_per_cell = {3, 1, 4, 2, 2, 3, 1, 4};
    const std::vector<int> transparent = {2, 5};
    const PixelStream stream =
        make_pixel_stream(3, 1, 0.75, regular_ray(steps_per_cell, transparent, 0.75, 0.3, 7));
    // Another pixel's events must not enter the probe.
    const PixelStream other = make_pixel_stream(2, 1, 0.75, regular_ray({2, 2}, {}, 0.75, 0.3, 8));

    PixelProbe probe({{3, 1}}, 5, 4);
    for (const CompositeEvent &e : other.events) probe.on_step(e);
    for (const CompositeEvent &e : stream.events) probe.on_step(e);
    probe.finish();
    const std::vector<PixelProbeResult> results = probe.results();
    ASSERT_EQ(results.size(), 1u);
    const PixelProbeResult &r = results[0];

    EXPECT_EQ(r.pixel, glm::ivec2(3, 1));
    EXPECT_EQ(r.steps, 20);
    EXPECT_EQ(r.cells_with_steps, 8);
    EXPECT_EQ(r.t_entry, 0.75);
    // The two transparent cells do not contribute and are not listed.
    ASSERT_EQ(r.contributions.size(), 6u);

    const auto runs = runs_by_cell(stream.events);
    ASSERT_EQ(runs.size(), 8u);
    std::size_t listed = 0;
    for (std::size_t c = 0; c < runs.size(); ++c) {
        if (std::find(transparent.begin(), transparent.end(), static_cast<int>(c)) != transparent.end())
            continue;
        const CellContribution &got = r.contributions[listed++];
        const auto &run = runs[c];
        EXPECT_EQ(got.cell, run.front().cell);
        EXPECT_EQ(got.steps, static_cast<int>(run.size()));
        EXPECT_EQ(got.t_front, run.front().t_front);
        EXPECT_EQ(got.t_back, run.back().t_back);
        // Absolute = the cell's own composite. Both are float64 over the same float32 inputs, in a
        // different order of operations: they agree to a few ulps of 1, far inside 1e-12.
        const glm::dvec4 absolute = own_composite(run);
        // Additive, independently: the sum of the steps' own additive terms (1 - A_before,k) c_k, with
        // the float32 accumulated alpha of each step. Equal to (1 - a_acc,old) C_cell in exact
        // arithmetic; the float32 accumulator rounds each of at most 4 steps by 2^-24 relative, so 1e-6.
        glm::dvec4 additive(0.0);
        for (const CompositeEvent &e : run)
            additive += (1.0 - double(e.accumulated_before.w)) * glm::dvec4(e.absolute);
        for (int ch = 0; ch < 4; ++ch) {
            EXPECT_NEAR(got.absolute[ch], absolute[ch], 1e-12) << "cell " << c << " channel " << ch;
            EXPECT_NEAR(got.additive()[ch], additive[ch], 1e-6) << "cell " << c << " channel " << ch;
            EXPECT_EQ(got.accumulated_before[ch], double(run.front().accumulated_before[ch]));
        }
    }
    // The additive contributions sum to the pixel's final colour. The colour is the float32
    // compositor's: each of 20 steps rounds two operations by at most 2^-24 (6e-8) relative on values
    // <= 1, so it is within 20 * 2 * 6e-8 = 2.4e-6 of the exact sum; 1e-5 leaves room.
    const glm::dvec4 sum = r.additive_sum();
    for (int ch = 0; ch < 4; ++ch) {
        EXPECT_NEAR(sum[ch], double(stream.composite[ch]), 1e-5) << "channel " << ch;
        EXPECT_EQ(r.composite[ch], double(stream.composite[ch]));
    }
    EXPECT_GT(stream.composite.w, 0.5f);  // the test has substance: much opacity, much attenuation

    const nlohmann::json json = r.to_json();
    EXPECT_EQ(json["cells"].size(), 6u);
    EXPECT_EQ(json["cells"][0]["cell"], nlohmann::json({0, 1, 2}));
    EXPECT_EQ(json["cells"][2]["cell"], nlohmann::json({3, 1, 2}));
    EXPECT_NEAR(json["additive_sum"][3].get<double>(), double(stream.composite.w), 1e-5);
}

TEST(PixelProbe, UnprobedPixelAndRepeatedRequests) {
    PixelProbe probe({{1, 0}, {0, 0}, {1, 0}}, 2, 1);
    const PixelStream stream = make_pixel_stream(1, 0, 0.0, regular_ray({1, 1}, {}, 0.0, 1.0, 3));
    for (const CompositeEvent &e : stream.events) probe.on_step(e);
    probe.finish();
    const auto results = probe.results();
    ASSERT_EQ(results.size(), 3u);
    EXPECT_EQ(results[0].contributions.size(), 2u);
    EXPECT_EQ(results[2].to_json(), results[0].to_json());
    // A pixel with no step: nothing contributes, t_entry undefined (JSON null).
    EXPECT_EQ(results[1].steps, 0);
    EXPECT_TRUE(results[1].contributions.empty());
    EXPECT_TRUE(results[1].to_json()["t_entry"].is_null());
}

// ---- cell and data probes -----------------------------------------------------------------------

constexpr int kWidth = 5, kHeight = 4;
const glm::ivec3 kProbed(2, 3, 4);

// Per pixel: a few cells in front, then (on some pixels) the probed cell with 1..3 steps, then more
// cells behind. Pixel (4, 3) holds only transparent steps in the probed cell: covered, not contributing.
std::vector<PixelStream> probe_streams() {
    std::vector<PixelStream> streams;
    std::mt19937 random(11);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    for (int y = 0; y < kHeight; ++y) {
        for (int x = 0; x < kWidth; ++x) {
            std::vector<StepSpec> steps;
            double t = 1.0 + 0.1 * x;
            const int front = (x + 2 * y) % 4;
            for (int c = 0; c < front; ++c, t += 0.5) {
                steps.push_back({glm::ivec3(c, 3, 4) - glm::ivec3(4, 0, 0), t, t + 0.5,
                                 glm::vec4(unit(random), unit(random), unit(random), 0.4f * unit(random)),
                                 0});
            }
            const bool covers = (x + y) % 3 != 0;
            if (covers) {
                const int n = 1 + (x * y) % 3;
                const bool clear = x == 4 && y == 3;
                for (int k = 0; k < n; ++k, t += 0.25) {
                    steps.push_back({kProbed, t, t + 0.25,
                                     glm::vec4(unit(random), unit(random), unit(random),
                                               clear ? 0.0f : 0.5f * unit(random)),
                                     0});
                }
            }
            for (int c = 0; c < 2; ++c, t += 0.5) {
                steps.push_back({glm::ivec3(3 + c, 3, 4), t, t + 0.5,
                                 glm::vec4(unit(random), unit(random), unit(random), 0.4f * unit(random)),
                                 0});
            }
            streams.push_back(make_pixel_stream(x, y, 1.0 + 0.1 * x, steps));
        }
    }
    return streams;
}

struct Expected {
    std::map<std::pair<int, int>, std::pair<glm::dvec4, glm::dvec4>>
        per_pixel;  // (x, y) -> (absolute, additive)
};

// The probed cell's contributions, straight from the events.
Expected expected_contributions(const std::vector<PixelStream> &streams) {
    Expected out;
    for (const PixelStream &s : streams) {
        std::vector<CompositeEvent> run;
        for (const CompositeEvent &e : s.events) {
            if (e.cell == kProbed) run.push_back(e);
        }
        if (run.empty()) continue;
        const glm::dvec4 absolute = own_composite(run);
        if (absolute == glm::dvec4(0.0)) continue;
        const glm::dvec4 additive = (1.0 - double(run.front().accumulated_before.w)) * absolute;
        out.per_pixel[{run.front().x, run.front().y}] = {absolute, additive};
    }
    return out;
}

TEST(CellProbe, StatisticsAgainstDirectComputation) {
    const std::vector<PixelStream> streams = probe_streams();
    CellContributionMap map(kProbed, kWidth, kHeight);
    for (const PixelStream &s : streams) {
        for (const CompositeEvent &e : s.events) {
            if (e.cell == kProbed) map.on_step(e);
        }
    }
    const Expected expected = expected_contributions(streams);
    ASSERT_GE(expected.per_pixel.size(), 8u);
    EXPECT_FALSE(map.contributes(4, 3));
    EXPECT_EQ(map.steps(4, 3), 1 + (4 * 3) % 3);

    const CellProbeResult probe = cell_probe(map);
    EXPECT_EQ(probe.cell, kProbed);
    EXPECT_EQ(probe.pixel_count, static_cast<std::int64_t>(expected.per_pixel.size()));

    // Direct: one pass with sums of squares (var = E[x^2] - E[x]^2), a different formula from the
    // collector's two passes. Values are in [0, 1] and n < 20, so cancellation costs at most a few
    // ulps of 1: 1e-12 (the standard deviation, a square root, gets 1e-7: sqrt near 0 amplifies).
    const double n = static_cast<double>(expected.per_pixel.size());
    for (int which = 0; which < 2; ++which) {
        const RgbaStatistics &stats = which == 0 ? probe.absolute : probe.additive;
        for (int ch = 0; ch < 4; ++ch) {
            double sum = 0.0, squares = 0.0, lo = 1e300, hi = -1e300;
            for (const auto &[pixel, values] : expected.per_pixel) {
                const double v = (which == 0 ? values.first : values.second)[ch];
                sum += v;
                squares += v * v;
                lo = std::min(lo, v);
                hi = std::max(hi, v);
            }
            const double average = sum / n;
            const double deviation = std::sqrt(std::max(0.0, squares / n - average * average));
            EXPECT_NEAR(stats.channels[ch].average, average, 1e-12);
            EXPECT_NEAR(stats.channels[ch].min, lo, 1e-12);
            EXPECT_NEAR(stats.channels[ch].max, hi, 1e-12);
            EXPECT_NEAR(stats.channels[ch].standard_deviation, deviation, 1e-7);
        }
    }

    // Spread: additive-alpha-weighted centroid and RMS radius of the pixel centres, CV of that alpha.
    double total = 0.0, cx = 0.0, cy = 0.0, sum = 0.0, squares = 0.0;
    glm::ivec2 lower(100), upper(-1);
    for (const auto &[pixel, values] : expected.per_pixel) {
        const double w = values.second.w;
        total += w;
        cx += w * (pixel.first + 0.5);
        cy += w * (pixel.second + 0.5);
        sum += w;
        squares += w * w;
        lower = glm::min(lower, glm::ivec2(pixel.first, pixel.second));
        upper = glm::max(upper, glm::ivec2(pixel.first, pixel.second));
    }
    cx /= total;
    cy /= total;
    double second = 0.0;
    for (const auto &[pixel, values] : expected.per_pixel) {
        const double dx = pixel.first + 0.5 - cx, dy = pixel.second + 0.5 - cy;
        second += values.second.w * (dx * dx + dy * dy);
    }
    const double average = sum / n;
    const double cv = std::sqrt(squares / n - average * average) / average;
    EXPECT_NEAR(probe.spread.total_additive_alpha, total, 1e-12);
    // Pixel coordinates are at most 5: 1e-12 is still thousands of ulps.
    EXPECT_NEAR(probe.spread.centroid.x, cx, 1e-12);
    EXPECT_NEAR(probe.spread.centroid.y, cy, 1e-12);
    EXPECT_NEAR(probe.spread.radius, std::sqrt(second / total), 1e-9);
    EXPECT_NEAR(probe.spread.coefficient_of_variation, cv, 1e-7);
    EXPECT_EQ(probe.spread.lower, lower);
    EXPECT_EQ(probe.spread.upper, upper);
    EXPECT_GT(probe.spread.radius, 0.5);  // spread over several pixels
}

TEST(CellProbe, NoContributionIsUndefined) {
    CellContributionMap map(kProbed, 3, 3);
    const CellProbeResult probe = cell_probe(map);
    EXPECT_EQ(probe.pixel_count, 0);
    EXPECT_TRUE(std::isnan(probe.absolute.channels[0].average));
    EXPECT_TRUE(std::isnan(probe.spread.radius));
    const nlohmann::json json = probe.to_json();
    EXPECT_TRUE(json["additive"]["a"]["max"].is_null());
    EXPECT_TRUE(json["spread"]["centroid"][0].is_null());
}

TEST(DataProbe, LayersHoldTheCellsContributionAndNaNElsewhere) {
    const std::vector<PixelStream> streams = probe_streams();
    CellContributionMap map(kProbed, kWidth, kHeight);
    for (const PixelStream &s : streams) {
        for (const CompositeEvent &e : s.events) {
            if (e.cell == kProbed) map.on_step(e);
        }
    }
    const std::vector<Layer> layers = data_probe_layers(map, 1);
    const char *names[] = {"data_probe1_absolute",   "data_probe1_additive",   "data_probe1_absolute_r",
                           "data_probe1_absolute_g", "data_probe1_absolute_b", "data_probe1_absolute_a",
                           "data_probe1_additive_r", "data_probe1_additive_g", "data_probe1_additive_b",
                           "data_probe1_additive_a"};
    ASSERT_EQ(layers.size(), 10u);
    for (int l = 0; l < 10; ++l) EXPECT_EQ(layers[l].name, names[l]);
    const Expected expected = expected_contributions(streams);
    for (int y = 0; y < kHeight; ++y) {
        for (int x = 0; x < kWidth; ++x) {
            const auto it = expected.per_pixel.find({x, y});
            if (it == expected.per_pixel.end()) {
                for (const Layer &layer : layers)
                    EXPECT_TRUE(std::isnan(layer.at(x, y))) << layer.name << " " << x << "," << y;
                continue;
            }
            const auto &[absolute, additive] = it->second;
            // float layers of float64 values: rounded once, 6e-8 relative on values <= 1.
            EXPECT_NEAR(layers[0].at(x, y), absolute.w, 1e-7);
            EXPECT_NEAR(layers[1].at(x, y), additive.w, 1e-7);
            for (int ch = 0; ch < 4; ++ch) {
                EXPECT_NEAR(layers[2 + ch].at(x, y), absolute[ch], 1e-7);
                EXPECT_NEAR(layers[6 + ch].at(x, y), additive[ch], 1e-7);
            }
            EXPECT_EQ(layers[0].at(x, y), layers[5].at(x, y));
            EXPECT_EQ(layers[1].at(x, y), layers[9].at(x, y));
        }
    }
}

TEST(MetricCollection, ProbesFromTwoThreadsEqualSerial) {
    RenderSpec spec;
    spec.view.width = kWidth;
    spec.view.height = kHeight;
    spec.metrics.pixel_probe = {{1, 1}, {4, 3}, {2, 0}};
    spec.metrics.cell_probe = {kProbed, glm::ivec3(3, 3, 4)};
    spec.metrics.data_probe = {glm::ivec3(3, 3, 4), kProbed};
    const std::vector<PixelStream> streams = probe_streams();

    auto serial = make_collectors(spec);
    for (const PixelStream &s : streams) {
        for (const CompositeEvent &e : s.events) serial->on_step(e);
    }
    Frame serial_frame;
    serial->finish(serial_frame);

    auto threaded = make_collectors(spec);
    auto run_columns = [&](int parity) {
        for (const PixelStream &s : streams) {
            if (s.events.front().x % 2 != parity) continue;
            for (const CompositeEvent &e : s.events) threaded->on_step(e);
        }
    };
    std::thread even(run_columns, 0), odd(run_columns, 1);
    even.join();
    odd.join();
    Frame threaded_frame;
    threaded->finish(threaded_frame);

    EXPECT_EQ(serial_frame.probes.dump(), threaded_frame.probes.dump());
    ASSERT_EQ(serial_frame.layers.size(), 20u);
    ASSERT_EQ(threaded_frame.layers.size(), 20u);
    for (std::size_t l = 0; l < serial_frame.layers.size(); ++l) {
        const auto &a = serial_frame.layers[l].values, &b = threaded_frame.layers[l].values;
        for (std::size_t p = 0; p < a.size(); ++p) {
            EXPECT_TRUE((std::isnan(a[p]) && std::isnan(b[p])) || a[p] == b[p])
                << serial_frame.layers[l].name;
        }
    }

    const nlohmann::json &probes = serial_frame.probes;
    EXPECT_FALSE(probes.contains("threshold"));
    ASSERT_EQ(probes["pixel_probe"].size(), 3u);
    ASSERT_EQ(probes["cell_probe"].size(), 2u);
    ASSERT_EQ(probes["data_probe"].size(), 2u);
    EXPECT_EQ(probes["data_probe"][1]["cell"], nlohmann::json({2, 3, 4}));
    EXPECT_EQ(serial_frame.layers[10].name, "data_probe1_absolute");
    // The cell probe and data probe of the same cell agree (they share one map).
    EXPECT_EQ(probes["cell_probe"][0]["pixel_count"], probes["data_probe"][1]["pixel_count"]);
    EXPECT_EQ(serial->cell_probe_results()[0].pixel_count,
              static_cast<std::int64_t>(expected_contributions(streams).per_pixel.size()));
    // The probes read back from their JSON, also through text (as from probes.json).
    for (const nlohmann::json &j : probes["pixel_probe"]) {
        EXPECT_EQ(PixelProbeResult::from_json(j).to_json(), j);
        EXPECT_EQ(PixelProbeResult::from_json(nlohmann::json::parse(j.dump())).to_json().dump(), j.dump());
    }
    for (const nlohmann::json &j : probes["cell_probe"]) {
        EXPECT_EQ(CellProbeResult::from_json(j).to_json(), j);
        EXPECT_EQ(CellProbeResult::from_json(nlohmann::json::parse(j.dump())).to_json().dump(), j.dump());
    }
    CellContributionMap empty(kProbed, 2, 2);
    const nlohmann::json undefined = cell_probe(empty).to_json();
    EXPECT_EQ(CellProbeResult::from_json(undefined).to_json(), undefined);
    // Every probed pixel: additive contributions sum to its colour (tolerance as above, fewer steps).
    for (const PixelProbeResult &r : serial->pixel_probe_results()) {
        const PixelStream &s = streams[static_cast<std::size_t>(r.pixel.y) * kWidth + r.pixel.x];
        for (int ch = 0; ch < 4; ++ch) EXPECT_NEAR(r.additive_sum()[ch], double(s.composite[ch]), 1e-5);
    }
}

}  // namespace
}  // namespace dvr
