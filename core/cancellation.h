// Cooperative cancellation: one process-wide flag that SIGINT and SIGTERM set and that long loops
// (render bands, cells, spans, studies) poll; the work then unwinds with Cancelled, output
// directories remove their temporaries, and the command line exits 128 + the signal's number.
#pragma once

#include <stdexcept>

namespace dvr {

// Thrown by throw_if_cancelled. Not an InputError: the input was fine, the user stopped the work.
class Cancelled : public std::runtime_error {
  public:
    Cancelled() : std::runtime_error("interrupted") {}
};

// Sets the flag (async-signal-safe: one lock-free atomic store). `signal_number` is kept for the
// exit status; 0 for a request that came from code.
void request_cancellation(int signal_number = 0) noexcept;
// Relaxed load of the flag: cheap enough for every span or every few thousand samples.
bool cancellation_requested() noexcept;
void throw_if_cancelled();
// The signal that requested cancellation, or 0.
int cancellation_signal() noexcept;
// Clears the flag (tests, and a library user that cancelled one job and starts another).
void reset_cancellation() noexcept;

// SIGINT and SIGTERM request cancellation; the handler then restores the default action, so a
// second Ctrl-C ends the process at once (leaving, at worst, a temporary that the next write into
// the same directory removes; see compare/output_directory.h).
void install_cancellation_handlers();

}  // namespace dvr
