#include "core/volume_io.h"

#include <nifti1_io.h>
#include <teem/nrrd.h>
#include <fcntl.h>
#include <unistd.h>
#include <bzlib.h>
#include <zlib.h>

#include <algorithm>
#include <bit>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <mutex>
#include <sstream>
#include <type_traits>
#include <vector>

#include "core/error.h"
#include "core/file_stamp.h"
#include "core/generators.h"
#include "core/volume_loading.h"

namespace dvr {

namespace fs = std::filesystem;

namespace volume_loading {

// ---- shared checks ------------------------------------------------------------------------------

void require_regular_file(const std::string &path) {
    std::error_code ec;
    const auto status = fs::status(path, ec);
    if (ec || !fs::exists(status)) throw_input_error(path, "file not found");
    if (!fs::is_regular_file(status)) throw_input_error(path, "not a regular file");
}

std::size_t physical_memory_bytes() {
    const long pages = sysconf(_SC_PHYS_PAGES);
    const long page_size = sysconf(_SC_PAGESIZE);
    if (pages <= 0 || page_size <= 0) return SIZE_MAX;
    std::size_t bytes = 0;
    if (__builtin_mul_overflow(static_cast<std::size_t>(pages), static_cast<std::size_t>(page_size), &bytes))
        return SIZE_MAX;
    return bytes;
}

// Checks a grid's dimensions and returns the number of points. The cell model needs at least 2 points
// per axis; the float32 copy must fit in physical memory.
std::size_t check_grid(const std::string &where, long long nx, long long ny, long long nz) {
    const long long n[3] = {nx, ny, nz};
    for (long long d : n) {
        if (d <= 0)
            throw_input_error(where, "dimensions {} x {} x {}: every dimension must be positive", nx, ny, nz);
    }
    for (long long d : n) {
        if (d < 2)
            throw_input_error(where,
                              "dimensions {} x {} x {}: a volume needs at least 2 points per axis "
                              "(a cell spans 2 x 2 x 2 points)",
                              nx, ny, nz);
        if (d > INT_MAX)
            throw_input_error(where, "dimensions {} x {} x {}: a dimension exceeds {}", nx, ny, nz, INT_MAX);
    }
    std::size_t points = 1;
    for (long long d : n) {
        if (__builtin_mul_overflow(points, static_cast<std::size_t>(d), &points))
            throw_input_error(where, "dimensions {} x {} x {}: the number of points overflows size_t", nx, ny,
                              nz);
    }
    std::size_t bytes = 0;
    const std::size_t memory = physical_memory_bytes();
    if (__builtin_mul_overflow(points, sizeof(float), &bytes) || bytes >= memory)
        throw_input_error(
            where,
            "dimensions {} x {} x {}: {} points need {} bytes as float32, more than the {} bytes "
            "of physical memory",
            nx, ny, nz, points, points * sizeof(float), memory);
    return points;
}

// ---- conversion to float32 ----------------------------------------------------------------------

template <typename T>
T load_scalar(const unsigned char *p, bool swap) {
    unsigned char bytes[sizeof(T)];
    std::memcpy(bytes, p, sizeof(T));
    if (swap) std::reverse(bytes, bytes + sizeof(T));
    T value;
    std::memcpy(&value, bytes, sizeof(T));
    return value;
}


// Converts count values of type T to float. Returns the index of the first finite source value that
// does not fit in float32 (after scaling), or SIZE_MAX if every one fits.
template <typename T>
std::size_t convert_typed(const unsigned char *src, std::size_t count, bool swap, Scaling scaling,
                          float *dst) {
    std::size_t first_overflow = SIZE_MAX;
    for (std::size_t n = 0; n < count; ++n) {
        const T raw = load_scalar<T>(src + n * sizeof(T), swap);
        float out;
        if (scaling.apply) {
            const double v = scaling.slope * static_cast<double>(raw) + scaling.intercept;
            out = static_cast<float>(v);
            if (std::isfinite(v) && !std::isfinite(out) && first_overflow == SIZE_MAX) first_overflow = n;
        } else {
            out = static_cast<float>(raw);
            if constexpr (std::is_same_v<T, double>) {
                if (std::isfinite(raw) && !std::isfinite(out) && first_overflow == SIZE_MAX)
                    first_overflow = n;
            }
        }
        dst[n] = out;
    }
    return first_overflow;
}

std::string grid_point_text(const Volume &volume, std::size_t n) {
    const std::size_t nx = static_cast<std::size_t>(volume.dims.x);
    const std::size_t ny = static_cast<std::size_t>(volume.dims.y);
    return fmt::format("({}, {}, {})", n % nx, (n / nx) % ny, n / (nx * ny));
}

// Fills volume.values (volume.dims set) from bytes of the named type.
void convert_values(const std::string &where, Volume &volume, const std::string &type,
                    const unsigned char *src, bool swap, Scaling scaling) {
    const std::size_t count = volume.point_count();
    volume.values.resize(count);
    float *dst = volume.values.data();
    std::size_t overflow = SIZE_MAX;
    if (type == "uint8")
        overflow = convert_typed<std::uint8_t>(src, count, swap, scaling, dst);
    else if (type == "int8")
        overflow = convert_typed<std::int8_t>(src, count, swap, scaling, dst);
    else if (type == "uint16")
        overflow = convert_typed<std::uint16_t>(src, count, swap, scaling, dst);
    else if (type == "int16")
        overflow = convert_typed<std::int16_t>(src, count, swap, scaling, dst);
    else if (type == "uint32")
        overflow = convert_typed<std::uint32_t>(src, count, swap, scaling, dst);
    else if (type == "int32")
        overflow = convert_typed<std::int32_t>(src, count, swap, scaling, dst);
    else if (type == "uint64")
        overflow = convert_typed<std::uint64_t>(src, count, swap, scaling, dst);
    else if (type == "int64")
        overflow = convert_typed<std::int64_t>(src, count, swap, scaling, dst);
    else if (type == "float32")
        overflow = convert_typed<float>(src, count, swap, scaling, dst);
    else if (type == "float64")
        overflow = convert_typed<double>(src, count, swap, scaling, dst);
    else
        throw_input_error(where, "unsupported scalar type \"{}\"", type);
    volume.source_type = type;
    if (overflow != SIZE_MAX)
        throw_input_error(where, "the value at grid point {} is outside the float32 range",
                          grid_point_text(volume, overflow));
}

// Applies the non-finite policy, then computes the value range.
void finish_values(const std::string &where, Volume &volume, NonFinitePolicy policy, LoadReport *report) {
    std::size_t first = SIZE_MAX;
    std::size_t count = 0;
    for (std::size_t n = 0; n < volume.values.size(); ++n) {
        if (!std::isfinite(volume.values[n])) {
            if (first == SIZE_MAX) first = n;
            ++count;
        }
    }
    if (count > 0) {
        if (policy == NonFinitePolicy::error) {
            const float v = volume.values[first];
            throw_input_error(
                where,
                "{} at grid point {} ({}); set volume.non_finite to \"zero\" to replace non-finite "
                "values with 0",
                std::isnan(v) ? "NaN" : (v > 0 ? "+Inf" : "-Inf"), grid_point_text(volume, first),
                count == 1 ? std::string("the only non-finite value")
                           : fmt::format("the first of {} non-finite values", count));
        }
        for (float &v : volume.values) {
            if (!std::isfinite(v)) v = 0.0f;
        }
    }
    if (report) report->non_finite_replaced = count;
    volume.update_range();
}

std::string lowercase(std::string s) {
    std::transform(s.begin(), s.end(), s.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return s;
}

bool ends_with(const std::string &s, const std::string &suffix) {
    return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// ---- gzip streams ------------------------------------------------------------------------------

struct GzStream {
    std::vector<unsigned char> bytes;  // the first `limit` bytes of the stream
    std::size_t total = 0;             // bytes in the whole stream (up to where reading stopped)
    std::string error;                 // zlib's message, empty when the stream read cleanly to its end
};

// Reads a (possibly gzip-compressed) stream that starts `offset` bytes into the file to its end: the
// first `limit` bytes are kept, the rest only counted. zlib checks the CRC and length of every gzip
// member; a truncated stream is an error.
GzStream read_gz_stream(const std::string &path, std::size_t limit, std::size_t offset = 0) {
    GzStream stream;
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0 || ::lseek(fd, static_cast<off_t>(offset), SEEK_SET) < 0) {
        if (fd >= 0) ::close(fd);
        stream.error = "cannot open";
        return stream;
    }
    gzFile gz = gzdopen(fd, "rb");  // owns fd from here
    if (!gz) {
        ::close(fd);
        stream.error = "cannot open";
        return stream;
    }
    gzbuffer(gz, 1 << 17);
    // Moderate chunks: a read that fails (bad CRC) returns -1 and its bytes go uncounted. The buffer
    // grows with what was read, not to `limit` at once: a header may claim gigabytes in a file of a
    // few hundred bytes (found by fuzzing: 180 M voxels allocated and zeroed before the short read).
    constexpr std::size_t kChunk = std::size_t{1} << 16;
    bool eof = false;
    while (stream.total < limit) {
        const unsigned want = static_cast<unsigned>(std::min(kChunk, limit - stream.total));
        stream.bytes.resize(stream.total + want);
        const int got = gzread(gz, stream.bytes.data() + stream.total, want);
        if (got <= 0) {
            eof = true;
            break;
        }
        stream.total += static_cast<std::size_t>(got);
    }
    if (!eof) {
        std::vector<unsigned char> scratch(1 << 16);
        for (;;) {
            const int got = gzread(gz, scratch.data(), static_cast<unsigned>(scratch.size()));
            if (got <= 0) break;
            stream.total += static_cast<std::size_t>(got);
        }
    }
    int errnum = Z_OK;
    const char *message = gzerror(gz, &errnum);
    if (errnum != Z_OK) {
        stream.error = (message && *message) ? message : fmt::format("zlib error {}", errnum);
        // zlib prefixes its message with the path, which the caller names already.
        const std::string prefix = path + ": ";
        if (stream.error.compare(0, prefix.size(), prefix) == 0) stream.error.erase(0, prefix.size());
    }
    gzclose_r(gz);
    stream.bytes.resize(std::min(stream.total, limit));
    return stream;
}


std::vector<unsigned char> inflate_exactly(const std::string &where, const std::string &what,
                                           const unsigned char *data, std::size_t size, std::size_t expected) {
    std::vector<unsigned char> out(expected);
    z_stream stream{};
    // 15 + 32: a zlib or a gzip header, detected from the stream.
    if (inflateInit2(&stream, 15 + 32) != Z_OK) throw_input_error(where, "{}: zlib cannot start", what);
    std::size_t in_done = 0, out_done = 0;
    int status = Z_OK;
    unsigned char spare = 0;  // receives a byte beyond `expected`, if the stream holds more
    while (status == Z_OK) {
        const std::size_t in_chunk = std::min<std::size_t>(size - in_done, UINT_MAX);
        stream.next_in = const_cast<unsigned char *>(data + in_done);
        stream.avail_in = static_cast<unsigned>(in_chunk);
        const bool beyond = out_done == expected;
        const std::size_t out_chunk = beyond ? 1 : std::min<std::size_t>(expected - out_done, UINT_MAX);
        stream.next_out = beyond ? &spare : out.data() + out_done;
        stream.avail_out = static_cast<unsigned>(out_chunk);
        status = inflate(&stream, Z_NO_FLUSH);
        in_done += in_chunk - stream.avail_in;
        const std::size_t produced = out_chunk - stream.avail_out;
        if (beyond && produced > 0) {
            inflateEnd(&stream);
            throw_input_error(where, "{}: decompresses to more than the {} bytes expected", what, expected);
        }
        if (!beyond) out_done += produced;
        // Output space is always left, so Z_BUF_ERROR means the input ended before the stream did.
        if (status == Z_BUF_ERROR) break;
    }
    const std::string message = stream.msg ? stream.msg : "";
    inflateEnd(&stream);
    if (status != Z_STREAM_END) {
        if (status == Z_OK || status == Z_BUF_ERROR)
            throw_input_error(where, "{}: truncated zlib stream ({} of {} bytes decompressed)", what, out_done,
                              expected);
        throw_input_error(where, "{}: corrupt zlib stream: {} ({} of {} bytes decompressed)", what,
                          message.empty() ? fmt::format("zlib error {}", status) : message, out_done, expected);
    }
    if (out_done != expected)
        throw_input_error(where, "{}: decompresses to {} bytes; {} were expected", what, out_done, expected);
    return out;
}

}  // namespace volume_loading

using namespace volume_loading;

namespace {

// ---- NRRD (teem) --------------------------------------------------------------------------------

// teem's error text for NRRD: several lines, the last non-empty one names the cause.
std::string take_teem_error() {
    char *text = biffGetDone(NRRD);
    if (!text) return "unknown teem error";
    std::string all(text);
    std::free(text);
    std::string last;
    std::istringstream lines(all);
    for (std::string line; std::getline(lines, line);) {
        const auto start = line.find_first_not_of(" \t");
        if (start == std::string::npos) continue;
        last = line.substr(start);
    }
    const std::string prefix = "[nrrd] ";
    if (last.compare(0, prefix.size(), prefix) == 0) last = last.substr(prefix.size());
    return last.empty() ? "unknown teem error" : last;
}

const char *nrrd_type_name(int type) {
    switch (type) {
        case nrrdTypeChar:
            return "int8";
        case nrrdTypeUChar:
            return "uint8";
        case nrrdTypeShort:
            return "int16";
        case nrrdTypeUShort:
            return "uint16";
        case nrrdTypeInt:
            return "int32";
        case nrrdTypeUInt:
            return "uint32";
        case nrrdTypeLLong:
            return "int64";
        case nrrdTypeULLong:
            return "uint64";
        case nrrdTypeFloat:
            return "float32";
        case nrrdTypeDouble:
            return "float64";
        default:
            return nullptr;
    }
}

struct NrrdDeleter {
    void operator()(Nrrd *nrrd) const { nrrdNuke(nrrd); }
};
struct NrrdIoDeleter {
    void operator()(NrrdIoState *nio) const { nrrdIoStateNix(nio); }
};
using NrrdPtr = std::unique_ptr<Nrrd, NrrdDeleter>;

// Reads the header alone (header_only) or the whole file. `data_bytes` (for a whole read) is what the
// header describes, quoted when the data turns out short or corrupt.
// teem's error stack (biff) and its settings are process-wide: one load at a time.
std::mutex &teem_mutex() {
    static std::mutex mutex;
    return mutex;
}

// How the header says the data is stored: for the data that is read here rather than by teem, and
// for the check that the data the header describes is there before teem allocates room for it.
struct NrrdStorage {
    bool gzip_attached = false;  // gzip encoding, data in the same file right after the header
    int endian = 0;              // airEndianLittle, airEndianBig, or 0 (unknown: 1-byte types)
    const NrrdEncoding *encoding = nullptr;
    std::vector<std::string> data_files;  // the detached data files, in order; empty: attached data
    unsigned line_skip = 0;
    long byte_skip = 0;  // -1: the data ends the file (raw only)
};

// The detached data files of a header read by teem, as teem opens them: a name that is not absolute
// is relative to the header's directory. The "data file: FORMAT MIN MAX STEP" form holds one integer
// conversion (teem checks it as it reads the header); the loop stops at the first file that is not
// there, so a header naming two billion files costs one failed stat.
std::vector<std::string> nrrd_data_files(const std::string &path, const NrrdIoState &nio) {
    const auto resolve = [&](const std::string &name) {
        if (name.empty() || name[0] == '/' || !nio.path) return name;
        return std::string(nio.path) + "/" + name;
    };
    std::vector<std::string> files;
    if (nio.dataFNFormat) {
        const std::string format = nio.dataFNFormat;
        const std::size_t percent = format.find('%');
        std::size_t end = percent == std::string::npos ? percent : percent + 1;
        while (end != std::string::npos && end < format.size() && std::isdigit(static_cast<unsigned char>(format[end])))
            ++end;
        if (end == std::string::npos || end >= format.size() || format[end] != 'd' ||
            format.find('%', end) != std::string::npos)
            throw_input_error(path, "data file format \"{}\": expected one %d conversion (such as %03d)", format);
        if (nio.dataFNStep == 0) throw_input_error(path, "data file format \"{}\": the step is 0", format);
        for (long long i = nio.dataFNMin; nio.dataFNStep > 0 ? i <= nio.dataFNMax : i >= nio.dataFNMax;
             i += nio.dataFNStep) {
            char name[4096];
            std::snprintf(name, sizeof(name), format.c_str(), static_cast<int>(i));
            files.push_back(resolve(name));
            std::error_code ec;
            if (!fs::is_regular_file(files.back(), ec)) break;
        }
    } else {
        for (unsigned i = 0; i < nio.dataFNArr->len; ++i) files.push_back(resolve(nio.dataFN[i]));
    }
    return files;
}

NrrdPtr nrrd_read(const std::string &path, bool header_only, std::size_t data_bytes = 0,
                  NrrdStorage *storage = nullptr) {
    const std::lock_guard<std::mutex> lock(teem_mutex());
    nrrdStateVerboseIO = 0;
    NrrdPtr nrrd(nrrdNew());
    std::unique_ptr<NrrdIoState, NrrdIoDeleter> nio(nrrdIoStateNew());
    nio->skipData = header_only ? 1 : 0;
    if (nrrdLoad(nrrd.get(), path.c_str(), nio.get()) != 0) {
        const std::string cause = take_teem_error();
        if (header_only) throw_input_error(path, "{}", cause);
        throw_input_error(path, "{} (the header describes {} bytes of data)", cause, data_bytes);
    }
    if (storage) {
        storage->data_files = nrrd_data_files(path, *nio);
        storage->gzip_attached = nio->encoding == nrrdEncodingGzip && storage->data_files.empty() &&
                                 nio->lineSkip == 0 && nio->byteSkip == 0;
        storage->endian = nio->endian;
        storage->encoding = nio->encoding;
        storage->line_skip = nio->lineSkip;
        storage->byte_skip = nio->dataFSkip ? 0 : nio->byteSkip;
    }
    return nrrd;
}

// Where attached data starts: after the first empty line (the header's end, "\n" or "\r\n").
std::size_t nrrd_attached_data_offset(const std::string &path) {
    std::ifstream in(path, std::ios::binary);
    std::size_t offset = 0;
    for (std::string line; std::getline(in, line);) {
        offset += line.size() + 1;
        if (line.empty() || line == "\r") return offset;
    }
    throw_input_error(path, "the header has no end (no empty line before the data)");
}

// gzip-encoded attached data, read with zlib here: teem's gzip reader leaks its stream when the data
// is corrupt (found by fuzzing, see docs/reliability.md). Returns the bytes in the header's byte order.
std::vector<unsigned char> read_nrrd_gzip_data(const std::string &path, std::size_t data_bytes) {
    const GzStream stream = read_gz_stream(path, data_bytes, nrrd_attached_data_offset(path));
    if (!stream.error.empty())
        throw_input_error(path, "corrupt or truncated gzip data: {} (expected {} bytes of data, {} read)",
                          stream.error, data_bytes, stream.total);
    if (stream.total < data_bytes)
        throw_input_error(path, "the gzip data holds {} bytes; the header describes {} (expected {})",
                          stream.total, data_bytes, data_bytes);
    return stream.bytes;
}

// The bytes one data file offers after its skipped lines, and where they start. For a compressed
// encoding, the bytes it decompresses to, counted in a 64 KiB buffer up to `enough`.
struct DataRegion {
    std::size_t start = 0;
    std::size_t bytes = 0;
};

DataRegion nrrd_data_region(const std::string &header_path, const std::string &file, std::size_t offset,
                            unsigned line_skip) {
    std::ifstream in(file, std::ios::binary);
    if (!in)
        throw_input_error(header_path, "the data file {} it names cannot be opened (file not found or unreadable)",
                          file);
    in.seekg(static_cast<std::streamoff>(offset));
    DataRegion region{offset, 0};
    for (unsigned line = 0; line < line_skip; ++line) {
        in.ignore(std::numeric_limits<std::streamsize>::max(), '\n');
        if (!in) break;
    }
    if (in) region.start = static_cast<std::size_t>(in.tellg());
    std::error_code ec;
    const auto size = fs::file_size(file, ec);
    if (!ec && in && size > region.start) region.bytes = size - region.start;
    return region;
}

std::size_t gz_decoded_bytes(const std::string &file, std::size_t start, std::size_t enough) {
    const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) return 0;
    if (::lseek(fd, static_cast<off_t>(start), SEEK_SET) < 0) {
        ::close(fd);
        return 0;
    }
    gzFile gz = gzdopen(fd, "rb");  // owns fd from here
    if (!gz) {
        ::close(fd);
        return 0;
    }
    std::vector<unsigned char> scratch(1 << 16);
    std::size_t total = 0;
    while (total < enough) {
        const int got = gzread(gz, scratch.data(), static_cast<unsigned>(scratch.size()));
        if (got <= 0) break;
        total += static_cast<std::size_t>(got);
    }
    gzclose(gz);
    return total;
}

std::size_t bz2_decoded_bytes(const std::string &file, std::size_t start, std::size_t enough) {
    FILE *f = std::fopen(file.c_str(), "rb");
    if (!f) return 0;
    std::size_t total = 0;
    int status = BZ_OK;
    if (std::fseek(f, static_cast<long>(start), SEEK_SET) == 0) {
        BZFILE *bz = BZ2_bzReadOpen(&status, f, 0, 0, nullptr, 0);
        std::vector<char> scratch(1 << 16);
        while (status == BZ_OK && total < enough) {
            const int got = BZ2_bzRead(&status, bz, scratch.data(), static_cast<int>(scratch.size()));
            if (got > 0) total += static_cast<std::size_t>(got);
        }
        int closed = BZ_OK;
        BZ2_bzReadClose(&closed, bz);
    }
    std::fclose(f);
    return total;
}

// Refuses a header whose data cannot be in its file(s) before teem allocates room for all of it: a
// header of a few lines can describe gigabytes, which teem allocates and zeroes first (found by
// fuzzing: 7.8 GB for a 150-byte file with "sizes: 1000 1000 1000"). Raw data needs its bytes, hex
// two characters a byte, ASCII at least a character a value; compressed data is decompressed and
// counted (in constant memory) until it holds what the header describes.
void require_nrrd_data_present(const std::string &path, const NrrdStorage &storage, std::size_t points,
                               std::size_t data_bytes) {
    const NrrdEncoding *encoding = storage.encoding;
    const bool compressed = encoding == nrrdEncodingGzip || encoding == nrrdEncodingBzip2;
    std::vector<std::string> files = storage.data_files;
    std::vector<std::size_t> offsets(files.size(), 0);
    if (files.empty()) {
        files.push_back(path);
        offsets.push_back(nrrd_attached_data_offset(path));
    }
    std::size_t needed = data_bytes;
    const char *unit = "bytes of data";
    if (encoding == nrrdEncodingHex) {
        needed = 2 * data_bytes;
        unit = "characters of hex (two a byte)";
    } else if (encoding == nrrdEncodingAscii) {
        needed = points;
        unit = "characters of ASCII (at least one a value)";
    } else if (compressed) {
        unit = "bytes of decompressed data";
    } else if (encoding != nrrdEncodingRaw) {
        return;  // an encoding this check does not know: teem's own read decides
    }
    const std::size_t skip = storage.byte_skip > 0 ? static_cast<std::size_t>(storage.byte_skip) : 0;
    std::size_t available = 0;
    for (std::size_t i = 0; i < files.size() && available < needed; ++i) {
        const DataRegion region = nrrd_data_region(path, files[i], offsets[i], storage.line_skip);
        std::size_t bytes = region.bytes;
        if (compressed) {
            const std::size_t enough = needed - available + skip;
            bytes = encoding == nrrdEncodingGzip ? gz_decoded_bytes(files[i], region.start, enough)
                                                 : bz2_decoded_bytes(files[i], region.start, enough);
        }
        available += bytes > skip ? bytes - skip : 0;
    }
    if (available < needed)
        throw_input_error(path, "the header describes {} points ({} bytes); its data holds {} of the {} {} they need",
                          points, data_bytes, available, needed, unit);
}

// The first line must be a NRRD magic, NRRD0001 ... NRRD0005, alone. nrrdLoad also reads PNM, VTK,
// PNG and plain-text tables by their content, and teem leaks memory on some first lines that are
// none of these (found by fuzzing, see docs/reliability.md): what is not NRRD never reaches it.
void require_nrrd_magic(const std::string &path) {
    char line[10] = {};
    std::ifstream in(path, std::ios::binary);
    in.read(line, sizeof(line));
    const std::streamsize got = in.gcount();
    const bool magic = got >= 9 && std::memcmp(line, "NRRD000", 7) == 0 && line[7] >= '1' && line[7] <= '5';
    const bool alone = got >= 9 && (line[8] == '\n' || (got == 10 && line[8] == '\r' && line[9] == '\n'));
    if (!magic || !alone)
        throw_input_error(path, "not a NRRD file: its first line is not NRRD0001 ... NRRD0005");
}

// Spacing of one axis: `spacings`, else the norm of its `space directions` vector, else 1.
double nrrd_axis_spacing(const std::string &path, const Nrrd &nrrd, unsigned axis) {
    const NrrdAxisInfo &info = nrrd.axis[axis];
    double spacing = 1.0;
    if (std::isfinite(info.spacing)) {
        spacing = std::fabs(info.spacing);
    } else if (nrrd.spaceDim > 0 && std::isfinite(info.spaceDirection[0])) {
        double sum = 0.0;
        for (unsigned c = 0; c < nrrd.spaceDim; ++c) sum += info.spaceDirection[c] * info.spaceDirection[c];
        spacing = std::sqrt(sum);
    }
    if (!(spacing > 0.0) || !std::isfinite(spacing))
        throw_input_error(path, "the spacing of axis {} is {}; it must be positive", axis, spacing);
    return spacing;
}

}  // namespace

Volume load_nrrd(const std::string &path, NonFinitePolicy policy, LoadReport *report) {
    require_regular_file(path);
    require_nrrd_magic(path);
    // First the header alone, so the grid is checked before teem allocates the data.
    std::size_t points = 0;
    std::size_t data_bytes = 0;
    NrrdStorage storage;
    {
        NrrdPtr header = nrrd_read(path, true, 0, &storage);
        if (header->dim != 3)
            throw_input_error(path, "the data is {}-dimensional; a volume must be 3-dimensional",
                              header->dim);
        if (!nrrd_type_name(header->type))
            throw_input_error(
                path, "unsupported NRRD type \"{}\"; expected a scalar integer or floating-point type",
                airEnumStr(nrrdType, header->type));
        points =
            check_grid(path, static_cast<long long>(std::min<std::size_t>(header->axis[0].size, LLONG_MAX)),
                       static_cast<long long>(std::min<std::size_t>(header->axis[1].size, LLONG_MAX)),
                       static_cast<long long>(std::min<std::size_t>(header->axis[2].size, LLONG_MAX)));
        data_bytes = points * nrrdTypeSize[header->type];
    }
    std::vector<unsigned char> gzip_data;
    if (storage.gzip_attached)
        gzip_data = read_nrrd_gzip_data(path, data_bytes);
    else
        require_nrrd_data_present(path, storage, points, data_bytes);
    // With gzip data read above, teem reads the header only (the grid, spacing and origin).
    NrrdPtr nrrd = nrrd_read(path, storage.gzip_attached, data_bytes);
    Volume volume;
    volume.source = path;
    volume.dims = glm::ivec3(static_cast<int>(nrrd->axis[0].size), static_cast<int>(nrrd->axis[1].size),
                             static_cast<int>(nrrd->axis[2].size));
    for (unsigned a = 0; a < 3; ++a) volume.spacing[a] = nrrd_axis_spacing(path, *nrrd, a);
    if (nrrd->spaceDim > 0 && std::isfinite(nrrd->spaceOrigin[0])) {
        for (unsigned c = 0; c < std::min(3u, nrrd->spaceDim); ++c) volume.origin[c] = nrrd->spaceOrigin[c];
    }
    if (storage.gzip_attached) {
        if (nrrdTypeSize[nrrd->type] > 1 && storage.endian != airEndianLittle && storage.endian != airEndianBig)
            throw_input_error(path, "the header gives no endian for {}-byte values (expected \"endian: little\" or \"big\")",
                              nrrdTypeSize[nrrd->type]);
        const bool swap = nrrdTypeSize[nrrd->type] > 1 && storage.endian != airMyEndian();
        convert_values(path, volume, nrrd_type_name(nrrd->type), gzip_data.data(), swap);
    } else {
        // teem has already converted the data to the host's byte order.
        convert_values(path, volume, nrrd_type_name(nrrd->type), static_cast<const unsigned char *>(nrrd->data),
                       false);
    }
    nrrd.reset();
    finish_values(path, volume, policy, report);
    return volume;
}

// ---- NIfTI-1 ------------------------------------------------------------------------------------

namespace {

const char *nifti_type_name(int datatype) {
    switch (datatype) {
        case NIFTI_TYPE_UINT8:
            return "uint8";
        case NIFTI_TYPE_INT8:
            return "int8";
        case NIFTI_TYPE_UINT16:
            return "uint16";
        case NIFTI_TYPE_INT16:
            return "int16";
        case NIFTI_TYPE_UINT32:
            return "uint32";
        case NIFTI_TYPE_INT32:
            return "int32";
        case NIFTI_TYPE_UINT64:
            return "uint64";
        case NIFTI_TYPE_INT64:
            return "int64";
        case NIFTI_TYPE_FLOAT32:
            return "float32";
        case NIFTI_TYPE_FLOAT64:
            return "float64";
        default:
            return nullptr;
    }
}


struct NiftiDeleter {
    void operator()(nifti_image *nim) const { nifti_image_free(nim); }
};

}  // namespace

Volume load_nifti(const std::string &path, NonFinitePolicy policy, LoadReport *report) {
    require_regular_file(path);
    // nifti_clib reads the header only: it zero-fills truncated gzip data, ignores CRC errors and turns
    // NaN/Inf into 0, so the voxel bytes are read and checked here. Its debug level is process-wide.
    std::unique_ptr<nifti_image, NiftiDeleter> nim;
    {
        static std::mutex mutex;
        const std::lock_guard<std::mutex> lock(mutex);
        nifti_set_debug_level(0);
        nim.reset(nifti_image_read(path.c_str(), 0));
    }
    if (!nim) {
        const GzStream probe = read_gz_stream(path, 0);
        if (!probe.error.empty())
            throw_input_error(
                path, "corrupt or truncated gzip stream: {}{}", probe.error,
                probe.total > 0 ? fmt::format(" (after {} bytes)", probe.total) : std::string());
        throw_input_error(path,
                          "not a readable NIfTI-1 file (bad or truncated 348-byte header, or not NIfTI-1)");
    }
    if (nim->ndim < 3 || nim->ndim > 7)
        throw_input_error(path, "the data is {}-dimensional; a volume must be 3-dimensional", nim->ndim);
    for (int d = 4; d <= nim->ndim; ++d) {
        if (nim->dim[d] != 1)
            throw_input_error(path,
                              "the data is {}-dimensional (dim[{}] = {}); a volume must be 3-dimensional",
                              nim->ndim, d, nim->dim[d]);
    }
    const char *type = nifti_type_name(nim->datatype);
    if (!type)
        throw_input_error(path,
                          "unsupported NIfTI datatype {} ({}); expected a scalar integer or float32/float64",
                          nim->datatype, nifti_datatype_string(nim->datatype));
    const std::size_t points = check_grid(path, nim->dim[1], nim->dim[2], nim->dim[3]);
    const std::size_t value_bytes = static_cast<std::size_t>(nim->nbyper);
    if (nim->iname_offset < 0) throw_input_error(path, "negative vox_offset {}", nim->iname_offset);
    const std::size_t offset = static_cast<std::size_t>(nim->iname_offset);
    const std::size_t expected = offset + points * value_bytes;

    const GzStream stream = read_gz_stream(path, expected);
    if (!stream.error.empty())
        throw_input_error(
            path, "corrupt or truncated gzip stream: {} (expected {} bytes; {} read before the error)",
            stream.error, expected, stream.total);
    if (stream.total != expected)
        throw_input_error(
            path, "data size mismatch: expected {} bytes (vox_offset {} + {} voxels x {} bytes), got {}",
            expected, offset, points, value_bytes, stream.total);

    Volume volume;
    volume.source = path;
    volume.dims = glm::ivec3(nim->dim[1], nim->dim[2], nim->dim[3]);
    for (int a = 0; a < 3; ++a) {
        const double spacing = std::fabs(static_cast<double>(nim->pixdim[a + 1]));
        if (!(spacing > 0.0) || !std::isfinite(spacing))
            throw_input_error(path, "pixdim[{}] is {}; the spacing must be positive", a + 1,
                              nim->pixdim[a + 1]);
        volume.spacing[a] = spacing;
    }
    Scaling scaling;
    if (nim->scl_slope != 0.0f && std::isfinite(nim->scl_slope)) {
        scaling.apply = true;
        scaling.slope = nim->scl_slope;
        scaling.intercept = std::isfinite(nim->scl_inter) ? nim->scl_inter : 0.0;
    }
    const bool swap = nim->byteorder != nifti_short_order();
    convert_values(path, volume, type, stream.bytes.data() + offset, swap, scaling);
    finish_values(path, volume, policy, report);
    return volume;
}

// ---- raw ----------------------------------------------------------------------------------------

std::size_t scalar_type_size(const std::string &type) {
    if (type == "uint8" || type == "int8") return 1;
    if (type == "uint16" || type == "int16") return 2;
    if (type == "uint32" || type == "int32" || type == "float32") return 4;
    if (type == "uint64" || type == "int64" || type == "float64") return 8;
    return 0;
}

Volume load_raw(const VolumeSpec &spec, LoadReport *report) {
    const std::string &path = spec.path;
    require_regular_file(path);
    const std::size_t value_bytes = scalar_type_size(spec.raw_type);
    if (value_bytes == 0)
        throw_input_error(path,
                          "raw_type \"{}\" is not one of uint8, int8, uint16, int16, uint32, int32, uint64, "
                          "int64, float32, float64",
                          spec.raw_type);
    if (spec.raw_endian != "little" && spec.raw_endian != "big")
        throw_input_error(path, "raw_endian \"{}\" is not one of little, big", spec.raw_endian);
    if (spec.raw_header_bytes < 0)
        throw_input_error(path, "raw_header_bytes is {}; it must be 0 or more", spec.raw_header_bytes);
    for (int a = 0; a < 3; ++a) {
        if (!(spec.raw_spacing[a] > 0.0) || !std::isfinite(spec.raw_spacing[a]))
            throw_input_error(path, "raw_spacing[{}] is {}; it must be positive", a, spec.raw_spacing[a]);
    }
    const std::size_t points = check_grid(path, spec.raw_dims.x, spec.raw_dims.y, spec.raw_dims.z);
    std::size_t data_bytes = 0, expected = 0;
    if (__builtin_mul_overflow(points, value_bytes, &data_bytes) ||
        __builtin_add_overflow(data_bytes, static_cast<std::size_t>(spec.raw_header_bytes), &expected))
        throw_input_error(path, "header and data size overflow size_t");
    std::error_code ec;
    const std::uintmax_t size = fs::file_size(path, ec);
    if (ec) throw_input_error(path, "cannot read the file size: {}", ec.message());
    if (size != expected)
        throw_input_error(
            path, "file size is {} bytes but header {} + {} points x {} bytes = {} bytes were expected", size,
            spec.raw_header_bytes, points, value_bytes, expected);

    std::vector<unsigned char> bytes(data_bytes);
    std::ifstream in(path, std::ios::binary);
    in.seekg(spec.raw_header_bytes);
    in.read(reinterpret_cast<char *>(bytes.data()), static_cast<std::streamsize>(data_bytes));
    if (!in || static_cast<std::size_t>(in.gcount()) != data_bytes)
        throw_input_error(path, "read error: expected {} bytes of data, got {}", data_bytes,
                          static_cast<std::size_t>(in.gcount()));

    Volume volume;
    volume.source = path;
    volume.dims = spec.raw_dims;
    volume.spacing = spec.raw_spacing;
    const bool file_big = spec.raw_endian == "big";
    const bool swap = file_big != (std::endian::native == std::endian::big);
    convert_values(path, volume, spec.raw_type, bytes.data(), swap);
    finish_values(path, volume, spec.non_finite, report);
    return volume;
}

// ---- memory -------------------------------------------------------------------------------------

Volume volume_from_memory(const std::string &where, glm::ivec3 dims, const std::string &type, const void *values,
                          glm::dvec3 spacing, glm::dvec3 origin, NonFinitePolicy policy, LoadReport *report) {
    if (scalar_type_size(type) == 0)
        throw_input_error(where,
                          "type \"{}\" is not one of uint8, int8, uint16, int16, uint32, int32, uint64, int64, "
                          "float32, float64",
                          type);
    check_grid(where, dims.x, dims.y, dims.z);
    for (int a = 0; a < 3; ++a) {
        if (!(spacing[a] > 0.0) || !std::isfinite(spacing[a]))
            throw_input_error(where, "spacing[{}] is {}; it must be positive", a, spacing[a]);
        if (!std::isfinite(origin[a])) throw_input_error(where, "origin[{}] is {}; it must be finite", a, origin[a]);
    }
    if (report) *report = LoadReport{};
    Volume volume;
    volume.source = where;
    volume.dims = dims;
    volume.spacing = spacing;
    volume.origin = origin;
    convert_values(where, volume, type, static_cast<const unsigned char *>(values), false);
    finish_values(where, volume, policy, report);
    return volume;
}

// ---- dispatch -----------------------------------------------------------------------------------

Volume load_volume(const VolumeSpec &spec, LoadReport *report) {
    if (report) *report = LoadReport{};
    if (!spec.generator.empty()) {
        if (!spec.path.empty()) throw_input_error("volume", "both path and generator are given; give one");
        return generate_volume(spec);
    }
    if (spec.path.empty()) throw_input_error("volume", "neither path nor generator is given");
    const std::string name = lowercase(fs::path(spec.path).filename().string());
    // Each file is stamped before and after it is read (core/file_stamp.h): a file that changes
    // meanwhile is an error, not a volume made of two versions. A missing file is left to the
    // loaders, whose messages say what was expected.
    std::error_code ec;
    const bool exists = fs::exists(spec.path, ec);
    auto unchanged = [&](auto &&read) { return exists ? read_unchanged(spec.path, read) : read(); };
    if (ends_with(name, ".nrrd") || ends_with(name, ".nhdr"))
        return unchanged([&] { return load_nrrd(spec.path, spec.non_finite, report); });
    if (ends_with(name, ".nii") || ends_with(name, ".nii.gz"))
        return unchanged([&] { return load_nifti(spec.path, spec.non_finite, report); });
    if (ends_with(name, ".vti")) return unchanged([&] { return load_vti(spec.path, spec.non_finite, report); });
    if (ends_with(name, ".mha") || ends_with(name, ".mhd"))
        return unchanged([&] { return load_metaimage(spec.path, spec.non_finite, report); });
    if (ends_with(name, ".raw")) return unchanged([&] { return load_raw(spec, report); });
    throw_input_error(spec.path,
                      "unknown volume file extension; expected .nrrd, .nhdr, .nii, .nii.gz, .vti, .mha, .mhd or .raw");
}

}  // namespace dvr
