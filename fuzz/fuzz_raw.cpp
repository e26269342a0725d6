// libFuzzer target: the headerless raw loader. The first 7 bytes choose the spec keys (dims, type,
// endian, header bytes, spacing, non-finite policy); the rest is the file.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>

#include "core/error.h"
#include "core/volume_io.h"
#include "fuzz/fuzz_support.h"
#include "fuzz/fuzz_targets.h"

int dvr::fuzz::fuzz_raw(const std::uint8_t *data, std::size_t size) {
    constexpr std::size_t kKeys = 7;
    if (size < kKeys) return 0;
    static const char *const kTypes[] = {"uint8", "int8",  "uint16",  "int16",   "uint32", "int32",
                                         "uint64", "int64", "float32", "float64", "float16"};
    static const double kSpacings[] = {1.0, 0.5, 3.0, 1e-30, 1e30, 0.0, -1.0,
                                       std::numeric_limits<double>::quiet_NaN()};
    dvr::VolumeSpec spec;
    // Dimensions 0..15 (0 and 1 are errors); with the type size this keeps files small.
    spec.raw_dims = {data[0] & 15, data[1] & 15, data[2] & 15};
    spec.raw_type = kTypes[data[3] % (sizeof(kTypes) / sizeof(kTypes[0]))];
    spec.raw_endian = (data[4] & 1) ? "big" : (data[4] & 2) ? "middle" : "little";
    spec.raw_header_bytes = static_cast<long long>(data[5] & 63) - 2;  // -2 and -1 are errors
    spec.raw_spacing = glm::dvec3(kSpacings[data[6] & 7], kSpacings[(data[6] >> 3) & 7], 1.0);
    spec.non_finite = (data[4] & 4) ? dvr::NonFinitePolicy::zero : dvr::NonFinitePolicy::error;
    spec.path = dvr::fuzz::write_scratch_file("input.raw", data + kKeys, size - kKeys);
    try {
        dvr::LoadReport report;
        dvr::load_raw(spec, &report);
    } catch (const dvr::InputError &) {
    }
    return 0;
}
