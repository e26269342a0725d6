// InputError: the one exception type for bad input (a file, a spec key, a value). Its message is
// one line that names the offending location and what was expected; the CLI prints it and exits 2.
#pragma once

#include <fmt/format.h>

#include <stdexcept>
#include <string>

namespace dvr {

class InputError : public std::runtime_error {
  public:
    explicit InputError(const std::string &message) : std::runtime_error(message) {}
};

// Throws InputError("<where>: <formatted message>"), e.g. where = "spec.json: algorithm.step".
template <typename... Args>
[[noreturn]] void throw_input_error(const std::string &where, fmt::format_string<Args...> format,
                                    Args &&...args) {
    throw InputError(where + ": " + fmt::format(format, std::forward<Args>(args)...));
}

}  // namespace dvr
