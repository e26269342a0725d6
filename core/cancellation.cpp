#include "core/cancellation.h"

#include <atomic>
#include <csignal>

namespace dvr {

namespace {

std::atomic<bool> requested{false};
std::atomic<int> requested_by{0};
static_assert(std::atomic<bool>::is_always_lock_free && std::atomic<int>::is_always_lock_free,
              "the signal handler may only touch lock-free atomics");

extern "C" void on_signal(int signal_number) {
    request_cancellation(signal_number);
}

}  // namespace

void request_cancellation(int signal_number) noexcept {
    requested_by.store(signal_number, std::memory_order_relaxed);
    requested.store(true, std::memory_order_release);
}

bool cancellation_requested() noexcept { return requested.load(std::memory_order_relaxed); }

void throw_if_cancelled() {
    if (requested.load(std::memory_order_acquire)) throw Cancelled();
}

int cancellation_signal() noexcept { return requested_by.load(std::memory_order_relaxed); }

void reset_cancellation() noexcept {
    requested.store(false, std::memory_order_relaxed);
    requested_by.store(0, std::memory_order_relaxed);
}

void install_cancellation_handlers() {
    struct sigaction action {};
    action.sa_handler = on_signal;
    sigemptyset(&action.sa_mask);
    // SA_RESETHAND: the handler runs once, a second signal takes the default action (ends the
    // process). No SA_RESTART: a blocking read returns EINTR and the loop above it polls the flag.
    action.sa_flags = SA_RESETHAND;
    sigaction(SIGINT, &action, nullptr);
    sigaction(SIGTERM, &action, nullptr);
}

}  // namespace dvr
