// A file written whole or not at all: the bytes go to a temporary beside the target (same directory,
// so the rename is atomic) and are renamed into place when complete; on failure the temporary goes.
#pragma once

#include <string>

namespace dvr {

// A unique temporary name beside `path`.
std::string temporary_path(const std::string &path);

// Renames `temporary` to `path`; InputError naming `path` (and the temporary removed) when it fails.
void publish(const std::string &temporary, const std::string &path);

// Removes `temporary` if it exists (after a failed write); never throws.
void discard(const std::string &temporary);

// Writes `size` bytes to `path` through a temporary; InputError naming `path` when it fails.
void write_whole_file(const std::string &path, const void *data, std::size_t size);

}  // namespace dvr
