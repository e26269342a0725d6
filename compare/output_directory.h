// Output directories written whole or not at all: everything goes into a temporary sibling that is
// renamed into place at the end, so a failure never leaves a half-written directory. An existing
// directory is replaced only when it is empty or holds the marker file of its kind (render.json,
// report.json, probe.json, verify.json), so a user's other folder is never removed.
#pragma once

#include <filesystem>
#include <functional>
#include <string>

namespace dvr {

// Throws InputError when `dir` exists and may not be replaced: "DIR: exists and is not a KIND
// directory (no MARKER); not replacing it".
void check_output_directory(const std::string &dir, const std::string &marker, const std::string &kind);

// check_output_directory, then `write` fills a temporary sibling directory, which then replaces `dir`.
void write_directory_atomically(const std::string &dir, const std::string &marker, const std::string &kind,
                                const std::function<void(const std::filesystem::path &)> &write);

}  // namespace dvr
