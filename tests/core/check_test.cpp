// core/check.h: a failed check names the condition, both operands and the place, then aborts; a
// passing one evaluates its operands once; debug checks are evaluated only where they are on (Debug
// and Sanitize builds), and never otherwise.
#include "core/check.h"

#include <gtest/gtest.h>

#include <cmath>

namespace {

TEST(CheckDeathTest, AFailedCheckPrintsBothOperandsAndAborts) {
    const double front = 2.5, back = 1.25;
    EXPECT_DEATH(DVR_CHECK_LE(front, back), "check_test.cpp:[0-9]+: check failed: front <= back \\(with 2.5 and 1.25\\)");
    EXPECT_DEATH(DVR_CHECK(front < back), "check failed: front < back");
    EXPECT_DEATH(DVR_CHECK_IN_RANGE(std::nan(""), 0.0, 1.0), "check failed: .* >= 0.0 \\(with nan and 0\\)");
}

TEST(Check, APassingCheckEvaluatesEachOperandOnce) {
    int a = 0, b = 10;
    DVR_CHECK_LT(++a, ++b);
    DVR_CHECK_IN_RANGE(0.5, 0.0, 1.0);
    EXPECT_EQ(a, 1);
    EXPECT_EQ(b, 11);
}

TEST(CheckDeathTest, DebugChecksRunOnlyWhereTheyAreOn) {
    int evaluated = 0;
    auto count = [&] {
        ++evaluated;
        return 1;
    };
    if (DVR_DCHECKS_ON) {
        EXPECT_DEATH(DVR_DCHECK_EQ(count(), 2), "check failed: count\\(\\) == 2 \\(with 1 and 2\\)");
        DVR_DCHECK_EQ(count(), 1);
        EXPECT_EQ(evaluated, 1);  // the death test ran in a child process
    } else {
        DVR_DCHECK_EQ(count(), 2);
        DVR_DCHECK(count() == 2);
        EXPECT_EQ(evaluated, 0);
    }
}

}  // namespace
