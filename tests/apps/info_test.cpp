// `dvrcompare info` end to end: the bundled volumes print their grid, type and range; bad input is
// one line on stderr and exit status 2.
#include "apps/command_runner.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

namespace {

using Result = dvr::test::CommandResult;
Result run_info(const std::string &volume) { return dvr::test::run_dvrcompare("info '" + volume + "'"); }

std::string data_file(const std::string &name) { return std::string(DVR_TEST_DATA_DIR) + "/" + name; }

void expect_contains(const std::string &text, const std::string &part) {
    EXPECT_NE(text.find(part), std::string::npos) << "missing \"" << part << "\" in\n" << text;
}

TEST(InfoCommand, BundledVolumes) {
    const Result ct = run_info(data_file("ct_stent.nrrd"));
    EXPECT_EQ(ct.status, 0) << ct.output;
    expect_contains(ct.output, "128 x 128 x 256 points");
    expect_contains(ct.output, "int16");
    expect_contains(ct.output, "0 .. 2000");
    expect_contains(ct.output, "histogram");

    const Result mri = run_info(data_file("mri_head_ch2.nii.gz"));
    EXPECT_EQ(mri.status, 0) << mri.output;
    expect_contains(mri.output, "181 x 217 x 181 points");
    expect_contains(mri.output, "uint8");

    const Result imide = run_info(data_file("imide_potential.nrrd"));
    EXPECT_EQ(imide.status, 0) << imide.output;
    expect_contains(imide.output, "spacing      0.4 0.4 0.4");
}

TEST(InfoCommand, BadInputIsOneLineAndStatus2) {
    const std::filesystem::path dir =
        std::filesystem::temp_directory_path() / ("dvr_info_test_" + std::to_string(getpid()));
    std::filesystem::create_directories(dir);
    const Result missing = run_info((dir / "missing.nrrd").string());
    EXPECT_EQ(missing.status, 2);
    expect_contains(missing.output, "missing.nrrd: file not found");
    EXPECT_EQ(std::count(missing.output.begin(), missing.output.end(), '\n'), 1) << missing.output;

    // Float data with a NaN at grid point (1, 0, 1): info never replaces non-finite values.
    const std::string nan_path = (dir / "nan.nrrd").string();
    {
        std::ofstream out(nan_path, std::ios::binary);
        out << "NRRD0004\ntype: float\ndimension: 3\nsizes: 2 2 2\nendian: little\nencoding: raw\n\n";
        for (int n = 0; n < 8; ++n) {
            const float v = n == 5 ? std::numeric_limits<float>::quiet_NaN() : 1.0f;
            out.write(reinterpret_cast<const char *>(&v), sizeof v);
        }
    }
    const Result nan = run_info(nan_path);
    EXPECT_EQ(nan.status, 2);
    expect_contains(nan.output, "nan.nrrd: NaN at grid point (1, 0, 1)");

    const Result raw = run_info((dir / "volume.raw").string());
    EXPECT_EQ(raw.status, 2);
    expect_contains(raw.output, "volume.raw");
    std::filesystem::remove_all(dir);
}

}  // namespace
