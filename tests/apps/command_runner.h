// Runs the dvrcompare binary (DVRCOMPARE_EXE) with arguments through the shell and returns its exit
// status and its standard output and error together: the command-line tests' one way to call it.
#pragma once

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <string>
#include <thread>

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

// Starts dvrcompare in the background (the shell execs it, so the pid is dvrcompare's own), its
// stdout and stderr going to the files named, with `environment` ("NAME=VALUE ...") added. Returns
// the pid, or -1.
inline pid_t spawn_dvrcompare(const std::string &arguments, const std::string &stdout_path,
                              const std::string &stderr_path, const std::string &environment = "") {
    const std::string command = std::string("exec ") + (environment.empty() ? "" : "env " + environment + " ") + "'" +
                                DVRCOMPARE_EXE + "' " + arguments + " > '" + stdout_path + "' 2> '" + stderr_path + "'";
    const pid_t pid = fork();
    if (pid == 0) {
        execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char *>(nullptr));
        _exit(127);
    }
    return pid;
}

struct Finished {
    bool exited = false;  // false: still running after the timeout (then killed) or killed by a signal
    int status = -1;      // exit status when exited
    int signal = 0;       // the signal that ended it, if one did
    double seconds = 0.0;
};

// Kills (SIGKILL) and reaps a spawned process that is still running when the guard goes out of scope,
// so that a test which fails before it waits for its child leaves no render running behind it.
class KillOnExit {
  public:
    explicit KillOnExit(pid_t pid) : pid_(pid) {}
    KillOnExit(const KillOnExit &) = delete;
    KillOnExit &operator=(const KillOnExit &) = delete;
    ~KillOnExit() {
        if (pid_ <= 0) return;
        int status = 0;
        if (waitpid(pid_, &status, WNOHANG) != 0) return;  // already reaped (wait_for) or gone
        kill(pid_, SIGKILL);
        waitpid(pid_, &status, 0);
    }

  private:
    pid_t pid_;
};

// Waits up to `timeout_seconds` until the file at `path` holds `text`; false if it never does.
inline bool wait_for_text(const std::string &path, const std::string &text, double timeout_seconds) {
    const auto start = std::chrono::steady_clock::now();
    while (std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() < timeout_seconds) {
        std::string content;
        if (FILE *f = std::fopen(path.c_str(), "rb")) {
            char buffer[4096];
            std::size_t got;
            while ((got = std::fread(buffer, 1, sizeof buffer, f)) > 0) content.append(buffer, got);
            std::fclose(f);
        }
        if (content.find(text) != std::string::npos) return true;
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    return false;
}

// Waits up to `timeout_seconds` for `pid`; kills it with SIGKILL after that.
inline Finished wait_for(pid_t pid, double timeout_seconds) {
    Finished f;
    const auto start = std::chrono::steady_clock::now();
    int status = 0;
    for (;;) {
        const pid_t got = waitpid(pid, &status, WNOHANG);
        f.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        if (got == pid) break;
        if (f.seconds > timeout_seconds) {
            kill(pid, SIGKILL);
            waitpid(pid, &status, 0);
            f.signal = SIGKILL;
            return f;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    if (WIFEXITED(status)) {
        f.exited = true;
        f.status = WEXITSTATUS(status);
    } else if (WIFSIGNALED(status)) {
        f.signal = WTERMSIG(status);
    }
    return f;
}

}  // namespace dvr::test
