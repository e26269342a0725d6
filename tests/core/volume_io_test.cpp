// Volume loaders: the bundled files against an independent decoder (zlib + a hand-parsed header),
// hand-written NRRD / NIfTI / raw files of every type and byte order, and every kind of bad input.
#include "core/volume_io.h"

#include <bzlib.h>
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <sstream>

#include "core/error.h"
#include "io_test_util.h"

namespace dvr {
namespace {

using test::Bytes;
using test::TempDir;

static_assert(std::endian::native == std::endian::little, "the independent decoders assume little-endian");

std::string data_file(const std::string &name) { return std::string(DVR_TEST_DATA_DIR) + "/" + name; }

// Runs f, which must throw InputError whose message holds every one of `parts`.
void expect_input_error(const std::function<void()> &f, const std::vector<std::string> &parts) {
    try {
        f();
        ADD_FAILURE() << "no InputError thrown; expected one mentioning " << parts.front();
    } catch (const InputError &e) {
        const std::string message = e.what();
        for (const std::string &part : parts)
            EXPECT_NE(message.find(part), std::string::npos)
                << "message \"" << message << "\" lacks \"" << part << "\"";
        EXPECT_EQ(message.find('\n'), std::string::npos) << "message is not one line: " << message;
    }
}

// ---- an independent NRRD reader for the bundled files: text header, blank line, gzip payload -----
struct NrrdFile {
    std::map<std::string, std::string> fields;
    Bytes payload;  // decompressed
};

NrrdFile read_nrrd_independently(const std::string &path) {
    const Bytes bytes = test::read_bytes(path);
    const std::string text(bytes.begin(), bytes.end());
    const std::size_t end = text.find("\n\n");
    if (end == std::string::npos) throw std::runtime_error("no blank line");
    NrrdFile file;
    std::istringstream lines(text.substr(0, end));
    for (std::string line; std::getline(lines, line);) {
        const std::size_t colon = line.find(": ");
        if (line.empty() || line[0] == '#' || colon == std::string::npos) continue;
        file.fields[line.substr(0, colon)] = line.substr(colon + 2);
    }
    file.payload = test::gunzip(bytes.data() + end + 2, bytes.size() - end - 2);
    return file;
}

TEST(VolumeIoBundled, CtStentMatchesIndependentDecoder) {
    const std::string path = data_file("ct_stent.nrrd");
    const NrrdFile file = read_nrrd_independently(path);
    ASSERT_EQ(file.fields.at("type"), "short");
    ASSERT_EQ(file.fields.at("sizes"), "128 128 256");
    ASSERT_EQ(file.fields.at("endian"), "little");
    ASSERT_EQ(file.payload.size(), 128u * 128 * 256 * 2);

    VolumeSpec spec;
    spec.path = path;
    const Volume v = load_volume(spec);
    EXPECT_EQ(v.dims, glm::ivec3(128, 128, 256));
    EXPECT_EQ(v.spacing, glm::dvec3(1.0));
    EXPECT_EQ(v.origin, glm::dvec3(0.0));
    EXPECT_EQ(v.source_type, "int16");
    EXPECT_EQ(v.source, path);
    EXPECT_EQ(v.min_value, 0.0f);
    EXPECT_EQ(v.max_value, 2000.0f);
    ASSERT_EQ(v.values.size(), v.point_count());
    // Every value, i fastest: int16 is exact in float, so equality.
    std::size_t mismatches = 0;
    for (std::size_t n = 0; n < v.values.size(); ++n)
        mismatches += v.values[n] != static_cast<float>(test::get_le<std::int16_t>(&file.payload[2 * n]));
    EXPECT_EQ(mismatches, 0u);
    const std::size_t n = v.index(64, 70, 128);
    EXPECT_EQ(v.at(64, 70, 128), test::get_le<std::int16_t>(&file.payload[2 * n]));
}

TEST(VolumeIoBundled, ImidePotentialMatchesIndependentDecoder) {
    const std::string path = data_file("imide_potential.nrrd");
    const NrrdFile file = read_nrrd_independently(path);
    ASSERT_EQ(file.fields.at("type"), "float");
    ASSERT_EQ(file.payload.size(), 23u * 43 * 48 * 4);

    const Volume v = load_nrrd(path, NonFinitePolicy::error);
    EXPECT_EQ(v.dims, glm::ivec3(23, 43, 48));
    EXPECT_EQ(v.spacing, glm::dvec3(0.4));  // "0.4" parsed to the nearest double, as here
    EXPECT_EQ(v.source_type, "float32");
    float lo = std::numeric_limits<float>::max(), hi = -lo;
    std::size_t mismatches = 0;
    for (std::size_t n = 0; n < v.values.size(); ++n) {
        const float expected = test::get_le<float>(&file.payload[4 * n]);
        mismatches += std::memcmp(&v.values[n], &expected, 4) != 0;
        lo = std::min(lo, expected);
        hi = std::max(hi, expected);
    }
    EXPECT_EQ(mismatches, 0u);
    EXPECT_EQ(v.min_value, lo);
    EXPECT_EQ(v.max_value, hi);
    // PROVENANCE.md gives the range to 2-3 digits.
    EXPECT_NEAR(v.min_value, -0.08, 0.005);
    EXPECT_NEAR(v.max_value, 52.2, 0.05);
}

TEST(VolumeIoBundled, MriHeadMatchesIndependentDecoder) {
    const std::string path = data_file("mri_head_ch2.nii.gz");
    const Bytes stream = [&] {
        const Bytes compressed = test::read_bytes(path);
        return test::gunzip(compressed.data(), compressed.size());
    }();
    ASSERT_GE(stream.size(), 352u);
    ASSERT_EQ(test::get_le<std::int32_t>(&stream[0]), 348);
    ASSERT_EQ(test::get_le<std::int16_t>(&stream[70]), 2);  // DT_UINT8
    const auto vox_offset = static_cast<std::size_t>(test::get_le<float>(&stream[108]));
    ASSERT_EQ(stream.size(), vox_offset + 181u * 217 * 181);

    VolumeSpec spec;
    spec.path = path;
    const Volume v = load_volume(spec);
    EXPECT_EQ(v.dims, glm::ivec3(181, 217, 181));
    EXPECT_EQ(v.spacing, glm::dvec3(1.0));
    EXPECT_EQ(v.source_type, "uint8");
    std::size_t mismatches = 0;
    unsigned char lo = 255, hi = 0;
    for (std::size_t n = 0; n < v.values.size(); ++n) {
        const unsigned char b = stream[vox_offset + n];
        mismatches += v.values[n] != static_cast<float>(b);
        lo = std::min(lo, b);
        hi = std::max(hi, b);
    }
    EXPECT_EQ(mismatches, 0u);
    EXPECT_EQ(v.min_value, lo);
    EXPECT_EQ(v.max_value, hi);
    EXPECT_GT(v.max_value, v.min_value);
}

// ---- hand-written NRRD files ----------------------------------------------------------------------
constexpr glm::ivec3 kDims{3, 4, 5};
constexpr std::size_t kCount = 60;

// Known values of each type: negatives for signed types, and for 64-bit types one value beyond 32 bits.
template <typename T>
T known_value(std::size_t n) {
    if constexpr (std::is_floating_point_v<T>) {
        if (n == kCount - 1) return static_cast<T>(sizeof(T) == 8 ? 1e30 : -1e20);
        return static_cast<T>(n * 0.25 - 3.0);
    } else if constexpr (std::is_signed_v<T>) {
        if (sizeof(T) == 8 && n == kCount - 1) return static_cast<T>(-(1LL << 40));
        return static_cast<T>(static_cast<int>(n * 7 % 61) - 30);
    } else {
        if (sizeof(T) == 8 && n == kCount - 1) return static_cast<T>(1ULL << 40);
        return static_cast<T>(n * 3);
    }
}

template <typename T>
Bytes known_payload(bool big_endian) {
    Bytes b;
    for (std::size_t n = 0; n < kCount; ++n) test::put<T>(b, known_value<T>(n), big_endian);
    return b;
}

std::string nrrd_header(const std::string &type, const std::string &sizes, bool big_endian, bool gz,
                        const std::string &extra = "spacings: 1 1 1\n", int dimension = 3) {
    return "NRRD0004\ntype: " + type + "\ndimension: " + std::to_string(dimension) + "\nsizes: " + sizes +
           "\n" + extra + "endian: " + (big_endian ? "big" : "little") +
           "\nencoding: " + (gz ? "gzip" : "raw") + "\n\n";
}

std::string write_nrrd(const TempDir &dir, const std::string &name, const std::string &header,
                       const Bytes &payload, bool gz) {
    Bytes file;
    test::append(file, header);
    test::append(file, gz ? test::gzip(payload) : payload);
    const std::string path = dir.file(name);
    test::write_bytes(path, file);
    return path;
}

template <typename T>
void nrrd_round_trip(const std::string &nrrd_type, const std::string &type_name) {
    TempDir dir;
    for (bool big : {false, true}) {
        for (bool gz : {false, true}) {
            SCOPED_TRACE(nrrd_type + (big ? " big" : " little") + (gz ? " gzip" : " raw"));
            const std::string path =
                write_nrrd(dir, "v.nrrd", nrrd_header(nrrd_type, "3 4 5", big, gz, "spacings: 0.5 2 3\n"),
                           known_payload<T>(big), gz);
            const Volume v = load_nrrd(path, NonFinitePolicy::error);
            ASSERT_EQ(v.dims, kDims);
            EXPECT_EQ(v.spacing, glm::dvec3(0.5, 2.0, 3.0));
            EXPECT_EQ(v.source_type, type_name);
            ASSERT_EQ(v.values.size(), kCount);
            for (std::size_t n = 0; n < kCount; ++n)
                EXPECT_EQ(v.values[n], static_cast<float>(known_value<T>(n)))
                    << "n = " << n;  // exact conversions
            float lo = v.values[0], hi = v.values[0];
            for (float x : v.values) lo = std::min(lo, x), hi = std::max(hi, x);
            EXPECT_EQ(v.min_value, lo);
            EXPECT_EQ(v.max_value, hi);
        }
    }
}

TEST(VolumeIoNrrd, RoundTripEveryTypeEndianEncoding) {
    nrrd_round_trip<std::int8_t>("int8", "int8");
    nrrd_round_trip<std::uint8_t>("uint8", "uint8");
    nrrd_round_trip<std::int16_t>("int16", "int16");
    nrrd_round_trip<std::uint16_t>("ushort", "uint16");
    nrrd_round_trip<std::int32_t>("int", "int32");
    nrrd_round_trip<std::uint32_t>("uint32", "uint32");
    nrrd_round_trip<std::int64_t>("int64", "int64");
    nrrd_round_trip<std::uint64_t>("uint64", "uint64");
    nrrd_round_trip<float>("float", "float32");
    nrrd_round_trip<double>("double", "float64");
}

TEST(VolumeIoNrrd, SpaceDirectionsAndOrigin) {
    TempDir dir;
    const std::string extra =
        "space: right-anterior-superior\nspace directions: (0.6,0.8,0) (0,3,0) (0,0,-0.5)\n"
        "space origin: (1.5,-2,3)\n";
    const std::string path = write_nrrd(dir, "s.nrrd", nrrd_header("float", "3 4 5", false, false, extra),
                                        known_payload<float>(false), false);
    const Volume v = load_nrrd(path, NonFinitePolicy::error);
    // Norms of the direction vectors; 0.6^2 + 0.8^2 rounds to within an ulp of 1.
    EXPECT_NEAR(v.spacing.x, 1.0, 1e-15);
    EXPECT_EQ(v.spacing.y, 3.0);
    EXPECT_EQ(v.spacing.z, 0.5);
    EXPECT_EQ(v.origin, glm::dvec3(1.5, -2.0, 3.0));
}

TEST(VolumeIoNrrd, DetachedHeader) {
    TempDir dir;
    test::write_bytes(dir.file("d.raw.gz"), test::gzip(known_payload<std::int16_t>(true)));
    std::string header = nrrd_header("short", "3 4 5", true, true);
    header.pop_back();  // the blank line ends an attached header only
    header += "data file: d.raw.gz\n";
    Bytes h;
    test::append(h, header);
    test::write_bytes(dir.file("d.nhdr"), h);
    VolumeSpec spec;
    spec.path = dir.file("d.nhdr");
    const Volume v = load_volume(spec);
    ASSERT_EQ(v.values.size(), kCount);
    for (std::size_t n = 0; n < kCount; ++n) EXPECT_EQ(v.values[n], known_value<std::int16_t>(n));
}

TEST(VolumeIoNrrd, BadInput) {
    TempDir dir;
    const auto load = [](const std::string &path) {
        return [path] { load_nrrd(path, NonFinitePolicy::error); };
    };

    expect_input_error(load(dir.file("missing.nrrd")), {"missing.nrrd", "not found"});

    // Truncated gzip payload: teem names expected and received byte counts.
    {
        Bytes file;
        test::append(file, nrrd_header("float", "3 4 5", false, true));
        Bytes gz = test::gzip(known_payload<float>(false));
        gz.resize(gz.size() / 2);
        test::append(file, gz);
        test::write_bytes(dir.file("cut_gz.nrrd"), file);
        expect_input_error(load(dir.file("cut_gz.nrrd")), {"cut_gz.nrrd", "expected"});
    }
    // Truncated raw payload.
    {
        Bytes payload = known_payload<float>(false);
        payload.resize(100);
        write_nrrd(dir, "cut_raw.nrrd", nrrd_header("float", "3 4 5", false, false), payload, false);
        expect_input_error(load(dir.file("cut_raw.nrrd")), {"cut_raw.nrrd", "240 bytes"});
    }
    // Corrupt gzip: the CRC-32 in the trailer no longer matches the data.
    {
        Bytes file;
        test::append(file, nrrd_header("float", "3 4 5", false, true));
        Bytes gz = test::gzip(known_payload<float>(false));
        gz[gz.size() - 8] ^= 0xff;
        test::append(file, gz);
        test::write_bytes(dir.file("crc.nrrd"), file);
        expect_input_error(load(dir.file("crc.nrrd")), {"crc.nrrd"});
    }
    // Corrupt deflate data.
    {
        Bytes file;
        test::append(file, nrrd_header("float", "3 4 5", false, true));
        Bytes gz = test::gzip(known_payload<float>(false));
        for (std::size_t n = 12; n < gz.size() - 8; ++n) gz[n] = 0xff;
        test::append(file, gz);
        test::write_bytes(dir.file("garbage.nrrd"), file);
        expect_input_error(load(dir.file("garbage.nrrd")), {"garbage.nrrd"});
    }
    // Dimensions other than 3.
    write_nrrd(
        dir, "4d.nrrd", nrrd_header("float", "3 4 5 2", false, false, "", 4),
        [] {
            Bytes b = known_payload<float>(false);
            test::append(b, known_payload<float>(false));
            return b;
        }(),
        false);
    expect_input_error(load(dir.file("4d.nrrd")), {"4d.nrrd", "4-dimensional"});
    write_nrrd(dir, "2d.nrrd", nrrd_header("float", "12 5", false, false, "", 2), known_payload<float>(false),
               false);
    expect_input_error(load(dir.file("2d.nrrd")), {"2d.nrrd", "2-dimensional"});
    // Block type.
    write_nrrd(
        dir, "block.nrrd",
        "NRRD0004\ntype: block\nblock size: 4\ndimension: 3\nsizes: 3 4 5\nendian: little\nencoding: raw\n\n",
        known_payload<float>(false), false);
    expect_input_error(load(dir.file("block.nrrd")), {"block.nrrd", "unsupported", "block"});
    // One point along an axis: no cells.
    write_nrrd(dir, "flat.nrrd", nrrd_header("float", "12 5 1", false, false), known_payload<float>(false),
               false);
    expect_input_error(load(dir.file("flat.nrrd")), {"flat.nrrd", "12 x 5 x 1", "at least 2 points"});
    // Sizes whose product overflows size_t, and sizes too big for memory (data never read).
    write_nrrd(dir, "overflow.nrrd", nrrd_header("uint8", "4294967296 4294967296 4294967296", false, false),
               {}, false);
    expect_input_error(load(dir.file("overflow.nrrd")), {"overflow.nrrd", "size_t"});
    write_nrrd(dir, "huge.nrrd", nrrd_header("uint8", "100000 100000 100000", false, false), {}, false);
    expect_input_error(load(dir.file("huge.nrrd")), {"huge.nrrd", "physical memory"});
    // Not NRRD: teem would read these as PNM or as a plain-text table (whose reader leaked on this
    // input, found by fuzzing); the loader takes only files with a NRRD magic.
    for (const char *text : {"NRRD00XXXXXXXXXnanXXXXX\n\n", "NRRD0001XXXXXXXnanXXXXX\n\n", "P5\n2 2\n255\n1234",
                             "1 2 3\n4 5 6\n", "NRRD0009\n", "NRRD0004", ""}) {
        Bytes file;
        test::append(file, std::string(text));
        test::write_bytes(dir.file("other.nrrd"), file);
        expect_input_error(load(dir.file("other.nrrd")), {"other.nrrd", "not a NRRD file"});
    }
    // A header cut short.
    {
        Bytes file;
        test::append(file, std::string("NRRD0004\ntype: float\ndimension: 3\n"));
        test::write_bytes(dir.file("header.nrrd"), file);
        expect_input_error(load(dir.file("header.nrrd")), {"header.nrrd"});
    }
}

// The other encodings teem reads (hex, ASCII, bzip2) and detached data in several files and after
// skipped lines: read as the header says, against the known payload.
Bytes bzip2(const Bytes &payload) {
    Bytes out(payload.size() + payload.size() / 100 + 600);
    unsigned int size = static_cast<unsigned int>(out.size());
    Bytes in = payload;
    EXPECT_EQ(BZ2_bzBuffToBuffCompress(reinterpret_cast<char *>(out.data()), &size,
                                       reinterpret_cast<char *>(in.data()), static_cast<unsigned int>(in.size()),
                                       9, 0, 0),
              BZ_OK);
    out.resize(size);
    return out;
}

std::string header_with(const std::string &encoding, const std::string &sizes, const std::string &extra = "") {
    return "NRRD0004\ntype: uchar\ndimension: 3\nsizes: " + sizes + "\n" + extra + "encoding: " + encoding + "\n";
}

void expect_known_uint8(const std::string &path) {
    const Volume v = load_nrrd(path, NonFinitePolicy::error);
    ASSERT_EQ(v.values.size(), kCount);
    for (std::size_t n = 0; n < kCount; ++n) EXPECT_EQ(v.values[n], known_value<std::uint8_t>(n)) << "n = " << n;
}

TEST(VolumeIoNrrd, HexAsciiBzip2AndDetachedFiles) {
    TempDir dir;
    const Bytes payload = known_payload<std::uint8_t>(false);
    {
        std::string hex;
        for (unsigned char b : payload) hex += fmt::format("{:02x}{}", b, hex.size() % 32 == 30 ? "\n" : "");
        write_nrrd(dir, "hex.nrrd", header_with("hex", "3 4 5") + "\n", Bytes(hex.begin(), hex.end()), false);
        expect_known_uint8(dir.file("hex.nrrd"));
    }
    {
        std::string ascii;
        for (unsigned char b : payload) ascii += std::to_string(b) + " ";
        write_nrrd(dir, "ascii.nrrd", header_with("ascii", "3 4 5") + "\n", Bytes(ascii.begin(), ascii.end()),
                   false);
        expect_known_uint8(dir.file("ascii.nrrd"));
    }
    write_nrrd(dir, "bz.nrrd", header_with("bzip2", "3 4 5") + "\n", bzip2(payload), false);
    expect_known_uint8(dir.file("bz.nrrd"));
    // Five slices, one a file, named by a format; each file starts with a line to skip.
    for (int z = 0; z < 5; ++z) {
        Bytes slice;
        test::append(slice, std::string("slice header line\n"));
        slice.insert(slice.end(), payload.begin() + z * 12, payload.begin() + (z + 1) * 12);
        test::write_bytes(dir.file(fmt::format("slice{:02d}.raw", z)), slice);
    }
    Bytes h;
    test::append(h, header_with("raw", "3 4 5", "line skip: 1\n") + "data file: slice%02d.raw 0 4 1\n");
    test::write_bytes(dir.file("slices.nhdr"), h);
    expect_known_uint8(dir.file("slices.nhdr"));
}

// A header can describe far more data than its file holds; teem allocates (and zeroes) the whole of
// it before reading, so the loader refuses such a file first, from the file's size, or, compressed,
// from what its data decompresses to. 400^3 doubles are 512 MB: any machine's check_grid passes
// them, and the message is the loader's own, naming what the data holds (teem's would not).
TEST(VolumeIoNrrd, DataTheHeaderDescribesMustBeInTheFile) {
    TempDir dir;
    const std::string sizes = "400 400 400";
    const std::string big = "NRRD0004\ntype: double\ndimension: 3\nsizes: " + sizes + "\nendian: little\nencoding: ";
    const Bytes six = {'1', ' ', '2', ' ', '3', '\n'};
    const struct {
        const char *encoding;
        Bytes data;
        const char *unit;
    } cases[] = {{"raw", six, "bytes of data"},
                 {"ascii", six, "characters of ASCII"},
                 {"hex", six, "characters of hex"},
                 {"bzip2", bzip2(six), "bytes of decompressed data"}};
    for (const auto &c : cases) {
        SCOPED_TRACE(c.encoding);
        const std::string name = std::string(c.encoding) + ".nrrd";
        write_nrrd(dir, name, big + c.encoding + "\n\n", c.data, false);
        expect_input_error([&] { load_nrrd(dir.file(name), NonFinitePolicy::error); },
                           {name, "64000000 points (512000000 bytes)", "its data holds", c.unit});
    }
    // Detached gzip data (teem reads it), and a list of two detached raw files, each short.
    test::write_bytes(dir.file("d.gz"), test::gzip(six));
    Bytes h;
    test::append(h, big + "gzip\ndata file: d.gz\n");
    test::write_bytes(dir.file("gz.nhdr"), h);
    expect_input_error([&] { load_nrrd(dir.file("gz.nhdr"), NonFinitePolicy::error); },
                       {"gz.nhdr", "its data holds 6 of the 512000000 bytes of decompressed data"});
    h.clear();
    test::append(h, "NRRD0004\ntype: double\ndimension: 3\nsizes: 400 400 2\nendian: little\nencoding: raw\n"
                    "data file: LIST\nd.gz\nd.gz\n");
    test::write_bytes(dir.file("list.nhdr"), h);
    const std::size_t gz_bytes = test::gzip(six).size();
    expect_input_error([&] { load_nrrd(dir.file("list.nhdr"), NonFinitePolicy::error); },
                       {"list.nhdr", fmt::format("its data holds {} of the 2560000 bytes of data", 2 * gz_bytes)});
}

TEST(VolumeIoNrrd, NonFiniteValues) {
    TempDir dir;
    for (bool gz : {false, true}) {
        Bytes payload;
        for (std::size_t n = 0; n < kCount; ++n) {
            float v = static_cast<float>(n);
            if (n == 1 + 3 * (2 + 4 * 3))
                v = std::numeric_limits<float>::quiet_NaN();  // grid point (1, 2, 3)
            if (n == kCount - 1) v = -std::numeric_limits<float>::infinity();
            test::put<float>(payload, v);
        }
        const std::string path =
            write_nrrd(dir, "nan.nrrd", nrrd_header("float", "3 4 5", false, gz), payload, gz);
        expect_input_error([&] { load_nrrd(path, NonFinitePolicy::error); },
                           {"nan.nrrd", "NaN", "(1, 2, 3)", "2 non-finite"});
        LoadReport report;
        const Volume v = load_nrrd(path, NonFinitePolicy::zero, &report);
        EXPECT_EQ(report.non_finite_replaced, 2u);
        EXPECT_EQ(v.at(1, 2, 3), 0.0f);
        EXPECT_EQ(v.at(2, 3, 4), 0.0f);
        EXPECT_EQ(v.at(2, 2, 3), 44.0f);
        EXPECT_EQ(v.min_value, 0.0f);
        EXPECT_EQ(v.max_value, 58.0f);
    }
    // Inf first: the message says which.
    Bytes payload;
    for (std::size_t n = 0; n < kCount; ++n) test::put<double>(payload, n == 5 ? HUGE_VAL : 1.0);
    const std::string path =
        write_nrrd(dir, "inf.nrrd", nrrd_header("double", "3 4 5", false, false), payload, false);
    expect_input_error([&] { load_nrrd(path, NonFinitePolicy::error); },
                       {"inf.nrrd", "+Inf", "(2, 1, 0)", "the only non-finite value"});
    // A finite float64 beyond the float32 range is an error too (it would become Inf).
    payload.clear();
    for (std::size_t n = 0; n < kCount; ++n) test::put<double>(payload, n == 7 ? 1e300 : 1.0);
    write_nrrd(dir, "big.nrrd", nrrd_header("double", "3 4 5", false, false), payload, false);
    expect_input_error([&] { load_nrrd(dir.file("big.nrrd"), NonFinitePolicy::zero); },
                       {"big.nrrd", "(1, 2, 0)", "float32 range"});
}

// ---- hand-written NIfTI-1 files (348-byte header, 4-byte extension flag, data at 352) ------------
struct NiftiHeader {
    short dim[8] = {3, 3, 4, 5, 1, 1, 1, 1};
    short datatype = 16;
    short bitpix = 32;
    float pixdim[8] = {1, 1, 1, 1, 0, 0, 0, 0};
    float vox_offset = 352;
    float scl_slope = 0;
    float scl_inter = 0;
};

Bytes nifti_bytes(const NiftiHeader &h, const Bytes &payload, bool big) {
    Bytes b(352, 0);
    auto set = [&](std::size_t at, auto value) {
        Bytes v;
        test::put(v, value, big);
        std::copy(v.begin(), v.end(), b.begin() + static_cast<std::ptrdiff_t>(at));
    };
    set(0, std::int32_t{348});
    for (int d = 0; d < 8; ++d) set(40 + 2 * d, h.dim[d]);
    set(70, h.datatype);
    set(72, h.bitpix);
    for (int d = 0; d < 8; ++d) set(76 + 4 * d, h.pixdim[d]);
    set(108, h.vox_offset);
    set(112, h.scl_slope);
    set(116, h.scl_inter);
    std::memcpy(&b[344], "n+1", 4);
    test::append(b, payload);
    return b;
}

std::string write_nifti(const TempDir &dir, const std::string &name, const NiftiHeader &h,
                        const Bytes &payload, bool big = false) {
    const Bytes file = nifti_bytes(h, payload, big);
    const bool gz = name.size() > 3 && name.substr(name.size() - 3) == ".gz";
    test::write_bytes(dir.file(name), gz ? test::gzip(file) : file);
    return dir.file(name);
}

TEST(VolumeIoNifti, Int16WithScaling) {
    TempDir dir;
    NiftiHeader h;
    h.datatype = 4;
    h.bitpix = 16;
    h.pixdim[1] = -0.5f;  // |pixdim|: the sign is the orientation, not the spacing
    h.pixdim[2] = 2.0f;
    h.pixdim[3] = 1.25f;
    h.scl_slope = 2.0f;
    h.scl_inter = -1.0f;
    for (bool big : {false, true}) {
        for (const char *name : {"s.nii", "s.nii.gz"}) {
            SCOPED_TRACE(std::string(name) + (big ? " big" : " little"));
            const std::string path = write_nifti(dir, name, h, known_payload<std::int16_t>(big), big);
            VolumeSpec spec;
            spec.path = path;
            const Volume v = load_volume(spec);
            EXPECT_EQ(v.dims, kDims);
            EXPECT_EQ(v.spacing, glm::dvec3(0.5, 2.0, 1.25));
            EXPECT_EQ(v.origin, glm::dvec3(0.0));
            EXPECT_EQ(v.source_type, "int16");
            for (std::size_t n = 0; n < kCount; ++n)  // small integers: exact
                EXPECT_EQ(v.values[n], 2.0f * known_value<std::int16_t>(n) - 1.0f) << n;
        }
    }
}

TEST(VolumeIoNifti, TypesWithoutScaling) {
    TempDir dir;
    const auto check = [&](short datatype, short bitpix, const Bytes &payload, const std::string &type,
                           const std::function<float(std::size_t)> &expected) {
        SCOPED_TRACE(type);
        NiftiHeader h;
        h.datatype = datatype;
        h.bitpix = bitpix;
        const Volume v = load_nifti(write_nifti(dir, "t.nii.gz", h, payload), NonFinitePolicy::error);
        EXPECT_EQ(v.source_type, type);
        for (std::size_t n = 0; n < kCount; ++n) EXPECT_EQ(v.values[n], expected(n)) << n;
    };
    check(2, 8, known_payload<std::uint8_t>(false), "uint8",
          [](std::size_t n) { return known_value<std::uint8_t>(n); });
    check(256, 8, known_payload<std::int8_t>(false), "int8",
          [](std::size_t n) { return known_value<std::int8_t>(n); });
    check(512, 16, known_payload<std::uint16_t>(false), "uint16",
          [](std::size_t n) { return known_value<std::uint16_t>(n); });
    check(8, 32, known_payload<std::int32_t>(false), "int32",
          [](std::size_t n) { return known_value<std::int32_t>(n); });
    check(768, 32, known_payload<std::uint32_t>(false), "uint32",
          [](std::size_t n) { return known_value<std::uint32_t>(n); });
    check(1024, 64, known_payload<std::int64_t>(false), "int64",
          [](std::size_t n) { return static_cast<float>(known_value<std::int64_t>(n)); });
    check(1280, 64, known_payload<std::uint64_t>(false), "uint64",
          [](std::size_t n) { return static_cast<float>(known_value<std::uint64_t>(n)); });
    check(16, 32, known_payload<float>(false), "float32",
          [](std::size_t n) { return known_value<float>(n); });
    check(64, 64, known_payload<double>(false), "float64",
          [](std::size_t n) { return static_cast<float>(known_value<double>(n)); });
}

TEST(VolumeIoNifti, BadInput) {
    TempDir dir;
    const auto load = [](const std::string &path) {
        return [path] { load_nifti(path, NonFinitePolicy::error); };
    };
    const NiftiHeader h;  // float32 3 x 4 x 5
    const Bytes payload = known_payload<float>(false);
    const std::size_t expected = 352 + kCount * 4;

    expect_input_error(load(dir.file("missing.nii.gz")), {"missing.nii.gz", "not found"});

    // Truncated gzip: nifti_clib would zero-fill the missing bytes.
    {
        Bytes gz = test::gzip(nifti_bytes(h, payload, false));
        gz.resize(gz.size() - 40);
        test::write_bytes(dir.file("cut.nii.gz"), gz);
        expect_input_error(load(dir.file("cut.nii.gz")), {"cut.nii.gz", "unexpected end of file",
                                                          "expected " + std::to_string(expected) + " bytes"});
    }
    // Corrupt CRC: nifti_clib never reads it.
    {
        Bytes gz = test::gzip(nifti_bytes(h, payload, false));
        gz[gz.size() - 8] ^= 0x5a;
        test::write_bytes(dir.file("crc.nii.gz"), gz);
        expect_input_error(load(dir.file("crc.nii.gz")), {"crc.nii.gz", "incorrect data check"});
    }
    // Uncompressed with data missing, and with extra data.
    {
        Bytes short_payload(payload.begin(), payload.end() - 4);
        write_nifti(dir, "short.nii", h, short_payload);
        expect_input_error(load(dir.file("short.nii")), {"short.nii", "expected " + std::to_string(expected),
                                                         "got " + std::to_string(expected - 4)});
        Bytes long_payload = payload;
        long_payload.resize(payload.size() + 8);
        write_nifti(dir, "long.nii.gz", h, long_payload);
        expect_input_error(
            load(dir.file("long.nii.gz")),
            {"long.nii.gz", "expected " + std::to_string(expected), "got " + std::to_string(expected + 8)});
    }
    // Unsupported types: complex64, RGB24.
    {
        NiftiHeader c = h;
        c.datatype = 32;
        c.bitpix = 64;
        Bytes p = payload;
        test::append(p, payload);
        write_nifti(dir, "complex.nii", c, p);
        expect_input_error(load(dir.file("complex.nii")), {"complex.nii", "unsupported", "32"});
        NiftiHeader rgb = h;
        rgb.datatype = 128;
        rgb.bitpix = 24;
        write_nifti(dir, "rgb.nii", rgb, Bytes(kCount * 3, 7));
        expect_input_error(load(dir.file("rgb.nii")), {"rgb.nii", "unsupported", "128"});
    }
    // Four dimensions with two volumes; and one point along an axis.
    {
        NiftiHeader t = h;
        t.dim[0] = 4;
        t.dim[4] = 2;
        Bytes p = payload;
        test::append(p, payload);
        write_nifti(dir, "4d.nii", t, p);
        expect_input_error(load(dir.file("4d.nii")), {"4d.nii", "4-dimensional"});
        NiftiHeader f = h;
        f.dim[1] = 1;
        f.dim[2] = 12;
        write_nifti(dir, "flat.nii", f, Bytes(payload.begin(), payload.begin() + 12 * 5 * 4));
        expect_input_error(load(dir.file("flat.nii")), {"flat.nii", "1 x 12 x 5", "at least 2 points"});
    }
    // Dimensions too big for memory (checked before reading any data).
    {
        NiftiHeader b = h;
        b.dim[1] = b.dim[2] = b.dim[3] = 32767;
        write_nifti(dir, "huge.nii", b, {});
        expect_input_error(load(dir.file("huge.nii")), {"huge.nii", "physical memory"});
    }
    // Not NIfTI at all.
    {
        Bytes junk;
        test::append(junk, std::string("this is not a nifti file"));
        test::write_bytes(dir.file("junk.nii"), junk);
        expect_input_error(load(dir.file("junk.nii")), {"junk.nii"});
    }
}

TEST(VolumeIoNifti, CorruptCrcAfterReadableHeader) {
    // Incompressible data, so the header inflates from the first input block and nifti_clib accepts
    // it; the CRC error shows only at the end of the stream.
    TempDir dir;
    NiftiHeader h;
    h.dim[1] = h.dim[2] = h.dim[3] = 24;
    Bytes payload;
    std::uint32_t state = 12345;
    for (int n = 0; n < 24 * 24 * 24; ++n) {
        state = state * 1664525u + 1013904223u;  // LCG: deterministic noise
        test::put<float>(payload, static_cast<float>(state >> 8) / (1 << 24));
    }
    Bytes gz = test::gzip(nifti_bytes(h, payload, false));
    ASSERT_GT(gz.size(), 40000u);
    const std::string path = dir.file("noise.nii.gz");
    test::write_bytes(path, gz);
    EXPECT_EQ(load_nifti(path, NonFinitePolicy::error).dims, glm::ivec3(24));
    gz[gz.size() - 6] ^= 0x01;  // a CRC-32 byte
    test::write_bytes(path, gz);
    expect_input_error(
        [&] { load_nifti(path, NonFinitePolicy::error); },
        {"noise.nii.gz", "incorrect data check", "expected " + std::to_string(352 + 24 * 24 * 24 * 4)});
}

TEST(VolumeIoNifti, NonFiniteValues) {
    TempDir dir;
    Bytes payload;
    for (std::size_t n = 0; n < kCount; ++n)
        test::put<float>(payload, n == 2 + 3 * (3 + 4 * 1) ? std::numeric_limits<float>::infinity() : 1.5f);
    const std::string path = write_nifti(dir, "inf.nii.gz", NiftiHeader{}, payload);
    // nifti_clib would silently turn this into 0.
    expect_input_error([&] { load_nifti(path, NonFinitePolicy::error); },
                       {"inf.nii.gz", "+Inf", "(2, 3, 1)"});
    LoadReport report;
    VolumeSpec spec;
    spec.path = path;
    spec.non_finite = NonFinitePolicy::zero;
    const Volume v = load_volume(spec, &report);
    EXPECT_EQ(report.non_finite_replaced, 1u);
    EXPECT_EQ(v.at(2, 3, 1), 0.0f);
    EXPECT_EQ(v.min_value, 0.0f);
    EXPECT_EQ(v.max_value, 1.5f);
}

// ---- raw ------------------------------------------------------------------------------------------
TEST(VolumeIoRaw, HeaderEndianAndSize) {
    TempDir dir;
    for (bool big : {false, true}) {
        Bytes file(16, 0xee);  // a 16-byte header to skip
        test::append(file, known_payload<std::uint16_t>(big));
        test::write_bytes(dir.file("v.raw"), file);
        VolumeSpec spec;
        spec.path = dir.file("v.raw");
        spec.raw_dims = kDims;
        spec.raw_type = "uint16";
        spec.raw_endian = big ? "big" : "little";
        spec.raw_spacing = glm::dvec3(1.0, 2.0, 4.0);
        spec.raw_header_bytes = 16;
        const Volume v = load_volume(spec);
        EXPECT_EQ(v.dims, kDims);
        EXPECT_EQ(v.spacing, glm::dvec3(1.0, 2.0, 4.0));
        EXPECT_EQ(v.source_type, "uint16");
        for (std::size_t n = 0; n < kCount; ++n) EXPECT_EQ(v.values[n], known_value<std::uint16_t>(n));

        spec.raw_header_bytes = 0;  // now the file is 16 bytes too long
        expect_input_error([&] { load_volume(spec); }, {"v.raw", "136", "120"});
        spec.raw_header_bytes = 16;
        spec.raw_type = "complex";
        expect_input_error([&] { load_volume(spec); }, {"v.raw", "complex", "uint8"});
        spec.raw_type = "uint16";
        spec.raw_endian = "middle";
        expect_input_error([&] { load_volume(spec); }, {"v.raw", "middle"});
        spec.raw_endian = "little";
        spec.raw_dims = glm::ivec3(0, 4, 5);
        expect_input_error([&] { load_volume(spec); }, {"v.raw", "0 x 4 x 5", "positive"});
        spec.raw_dims = glm::ivec3(1 << 20, 1 << 20, 4);
        expect_input_error([&] { load_volume(spec); }, {"v.raw", "physical memory"});
    }
}

TEST(VolumeIoDispatch, GeneratorAndExtensions) {
    VolumeSpec spec;
    spec.generator = "constant";
    spec.size = glm::ivec3(2, 3, 4);
    spec.value = 0.5;
    const Volume v = load_volume(spec);
    EXPECT_EQ(v.dims, glm::ivec3(2, 3, 4));
    EXPECT_EQ(v.min_value, 0.5f);

    VolumeSpec bad;
    bad.path = "/nonexistent/volume.vtk";
    expect_input_error([&] { load_volume(bad); }, {"volume.vtk", ".nrrd"});
    VolumeSpec none;
    expect_input_error([&] { load_volume(none); }, {"neither"});
    // Upper-case extensions are recognised.
    TempDir dir;
    std::filesystem::copy_file(data_file("imide_potential.nrrd"), dir.file("IMIDE.NRRD"));
    VolumeSpec upper;
    upper.path = dir.file("IMIDE.NRRD");
    EXPECT_EQ(load_volume(upper).dims, glm::ivec3(23, 43, 48));
}

}  // namespace
}  // namespace dvr
