#include "core/progress.h"

#include <fmt/format.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <thread>
#include <type_traits>
#include <utility>

namespace dvr {

namespace {

ProgressDisplay display_from_environment() {
    ProgressDisplay d;
    if (const char *mode = std::getenv("DVRCOMPARE_PROGRESS")) {
        if (std::strcmp(mode, "always") == 0) d.mode = ProgressDisplay::Mode::always;
        if (std::strcmp(mode, "never") == 0) d.mode = ProgressDisplay::Mode::never;
    }
    if (const char *delay = std::getenv("DVRCOMPARE_PROGRESS_DELAY")) {
        char *end = nullptr;
        double seconds = std::strtod(delay, &end);
        if (end != delay && seconds >= 0.0) d.delay_seconds = seconds;
    }
    return d;
}

int terminal_columns() {
    winsize w{};
    if (ioctl(STDERR_FILENO, TIOCGWINSZ, &w) == 0 && w.ws_col >= 20) return w.ws_col;
    return 80;
}

std::string duration_text(double seconds) {
    if (!std::isfinite(seconds)) return "?";
    if (seconds < 60.0) return fmt::format("{:.0f} s", std::ceil(seconds));
    if (seconds < 3600.0) return fmt::format("{:.0f} min {:02.0f} s", std::floor(seconds / 60.0), std::fmod(seconds, 60.0));
    return fmt::format("{:.0f} h {:02.0f} min", std::floor(seconds / 3600.0), std::floor(std::fmod(seconds, 3600.0) / 60.0));
}

}  // namespace

// The active Progress objects (outermost first) and the one thread that draws them. Locked only
// when a Progress starts, finishes or changes phase, and by the drawing thread a few times a second.
struct ProgressRegistry {
    std::mutex mutex;
    std::condition_variable wake;
    std::vector<Progress *> active;
    std::thread drawer;
    // Each drawing thread runs while the generation it started with is current; a new outermost
    // Progress starts a new generation, so a thread being joined never sees its stop undone.
    std::uint64_t generation = 0;
    bool drawn = false;  // something is on the line now
    ProgressDisplay display = display_from_environment();

    static ProgressRegistry &get() {
        static ProgressRegistry registry;
        return registry;
    }

    bool wants_drawing() const {
        switch (display.mode) {
            case ProgressDisplay::Mode::never: return false;
            case ProgressDisplay::Mode::always: return true;
            case ProgressDisplay::Mode::automatic: return isatty(STDERR_FILENO) == 1;
        }
        return false;
    }

    void add(Progress *p) {
        std::thread finished;
        {
            std::lock_guard lock(mutex);
            active.push_back(p);
            p->active_ = true;
            if (active.size() != 1 || !wants_drawing()) return;
            if (drawer.joinable()) finished = std::move(drawer);  // a drawer that has already stopped
            const std::uint64_t g = ++generation;
            drawer = std::thread([this, g] { draw_loop(g); });
        }
        if (finished.joinable()) finished.join();
    }

    void remove(Progress *p) {
        std::thread to_join;
        {
            std::lock_guard lock(mutex);
            if (!p->active_) return;
            p->active_ = false;
            active.erase(std::find(active.begin(), active.end(), p));
            if (!active.empty()) return;
            ++generation;
            to_join = std::move(drawer);
        }
        wake.notify_all();
        if (to_join.joinable()) to_join.join();
    }

