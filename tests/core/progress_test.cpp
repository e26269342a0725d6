// Progress: the line's figures (share folded over nested levels, time left), its fitting to the
// terminal, thread-safe counting, and that nothing is drawn when stderr is not a terminal.
#include "core/cancellation.h"
#include "core/progress.h"

#include <gtest/gtest.h>

#include <thread>
#include <vector>

namespace {

using dvr::ProgressLevel;

TEST(Progress, FoldsInnerLevelsIntoTheOuterShare) {
    // 2 of 8 renders done, the third half way: (2 + 0.5) / 8.
    std::vector<ProgressLevel> levels{{"study", 2, 8}, {"render raycast", 50, 100}};
    EXPECT_DOUBLE_EQ(dvr::folded_fraction(levels), 2.5 / 8.0);
    // An inner level with its total unknown adds nothing.
    levels[1].total = 0;
    EXPECT_DOUBLE_EQ(dvr::folded_fraction(levels), 2.0 / 8.0);
    // A finished outer level is 1 whatever the inner says; over-counting is clamped.
    EXPECT_DOUBLE_EQ(dvr::folded_fraction({{"a", 8, 8}, {"b", 3, 4}}), 1.0);
    EXPECT_DOUBLE_EQ(dvr::folded_fraction({{"a", 12, 8}}), 1.0);
    EXPECT_DOUBLE_EQ(dvr::folded_fraction({{"a", 0, 0}}), 0.0);
}

TEST(Progress, LineShowsBarShareAndTimeLeft) {
    // A quarter done after 10 s: 30 s left at the same rate.
    std::string line = dvr::format_progress_line({{"render raycast · compositing", 25, 100}}, 10.0, 100);
    EXPECT_NE(line.find("render raycast · compositing [#####...............]"), std::string::npos) << line;
    EXPECT_NE(line.find(" 25%"), std::string::npos) << line;
    EXPECT_NE(line.find("30 s left"), std::string::npos) << line;
    // Nested: the outer level counts the unit in progress ("3/8").
    line = dvr::format_progress_line({{"study", 2, 8}, {"render raycast", 50, 100}}, 25.0, 100);
    EXPECT_NE(line.find("study 3/8 · render raycast ["), std::string::npos) << line;
    EXPECT_NE(line.find(" 31%"), std::string::npos) << line;  // 2.5 / 8 = 31.25 %
    EXPECT_NE(line.find("55 s left"), std::string::npos) << line;  // 25 * (1 - f) / f = 55
    // Unknown total: no bar, the time so far.
    line = dvr::format_progress_line({{"render raycast · gl", 0, 0}}, 3.2, 100);
    EXPECT_EQ(line.find('['), std::string::npos) << line;
    EXPECT_NE(line.find("4 s so far"), std::string::npos) << line;
    // Long times read in minutes and hours.
    EXPECT_NE(dvr::format_progress_line({{"x", 1, 100}}, 90.0, 100).find("2 h 28 min left"), std::string::npos);
}

TEST(Progress, LineFitsTheTerminalByShorteningTheLabel) {
    const std::string label(200, 'x');
    for (int columns : {40, 60, 80}) {
        std::string line = dvr::format_progress_line({{label, 1, 2}, {"render", 0, 0}}, 1.0, columns);
        EXPECT_LE(int(line.size()), columns) << line;
        EXPECT_NE(line.find("50%"), std::string::npos) << line;  // the figures are kept
    }
}

TEST(Progress, CountsFromManyThreadsWithoutLosingUnits) {
    dvr::Progress progress("count", 8 * 100000);
    std::vector<std::thread> threads;
    for (int t = 0; t < 8; ++t)
        threads.emplace_back([&] {
            for (int n = 0; n < 100000; ++n) progress.advance();
        });
    for (std::thread &t : threads) t.join();
    EXPECT_EQ(progress.done(), 800000);
    EXPECT_DOUBLE_EQ(progress.fraction(), 1.0);
    progress.finish();
    progress.finish();  // idempotent
}

TEST(Progress, PhasesNestAndRestore) {
    dvr::Progress progress("render", 10);
    {
        dvr::Progress::Phase a(progress, "binning");
        dvr::Progress::Phase b(progress, "compositing");
    }
    dvr::Progress inner("inner", 0);  // a second, nested Progress starts and finishes cleanly
    inner.finish();
    progress.finish();
}

TEST(Progress, DrawsNothingWhenStderrIsNotATerminal) {
    // ctest runs with stderr on a pipe or file: automatic mode stays silent even past the delay.
    dvr::ProgressDisplay saved = dvr::progress_display();
    dvr::ProgressDisplay quick = saved;
    quick.mode = dvr::ProgressDisplay::Mode::automatic;
    quick.delay_seconds = 0.0;
    quick.refresh_seconds = 0.01;
    dvr::set_progress_display(quick);
    testing::internal::CaptureStderr();
    {
        dvr::Progress progress("quiet", 10);
        progress.advance(5);
        std::this_thread::sleep_for(std::chrono::milliseconds(60));
    }
    const std::string err = testing::internal::GetCapturedStderr();
    dvr::set_progress_display(saved);
    EXPECT_EQ(err, "");
}

TEST(Progress, StartsAndFinishesFromManyThreadsWhileDrawing) {
    // Outermost Progress objects come and go on several threads at once while the line is drawn
    // (into a captured stderr): every drawing thread is joined, none is left running.
    dvr::ProgressDisplay saved = dvr::progress_display();
    dvr::ProgressDisplay busy;
    busy.mode = dvr::ProgressDisplay::Mode::always;
    busy.delay_seconds = 0.0;
    busy.refresh_seconds = 0.001;
    dvr::set_progress_display(busy);
    testing::internal::CaptureStderr();
    std::vector<std::thread> threads;
    for (int t = 0; t < 6; ++t)
        threads.emplace_back([] {
            for (int n = 0; n < 100; ++n) {
                dvr::Progress progress("busy", 10);
                dvr::Progress::Phase phase(progress, "phase");
                progress.advance(5);
                if (n % 10 == 0) std::this_thread::sleep_for(std::chrono::milliseconds(2));
            }
        });
    for (std::thread &t : threads) t.join();
    const std::string err = testing::internal::GetCapturedStderr();
    dvr::set_progress_display(saved);
    EXPECT_NE(err.find("busy"), std::string::npos);  // it did draw
    EXPECT_EQ(err.substr(err.size() - 4), "\r\x1b[K");  // and cleared the line last
}

TEST(Cancellation, FlagIsSetReadAndCleared) {
    dvr::reset_cancellation();
    EXPECT_FALSE(dvr::cancellation_requested());
    EXPECT_NO_THROW(dvr::throw_if_cancelled());
    dvr::request_cancellation(2);
    EXPECT_TRUE(dvr::cancellation_requested());
    EXPECT_EQ(dvr::cancellation_signal(), 2);
    EXPECT_THROW(dvr::throw_if_cancelled(), dvr::Cancelled);
    dvr::reset_cancellation();
    EXPECT_FALSE(dvr::cancellation_requested());
}

}  // namespace
