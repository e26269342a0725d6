// MetaImage (.mha, .mhd) loader: the "Key = Value" header read here (MetaIO is not packaged on its
// own in Debian; ITK and VTK vendor it), the data read and checked here. See load_metaimage.
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <sstream>
#include <vector>

#include "core/error.h"
#include "core/volume_io.h"
#include "core/volume_loading.h"

namespace dvr {

using namespace volume_loading;

namespace {

namespace fs = std::filesystem;
using Bytes = std::vector<unsigned char>;

// MetaIO's element types and their sizes (metaTypes.h: MET_LONG and MET_ULONG are 4 bytes).
const char *met_type_name(const std::string &type) {
    static const std::pair<const char *, const char *> kTypes[] = {
        {"MET_CHAR", "int8"},      {"MET_UCHAR", "uint8"},       {"MET_SHORT", "int16"},
        {"MET_USHORT", "uint16"},  {"MET_INT", "int32"},         {"MET_UINT", "uint32"},
        {"MET_LONG", "int32"},     {"MET_ULONG", "uint32"},      {"MET_LONG_LONG", "int64"},
        {"MET_ULONG_LONG", "uint64"}, {"MET_FLOAT", "float32"},  {"MET_DOUBLE", "float64"}};
    for (const auto &[met, ours] : kTypes)
        if (type == met) return ours;
    return nullptr;
}

std::string trim(const std::string &s) {
    const auto start = s.find_first_not_of(" \t\r");
    if (start == std::string::npos) return "";
    const auto end = s.find_last_not_of(" \t\r");
    return s.substr(start, end - start + 1);
}

std::vector<double> numbers(const std::string &path, const std::string &key, const std::string &value, int n) {
    std::istringstream in(value);
    std::vector<double> out;
    double v;
    while (in >> v) out.push_back(v);
    in.clear();
    std::string rest;
    if (static_cast<int>(out.size()) != n || (in >> rest))
        throw_input_error(path, "{} = {}: expected {} numbers", key, value, n);
    return out;
}

bool boolean(const std::string &path, const std::string &key, const std::string &value) {
    const std::string v = lowercase(value);
    if (v == "true" || v == "1") return true;
    if (v == "false" || v == "0") return false;
    throw_input_error(path, "{} = {}: expected True or False", key, value);
}

template <typename T>
void parse_ascii(const std::string &where, std::istream &in, std::size_t count, Bytes &out) {
    out.resize(count * sizeof(T));
    for (std::size_t n = 0; n < count; ++n) {
        double wide = 0.0;  // MetaIO writes ASCII values as decimal numbers
        if (!(in >> wide))
            throw_input_error(where, "ASCII data: value {} of {} is missing or not a number", n + 1, count);
        if constexpr (std::is_integral_v<T>) {
            if (wide != std::floor(wide) || wide < static_cast<double>(std::numeric_limits<T>::min()) ||
                wide > static_cast<double>(std::numeric_limits<T>::max()))
                throw_input_error(where, "ASCII data: value {} ({}) is not an integer of the element type", n + 1,
                                  wide);
        }
        const T value = static_cast<T>(wide);
        std::memcpy(out.data() + n * sizeof(T), &value, sizeof(T));
    }
}

Bytes parse_ascii_values(const std::string &where, const std::string &type, std::istream &in, std::size_t count) {
    Bytes out;
    if (type == "int8") parse_ascii<std::int8_t>(where, in, count, out);
    else if (type == "uint8") parse_ascii<std::uint8_t>(where, in, count, out);
    else if (type == "int16") parse_ascii<std::int16_t>(where, in, count, out);
    else if (type == "uint16") parse_ascii<std::uint16_t>(where, in, count, out);
    else if (type == "int32") parse_ascii<std::int32_t>(where, in, count, out);
    else if (type == "uint32") parse_ascii<std::uint32_t>(where, in, count, out);
    else if (type == "int64") parse_ascii<std::int64_t>(where, in, count, out);
    else if (type == "uint64") parse_ascii<std::uint64_t>(where, in, count, out);
    else if (type == "float32") parse_ascii<float>(where, in, count, out);
    else parse_ascii<double>(where, in, count, out);
    std::string extra;
    if (in >> extra) throw_input_error(where, "ASCII data holds more than the {} values of DimSize", count);
    return out;
}

std::string read_file(const std::string &path) {
    require_regular_file(path);
    std::ifstream in(path, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (!in && !in.eof()) throw_input_error(path, "read error");
    return bytes;
}

}  // namespace

Volume load_metaimage(const std::string &path, NonFinitePolicy policy, LoadReport *report) {
    const std::string file = read_file(path);
    // The header: "Key = Value" lines up to ElementDataFile, which MetaIO requires to be the last.
    std::map<std::string, std::string> fields;
    std::size_t at = 0;
    std::size_t data_start = std::string::npos;  // LOCAL: the byte after ElementDataFile's line
    int line_number = 0;
    while (at < file.size()) {
        std::size_t end = file.find('\n', at);
        if (end == std::string::npos) end = file.size();
        const std::string line = file.substr(at, end - at);
        ++line_number;
        at = end + 1;
        if (trim(line).empty()) continue;
        const std::size_t equals = line.find('=');
        if (equals == std::string::npos)
            throw_input_error(path, "header line {} \"{}\" is not \"Key = Value\"", line_number,
                              trim(line).substr(0, 60));
        const std::string key = trim(line.substr(0, equals));
        const std::string value = trim(line.substr(equals + 1));
        fields[key] = value;
        if (key == "ElementDataFile") {
            data_start = std::min(at, file.size());
            break;
        }
    }
    auto field = [&](const std::string &key) -> const std::string * {
        const auto it = fields.find(key);
        return it == fields.end() ? nullptr : &it->second;
    };
    auto required = [&](const std::string &key) -> const std::string & {
        const std::string *v = field(key);
        if (!v) throw_input_error(path, "the header lacks {}", key);
        return *v;
    };
    if (!field("ElementDataFile"))
        throw_input_error(path, "not a MetaImage header, or truncated: no ElementDataFile line");
    if (const std::string *object = field("ObjectType"); object && *object != "Image")
        throw_input_error(path, "ObjectType = {}; expected Image", *object);
    const std::string &ndims = required("NDims");
    if (ndims != "3") throw_input_error(path, "NDims = {}; a volume must be 3-dimensional", ndims);
    const std::vector<double> dims = numbers(path, "DimSize", required("DimSize"), 3);
    for (double d : dims)
        if (d != std::floor(d)) throw_input_error(path, "DimSize = {}: expected integers", required("DimSize"));
    if (const std::string *channels = field("ElementNumberOfChannels"); channels && *channels != "1")
        throw_input_error(path, "ElementNumberOfChannels = {}; a volume needs 1 (scalars)", *channels);
    const std::string &element_type = required("ElementType");
    const char *type = met_type_name(element_type);
    if (!type)
        throw_input_error(path,
                          "ElementType = {} is not one of MET_CHAR, MET_UCHAR, MET_SHORT, MET_USHORT, MET_INT, "
                          "MET_UINT, MET_LONG, MET_ULONG, MET_LONG_LONG, MET_ULONG_LONG, MET_FLOAT, MET_DOUBLE",
                          element_type);
    for (const char *key : {"TransformMatrix", "Rotation", "Orientation"}) {
        if (const std::string *m = field(key)) {
            const std::vector<double> matrix = numbers(path, key, *m, 9);
            for (int n = 0; n < 9; ++n)
                if (matrix[static_cast<std::size_t>(n)] != (n % 4 == 0 ? 1.0 : 0.0))
                    throw_input_error(path, "{} = {} is not the identity; dvrcompare's grids are axis-aligned",
                                      key, *m);
        }
    }
    glm::dvec3 origin(0.0), spacing(1.0);
    for (const char *key : {"Offset", "Position", "Origin"}) {
        if (const std::string *o = field(key)) {
            const std::vector<double> v = numbers(path, key, *o, 3);
            origin = glm::dvec3(v[0], v[1], v[2]);
            break;
        }
    }
    for (const char *key : {"ElementSpacing", "ElementSize"}) {
        if (const std::string *s = field(key)) {
            const std::vector<double> v = numbers(path, key, *s, 3);
            spacing = glm::dvec3(v[0], v[1], v[2]);
            for (int a = 0; a < 3; ++a)
                if (!(spacing[a] > 0.0) || !std::isfinite(spacing[a]))
                    throw_input_error(path, "{} = {}: the spacing must be positive", key, *s);
            break;
        }
    }
    bool msb = false;
    for (const char *key : {"BinaryDataByteOrderMSB", "ElementByteOrderMSB"})
        if (const std::string *v = field(key)) msb = boolean(path, key, *v);
    const bool binary = field("BinaryData") ? boolean(path, "BinaryData", *field("BinaryData")) : true;
    const bool compressed =
        field("CompressedData") ? boolean(path, "CompressedData", *field("CompressedData")) : false;
    if (compressed && !binary) throw_input_error(path, "CompressedData = True with BinaryData = False");

    const std::size_t points = check_grid(path, static_cast<long long>(dims[0]), static_cast<long long>(dims[1]),
                                          static_cast<long long>(dims[2]));
    const std::size_t value_bytes = scalar_type_size(type);
    const std::size_t expected = points * value_bytes;

    // The data: the rest of this file (LOCAL) or a file beside the header.
    const std::string &data_file = required("ElementDataFile");
    std::string data_path = path;
    std::string separate;  // the separate file's bytes
    const char *data = nullptr;
    std::size_t available = 0;
    if (data_file == "LOCAL") {
        data = file.data() + data_start;
        available = file.size() - data_start;
    } else {
        if (data_file == "LIST" || data_file.find('%') != std::string::npos)
            throw_input_error(path, "ElementDataFile = {}: a list of slice files is not supported; expected LOCAL "
                                    "or one file", data_file);
        fs::path p(data_file);
        if (p.is_relative()) p = fs::path(path).parent_path() / p;
        data_path = p.lexically_normal().string();
        separate = read_file(data_path);
        data = separate.data();
        available = separate.size();
        long long header_size = 0;
        if (const std::string *h = field("HeaderSize")) {
            try {
                header_size = std::stoll(*h);
            } catch (const std::exception &) {
                throw_input_error(path, "HeaderSize = {}: expected an integer", *h);
            }
        }
        if (header_size == -1 && !compressed) {
            if (available < expected)
                throw_input_error(data_path, "holds {} bytes; DimSize and ElementType need {}", available, expected);
            data += available - expected;
            available = expected;
        } else if (header_size < 0) {
            throw_input_error(path, "HeaderSize = {}: expected 0 or more (or -1 for uncompressed data)", header_size);
        } else {
            if (static_cast<std::size_t>(header_size) > available)
                throw_input_error(data_path, "holds {} bytes, fewer than HeaderSize = {}", available, header_size);
            data += header_size;
            available -= static_cast<std::size_t>(header_size);
        }
    }

    Bytes bytes;
    bool swap = msb != (std::endian::native == std::endian::big);
    if (!binary) {
        std::istringstream in(std::string(data, available));
        bytes = parse_ascii_values(data_path, type, in, points);
        swap = false;
    } else if (compressed) {
        std::size_t size = available;
        if (const std::string *c = field("CompressedDataSize")) {
            unsigned long long stated = 0;
            try {
                stated = std::stoull(*c);
            } catch (const std::exception &) {
                throw_input_error(path, "CompressedDataSize = {}: expected an integer", *c);
            }
            if (stated > available)
                throw_input_error(data_path, "truncated: CompressedDataSize = {} but {} bytes follow the header",
                                  stated, available);
            size = stated;
        }
        bytes = inflate_exactly(data_path, "compressed data", reinterpret_cast<const unsigned char *>(data), size,
                                expected);
    } else {
        if (available != expected)
            throw_input_error(data_path, "{} bytes of data; DimSize {} x {} x {} of {} needs {}", available,
                              dims[0], dims[1], dims[2], element_type, expected);
        bytes.assign(data, data + available);
    }

    Volume volume;
    volume.source = path;
    volume.dims = glm::ivec3(static_cast<int>(dims[0]), static_cast<int>(dims[1]), static_cast<int>(dims[2]));
    volume.spacing = spacing;
    volume.origin = origin;
    convert_values(path, volume, type, bytes.data(), swap);
    finish_values(path, volume, policy, report);
    return volume;
}

}  // namespace dvr
