// Helpers for the file I/O tests: a temporary directory, whole-file read/write and in-memory gzip.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

namespace dvr::test {

using Bytes = std::vector<unsigned char>;

// A fresh directory under the system temp dir, removed with its contents at the end of the test.
class TempDir {
  public:
    TempDir() {
        const auto *info = ::testing::UnitTest::GetInstance()->current_test_info();
        std::string name = std::string("dvr_") + (info ? info->test_suite_name() : "test") + "_" +
                           (info ? info->name() : "x") + "_" + std::to_string(getpid());
        for (char &c : name)
            if (c == '/') c = '_';
        path_ = std::filesystem::temp_directory_path() / name;
        std::filesystem::remove_all(path_);
        std::filesystem::create_directories(path_);
    }
    ~TempDir() {
        std::error_code ec;
        std::filesystem::remove_all(path_, ec);
    }
    std::string file(const std::string &name) const { return (path_ / name).string(); }
    const std::filesystem::path &path() const { return path_; }

  private:
    std::filesystem::path path_;
};

inline void write_bytes(const std::string &path, const Bytes &bytes) {
    std::ofstream out(path, std::ios::binary);
    out.write(reinterpret_cast<const char *>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

inline Bytes read_bytes(const std::string &path) {
    std::ifstream in(path, std::ios::binary);
    return Bytes(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

inline void append(Bytes &to, const Bytes &more) { to.insert(to.end(), more.begin(), more.end()); }
inline void append(Bytes &to, const std::string &text) { to.insert(to.end(), text.begin(), text.end()); }

// One gzip member (RFC 1952) holding `data`.
inline Bytes gzip(const Bytes &data) {
    z_stream zs{};
    if (deflateInit2(&zs, 6, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY) != Z_OK)
        throw std::runtime_error("deflate");
    Bytes out(deflateBound(&zs, data.size()) + 64);
    zs.next_in = const_cast<unsigned char *>(data.data());
    zs.avail_in = static_cast<uInt>(data.size());
    zs.next_out = out.data();
    zs.avail_out = static_cast<uInt>(out.size());
    if (deflate(&zs, Z_FINISH) != Z_STREAM_END) throw std::runtime_error("deflate");
    out.resize(zs.total_out);
    deflateEnd(&zs);
    return out;
}

// Decompresses a gzip or zlib stream (all of it; throws on any zlib error).
inline Bytes gunzip(const unsigned char *data, std::size_t size) {
    z_stream zs{};
    if (inflateInit2(&zs, 15 + 32) != Z_OK) throw std::runtime_error("inflate");
    Bytes out;
    unsigned char buffer[1 << 16];
    zs.next_in = const_cast<unsigned char *>(data);
    zs.avail_in = static_cast<uInt>(size);
    int rc = Z_OK;
    while (rc != Z_STREAM_END) {
        zs.next_out = buffer;
        zs.avail_out = sizeof(buffer);
        rc = inflate(&zs, Z_NO_FLUSH);
        if (rc != Z_OK && rc != Z_STREAM_END) throw std::runtime_error("inflate error");
        out.insert(out.end(), buffer, buffer + (sizeof(buffer) - zs.avail_out));
    }
    inflateEnd(&zs);
    return out;
}

// Appends a value's bytes in the given byte order.
template <typename T>
void put(Bytes &to, T value, bool big_endian = false) {
    unsigned char b[sizeof(T)];
    std::memcpy(b, &value, sizeof(T));
    if (big_endian) std::reverse(b, b + sizeof(T));
    to.insert(to.end(), b, b + sizeof(T));
}

template <typename T>
T get_le(const unsigned char *p) {
    T value;
    std::memcpy(&value, p, sizeof(T));  // the test machine is little-endian (checked in the tests)
    return value;
}

}  // namespace dvr::test
