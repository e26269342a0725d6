// VTK XML image data (.vti) loader: the XML structure through pugixml, the data arrays (ascii,
// base64, raw appended; uncompressed or zlib blocks) decoded here. See load_vti in volume_io.h.
#include <pugixml.hpp>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <sstream>
#include <vector>

#include "core/error.h"
#include "core/volume_io.h"
#include "core/volume_loading.h"

namespace dvr {

using namespace volume_loading;

namespace {

using Bytes = std::vector<unsigned char>;

// VTK's type names -> the loaders' scalar type names.
const char *vtk_type_name(const std::string &type) {
    static const std::pair<const char *, const char *> kTypes[] = {
        {"Int8", "int8"},     {"UInt8", "uint8"},     {"Int16", "int16"},     {"UInt16", "uint16"},
        {"Int32", "int32"},   {"UInt32", "uint32"},   {"Int64", "int64"},     {"UInt64", "uint64"},
        {"Float32", "float32"}, {"Float64", "float64"}, {"Char", "int8"},     {"UnsignedChar", "uint8"}};
    for (const auto &[vtk, ours] : kTypes)
        if (type == vtk) return ours;
    return nullptr;
}

int base64_value(unsigned char c) {
    if (c >= 'A' && c <= 'Z') return c - 'A';
    if (c >= 'a' && c <= 'z') return c - 'a' + 26;
    if (c >= '0' && c <= '9') return c - '0' + 52;
    if (c == '+') return 62;
    if (c == '/') return 63;
    return -1;
}

// Decodes base64 four characters at a time, each group on its own: VTK encodes a compressed array's
// header and its blocks as separate base64 runs, each with its own '=' padding, so padding may appear
// inside the text and not only at its end. Whitespace is skipped.
Bytes decode_base64(const std::string &where, const char *text, std::size_t size) {
    Bytes out;
    out.reserve(size / 4 * 3 + 3);
    int group[4];
    int count = 0;
    for (std::size_t n = 0; n < size; ++n) {
        const unsigned char c = static_cast<unsigned char>(text[n]);
        if (c == ' ' || c == '\n' || c == '\r' || c == '\t') continue;
        if (c == '=') {
            group[count++] = -2;
        } else {
            const int v = base64_value(c);
            if (v < 0) throw_input_error(where, "invalid base64 character '{}' at offset {}", static_cast<char>(c), n);
            if (count > 0 && group[count - 1] == -2)
                throw_input_error(where, "invalid base64: data after '=' within a group at offset {}", n);
            group[count++] = v;
        }
        if (count == 4) {
            if (group[0] < 0 || group[1] < 0) throw_input_error(where, "invalid base64 padding at offset {}", n);
            out.push_back(static_cast<unsigned char>((group[0] << 2) | (group[1] >> 4)));
            if (group[2] >= 0) out.push_back(static_cast<unsigned char>(((group[1] & 15) << 4) | (group[2] >> 2)));
            if (group[2] >= 0 && group[3] >= 0)
                out.push_back(static_cast<unsigned char>(((group[2] & 3) << 6) | group[3]));
            count = 0;
        }
    }
    if (count != 0) throw_input_error(where, "truncated base64 data ({} characters left over)", count);
    return out;
}

// The file's conventions for binary data.
struct Encoding {
    bool swap = false;            // byte order differs from the host's
    std::size_t header_size = 4;  // UInt32 or UInt64
    bool zlib = false;            // vtkZLibDataCompressor
};

std::uint64_t read_header_word(const Encoding &encoding, const unsigned char *p) {
    unsigned char bytes[8] = {};
    std::memcpy(bytes, p, encoding.header_size);
    if (encoding.swap) std::reverse(bytes, bytes + encoding.header_size);
    if (encoding.header_size == 4) {
        std::uint32_t v;
        std::memcpy(&v, bytes, 4);
        return v;
    }
    std::uint64_t v;
    std::memcpy(&v, bytes, 8);
    return v;
}

// A binary data array: the bytes from `data` on hold a header and the array's bytes, uncompressed
// ([byte count][bytes]) or zlib ([blocks][block size][last block size][compressed sizes...][blocks]).
// Returns the array's expected_bytes bytes; `available` bounds every read.
Bytes decode_binary_array(const std::string &where, const Encoding &encoding, const unsigned char *data,
                          std::size_t available, std::size_t expected_bytes) {
    const std::size_t h = encoding.header_size;
    auto need = [&](std::size_t end, const char *what) {
        if (end > available)
            throw_input_error(where, "truncated data array: its {} needs {} bytes, {} are there", what, end,
                              available);
    };
    if (!encoding.zlib) {
        need(h, "header");
        const std::uint64_t bytes = read_header_word(encoding, data);
        if (bytes != expected_bytes)
            throw_input_error(where, "the data array holds {} bytes; its extent and type need {}", bytes,
                              expected_bytes);
        need(h + expected_bytes, "data");
        return Bytes(data + h, data + h + expected_bytes);
    }
    need(3 * h, "compression header");
    const std::uint64_t blocks = read_header_word(encoding, data);
    const std::uint64_t block_size = read_header_word(encoding, data + h);
    const std::uint64_t last_size = read_header_word(encoding, data + 2 * h);
    if (blocks > available / h) throw_input_error(where, "corrupt compression header: {} blocks", blocks);
    need((3 + blocks) * h, "compression header");
    const std::uint64_t total =
        blocks == 0 ? 0 : (blocks - 1) * block_size + (last_size == 0 ? block_size : last_size);
    if (total != expected_bytes)
        throw_input_error(where,
                          "the compressed data array holds {} bytes ({} blocks of {}, the last {}); its extent "
                          "and type need {}",
                          total, blocks, block_size, last_size == 0 ? block_size : last_size, expected_bytes);
    Bytes out;
    out.reserve(expected_bytes);
    std::size_t at = (3 + blocks) * h;
    for (std::uint64_t b = 0; b < blocks; ++b) {
        const std::uint64_t compressed = read_header_word(encoding, data + (3 + b) * h);
        if (compressed > available - at)
            throw_input_error(where, "truncated data array: block {} of {} needs {} bytes, {} are there", b + 1,
                              blocks, compressed, available - at);
        const std::size_t size = b + 1 == blocks && last_size != 0 ? last_size : block_size;
        const Bytes block = inflate_exactly(where, fmt::format("block {} of {}", b + 1, blocks), data + at,
                                            compressed, size);
        out.insert(out.end(), block.begin(), block.end());
        at += compressed;
    }
    return out;
}

// The header bytes (of a base64 array) needed before the rest can be sized: 1 word uncompressed,
// 3 + blocks words compressed.
Bytes decode_base64_array(const std::string &where, const Encoding &encoding, const char *text,
                          std::size_t size, std::size_t expected_bytes) {
    const Bytes bytes = decode_base64(where, text, size);
    return decode_binary_array(where, encoding, bytes.data(), bytes.size(), expected_bytes);
}

// ascii: whitespace-separated numbers, converted to float64 and then to the array's bytes would lose
// 64-bit integers; they are parsed into the host representation of the type instead.
template <typename T>
void parse_ascii(const std::string &where, const char *text, std::size_t count, Bytes &out) {
    std::istringstream in(text);
    out.resize(count * sizeof(T));
    for (std::size_t n = 0; n < count; ++n) {
        T value{};
        if constexpr (sizeof(T) == 1) {
            int wide = 0;
            if (!(in >> wide) || wide < static_cast<int>(std::numeric_limits<T>::min()) ||
                wide > static_cast<int>(std::numeric_limits<T>::max()))
                throw_input_error(where, "ascii data array: value {} of {} is missing or not a number in range",
                                  n + 1, count);
            value = static_cast<T>(wide);
        } else if (!(in >> value)) {
            throw_input_error(where, "ascii data array: value {} of {} is missing or not a number", n + 1, count);
        }
        std::memcpy(out.data() + n * sizeof(T), &value, sizeof(T));
    }
    std::string extra;
    if (in >> extra) throw_input_error(where, "ascii data array holds more than the {} values of its extent", count);
}

Bytes parse_ascii_array(const std::string &where, const std::string &type, const char *text, std::size_t count) {
    Bytes out;
    if (type == "int8") parse_ascii<std::int8_t>(where, text, count, out);
    else if (type == "uint8") parse_ascii<std::uint8_t>(where, text, count, out);
    else if (type == "int16") parse_ascii<std::int16_t>(where, text, count, out);
    else if (type == "uint16") parse_ascii<std::uint16_t>(where, text, count, out);
    else if (type == "int32") parse_ascii<std::int32_t>(where, text, count, out);
    else if (type == "uint32") parse_ascii<std::uint32_t>(where, text, count, out);
    else if (type == "int64") parse_ascii<std::int64_t>(where, text, count, out);
    else if (type == "uint64") parse_ascii<std::uint64_t>(where, text, count, out);
    else if (type == "float32") parse_ascii<float>(where, text, count, out);
    else parse_ascii<double>(where, text, count, out);
    return out;
}

// "a b c" -> exactly n numbers.
std::vector<double> parse_numbers(const std::string &where, const char *attribute, const char *text, int n) {
    std::istringstream in(text);
    std::vector<double> values;
    double v;
    while (in >> v) values.push_back(v);
    std::string rest;
    in.clear();
    if (static_cast<int>(values.size()) != n || (in >> rest))
        throw_input_error(where, "{}=\"{}\": expected {} numbers", attribute, text, n);
    return values;
}

}  // namespace

Volume load_vti(const std::string &path, NonFinitePolicy policy, LoadReport *report) {
    require_regular_file(path);
    std::string file;
    {
        std::ifstream in(path, std::ios::binary);
        file.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
        if (!in && !in.eof()) throw_input_error(path, "read error");
    }
    // Raw appended data is not XML: the document is parsed up to the '_' that starts it, and closed.
    std::size_t appended_start = std::string::npos;  // offset of the byte after '_'
    std::string xml = file;
    const std::size_t appended_tag = file.find("<AppendedData");
    if (appended_tag != std::string::npos) {
        const std::size_t tag_end = file.find('>', appended_tag);
        if (tag_end == std::string::npos) throw_input_error(path, "truncated <AppendedData> element");
        const std::size_t underscore = file.find('_', tag_end);
        if (underscore == std::string::npos) throw_input_error(path, "<AppendedData> lacks the '_' that starts its data");
        appended_start = underscore + 1;
        xml = file.substr(0, tag_end + 1) + "</AppendedData></VTKFile>";
    }
    pugi::xml_document document;
    const pugi::xml_parse_result parsed = document.load_buffer(xml.data(), xml.size());
    if (!parsed)
        throw_input_error(path, "not a readable VTK XML file: {} at byte {}", parsed.description(), parsed.offset);
    const pugi::xml_node root = document.child("VTKFile");
    if (!root) throw_input_error(path, "not a VTK XML file (no <VTKFile> element)");
    const std::string file_type = root.attribute("type").value();
    if (file_type != "ImageData")
        throw_input_error(path, "VTKFile type=\"{}\"; expected ImageData (a .vti file)", file_type);

    Encoding encoding;
    const std::string byte_order = root.attribute("byte_order").as_string("LittleEndian");
    if (byte_order != "LittleEndian" && byte_order != "BigEndian")
        throw_input_error(path, "byte_order=\"{}\" is not one of LittleEndian, BigEndian", byte_order);
    encoding.swap = (byte_order == "BigEndian") != (std::endian::native == std::endian::big);
    const std::string header_type = root.attribute("header_type").as_string("UInt32");
    if (header_type != "UInt32" && header_type != "UInt64")
        throw_input_error(path, "header_type=\"{}\" is not one of UInt32, UInt64", header_type);
    encoding.header_size = header_type == "UInt64" ? 8 : 4;
    const std::string compressor = root.attribute("compressor").as_string("");
    if (!compressor.empty() && compressor != "vtkZLibDataCompressor")
        throw_input_error(path, "compressor=\"{}\" is not supported; expected vtkZLibDataCompressor or none",
                          compressor);
    encoding.zlib = !compressor.empty();

    const pugi::xml_node image = root.child("ImageData");
    if (!image) throw_input_error(path, "no <ImageData> element");
    const char *whole_text = image.attribute("WholeExtent").as_string(nullptr);
    if (!whole_text) throw_input_error(path, "<ImageData> lacks WholeExtent");
    const std::vector<double> whole = parse_numbers(path, "WholeExtent", whole_text, 6);
    const std::vector<double> origin = parse_numbers(path, "Origin", image.attribute("Origin").as_string("0 0 0"), 3);
    const std::vector<double> spacing =
        parse_numbers(path, "Spacing", image.attribute("Spacing").as_string("1 1 1"), 3);
    const std::vector<double> direction =
        parse_numbers(path, "Direction", image.attribute("Direction").as_string("1 0 0 0 1 0 0 0 1"), 9);
    for (int n = 0; n < 9; ++n) {
        if (direction[static_cast<std::size_t>(n)] != (n % 4 == 0 ? 1.0 : 0.0))
            throw_input_error(path,
                              "Direction=\"{}\" is not the identity; dvrcompare's grids are axis-aligned",
                              image.attribute("Direction").value());
    }
    for (int a = 0; a < 3; ++a) {
        const double s = spacing[static_cast<std::size_t>(a)];
        if (!(s > 0.0) || !std::isfinite(s))
            throw_input_error(path, "Spacing[{}] is {}; the spacing must be positive", a, s);
    }
    long long lo[3], n_points[3];
    for (int a = 0; a < 3; ++a) {
        lo[a] = static_cast<long long>(whole[2 * a]);
        n_points[a] = static_cast<long long>(whole[2 * a + 1]) - lo[a] + 1;
    }
    const std::size_t points = check_grid(path, n_points[0], n_points[1], n_points[2]);

    std::vector<pugi::xml_node> pieces;
    for (pugi::xml_node piece : image.children("Piece")) pieces.push_back(piece);
    if (pieces.size() != 1)
        throw_input_error(path, "{} <Piece> elements; a volume is read from exactly one piece", pieces.size());
    const std::vector<double> extent =
        parse_numbers(path, "Piece Extent", pieces[0].attribute("Extent").as_string(""), 6);
    if (extent != whole)
        throw_input_error(path, "Piece Extent=\"{}\" differs from WholeExtent=\"{}\"; one piece must cover it",
                          pieces[0].attribute("Extent").value(), whole_text);

    const pugi::xml_node point_data = pieces[0].child("PointData");
    std::vector<pugi::xml_node> arrays;
    std::string names;
    for (pugi::xml_node a : point_data.children("DataArray")) {
        arrays.push_back(a);
        names += (names.empty() ? "" : ", ") + std::string(a.attribute("Name").value());
    }
    if (arrays.empty()) throw_input_error(path, "the piece has no point-data array (cell data is not read)");
    pugi::xml_node array;
    const std::string scalars = point_data.attribute("Scalars").as_string("");
    if (!scalars.empty()) {
        for (pugi::xml_node a : arrays)
            if (scalars == a.attribute("Name").value()) array = a;
        if (!array) throw_input_error(path, "PointData Scalars=\"{}\" names no array (there are: {})", scalars, names);
    } else if (arrays.size() == 1) {
        array = arrays[0];
    } else {
        throw_input_error(path, "{} point-data arrays ({}) and no PointData Scalars attribute naming one",
                          arrays.size(), names);
    }
    const std::string name = array.attribute("Name").value();
    const std::string where = fmt::format("{}: array \"{}\"", path, name);
    const int components = array.attribute("NumberOfComponents").as_int(1);
    if (components != 1)
        throw_input_error(where, "NumberOfComponents is {}; a volume needs 1 (scalars)", components);
    const std::string vtk_type = array.attribute("type").value();
    const char *type = vtk_type_name(vtk_type);
    if (!type)
        throw_input_error(where, "type=\"{}\" is not one of Int8, UInt8, Int16, UInt16, Int32, UInt32, Int64, "
                                 "UInt64, Float32, Float64",
                          vtk_type);
    const std::size_t expected_bytes = points * scalar_type_size(type);
    const std::string format = array.attribute("format").value();

    Bytes bytes;
    bool swap = encoding.swap;
    if (format == "ascii") {
        bytes = parse_ascii_array(where, type, array.child_value(), points);
        swap = false;
    } else if (format == "binary") {
        const std::string text = array.child_value();
        bytes = decode_base64_array(where, encoding, text.data(), text.size(), expected_bytes);
    } else if (format == "appended") {
        if (appended_start == std::string::npos)
            throw_input_error(where, "format=\"appended\" but the file has no <AppendedData>");
        const pugi::xml_attribute offset_attribute = array.attribute("offset");
        if (!offset_attribute) throw_input_error(where, "format=\"appended\" without an offset");
        const unsigned long long offset = offset_attribute.as_ullong();
        const std::string appended_encoding_value =
            root.child("AppendedData").attribute("encoding").as_string("raw");
        if (appended_encoding_value != "raw" && appended_encoding_value != "base64")
            throw_input_error(path, "AppendedData encoding=\"{}\" is not one of raw, base64", appended_encoding_value);
        // The data ends where </AppendedData> begins (raw bytes may contain anything, so from the end).
        std::size_t end = file.rfind("</AppendedData>");
        if (end == std::string::npos || end < appended_start) end = file.size();
        const std::size_t available = end - appended_start;
        if (offset > available)
            throw_input_error(where, "offset {} lies beyond the {} bytes of appended data", offset, available);
        if (appended_encoding_value == "raw") {
            bytes = decode_binary_array(where, encoding,
                                        reinterpret_cast<const unsigned char *>(file.data()) + appended_start + offset,
                                        available - offset, expected_bytes);
        } else {
            // Offsets count base64 characters; the array's text runs to the next array's offset or the end.
            std::size_t stop = available;
            for (const pugi::xpath_node &a : document.select_nodes("//DataArray[@format='appended']")) {
                const unsigned long long other = a.node().attribute("offset").as_ullong();
                if (other > offset && other < stop) stop = other;
            }
            bytes = decode_base64_array(where, encoding, file.data() + appended_start + offset, stop - offset,
                                        expected_bytes);
        }
    } else {
        throw_input_error(where, "format=\"{}\" is not one of ascii, binary, appended", format);
    }

    Volume volume;
    volume.source = path;
    volume.dims = glm::ivec3(static_cast<int>(n_points[0]), static_cast<int>(n_points[1]), static_cast<int>(n_points[2]));
    for (int a = 0; a < 3; ++a) {
        volume.spacing[a] = spacing[static_cast<std::size_t>(a)];
        volume.origin[a] = origin[static_cast<std::size_t>(a)] + static_cast<double>(lo[a]) * volume.spacing[a];
    }
    convert_values(path, volume, type, bytes.data(), swap);
    finish_values(path, volume, policy, report);
    return volume;
}

}  // namespace dvr
