// Bad input end to end through `dvrcompare render`: every case exits with status 2, prints exactly
// one line on stderr naming the file, key or value at fault, and leaves no output directory behind
// (neither DIR nor a temporary sibling). Spec errors (unknown, misspelt, wrongly typed or
// out-of-range keys) and volume errors (truncated NRRD and .nii.gz, raw sizes that disagree,
// unsupported types, overflowing dimensions, NaN in float data) are covered; with
// volume.non_finite "zero" the NaN volume renders.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

std::string read_text(const fs::path &path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

void write_bytes(const fs::path &path, const std::string &bytes) {
    std::ofstream out(path, std::ios::binary);
    out.write(bytes.data(), std::streamsize(bytes.size()));
}

std::string float_bytes(const std::vector<float> &values) {
    std::string s(values.size() * sizeof(float), '\0');
    std::memcpy(s.data(), values.data(), s.size());  // little endian on the machines we build on
    return s;
}

struct Outcome {
    int status = -1;
    std::string out, err;
};

// A scene small enough to render in milliseconds; `volume` and `extra` are JSON members.
std::string spec_text(const std::string &volume, const std::string &extra = "") {
    return "{\"volume\": " + volume +
           ", \"transfer_function\": {\"points\": [[0, 1, 1, 1, 0.2], [1, 1, 0.5, 0.2, 0.6]]}, "
           "\"view\": {\"width\": 8, \"height\": 8, \"eye\": [1.5, 1.5, -10], \"target\": [1.5, 1.5, 1.5]}, "
           "\"algorithm\": {\"preset\": \"raycast\"}" +
           extra + "}";
}
const std::string kGenerated = "{\"generator\": \"ramp\", \"size\": [4, 4, 4]}";

class BadInput : public ::testing::Test {
  protected:
    void SetUp() override {
        const auto *info = ::testing::UnitTest::GetInstance()->current_test_info();
        dir_ = fs::path(DVR_BINARY_DIR) / "bad_input_test" / info->name();
        fs::remove_all(dir_);
        fs::create_directories(dir_);
    }
    void TearDown() override {
        if (!HasFailure()) fs::remove_all(dir_);
    }

    fs::path write_spec(const std::string &text) {
        fs::path p = dir_ / "spec.json";
        std::ofstream(p) << text;
        return p;
    }

    Outcome render(const fs::path &spec) {
        const fs::path out = dir_ / "out", so = dir_ / ".." / (std::string(dir_.filename()) + ".stdout"),
                       se = dir_ / ".." / (std::string(dir_.filename()) + ".stderr");
        const std::string command = std::string("'") + DVRCOMPARE_EXE + "' render '" + spec.string() +
                                    "' -o '" + out.string() + "' -j 1 >'" + so.string() + "' 2>'" +
                                    se.string() + "'";
        Outcome o;
        int status = std::system(command.c_str());
        o.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
        o.out = read_text(so);
        o.err = read_text(se);
        fs::remove(so);
        fs::remove(se);
        return o;
    }

    // Status 2, one line on stderr holding every part, nothing in the case directory beyond the
    // inputs (no out, no out.tmp*, no hidden temporary).
    void expect_rejected(const fs::path &spec, const std::vector<std::string> &parts) {
        std::set<std::string> inputs;
        for (const auto &e : fs::directory_iterator(dir_)) inputs.insert(e.path().filename().string());
        Outcome o = render(spec);
        if (std::getenv("DVR_SHOW_ERRORS")) std::printf("%s", o.err.c_str());  // to read the messages
        EXPECT_EQ(o.status, 2) << "stdout:\n" << o.out << "stderr:\n" << o.err;
        ASSERT_FALSE(o.err.empty());
        EXPECT_EQ(o.err.back(), '\n') << o.err;
        EXPECT_EQ(std::count(o.err.begin(), o.err.end(), '\n'), 1) << "stderr:\n" << o.err;
        for (const std::string &part : parts)
            EXPECT_NE(o.err.find(part), std::string::npos) << "stderr does not name \"" << part << "\":\n"
                                                           << o.err;
        for (const auto &e : fs::directory_iterator(dir_)) {
            const std::string name = e.path().filename().string();
            EXPECT_TRUE(inputs.count(name)) << "left behind: " << e.path();
        }
        EXPECT_FALSE(fs::exists(dir_ / "out"));
    }

    fs::path dir_;
};

TEST_F(BadInput, UnknownKey) {
    expect_rejected(write_spec(spec_text(kGenerated, ", \"colour\": 1")), {"spec.json", "colour"});
}

TEST_F(BadInput, MisspeltKey) {
    std::string text = spec_text(kGenerated);
    text.replace(text.find("\"preset\""), 8, "\"presett\"");
    expect_rejected(write_spec(text), {"spec.json", "algorithm.presett", "preset"});
}

TEST_F(BadInput, WrongType) {
    std::string text = spec_text(kGenerated);
    text.replace(text.find("\"width\": 8"), 10, "\"width\": \"wide\"");
    expect_rejected(write_spec(text), {"spec.json", "view.width", "wide"});
}

TEST_F(BadInput, NegativeStep) {
    std::string text = spec_text(kGenerated);
    text.replace(text.find("\"preset\": \"raycast\""), 19, "\"preset\": \"raycast\", \"step\": -0.25");
    expect_rejected(write_spec(text), {"spec.json", "algorithm.step", "-0.25"});
}

TEST_F(BadInput, OpacityOutsideZeroOne) {
    std::string text = spec_text(kGenerated);
    text.replace(text.find("0.6]"), 3, "1.5");
    expect_rejected(write_spec(text), {"spec.json", "transfer_function", "1.5"});
}

TEST_F(BadInput, ZeroImageSize) {
    std::string text = spec_text(kGenerated);
    text.replace(text.find("\"height\": 8"), 11, "\"height\": 0");
    expect_rejected(write_spec(text), {"spec.json", "view.height", "0"});
}

TEST_F(BadInput, TruncatedNrrd) {
    // The bundled CT (gzip encoding) cut to half its bytes: the header is whole, the data short.
    std::string bytes = read_text(fs::path(DVR_TEST_DATA_DIR) / "ct_stent.nrrd");
    ASSERT_GT(bytes.size(), 1000u);
    write_bytes(dir_ / "truncated.nrrd", bytes.substr(0, bytes.size() / 2));
    expect_rejected(write_spec(spec_text("{\"path\": \"truncated.nrrd\"}")),
                    {"truncated.nrrd", "8388608"});  // the size the header describes
}

TEST_F(BadInput, TruncatedNiftiGz) {
    // nifti_clib zero-fills a truncated .nii.gz silently (DEPENDENCIES.md); the loader must not.
    std::string bytes = read_text(fs::path(DVR_TEST_DATA_DIR) / "mri_head_ch2.nii.gz");
    ASSERT_GT(bytes.size(), 1000u);
    write_bytes(dir_ / "truncated.nii.gz", bytes.substr(0, bytes.size() * 2 / 3));
    expect_rejected(write_spec(spec_text("{\"path\": \"truncated.nii.gz\"}")), {"truncated.nii.gz"});
}

TEST_F(BadInput, RawSizeDisagreesWithDims) {
    // 4 x 4 x 4 float32 needs 256 bytes; the file holds 200.
    write_bytes(dir_ / "short.raw", std::string(200, '\0'));
    expect_rejected(
        write_spec(spec_text("{\"path\": \"short.raw\", \"dims\": [4, 4, 4], \"type\": \"float32\"}")),
        {"short.raw", "256", "200"});
}

TEST_F(BadInput, RawSizeLargerThanDims) {
    write_bytes(dir_ / "long.raw", std::string(300, '\0'));
    expect_rejected(
        write_spec(spec_text("{\"path\": \"long.raw\", \"dims\": [4, 4, 4], \"type\": \"float32\"}")),
        {"long.raw", "256", "300"});
}

TEST_F(BadInput, UnsupportedRawType) {
    write_bytes(dir_ / "half.raw", std::string(128, '\0'));
    expect_rejected(
        write_spec(spec_text("{\"path\": \"half.raw\", \"dims\": [4, 4, 4], \"type\": \"float16\"}")),
        {"volume.type", "float16"});
}

TEST_F(BadInput, UnsupportedNrrdType) {
    // A well-formed NRRD of a type a scalar volume cannot hold (teem's "block").
    write_bytes(dir_ / "block.nrrd",
                "NRRD0004\ntype: block\nblock size: 2\ndimension: 3\nsizes: 2 2 2\nendian: little\nencoding: "
                "raw\n\n" +
                    std::string(16, '\0'));
    expect_rejected(write_spec(spec_text("{\"path\": \"block.nrrd\"}")), {"block.nrrd", "\"block\""});
}

TEST_F(BadInput, FourDimensionalNrrd) {
    write_bytes(dir_ / "four.nrrd",
                "NRRD0004\ntype: float\ndimension: 4\nsizes: 2 2 2 2\nendian: little\nencoding: raw\n\n" +
                    std::string(64, '\0'));
    expect_rejected(write_spec(spec_text("{\"path\": \"four.nrrd\"}")), {"four.nrrd", "4-dimensional"});
}

TEST_F(BadInput, OverflowingRawDims) {
    // 2e9^3 points overflow any 64-bit size; the spec names the key before anything is read.
    write_bytes(dir_ / "huge.raw", std::string(64, '\0'));
    expect_rejected(
        write_spec(spec_text(
            "{\"path\": \"huge.raw\", \"dims\": [2000000000, 2000000000, 2000000000], \"type\": \"uint8\"}")),
        {"spec.json", "volume.dims", "2000000000"});
}

TEST_F(BadInput, OverflowingNrrdSizes) {
    // The same dimensions in a file's own header: the loader must refuse them before allocating
    // (2e9^3 bytes wrap a 64-bit size).
    write_bytes(
        dir_ / "huge.nrrd",
        "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2000000000 2000000000 2000000000\nencoding: raw\n\n" +
            std::string(64, '\0'));
    expect_rejected(write_spec(spec_text("{\"path\": \"huge.nrrd\"}")), {"huge.nrrd"});
}

std::vector<float> ramp_with_nan() {
    std::vector<float> v(4 * 4 * 4);
    for (size_t n = 0; n < v.size(); ++n) v[n] = float(n % 4) / 3.0f;
    v[21] = std::numeric_limits<float>::quiet_NaN();  // grid point (1, 1, 1)
    return v;
}

TEST_F(BadInput, NanInFloatData) {
    write_bytes(dir_ / "nan.raw", float_bytes(ramp_with_nan()));
    expect_rejected(
        write_spec(spec_text("{\"path\": \"nan.raw\", \"dims\": [4, 4, 4], \"type\": \"float32\"}")),
        {"nan.raw", "NaN", "(1, 1, 1)", "non_finite"});
}

// A single-file NIfTI-1 (.nii) of float32 values, written field by field (348-byte header, the
// 4-byte extension flag, data at offset 352).
std::string nifti_float32(int nx, int ny, int nz, const std::vector<float> &values) {
    std::string h(352, '\0');
    auto put = [&](std::size_t offset, const auto &value) {
        std::memcpy(h.data() + offset, &value, sizeof value);
    };
    put(0, std::int32_t(348));
    const std::int16_t dim[8] = {3, std::int16_t(nx), std::int16_t(ny), std::int16_t(nz), 1, 1, 1, 1};
    std::memcpy(h.data() + 40, dim, sizeof dim);
    put(70, std::int16_t(16));  // DT_FLOAT32
    put(72, std::int16_t(32));  // bitpix
    const float pixdim[8] = {1, 1, 1, 1, 1, 1, 1, 1};
    std::memcpy(h.data() + 76, pixdim, sizeof pixdim);
    put(108, 352.0f);  // vox_offset
    std::memcpy(h.data() + 344, "n+1", 4);
    return h + float_bytes(values);
}

TEST_F(BadInput, NanInNiftiFloatData) {
    // nifti_clib itself turns NaN into 0 (DEPENDENCIES.md); the loader must still see it.
    write_bytes(dir_ / "nan.nii", nifti_float32(4, 4, 4, ramp_with_nan()));
    expect_rejected(write_spec(spec_text("{\"path\": \"nan.nii\"}")), {"nan.nii", "NaN", "(1, 1, 1)"});
}

TEST_F(BadInput, NiftiWithoutNanRenders) {
    // The writer above is a valid file: without the NaN the same volume renders.
    std::vector<float> values = ramp_with_nan();
    values[21] = 0.5f;
    write_bytes(dir_ / "ok.nii", nifti_float32(4, 4, 4, values));
    Outcome o = render(write_spec(spec_text("{\"path\": \"ok.nii\"}")));
    EXPECT_EQ(o.status, 0) << o.err;
}

TEST_F(BadInput, ExistingDirectoryThatIsNotARenderIsLeftAlone) {
    // -o names a directory holding other files: an error, and the directory is untouched.
    fs::create_directories(dir_ / "out");
    std::ofstream(dir_ / "out" / "keep.txt") << "mine";
    Outcome o = render(write_spec(spec_text(kGenerated)));
    EXPECT_EQ(o.status, 2) << o.out << o.err;
    EXPECT_EQ(std::count(o.err.begin(), o.err.end(), '\n'), 1) << o.err;
    EXPECT_NE(o.err.find("out"), std::string::npos) << o.err;
    std::vector<std::string> names;
    for (const auto &e : fs::directory_iterator(dir_ / "out")) names.push_back(e.path().filename().string());
    EXPECT_EQ(names, std::vector<std::string>{"keep.txt"});
    EXPECT_EQ(read_text(dir_ / "out" / "keep.txt"), "mine");
    for (const auto &e : fs::directory_iterator(dir_)) {
        const std::string name = e.path().filename().string();
        EXPECT_TRUE(name == "out" || name == "spec.json") << "left behind: " << e.path();
    }
}

TEST_F(BadInput, NanReplacedByZeroRenders) {
    write_bytes(dir_ / "nan.raw", float_bytes(ramp_with_nan()));
    fs::path spec = write_spec(spec_text(
        "{\"path\": \"nan.raw\", \"dims\": [4, 4, 4], \"type\": \"float32\", \"non_finite\": \"zero\"}"));
    Outcome o = render(spec);
    ASSERT_EQ(o.status, 0) << o.err;
    EXPECT_TRUE(o.err.empty()) << o.err;
    EXPECT_TRUE(fs::exists(dir_ / "out" / "image.exr"));
    EXPECT_TRUE(fs::exists(dir_ / "out" / "spec.resolved.json"));
    EXPECT_NE(read_text(dir_ / "out" / "spec.resolved.json").find("\"non_finite\": \"zero\""),
              std::string::npos);
}

}  // namespace
