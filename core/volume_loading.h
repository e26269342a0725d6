// The checks and conversions every volume loader shares (core/volume_io*.cpp): a file that exists,
// a grid that fits the cell model and memory, values of any scalar type as float32, the non-finite
// policy, zlib streams. Each failure is one InputError naming `where` (the file).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "core/spec.h"
#include "core/volume.h"
#include "core/volume_io.h"

namespace dvr::volume_loading {

struct Scaling {
    bool apply = false;
    double slope = 1.0;
    double intercept = 0.0;
};

// "file not found" / "not a regular file".
void require_regular_file(const std::string &path);

// Every dimension at least 2 and at most INT_MAX, the float32 copy within physical memory; returns
// the number of points.
std::size_t check_grid(const std::string &where, long long nx, long long ny, long long nz);

// Fills volume.values (volume.dims set) from point_count() values of the named type (uint8 ...
// float64) at src, byte-swapped when `swap`; sets source_type. Values outside float32 are an error.
void convert_values(const std::string &where, Volume &volume, const std::string &type,
                    const unsigned char *src, bool swap, Scaling scaling = {});

// Applies the non-finite policy, then computes the value range.
void finish_values(const std::string &where, Volume &volume, NonFinitePolicy policy, LoadReport *report);

// Inflates one zlib (RFC 1950) or gzip stream that must decompress to exactly `expected` bytes;
// `what` names the stream in messages ("block 3 of 7").
std::vector<unsigned char> inflate_exactly(const std::string &where, const std::string &what,
                                           const unsigned char *data, std::size_t size, std::size_t expected);

std::string lowercase(std::string s);
bool ends_with(const std::string &s, const std::string &suffix);

}  // namespace dvr::volume_loading
