// Progress: work done, reported by renders and studies and drawn as one line on stderr (a bar, the
// share done and the time left) only when stderr is a terminal and the work has run longer than
// two seconds; silent otherwise. Thread-safe and cheap: advance() is one relaxed atomic add, so
// parallel bands may call it directly (batching a few cells per call keeps the cache line cool).
//
//     Progress progress("study", renders);          // total 0 when not known yet: set_total later
//     for (...) {
//         Progress::Phase phase(progress, "step 0.25");  // scoped label, shown after the bar's label
//         ...render...
//         progress.advance();
//     }
//     progress.finish();                            // or let the destructor do it
//
// Progress objects nest: one made while another is active (a render inside a study) is drawn
// after it on the same line, and its share is folded into the outer one's, which sets the time
// left: "study 3/8 · render raycast · casting rays [#####.....] 45%  12 s left".
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

namespace dvr {

class Progress {
  public:
    explicit Progress(std::string label, std::int64_t total = 0);
    ~Progress();
    Progress(const Progress &) = delete;
    Progress &operator=(const Progress &) = delete;

    // Also restarts the clock of the time left: the rate is measured from here (a render's
    // ordering and binning, before the total is known, says nothing about its compositing).
    void set_total(std::int64_t total) noexcept;
    void advance(std::int64_t units = 1) noexcept { done_.fetch_add(units, std::memory_order_relaxed); }
    // Leaves the nesting and clears the line if it was drawn. Idempotent.
    void finish();

    std::int64_t done() const noexcept { return done_.load(std::memory_order_relaxed); }
    std::int64_t total() const noexcept { return total_.load(std::memory_order_relaxed); }
    const std::string &label() const noexcept { return label_; }
    // done / total in [0, 1]; 0 while the total is unknown.
    double fraction() const noexcept;

    // A scoped label for what the work is doing now ("binning cells", "sorting splats").
    class Phase {
      public:
        Phase(Progress &progress, std::string label);
        ~Phase();
        Phase(const Phase &) = delete;
        Phase &operator=(const Phase &) = delete;

      private:
        Progress &progress_;
        std::string previous_;
    };

  private:
    friend class Phase;
    friend struct ProgressRegistry;
    std::string label_;
    std::string phase_;  // guarded by the registry's mutex
    std::atomic<std::int64_t> total_{0};
    std::atomic<std::int64_t> done_{0};
    std::chrono::steady_clock::time_point start_;
    std::atomic<std::int64_t> rate_start_ns_{0};  // steady_clock time of the last set_total
    bool active_ = false;  // guarded by the registry's mutex
};

// One level of the nesting as the line shows it; the formatting is a pure function for tests.
struct ProgressLevel {
    std::string label;  // the label and, after " · ", the phase
    std::int64_t done = 0, total = 0;
};
// The line drawn for `levels` (outermost first) after `elapsed_seconds`, at most `columns` wide.
// The bar and share are of the whole: the outer level's share with the inner ones folded in.
std::string format_progress_line(const std::vector<ProgressLevel> &levels, double elapsed_seconds, int columns);
// The whole's share for `levels`: (done_0 + share of the rest) / total_0, recursively.
double folded_fraction(const std::vector<ProgressLevel> &levels);

// When the line is drawn: stderr a terminal (or `always`) and the work older than `delay_seconds`.
// The defaults come from the environment: DVRCOMPARE_PROGRESS=always|never|auto (auto: when
// stderr is a terminal) and DVRCOMPARE_PROGRESS_DELAY (seconds, default 2).
struct ProgressDisplay {
    enum class Mode { automatic, always, never } mode = Mode::automatic;
    double delay_seconds = 2.0;
    double refresh_seconds = 0.25;
};
void set_progress_display(const ProgressDisplay &display);
ProgressDisplay progress_display();

}  // namespace dvr
