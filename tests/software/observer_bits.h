// The two renders every "same bits with and without an observer" test of the software base
// compares: where no observer looks, volume scan conversion composites samples and segments
// directly (no Fragment, no Step); with one they take the integrators' general path.
#pragma once

#include <gtest/gtest.h>

#include <atomic>
#include <cstdint>
#include <string>

#include "software/project.h"
#include "thread_counts.h"

namespace dvr::test {

// Counts the steps it sees; asks for no cell counts (so the only difference it makes is the path
// the steps take to the compositor).
class CountingObserver : public CompositeObserver {
  public:
    void on_step(const CompositeEvent &) override { ++steps; }
    bool needs_cells_entered() const override { return false; }
    std::atomic<std::int64_t> steps{0};
};

// The spec rendered without and with an observer: the same fragments, the same steps (each one
// seen), the same bits (`what` names the case where they are not).
inline void expect_same_bits_with_an_observer(const RenderSpec &spec, const Volume &volume,
                                              const std::string &what = "") {
    CountingObserver observer;
    ProjectOptions observed;
    observed.observer = &observer;
    const Frame plain = project_volume_scan_conversion(spec, volume, {});
    const Frame seen = project_volume_scan_conversion(spec, volume, observed);
    EXPECT_GT(observer.steps.load(), 0) << what;
    EXPECT_EQ(observer.steps.load(), seen.stats.steps) << what;
    EXPECT_EQ(plain.stats.fragments, seen.stats.fragments) << what;
    EXPECT_EQ(plain.stats.steps, seen.stats.steps) << what;
    expect_same_bits(plain.image, seen.image, what);
}

}  // namespace dvr::test
