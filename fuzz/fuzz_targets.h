// The fuzz targets, one function per input format: each takes one input and returns 0 when the
// reader either accepted it or refused it with one InputError. libfuzzer_entry.cpp makes each a
// libFuzzer program (clang, DVR_BUILD_FUZZERS); the test suite replays kept inputs through them.
#pragma once

#include <cstddef>
#include <cstdint>

namespace dvr::fuzz {

int fuzz_nrrd(const std::uint8_t *data, std::size_t size);       // core/volume_io: load_nrrd
int fuzz_nifti(const std::uint8_t *data, std::size_t size);      // core/volume_io: load_nifti
int fuzz_raw(const std::uint8_t *data, std::size_t size);        // core/volume_io: load_raw
int fuzz_condition(const std::uint8_t *data, std::size_t size);  // core/condition: Condition::parse
int fuzz_spec(const std::uint8_t *data, std::size_t size);       // core/spec: parse_spec_file, base chains
int fuzz_study(const std::uint8_t *data, std::size_t size);      // compare/study_file: parse_study_file

}  // namespace dvr::fuzz
