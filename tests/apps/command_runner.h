// Runs the dvrcompare binary (DVRCOMPARE_EXE) with arguments through the shell and returns its exit
// status and its standard output and error together: the command-line tests' one way to call it.
#pragma once

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace dvr::test {

struct CommandResult {
    int status = -1;
    std::string output;  // stdout and stderr together
};

inline CommandResult run_dvrcompare(const std::string &arguments) {
    const std::string command = std::string("'") + DVRCOMPARE_EXE + "' " + arguments + " 2>&1";
    CommandResult result;
    FILE *pipe = popen(command.c_str(), "r");
    if (!pipe) return result;
    std::array<char, 4096> buffer;
    std::size_t got;
    while ((got = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0) result.output.append(buffer.data(), got);
    const int status = pclose(pipe);
    result.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return result;
}

}  // namespace dvr::test