    void draw_loop(std::uint64_t g) {
        std::unique_lock lock(mutex);
        while (generation == g) {
            wake.wait_for(lock, std::chrono::duration<double>(display.refresh_seconds));
            if (generation != g || active.empty()) break;
            const Progress &outer = *active.front();
            const auto now = std::chrono::steady_clock::now();
            const double elapsed = std::chrono::duration<double>(now - outer.start_).count();
            if (elapsed < display.delay_seconds) continue;
            const double rate_elapsed =
                double(now.time_since_epoch().count() - outer.rate_start_ns_.load(std::memory_order_relaxed)) * 1e-9;
            std::vector<ProgressLevel> levels;
            for (const Progress *p : active)
                levels.push_back({p->phase_.empty() ? p->label_ : p->label_ + " · " + p->phase_, p->done(), p->total()});
            std::string line = format_progress_line(levels, rate_elapsed, terminal_columns() - 1);
            std::fprintf(stderr, "\r%s\x1b[K", line.c_str());
            std::fflush(stderr);
            drawn = true;
        }
        if (drawn) {
            std::fprintf(stderr, "\r\x1b[K");
            std::fflush(stderr);
            drawn = false;
        }
    }
};

Progress::Progress(std::string label, std::int64_t total)
    : label_(std::move(label)), total_(total), start_(std::chrono::steady_clock::now()) {
    static_assert(std::is_same_v<std::chrono::steady_clock::duration, std::chrono::nanoseconds>);
    rate_start_ns_.store(start_.time_since_epoch().count(), std::memory_order_relaxed);
    ProgressRegistry::get().add(this);
}

void Progress::set_total(std::int64_t total) noexcept {
    total_.store(total, std::memory_order_relaxed);
    rate_start_ns_.store(std::chrono::steady_clock::now().time_since_epoch().count(), std::memory_order_relaxed);
}

Progress::~Progress() { finish(); }

void Progress::finish() { ProgressRegistry::get().remove(this); }

double Progress::fraction() const noexcept {
    const std::int64_t t = total();
    return t > 0 ? std::clamp(double(done()) / double(t), 0.0, 1.0) : 0.0;
}

Progress::Phase::Phase(Progress &progress, std::string label) : progress_(progress) {
    std::lock_guard lock(ProgressRegistry::get().mutex);
    previous_ = std::exchange(progress_.phase_, std::move(label));
}

Progress::Phase::~Phase() {
    std::lock_guard lock(ProgressRegistry::get().mutex);
    progress_.phase_ = std::move(previous_);
}

double folded_fraction(const std::vector<ProgressLevel> &levels) {
    double inner = 0.0;
    for (size_t n = levels.size(); n-- > 0;) {
        const ProgressLevel &l = levels[n];
        if (l.total <= 0) {
            inner = 0.0;  // unknown total: nothing known about this level's share
            continue;
        }
        const double done = std::min(double(l.done), double(l.total));
        inner = std::clamp((done + (done < double(l.total) ? inner : 0.0)) / double(l.total), 0.0, 1.0);
    }
    return inner;
}

std::string format_progress_line(const std::vector<ProgressLevel> &levels, double elapsed_seconds, int columns) {
    std::string label;
    for (size_t n = 0; n < levels.size(); ++n) {
        if (n) label += " · ";
        label += levels[n].label;
        // the outer levels of a nesting count whole units ("study 3/8"); the innermost shows the bar
        if (n + 1 < levels.size() && levels[n].total > 0)
            label += fmt::format(" {}/{}", std::min(levels[n].done + 1, levels[n].total), levels[n].total);
    }
    const double f = folded_fraction(levels);
    const bool known = !levels.empty() && levels.front().total > 0;
    std::string tail;
    if (known) {
        // Time left from the rate so far; unknown until a first share is done.
        const double left = f > 0.0 ? elapsed_seconds * (1.0 - f) / f : INFINITY;
        tail = fmt::format(" {:3.0f}%  {} left", std::floor(f * 100.0), duration_text(left));
    } else {
        tail = fmt::format("  {} so far", duration_text(elapsed_seconds));
    }
    const int bar_width = 20;
    std::string bar;
    if (known) {
        const int filled = std::clamp(int(std::floor(f * bar_width)), 0, bar_width);
        bar = " [" + std::string(size_t(filled), '#') + std::string(size_t(bar_width - filled), '.') + "]";
    }
    // Shorten the label, never the figures, to fit the terminal.
    const int room = columns - int(bar.size() + tail.size());
    if (room < int(label.size())) {
        // count code points: " · " is multi-byte
        if (room <= 3) {
            label.clear();
        } else {
            label = label.substr(0, size_t(room - 3));
            while (!label.empty() && (static_cast<unsigned char>(label.back()) & 0xC0) == 0x80) label.pop_back();
            if (!label.empty() && (static_cast<unsigned char>(label.back()) & 0x80)) label.pop_back();
            label += "...";
        }
    }
    return label + bar + tail;
}

void set_progress_display(const ProgressDisplay &display) {
    ProgressRegistry &r = ProgressRegistry::get();
    std::lock_guard lock(r.mutex);
    r.display = display;
}

ProgressDisplay progress_display() {
    ProgressRegistry &r = ProgressRegistry::get();
    std::lock_guard lock(r.mutex);
    return r.display;
}

}  // namespace dvr
