// Threshold metrics (docs/rendering-model.md (11)) on hand-built event streams: the slab's closed form, "not reached",
// `on: sample`, zero-alpha steps, and the same layers whatever threads deliver the pixels.
#include "compare/threshold_metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <thread>

#include "compare/collectors.h"
#include "composite_stream.h"
#include "core/error.h"

namespace dvr {
namespace {

using testing::make_pixel_stream;
using testing::make_slab_stream;
using testing::PixelStream;
using testing::StepSpec;

RenderSpec spec_with(int width, int height) {
    RenderSpec spec;
    spec.view.width = width;
    spec.view.height = height;
    return spec;
}

void feed(CompositeObserver &observer, const PixelStream &stream) {
    for (const CompositeEvent &e : stream.events) observer.on_step(e);
}

// Slab of n equal steps of alpha a: the accumulated alpha after k steps is 1 - (1 - a)^k, so the first
// step where a >= threshold holds is k* = ceil(ln(1 - threshold) / ln(1 - a)).
TEST(ThresholdMetric, SlabClosedForm) {
    struct Case {
        float alpha;
        double threshold;
    };
    const Case cases[] = {{0.1f, 0.5}, {0.05f, 0.11}, {0.2f, 0.9}, {0.3f, 0.2}, {0.01f, 0.31}};
    const double t_entry = 2.25, length = 0.5;
    const int n = 200;
    for (const Case &c : cases) {
        const int k_star = static_cast<int>(std::ceil(std::log(1.0 - c.threshold) / std::log(1.0 - c.alpha)));
        // The closed form is in double, the compositor in float: keep the crossing clear of the
        // threshold by far more than float's rounding (about 1e-7 per step), so both agree on k*.
        ASSERT_GT(1.0 - std::pow(1.0 - c.alpha, k_star) - c.threshold, 1e-4);
        ASSERT_GT(c.threshold - (1.0 - std::pow(1.0 - c.alpha, k_star - 1)), 1e-4);
        ASSERT_LT(k_star, n);

        ThresholdMetric metric(0, Condition::parse("a >= " + std::to_string(c.threshold), "test"),
                               ThresholdOn::accumulated, 3, 2);
        const PixelStream stream =
            make_slab_stream(1, 1, n, t_entry, length, glm::vec4(1.0f, 0.5f, 0.25f, c.alpha));
        for (const CompositeEvent &e : stream.events) metric.on_step(e);

        ASSERT_TRUE(metric.reached(1, 1));
        EXPECT_EQ(metric.cells().at(1, 1), static_cast<float>(k_star)) << "alpha " << c.alpha;
        // Distances are float layers of double t: exact to float rounding (relative 6e-8).
        EXPECT_NEAR(metric.eye_distance().at(1, 1), t_entry + k_star * length, 1e-5);
        EXPECT_NEAR(metric.volume_distance().at(1, 1), k_star * length, 1e-5);
        // The other pixels had no step: not reached, NaN in every layer, never 0.
        EXPECT_EQ(metric.reached_count(), 1);
        EXPECT_TRUE(std::isnan(metric.cells().at(0, 0)));
        EXPECT_TRUE(std::isnan(metric.eye_distance().at(2, 1)));
        EXPECT_TRUE(std::isnan(metric.volume_distance().at(0, 1)));
    }
}

TEST(ThresholdMetric, NotReachedIsNaN) {
    // 5 steps of alpha 0.1 accumulate 1 - 0.9^5 = 0.41 < 0.99.
    ThresholdMetric metric(3, Condition::parse("a >= 0.99", "test"), ThresholdOn::accumulated, 2, 2);
    const PixelStream stream = make_slab_stream(0, 1, 5, 0.0, 1.0, glm::vec4(1.0f, 1.0f, 1.0f, 0.1f));
    for (const CompositeEvent &e : stream.events) metric.on_step(e);
    EXPECT_FALSE(metric.reached(0, 1));
    EXPECT_TRUE(std::isnan(metric.cells().at(0, 1)));
    EXPECT_TRUE(std::isnan(metric.eye_distance().at(0, 1)));
    EXPECT_TRUE(std::isnan(metric.volume_distance().at(0, 1)));
    EXPECT_EQ(metric.reached_count(), 0);
    EXPECT_EQ(metric.cells().name, "threshold3_cells");
    EXPECT_EQ(metric.eye_distance().name, "threshold3_eye_distance");
    EXPECT_EQ(metric.volume_distance().name, "threshold3_volume_distance");
    EXPECT_EQ(metric.summary()["not_reached"], 4);
}

TEST(ThresholdMetric, ThresholdsExactlyZeroAndOne) {
    // a >= 0 holds after every step, zero-alpha ones too: reached at the first step. a >= 1 holds
    // only once the accumulated alpha is exactly 1: never on a slab of alpha 0.3 (float "over" stops
    // one step of 2^-24 below 1: (1 - a) 0.3 is below half that step), and at the opaque step of a
    // stream that reaches one (alpha exactly 1 makes the accumulation exactly 1).
    ThresholdMetric zero(0, Condition::parse("a >= 0", "test"), ThresholdOn::accumulated, 2, 1);
    const PixelStream empty = make_slab_stream(0, 0, 4, 1.0, 0.5, glm::vec4(1.0f, 1.0f, 1.0f, 0.0f));
    for (const CompositeEvent &e : empty.events) zero.on_step(e);
    ASSERT_TRUE(zero.reached(0, 0));
    EXPECT_EQ(zero.cells().at(0, 0), 1.0f);
    EXPECT_NEAR(zero.eye_distance().at(0, 0), 1.5, 1e-6);

    ThresholdMetric one(1, Condition::parse("a >= 1", "test"), ThresholdOn::accumulated, 2, 1);
    const PixelStream slab = make_slab_stream(0, 0, 400, 0.0, 0.25, glm::vec4(1.0f, 0.5f, 0.25f, 0.3f));
    ASSERT_LT(slab.composite.a, 1.0f);
    for (const CompositeEvent &e : slab.events) one.on_step(e);
    EXPECT_FALSE(one.reached(0, 0));
    const PixelStream opaque = make_pixel_stream(1, 0, 0.0,
                                                 {StepSpec{{0, 0, 0}, 0.0, 0.5, glm::vec4(1.0f, 1.0f, 1.0f, 0.3f)},
                                                  StepSpec{{1, 0, 0}, 0.5, 1.0, glm::vec4(1.0f, 1.0f, 1.0f, 1.0f)},
                                                  StepSpec{{2, 0, 0}, 1.0, 1.5, glm::vec4(1.0f, 1.0f, 1.0f, 0.5f)}});
    for (const CompositeEvent &e : opaque.events) one.on_step(e);
    ASSERT_TRUE(one.reached(1, 0));
    EXPECT_EQ(one.cells().at(1, 0), 2.0f);
    EXPECT_NEAR(one.eye_distance().at(1, 0), 1.0, 1e-6);
    for (const ThresholdMetric *m : {&zero, &one})
        for (const Layer *layer : {&m->cells(), &m->eye_distance(), &m->volume_distance()})
            for (float v : layer->values) EXPECT_TRUE(std::isnan(v) || std::isfinite(v));  // NaN: not reached
}

TEST(ThresholdMetric, OnSampleTestsTheStepsOwnRgba) {
    // Sample alphas 0.4, 0.4, 0.4, 0.6: the accumulated alpha is 0.4, 0.64, ... (reaches 0.5 at step
    // 2); the sample alpha first reaches 0.5 at step 4.
    std::vector<StepSpec> steps;
    const float alphas[] = {0.4f, 0.4f, 0.4f, 0.6f};
    for (int k = 0; k < 4; ++k)
        steps.push_back({glm::ivec3(0, 0, k), 1.0 + k, 2.0 + k, glm::vec4(0.5f, 0.0f, 0.0f, alphas[k]), 0});
    const PixelStream stream = make_pixel_stream(0, 0, 1.0, steps);
    ThresholdMetric accumulated(0, Condition::parse("a >= 0.5", "test"), ThresholdOn::accumulated, 1, 1);
    ThresholdMetric sample(1, Condition::parse("a >= 0.5", "test"), ThresholdOn::sample, 1, 1);
    for (const CompositeEvent &e : stream.events) {
        accumulated.on_step(e);
        sample.on_step(e);
    }
    EXPECT_EQ(accumulated.cells().at(0, 0), 2.0f);
    EXPECT_EQ(accumulated.eye_distance().at(0, 0), 3.0f);
    EXPECT_EQ(accumulated.volume_distance().at(0, 0), 2.0f);
    EXPECT_EQ(sample.cells().at(0, 0), 4.0f);
    EXPECT_EQ(sample.eye_distance().at(0, 0), 5.0f);
    EXPECT_EQ(sample.volume_distance().at(0, 0), 4.0f);
    // Sample colour is not premultiplied: r = 0.5 at every step, so "r >= 0.5" holds at once on the
    // sample, but the accumulated r is 0.5 * 0.4 = 0.2 after step 1, 0.32 after step 2 and 0.392
    // after step 3, and 0.5 * 0.4 + ... reaches 0.5 * (1 - 0.6^3 * 0.4) = 0.4568 after step 4: never.
    ThresholdMetric red_sample(2, Condition::parse("r >= 0.5", "test"), ThresholdOn::sample, 1, 1);
    ThresholdMetric red_accumulated(3, Condition::parse("r >= 0.5", "test"), ThresholdOn::accumulated, 1, 1);
    for (const CompositeEvent &e : stream.events) {
        red_sample.on_step(e);
        red_accumulated.on_step(e);
    }
    EXPECT_EQ(red_sample.cells().at(0, 0), 1.0f);
    EXPECT_FALSE(red_accumulated.reached(0, 0));
}

TEST(ThresholdMetric, CombinedConditionOnColourAndOpacity) {
    // Red slab of alpha 0.1: accumulated (r, a) = (1 - 0.9^k, 1 - 0.9^k) * (0.5, 1). "r >= 0.2 && a >=
    // 0.1": a >= 0.1 at k = 1 (0.1), r >= 0.2 needs 1 - 0.9^k >= 0.4, k = 5 (0.40951).
    const PixelStream stream = make_slab_stream(0, 0, 20, 0.0, 1.0, glm::vec4(0.5f, 0.0f, 0.0f, 0.1f));
    ThresholdMetric metric(0, Condition::parse("r >= 0.2 && a >= 0.1", "test"), ThresholdOn::accumulated, 1,
                           1);
    for (const CompositeEvent &e : stream.events) metric.on_step(e);
    EXPECT_EQ(metric.cells().at(0, 0), 5.0f);
}

TEST(ThresholdMetric, ZeroAlphaStepsAndEmptyCellsCount) {
    // Three zero-alpha steps, then two empty cells with no step, then alpha 0.6: "a >= 0.5" holds after
    // the fourth step, in the sixth cell entered. "a >= 0" holds after the very first (zero-alpha) step.
    std::vector<StepSpec> steps;
    for (int k = 0; k < 3; ++k) steps.push_back({glm::ivec3(k, 0, 0), 0.5 + k, 1.5 + k, glm::vec4(0.0f), 0});
    steps.push_back({glm::ivec3(5, 0, 0), 5.5, 6.5, glm::vec4(1.0f, 1.0f, 1.0f, 0.6f), 2});
    const PixelStream stream = make_pixel_stream(0, 0, 0.5, steps);
    ThresholdMetric half(0, Condition::parse("a >= 0.5", "test"), ThresholdOn::accumulated, 1, 1);
    ThresholdMetric any(1, Condition::parse("a >= 0", "test"), ThresholdOn::accumulated, 1, 1);
    for (const CompositeEvent &e : stream.events) {
        half.on_step(e);
        any.on_step(e);
    }
    EXPECT_EQ(half.cells().at(0, 0), 6.0f);
    EXPECT_EQ(half.eye_distance().at(0, 0), 6.5f);
    EXPECT_EQ(half.volume_distance().at(0, 0), 6.0f);
    EXPECT_EQ(any.cells().at(0, 0), 1.0f);
    EXPECT_EQ(any.volume_distance().at(0, 0), 1.0f);
}

// Streams for a 6x5 image with a different slab per pixel.
std::vector<PixelStream> image_streams(int width, int height) {
    std::vector<PixelStream> streams;
    for (int y = 0; y < height; ++y) {
        for (int x = 0; x < width; ++x) {
            const float alpha = 0.02f + 0.01f * static_cast<float>((x * 7 + y * 3) % 11);
            streams.push_back(make_slab_stream(x, y, 10 + x + y, 0.1 * y, 0.25 + 0.05 * x,
                                               glm::vec4(0.9f, 0.3f, 0.1f, alpha)));
        }
    }
    return streams;
}

TEST(MetricCollection, SameLayersFromTwoThreads) {
    const int width = 6, height = 5;
    RenderSpec spec = spec_with(width, height);
    spec.metrics.threshold = {{"a >= 0.2", ThresholdOn::accumulated},
                              {"r >= 0.3 || a >= 0.9", ThresholdOn::accumulated},
                              {"a >= 0.07", ThresholdOn::sample}};
    const std::vector<PixelStream> streams = image_streams(width, height);

    auto serial = make_collectors(spec);
    ASSERT_NE(serial, nullptr);
    EXPECT_TRUE(serial->needs_cells_entered());
    for (const PixelStream &s : streams) feed(*serial, s);
    Frame serial_frame;
    serial->finish(serial_frame);

    // Two threads, each its own pixels (even and odd rows), interleaved in time as the scheduler likes.
    auto threaded = make_collectors(spec);
    auto run_rows = [&](int parity) {
        for (const PixelStream &s : streams) {
            if (s.events.front().y % 2 == parity) feed(*threaded, s);
        }
    };
    std::thread even(run_rows, 0), odd(run_rows, 1);
    even.join();
    odd.join();
    Frame threaded_frame;
    threaded->finish(threaded_frame);

    ASSERT_EQ(serial_frame.layers.size(), 9u);
    ASSERT_EQ(threaded_frame.layers.size(), 9u);
    for (std::size_t l = 0; l < serial_frame.layers.size(); ++l) {
        const Layer &a = serial_frame.layers[l], &b = threaded_frame.layers[l];
        EXPECT_EQ(a.name, b.name);
        for (std::size_t p = 0; p < a.values.size(); ++p) {
            // bit-identical, NaN included
            EXPECT_EQ(std::isnan(a.values[p]), std::isnan(b.values[p])) << a.name << " pixel " << p;
            if (!std::isnan(a.values[p])) {
                EXPECT_EQ(a.values[p], b.values[p]) << a.name << " pixel " << p;
            }
        }
    }
    EXPECT_EQ(serial_frame.layers[0].name, "threshold0_cells");
    EXPECT_EQ(serial_frame.layers[8].name, "threshold2_volume_distance");
    EXPECT_EQ(serial_frame.probes["threshold"][1]["condition"], "r >= 0.3 || a >= 0.9");
    EXPECT_EQ(serial_frame.probes["threshold"][2]["on"], "sample");

    // And each reached pixel agrees with the closed form of its own slab.
    const Layer &cells = serial_frame.layers[0];
    for (int y = 0; y < height; ++y) {
        for (int x = 0; x < width; ++x) {
            const double alpha = 0.02f + 0.01f * static_cast<float>((x * 7 + y * 3) % 11);
            const int n = 10 + x + y;
            const int k_star = static_cast<int>(std::ceil(std::log(1.0 - 0.2) / std::log(1.0 - alpha)));
            if (k_star <= n) {
                EXPECT_EQ(cells.at(x, y), static_cast<float>(k_star)) << x << "," << y;
            } else {
                EXPECT_TRUE(std::isnan(cells.at(x, y))) << x << "," << y;
            }
        }
    }
}

TEST(MetricCollection, NothingAskedForIsNoObserver) {
    RenderSpec spec = spec_with(4, 4);
    EXPECT_EQ(make_collectors(spec), nullptr);
    spec.metrics.vertex_records = true;  // not an event metric
    EXPECT_EQ(make_collectors(spec), nullptr);
}

TEST(MetricCollection, OnlyThresholdsNeedCellsEntered) {
    RenderSpec spec = spec_with(4, 4);
    spec.metrics.pixel_probe = {{1, 2}};
    auto collectors = make_collectors(spec);
    ASSERT_NE(collectors, nullptr);
    EXPECT_FALSE(collectors->needs_cells_entered());
}

TEST(MetricCollection, MalformedConditionNamesTheKey) {
    RenderSpec spec = spec_with(4, 4);
    spec.source_file = "scene.json";
    spec.metrics.threshold = {{"a >= 0.1", ThresholdOn::accumulated}, {"a >=", ThresholdOn::accumulated}};
    try {
        make_collectors(spec);
        FAIL() << "no error";
    } catch (const InputError &e) {
        EXPECT_NE(std::string(e.what()).find("scene.json: metrics.threshold[1].condition"), std::string::npos)
            << e.what();
    }
}

TEST(MetricCollection, PixelProbeOutsideTheImageIsAnError) {
    RenderSpec spec = spec_with(8, 4);
    spec.metrics.pixel_probe = {{0, 0}, {7, 4}};
    try {
        make_collectors(spec);
        FAIL() << "no error";
    } catch (const InputError &e) {
        const std::string message = e.what();
        EXPECT_NE(message.find("metrics.pixel_probe[1]"), std::string::npos) << message;
        EXPECT_NE(message.find("8x4"), std::string::npos) << message;
    }
}

TEST(MetricCollection, EventsOutsideTheImageAreIgnored) {
    RenderSpec spec = spec_with(2, 2);
    spec.metrics.threshold = {{"a >= 0", ThresholdOn::accumulated}};
    auto collectors = make_collectors(spec);
    CompositeEvent e;
    e.x = 2;
    e.y = 0;
    collectors->on_step(e);
    e.x = -1;
    collectors->on_step(e);
    EXPECT_EQ(collectors->thresholds()[0].reached_count(), 0);
}

}  // namespace
}  // namespace dvr
