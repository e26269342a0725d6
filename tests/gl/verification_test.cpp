// The verification pieces of the GL path that need no context: the list of expected differences
// (the compiled-in file parses, bounds are checked, unlisted differences are unexpected), the
// vertex-record comparison (its relative tolerance, unmatched records) and the edge-distance map
// and its binning on hand-made segments and images.
#include <gtest/gtest.h>

#include "core/error.h"
#include "gl/edge_distance.h"
#include "gl/expected_differences.h"
#include "gl/vertex_record_check.h"

namespace dvr::gl {
namespace {

TEST(ExpectedDifferences, TheCompiledInListParsesAndNamesEveryVerifyComparison) {
    const std::vector<ExpectedDifference> &list = expected_differences();
    ASSERT_GT(list.size(), 15u);
    auto named = [&](const std::string &comparison) {
        for (const ExpectedDifference &e : list)
            if (e.comparison == comparison) return true;
        return false;
    };
    for (const char *preset : {"coherent_projection", "splatting", "raycast", "volume_texture"}) {
        EXPECT_TRUE(named(std::string(preset) + " gl vs software")) << preset;
        EXPECT_TRUE(named(std::string("rgba8 vs rgba32f, ") + preset)) << preset;
        EXPECT_TRUE(named(std::string("softpipe vs llvmpipe, ") + preset)) << preset;
    }
    EXPECT_TRUE(named("vertex_records gl vs software"));
    EXPECT_TRUE(named("triangulation, coherent_projection"));
    for (const ExpectedDifference &e : list) {
        EXPECT_FALSE(e.where.empty()) << e.line;
        EXPECT_FALSE(e.cause.empty()) << e.line;
    }
}

TEST(ExpectedDifferences, BoundsDecideAndUnlistedDifferencesAreUnexpected) {
    const std::string text =
        "# comment\n"
        "\n"
        "a gl vs software | near edges | the fill rule | bound: max_abs <= 0.01, share_within_1px >= 0.9\n"
        "b gl vs software | everywhere | float rounding\n";
    std::vector<ExpectedDifference> list = parse_expected_differences(text, "test");
    ASSERT_EQ(list.size(), 2u);
    EXPECT_EQ(list[0].line, 3);
    ASSERT_EQ(list[0].bounds.size(), 2u);
    EXPECT_TRUE(list[0].bounds[0].at_most);
    EXPECT_FALSE(list[0].bounds[1].at_most);
    EXPECT_DOUBLE_EQ(list[0].bounds[0].value, 0.01);

    std::vector<MeasuredDifference> measured = {
        {"a gl vs software", true, {{"max_abs", 0.005}, {"share_within_1px", 0.95}}},  // within both bounds
        {"a gl vs software", true, {{"max_abs", 0.02}, {"share_within_1px", 0.95}}},   // max_abs too large
        {"b gl vs software", true, {{"max_abs", 0.3}}},                                // listed, no bound
        {"c gl vs software", true, {{"max_abs", 1e-9}}},                               // not listed
        {"c gl vs software", false, {{"max_abs", 0.0}}}};                              // identical: fine
    std::vector<DifferenceVerdict> verdicts = check_expected(measured, list);
    ASSERT_EQ(verdicts.size(), 5u);
    EXPECT_TRUE(verdicts[0].expected);
    EXPECT_FALSE(verdicts[1].expected);
    ASSERT_EQ(verdicts[1].reasons.size(), 1u);
    EXPECT_NE(verdicts[1].reasons[0].find("max_abs = 0.02"), std::string::npos) << verdicts[1].reasons[0];
    EXPECT_TRUE(verdicts[2].expected);
    EXPECT_FALSE(verdicts[3].expected);
    EXPECT_TRUE(verdicts[4].expected);
}

TEST(ExpectedDifferences, MalformedLinesAreInputErrorsNamingTheLine) {
    EXPECT_THROW(parse_expected_differences("only | two\n", "f"), InputError);
    EXPECT_THROW(parse_expected_differences("a | b | c | limit: x <= 1\n", "f"), InputError);
    EXPECT_THROW(parse_expected_differences("a | b | c | bound: x < 1\n", "f"), InputError);
    EXPECT_THROW(parse_expected_differences("a | b | c | bound: x <= one\n", "f"), InputError);
    try {
        parse_expected_differences("# c\na | b\n", "list.txt");
        FAIL();
    } catch (const InputError &e) {
        EXPECT_NE(std::string(e.what()).find("list.txt:2"), std::string::npos) << e.what();
    }
}

std::vector<VertexRecord> some_records() {
    std::vector<VertexRecord> records;
    for (int n = 0; n < 6; ++n) {
        VertexRecord r;
        r.cell = {n, 1, 2};
        r.polygon = n % 2;
        r.vertex = n % 3;
        r.screen = {100.0 + n / 3.0, 200.0 - n / 7.0};
        r.t_front = 400.0 + n * 0.1;
        r.t_back = 401.0 + n * 0.1;
        r.data_front = 1234.5 + n;
        r.data_back = 0.25 * n;
        r.thickness = 1.0 / 3.0;
        r.rgba = {0.1 * n, 0.2, 0.3, 0.4};
        records.push_back(r);
    }
    return records;
}

// What GL receives: every value rounded to float once.
std::vector<VertexRecord> as_float(std::vector<VertexRecord> records) {
    for (VertexRecord &r : records) {
        r.screen = glm::dvec2(glm::vec2(r.screen));
        r.t_front = float(r.t_front);
        r.t_back = float(r.t_back);
        r.data_front = float(r.data_front);
        r.data_back = float(r.data_back);
        r.thickness = float(r.thickness);
        r.rgba = glm::dvec4(glm::vec4(r.rgba));
    }
    return records;
}

TEST(VertexRecordCheck, FloatRoundingPassesAndAnythingMoreFails) {
    std::vector<VertexRecord> software = some_records();
    std::vector<VertexRecord> gl = as_float(software);
    std::reverse(gl.begin(), gl.end());  // matched by key, not by position
    VertexRecordComparison c = compare_vertex_records(gl, software);
    EXPECT_TRUE(c.passed()) << c.to_json().dump();
    EXPECT_EQ(c.matched, 6);
    EXPECT_GT(c.max_relative(), 1e-9);     // rounding happened (screen 100.33..., t 400.1...)
    EXPECT_LE(c.max_relative(), 6e-8);     // 2^-24 relative at most
    EXPECT_GT(c.fields[0].max_abs, 1e-7);  // screen: absolute differences above 1e-7 still pass
    // Two float steps off in t: fails, and only t counts over the tolerance.
    gl[2].t_front = std::nextafter(std::nextafter(float(gl[2].t_front), 1e9f), 1e9f);
    c = compare_vertex_records(gl, software);
    EXPECT_FALSE(c.passed());
    EXPECT_EQ(c.fields[1].over_tolerance, 1);
    EXPECT_EQ(c.fields[0].over_tolerance + c.fields[2].over_tolerance + c.fields[4].over_tolerance, 0);
    // A record GL never received fails too.
    gl = as_float(software);
    gl.pop_back();
    c = compare_vertex_records(gl, software);
    EXPECT_FALSE(c.passed());
    EXPECT_EQ(c.only_in_software, 1);
    EXPECT_FALSE(compare_vertex_records({}, {}).passed());  // nothing compared is no pass
}

TEST(EdgeDistance, DistancesToSegmentsAndBins) {
    // A vertical edge at x = 2 on an 8 x 4 image: pixel centres x + 0.5 lie 1.5, 0.5, 0.5, 1.5, ...
    EdgeDistanceMap map(8, 4, 0.5, 3.0);
    map.add_segment({2.0, -1.0}, {2.0, 10.0});
    const Layer &d = map.layer();
    EXPECT_FLOAT_EQ(d.at(0, 0), 1.5f);
    EXPECT_FLOAT_EQ(d.at(1, 2), 0.5f);
    EXPECT_FLOAT_EQ(d.at(2, 3), 0.5f);
    EXPECT_FLOAT_EQ(d.at(4, 1), 2.5f);
    EXPECT_FLOAT_EQ(d.at(7, 1), 3.0f);        // capped
    map.add_segment({7.0, 2.0}, {7.0, 2.0});  // a point
    EXPECT_FLOAT_EQ(map.layer().at(7, 1), float(std::sqrt(0.25 + 0.25)));

    Image a(8, 4), b(8, 4);
    a.at(1, 0).r = 0.4f;   // 0.5 from the edge: bin [0.5, 1)
    a.at(0, 0).g = 0.1f;   // 1.5: bin [1, 2)
    a.at(5, 3).a = 0.05f;  // 2.5: bin [2, inf)
    EdgeBinnedDifference binned = bin_difference_by_edge_distance(a, b, map.layer());
    ASSERT_EQ(binned.bins.size(), 4u);
    EXPECT_EQ(binned.bins[0].pixels_differing, 0);
    EXPECT_EQ(binned.bins[1].pixels_differing, 1);
    EXPECT_NEAR(binned.bins[1].max_abs, 0.4, 1e-7);
    EXPECT_EQ(binned.bins[2].pixels_differing, 1);
    EXPECT_EQ(binned.bins[3].pixels_differing, 1);
    EXPECT_NEAR(binned.total_abs, 0.55, 1e-7);
    EXPECT_NEAR(binned.share_within_1px(), 0.4 / 0.55, 1e-6);
    EXPECT_NEAR(binned.max_abs_beyond(1.0), 0.1, 1e-7);
    EXPECT_NEAR(binned.max_abs_beyond(2.0), 0.05, 1e-7);
    EXPECT_EQ(binned.bins[0].pixels + binned.bins[1].pixels + binned.bins[2].pixels + binned.bins[3].pixels,
              32);
    EXPECT_THROW(bin_difference_by_edge_distance(a, Image(4, 4), map.layer()), InputError);
}

}  // namespace
}  // namespace dvr::gl
