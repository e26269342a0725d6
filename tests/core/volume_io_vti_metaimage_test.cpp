// .vti and MetaImage loaders: files written here in every encoding the formats allow (the values are a
// closed form of the grid index, so every point is checked exactly), truncated and bad files, and
// where python3-vtk9 is installed, files written by VTK itself.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/volume_io.h"
#include "io_test_util.h"

namespace dvr {
namespace {

using test::Bytes;
using test::TempDir;

// f(i, j, k) = i + 10 j + 100 k - 50: exact in every type from int16 up, negative at some points.
constexpr int kNx = 3, kNy = 4, kNz = 5;
double closed_form(int i, int j, int k) { return i + 10.0 * j + 100.0 * k - 50.0; }

template <typename T>
Bytes grid_bytes(bool big_endian, double shift = 0.0) {
    Bytes out;
    for (int k = 0; k < kNz; ++k)
        for (int j = 0; j < kNy; ++j)
            for (int i = 0; i < kNx; ++i) test::put<T>(out, static_cast<T>(closed_form(i, j, k) + shift), big_endian);
    return out;
}

void expect_closed_form(const Volume &v, double shift = 0.0) {
    ASSERT_EQ(v.dims, glm::ivec3(kNx, kNy, kNz));
    for (int k = 0; k < kNz; ++k)
        for (int j = 0; j < kNy; ++j)
            for (int i = 0; i < kNx; ++i)
                ASSERT_EQ(v.at(i, j, k), static_cast<float>(closed_form(i, j, k) + shift)) << i << "," << j << "," << k;
}

void expect_input_error(const std::function<void()> &f, const std::vector<std::string> &parts) {
    try {
        f();
        ADD_FAILURE() << "no InputError thrown; expected one mentioning " << parts.front();
    } catch (const InputError &e) {
        const std::string message = e.what();
        for (const std::string &part : parts)
            EXPECT_NE(message.find(part), std::string::npos) << "message \"" << message << "\" lacks \"" << part << "\"";
        EXPECT_EQ(message.find('\n'), std::string::npos) << "message is not one line: " << message;
    }
}

std::string base64(const Bytes &data) {
    static const char *kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    for (std::size_t n = 0; n < data.size(); n += 3) {
        const unsigned v = (data[n] << 16) | (n + 1 < data.size() ? data[n + 1] << 8 : 0) |
                           (n + 2 < data.size() ? data[n + 2] : 0);
        out += kAlphabet[(v >> 18) & 63];
        out += kAlphabet[(v >> 12) & 63];
        out += n + 1 < data.size() ? kAlphabet[(v >> 6) & 63] : '=';
        out += n + 2 < data.size() ? kAlphabet[v & 63] : '=';
    }
    return out;
}

Bytes zlib_compress(const unsigned char *data, std::size_t size) {
    z_stream zs{};
    deflateInit(&zs, 6);
    Bytes out(deflateBound(&zs, size) + 16);
    zs.next_in = const_cast<unsigned char *>(data);
    zs.avail_in = static_cast<uInt>(size);
    zs.next_out = out.data();
    zs.avail_out = static_cast<uInt>(out.size());
    deflate(&zs, Z_FINISH);
    out.resize(zs.total_out);
    deflateEnd(&zs);
    return out;
}

// ---- .vti ---------------------------------------------------------------------------------------

struct VtiOptions {
    std::string format = "appended";    // ascii, binary, appended
    std::string encoding = "raw";       // appended: raw or base64
    bool zlib = false;
    bool uint64_header = false;
    bool big_endian = false;
    std::size_t block_size = 64;        // zlib: uncompressed bytes per block (several blocks per array)
    bool separate_base64_runs = true;   // zlib base64: header and blocks encoded apart, as VTK does
};

// The header + data of one binary array, in the options' conventions. Returns {header, data}.
std::pair<Bytes, Bytes> binary_array(const Bytes &values, const VtiOptions &o) {
    auto word = [&](Bytes &to, std::uint64_t v) {
        if (o.uint64_header) test::put<std::uint64_t>(to, v, o.big_endian);
        else test::put<std::uint32_t>(to, static_cast<std::uint32_t>(v), o.big_endian);
    };
    Bytes header, data;
    if (!o.zlib) {
        word(header, values.size());
        data = values;
        return {header, data};
    }
    const std::size_t blocks = (values.size() + o.block_size - 1) / o.block_size;
    const std::size_t last = values.size() % o.block_size;
    word(header, blocks);
    word(header, o.block_size);
    word(header, last);
    std::vector<Bytes> compressed;
    for (std::size_t b = 0; b < blocks; ++b) {
        const std::size_t size = std::min(o.block_size, values.size() - b * o.block_size);
        compressed.push_back(zlib_compress(values.data() + b * o.block_size, size));
        word(header, compressed.back().size());
    }
    for (const Bytes &c : compressed) test::append(data, c);
    return {header, data};
}

// A .vti of the closed form as int16 (or float32), extent starting at (2, 0, -1).
std::string vti_text(const VtiOptions &o, const std::string &type = "Int16") {
    const Bytes values = type == "Int16" ? grid_bytes<std::int16_t>(o.big_endian) : grid_bytes<float>(o.big_endian);
    std::string array_body, appended;
    std::string attributes = "format=\"" + o.format + "\"";
    if (o.format == "ascii") {
        for (int k = 0; k < kNz; ++k)
            for (int j = 0; j < kNy; ++j)
                for (int i = 0; i < kNx; ++i) array_body += std::to_string(static_cast<int>(closed_form(i, j, k))) + " ";
    } else {
        const auto [header, data] = binary_array(values, o);
        Bytes all = header;
        test::append(all, data);
        const std::string text =
            o.zlib && o.separate_base64_runs ? base64(header) + base64(data) : base64(all);
        if (o.format == "binary") {
            array_body = "\n" + text + "\n";
        } else {
            attributes += " offset=\"0\"";
            appended = o.encoding == "raw" ? std::string(all.begin(), all.end()) : text;
        }
    }
    std::string xml = "<?xml version=\"1.0\"?>\n<VTKFile type=\"ImageData\" version=\"1.0\" byte_order=\"" +
                      std::string(o.big_endian ? "BigEndian" : "LittleEndian") + "\" header_type=\"" +
                      (o.uint64_header ? "UInt64" : "UInt32") + "\"" +
                      (o.zlib ? " compressor=\"vtkZLibDataCompressor\"" : "") + ">\n"
                      "  <ImageData WholeExtent=\"2 4 0 3 -1 3\" Origin=\"1 2 3\" Spacing=\"0.5 0.25 2\">\n"
                      "    <Piece Extent=\"2 4 0 3 -1 3\">\n"
                      "      <PointData Scalars=\"density\">\n"
                      "        <DataArray type=\"Float32\" Name=\"other\" format=\"ascii\">0</DataArray>\n"
                      "        <DataArray type=\"" + type + "\" Name=\"density\" " + attributes + ">" + array_body +
                      "</DataArray>\n"
                      "      </PointData>\n      <CellData></CellData>\n    </Piece>\n  </ImageData>\n";
    if (o.format == "appended")
        xml += "  <AppendedData encoding=\"" + o.encoding + "\">\n   _" + appended + "\n  </AppendedData>\n";
    xml += "</VTKFile>\n";
    return xml;
}

Volume load_text(const TempDir &dir, const std::string &name, const std::string &text) {
    const std::string path = dir.file(name);
    test::write_bytes(path, Bytes(text.begin(), text.end()));
    return load_vti(path, NonFinitePolicy::error);
}

TEST(VolumeIoVti, EveryFormatEncodingCompressionHeaderAndByteOrder) {
    TempDir dir;
    int cases = 0;
    for (const std::string format : {"ascii", "binary", "appended"})
        for (const std::string encoding : {"raw", "base64"})
            for (bool zlib : {false, true})
                for (bool uint64_header : {false, true})
                    for (bool big_endian : {false, true}) {
                        if (format != "appended" && encoding == "base64") continue;
                        if (format == "ascii" && (zlib || uint64_header || big_endian)) continue;
                        VtiOptions o{format, encoding, zlib, uint64_header, big_endian};
                        SCOPED_TRACE(format + " " + encoding + (zlib ? " zlib" : "") + (uint64_header ? " UInt64" : "") +
                                     (big_endian ? " big-endian" : ""));
                        const Volume v = load_text(dir, "v.vti", vti_text(o));
                        expect_closed_form(v);
                        EXPECT_EQ(v.source_type, "int16");
                        // Origin + extent start * spacing: (1 + 2 * 0.5, 2 + 0, 3 - 2).
                        EXPECT_EQ(v.origin, glm::dvec3(2.0, 2.0, 1.0));
                        EXPECT_EQ(v.spacing, glm::dvec3(0.5, 0.25, 2.0));
                        ++cases;
                    }
    EXPECT_EQ(cases, 1 + 8 + 16);
}

TEST(VolumeIoVti, Base64AsOneRunAndFloat32) {
    TempDir dir;
    VtiOptions o;
    o.format = "binary";
    o.zlib = true;
    o.separate_base64_runs = false;
    expect_closed_form(load_text(dir, "one_run.vti", vti_text(o)));
    o = VtiOptions{};
    EXPECT_EQ(load_text(dir, "f.vti", vti_text(o, "Float32")).source_type, "float32");
}

TEST(VolumeIoVti, BadFiles) {
    TempDir dir;
    const std::string good = vti_text(VtiOptions{});
    auto replaced = [&](const std::string &from, const std::string &to) {
        std::string s = good;
        const std::size_t at = s.find(from);
        EXPECT_NE(at, std::string::npos) << from;
        return s.replace(at, from.size(), to);
    };
    auto bad = [&](const std::string &text, const std::vector<std::string> &parts) {
        expect_input_error([&] { load_text(dir, "bad.vti", text); }, parts);
    };
    bad("<VTKFile type=\"ImageData\"><ImageData", {"bad.vti", "not a readable VTK XML file"});
    bad(replaced("type=\"ImageData\"", "type=\"PolyData\""), {"PolyData", "expected ImageData"});
    bad(replaced("Spacing=\"0.5 0.25 2\"", "Spacing=\"0.5 0 2\""), {"Spacing[1]", "positive"});
    bad(replaced("Spacing=\"0.5 0.25 2\"", "Spacing=\"0.5 0.25 2\" Direction=\"0 1 0 1 0 0 0 0 1\""),
        {"Direction", "identity"});
    bad(replaced("Piece Extent=\"2 4 0 3 -1 3\"", "Piece Extent=\"2 4 0 3 -1 2\""), {"differs from WholeExtent"});
    bad(replaced("PointData Scalars=\"density\"", "PointData Scalars=\"nothing\""), {"nothing", "other, density"});
    bad(replaced("PointData Scalars=\"density\"", "PointData"), {"2 point-data arrays", "other, density"});
    bad(replaced("type=\"Int16\"", "type=\"Int12\""), {"array \"density\"", "Int12"});
    bad(replaced("Name=\"density\"", "Name=\"density\" NumberOfComponents=\"3\""), {"NumberOfComponents is 3"});
    bad(replaced("header_type=\"UInt32\"", "header_type=\"UInt16\""), {"header_type", "UInt16"});
    bad(replaced("header_type=\"UInt32\"", "header_type=\"UInt32\" compressor=\"vtkLZ4DataCompressor\""),
        {"vtkLZ4DataCompressor", "not supported"});
    bad(replaced("WholeExtent=\"2 4 0 3 -1 3\"", "WholeExtent=\"2 2 0 3 -1 3\""), {"at least 2 points"});
    // Truncated: the appended data cut short, its byte count wrong.
    std::string truncated = good;
    truncated.resize(good.find("\n  </AppendedData>") - 7);
    bad(truncated, {"array \"density\"", "truncated data array"});
    bad(replaced("   _\x78", "   _\x77"), {"holds 119 bytes", "need 120"});
    // zlib: a corrupt block, a wrong uncompressed size.
    VtiOptions o;
    o.zlib = true;
    std::string compressed = vti_text(o);
    // 120 bytes in blocks of 64: 2 blocks, a header of 5 words; byte 2 of the first block is deflate data.
    compressed[compressed.find("   _") + 4 + 5 * 4 + 2] ^= 0x55;
    bad(compressed, {"block 1 of 2"});
    VtiOptions ascii;
    ascii.format = "ascii";
    std::string short_ascii = vti_text(ascii);
    short_ascii.replace(short_ascii.find("382 </DataArray>"), 4, "");
    bad(short_ascii, {"ascii data array", "missing"});
}

// ---- MetaImage ----------------------------------------------------------------------------------

struct MhaOptions {
    std::string element_type = "MET_SHORT";
    bool msb = false;
    bool compressed = false;
    bool ascii = false;
};

std::string mha_header(const MhaOptions &o, const std::string &data_file, std::size_t compressed_size = 0) {
    std::string h = "ObjectType = Image\nNDims = 3\nBinaryData = " + std::string(o.ascii ? "False" : "True") +
                    "\nBinaryDataByteOrderMSB = " + (o.msb ? "True" : "False") +
                    "\nCompressedData = " + (o.compressed ? "True" : "False") + "\n";
    if (o.compressed) h += "CompressedDataSize = " + std::to_string(compressed_size) + "\n";
    h += "TransformMatrix = 1 0 0 0 1 0 0 0 1\nOffset = -1 0.5 7\nCenterOfRotation = 0 0 0\n"
         "ElementSpacing = 0.5 0.25 2\nDimSize = 3 4 5\nElementType = " + o.element_type +
         "\nElementDataFile = " + data_file + "\n";
    return h;
}

Bytes mha_data(const MhaOptions &o) {
    if (o.ascii) {
        std::string text;
        for (int k = 0; k < kNz; ++k)
            for (int j = 0; j < kNy; ++j)
                for (int i = 0; i < kNx; ++i) text += std::to_string(static_cast<int>(closed_form(i, j, k))) + " ";
        return Bytes(text.begin(), text.end());
    }
    Bytes raw = o.element_type == "MET_SHORT"    ? grid_bytes<std::int16_t>(o.msb)
                : o.element_type == "MET_FLOAT"  ? grid_bytes<float>(o.msb)
                : o.element_type == "MET_DOUBLE" ? grid_bytes<double>(o.msb)
                : o.element_type == "MET_LONG"   ? grid_bytes<std::int32_t>(o.msb)
                                                 : grid_bytes<std::uint16_t>(o.msb, 50.0);
    return o.compressed ? zlib_compress(raw.data(), raw.size()) : raw;
}

TEST(VolumeIoMetaImage, LocalAndSeparateEveryTypeByteOrderCompression) {
    TempDir dir;
    for (const std::string type : {"MET_SHORT", "MET_USHORT", "MET_LONG", "MET_FLOAT", "MET_DOUBLE"})
        for (bool msb : {false, true})
            for (bool compressed : {false, true}) {
                SCOPED_TRACE(type + (msb ? " MSB" : "") + (compressed ? " compressed" : ""));
                MhaOptions o{type, msb, compressed};
                const Bytes data = mha_data(o);
                const double shift = type == "MET_USHORT" ? 50.0 : 0.0;
                // .mha: header and data in one file.
                std::string header = mha_header(o, "LOCAL", data.size());
                Bytes file(header.begin(), header.end());
                test::append(file, data);
                test::write_bytes(dir.file("v.mha"), file);
                const Volume local = load_metaimage(dir.file("v.mha"), NonFinitePolicy::error);
                expect_closed_form(local, shift);
                EXPECT_EQ(local.origin, glm::dvec3(-1.0, 0.5, 7.0));
                EXPECT_EQ(local.spacing, glm::dvec3(0.5, 0.25, 2.0));
                // .mhd: the data in a file beside it.
                header = mha_header(o, "v.raw", data.size());
                test::write_bytes(dir.file("v.mhd"), Bytes(header.begin(), header.end()));
                test::write_bytes(dir.file("v.raw"), data);
                expect_closed_form(load_metaimage(dir.file("v.mhd"), NonFinitePolicy::error), shift);
            }
    MhaOptions ascii;
    ascii.ascii = true;
    std::string header = mha_header(ascii, "LOCAL");
    Bytes file(header.begin(), header.end());
    test::append(file, mha_data(ascii));
    test::write_bytes(dir.file("ascii.mha"), file);
    expect_closed_form(load_metaimage(dir.file("ascii.mha"), NonFinitePolicy::error));
}

TEST(VolumeIoMetaImage, HeaderSizeOfASeparateFile) {
    TempDir dir;
    MhaOptions o;
    Bytes data = {1, 2, 3, 4, 5, 6, 7};
    test::append(data, mha_data(o));
    test::write_bytes(dir.file("h.raw"), data);
    for (const std::string size : {"7", "-1"}) {
        std::string header = mha_header(o, "h.raw");
        header.insert(header.find("ElementDataFile"), "HeaderSize = " + size + "\n");
        test::write_bytes(dir.file("h.mhd"), Bytes(header.begin(), header.end()));
        expect_closed_form(load_metaimage(dir.file("h.mhd"), NonFinitePolicy::error));
    }
}

TEST(VolumeIoMetaImage, BadFiles) {
    TempDir dir;
    const MhaOptions o;
    const Bytes data = mha_data(o);
    auto bad_header = [&](const std::string &from, const std::string &to, const std::vector<std::string> &parts,
                          const Bytes &body) {
        std::string header = mha_header(o, "LOCAL");
        const std::size_t at = header.find(from);
        ASSERT_NE(at, std::string::npos) << from;
        header.replace(at, from.size(), to);
        Bytes file(header.begin(), header.end());
        test::append(file, body);
        test::write_bytes(dir.file("bad.mha"), file);
        expect_input_error([&] { load_metaimage(dir.file("bad.mha"), NonFinitePolicy::error); }, parts);
    };
    bad_header("NDims = 3", "NDims = 2", {"bad.mha", "NDims = 2", "3-dimensional"}, data);
    bad_header("ElementType = MET_SHORT", "ElementType = MET_HALF", {"MET_HALF", "is not one of"}, data);
    bad_header("DimSize = 3 4 5", "DimSize = 3 4", {"DimSize", "expected 3 numbers"}, data);
    bad_header("DimSize = 3 4 5", "DimSize = 3 4 1", {"at least 2 points"}, data);
    bad_header("ElementSpacing = 0.5 0.25 2", "ElementSpacing = 0.5 -0.25 2", {"ElementSpacing", "positive"}, data);
    bad_header("TransformMatrix = 1 0 0 0 1 0 0 0 1", "TransformMatrix = 0 1 0 1 0 0 0 0 1",
               {"TransformMatrix", "identity"}, data);
    bad_header("ObjectType = Image", "ObjectType = Image\nElementNumberOfChannels = 3", {"ElementNumberOfChannels = 3"},
               data);
    bad_header("ElementDataFile = LOCAL", "", {"no ElementDataFile"}, Bytes{});
    bad_header("NDims = 3", "NDims 3", {"header line 2", "not \"Key = Value\""}, data);
    bad_header("ElementDataFile = LOCAL", "ElementDataFile = missing.raw", {"missing.raw", "file not found"}, data);
    // Truncated and too long.
    Bytes short_data(data.begin(), data.end() - 3);
    bad_header("NDims", "NDims", {"117 bytes of data", "needs 120"}, short_data);
    Bytes long_data = data;
    long_data.push_back(0);
    bad_header("NDims", "NDims", {"121 bytes of data", "needs 120"}, long_data);
    // Compressed: truncated, corrupt.
    MhaOptions c;
    c.compressed = true;
    const Bytes compressed = mha_data(c);
    auto bad_compressed = [&](const Bytes &body, std::size_t stated, const std::vector<std::string> &parts) {
        const std::string header = mha_header(c, "LOCAL", stated);
        Bytes file(header.begin(), header.end());
        test::append(file, body);
        test::write_bytes(dir.file("c.mha"), file);
        expect_input_error([&] { load_metaimage(dir.file("c.mha"), NonFinitePolicy::error); }, parts);
    };
    bad_compressed(Bytes(compressed.begin(), compressed.end() - 6), compressed.size() - 6,
                   {"c.mha", "compressed data", "truncated"});
    bad_compressed(Bytes(compressed.begin(), compressed.end() - 6), compressed.size(),
                   {"CompressedDataSize", "truncated"});
    Bytes corrupt = compressed;
    corrupt[4] ^= 0xff;
    bad_compressed(corrupt, corrupt.size(), {"c.mha", "compressed data"});
}

// ---- files written by VTK (python3-vtk9), when it is installed ------------------------------------

TEST(VolumeIoVtkWritten, VtiAndMhaFromVtk) {
    // Debian's interpreter, where python3-vtk9 lives (a python3 earlier on PATH may lack it).
    const std::string python = std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
    if (std::system((python + " -c 'import vtkmodules.vtkIOXML' > /dev/null 2>&1").c_str()) != 0)
        GTEST_SKIP() << "python3-vtk9 is not installed";
    TempDir dir;
    const std::string script = std::string(DVR_SOURCE_DIR) + "/tests/core/write_vtk_volumes.py";
    const std::string command = python + " " + script + " " + dir.path().string();
    ASSERT_EQ(std::system(command.c_str()), 0) << command;
    for (const std::string name : {"ascii.vti", "binary.vti", "appended.vti", "appended_zlib.vti", "base64_zlib.vti",
                                   "image.mha", "compressed.mha", "image.mhd"}) {
        SCOPED_TRACE(name);
        VolumeSpec spec;
        spec.path = dir.file(name);
        const Volume v = load_volume(spec);
        expect_closed_form(v);
        EXPECT_EQ(v.spacing, glm::dvec3(0.5, 0.25, 2.0));
        EXPECT_EQ(v.origin, glm::dvec3(1.0, 2.0, 3.0));
    }
}

}  // namespace
}  // namespace dvr
