// Replays every input kept under tests/fuzz/<target>/ (inputs the fuzzers once failed on, and a few
// written by hand for the same holes) through its fuzz target, in the ordinary test suite: each must
// now load or be refused with one InputError. A crash, another exception or (in the Sanitize build)
// a sanitizer report fails the test named after the file.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <ostream>
#include <string>
#include <vector>

#include "fuzz/fuzz_targets.h"

namespace {

namespace fs = std::filesystem;

using Target = int (*)(const std::uint8_t *, std::size_t);

const std::map<std::string, Target> &targets() {
    static const std::map<std::string, Target> map = {{"nrrd", dvr::fuzz::fuzz_nrrd},
                                                       {"nifti", dvr::fuzz::fuzz_nifti},
                                                       {"raw", dvr::fuzz::fuzz_raw},
                                                       {"condition", dvr::fuzz::fuzz_condition},
                                                       {"spec", dvr::fuzz::fuzz_spec},
                                                       {"study", dvr::fuzz::fuzz_study}};
    return map;
}

struct KeptInput {
    std::string target;
    fs::path file;
};

std::vector<KeptInput> kept_inputs() {
    std::vector<KeptInput> out;
    const fs::path root = fs::path(DVR_SOURCE_DIR) / "tests" / "fuzz";
    for (const auto &[name, fn] : targets()) {
        if (!fs::is_directory(root / name)) continue;
        for (const auto &entry : fs::directory_iterator(root / name))
            if (entry.is_regular_file()) out.push_back({name, entry.path()});
    }
    std::sort(out.begin(), out.end(), [](const KeptInput &a, const KeptInput &b) { return a.file < b.file; });
    return out;
}

// What gtest prints for a parameter (in test lists and failures): the kept file, not its bytes.
void PrintTo(const KeptInput &input, std::ostream *os) { *os << input.target << "/" << input.file.filename().string(); }

class FuzzReplay : public ::testing::TestWithParam<KeptInput> {};

TEST_P(FuzzReplay, LoadsOrRefusesWithOneInputError) {
    const KeptInput &input = GetParam();
    std::ifstream in(input.file, std::ios::binary);
    ASSERT_TRUE(in) << input.file;
    const std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_EQ(targets().at(input.target)(reinterpret_cast<const std::uint8_t *>(bytes.data()), bytes.size()), 0);
}

std::string test_name(const ::testing::TestParamInfo<KeptInput> &info) {
    std::string name = info.param.target + "_" + info.param.file.stem().string();
    for (char &c : name)
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
    return name;
}

INSTANTIATE_TEST_SUITE_P(Kept, FuzzReplay, ::testing::ValuesIn(kept_inputs()), test_name);

// Every target has kept inputs: the folder names match the targets.
TEST(FuzzReplay, EveryTargetHasKeptInputs) {
    for (const auto &[name, fn] : targets()) {
        const fs::path dir = fs::path(DVR_SOURCE_DIR) / "tests" / "fuzz" / name;
        EXPECT_TRUE(fs::is_directory(dir) && !fs::is_empty(dir)) << dir;
    }
}

}  // namespace
