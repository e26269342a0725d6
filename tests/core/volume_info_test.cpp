// Volume statistics on small volumes whose mean, deviation and histogram are worked out by hand.
#include "core/volume_info.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace dvr {
namespace {

Volume small_volume() {
    Volume v;
    v.dims = glm::ivec3(2, 2, 2);
    v.spacing = glm::dvec3(0.5, 1.0, 2.0);
    v.origin = glm::dvec3(1.0, 0.0, -1.0);
    v.values = {0, 0, 1, 2, 3, 4, 5, 15};
    v.source_type = "int16";
    v.source = "small.nrrd";
    v.update_range();
    return v;
}

TEST(VolumeInfo, StatisticsAndHistogram) {
    const nlohmann::json info = volume_info(small_volume());
    EXPECT_EQ(info["dims"], nlohmann::json({2, 2, 2}));
    EXPECT_EQ(info["points"], 8);
    EXPECT_EQ(info["cells"], nlohmann::json({1, 1, 1}));
    EXPECT_EQ(info["source_type"], "int16");
    EXPECT_EQ(info["source"], "small.nrrd");
    EXPECT_EQ(info["box_cell"]["lower"], nlohmann::json({1.0, 0.0, -1.0}));
    EXPECT_EQ(info["box_cell"]["upper"], nlohmann::json({1.5, 1.0, 1.0}));
    EXPECT_EQ(info["box_voxel"]["lower"], nlohmann::json({0.75, -0.5, -2.0}));
    EXPECT_EQ(info["min"], 0.0);
    EXPECT_EQ(info["max"], 15.0);
    // mean 30 / 8; variance 280 / 8 - 3.75^2 = 20.9375 (population). Small integers in double: 1e-12.
    EXPECT_NEAR(info["mean"].get<double>(), 3.75, 1e-12);
    EXPECT_NEAR(info["std"].get<double>(), std::sqrt(20.9375), 1e-12);
    EXPECT_EQ(info["zeros"], 2);
    // Bin width 15/16: v goes to floor(16 v / 15), 15 into the last bin.
    const std::vector<std::size_t> counts = info["histogram"]["counts"];
    const std::vector<std::size_t> expected = {2, 1, 1, 1, 1, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1};
    EXPECT_EQ(counts, expected);
    const std::vector<double> edges = info["histogram"]["edges"];
    ASSERT_EQ(edges.size(), 17u);
    EXPECT_EQ(edges.front(), 0.0);
    EXPECT_EQ(edges[1], 0.9375);
    EXPECT_EQ(edges.back(), 15.0);
}

TEST(VolumeInfo, ConstantVolumeFallsInOneBin) {
    Volume v;
    v.dims = glm::ivec3(3, 2, 2);
    v.values.assign(12, 7.0f);
    v.update_range();
    const nlohmann::json info = volume_info(v);
    EXPECT_EQ(info["histogram"]["counts"][0], 12);
    EXPECT_EQ(info["std"], 0.0);
    EXPECT_EQ(info["zeros"], 0);
}

TEST(VolumeInfo, TextNamesEverything) {
    const std::string text = format_volume_info(small_volume());
    for (const char *part : {"small.nrrd", "2 x 2 x 2 points (8)", "1 x 1 x 1 cells", "int16", "0.5 1 2",
                             "0 .. 15", "3.75", "zeros        2 (25.00%)"})
        EXPECT_NE(text.find(part), std::string::npos) << "missing \"" << part << "\" in\n" << text;
    // 11 lines of figures, "histogram", 16 bins.
    EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 11 + 1 + 16);
}

}  // namespace
}  // namespace dvr
