// What the fuzz targets share: a private scratch directory per process, into which each input is
// written as a file (the loaders read files, and their errors name them).
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace dvr::fuzz {

// A directory made once per process under $TMPDIR (or /tmp) and removed at exit.
const std::string &scratch_directory();

// Writes `size` bytes to scratch_directory()/name and returns the path.
std::string write_scratch_file(const std::string &name, const std::uint8_t *data, std::size_t size);

// Splits the input at lines "//--" (never valid JSON) into up to four files, stem0.json ...
// stem3.json (the files of earlier inputs beyond this one's count are removed), and returns the path
// of stem0.json: how the spec and study targets fuzz `base` chains and files that name others.
std::string write_scratch_chain(const std::string &stem, const std::uint8_t *data, std::size_t size);

}  // namespace dvr::fuzz
