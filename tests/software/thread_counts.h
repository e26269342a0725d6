// The two renders every "same bits for any thread count" test of the software base compares: the
// whole image as one band on one thread, and 5-row bands (which split cells' projections at other
// rows than one band does) on two threads.
#pragma once

#include <gtest/gtest.h>

#include <string>

#include "core/image.h"
#include "software/project.h"

namespace dvr::test {

struct ThreadCounts {
    ProjectOptions one, two;
};

inline ThreadCounts thread_counts(int image_height) {
    ThreadCounts t;
    t.one.threads = 1;
    t.one.band_rows = image_height;
    t.two.threads = 2;
    t.two.band_rows = 5;
    return t;
}

// a and b are the same image, bit for bit (`what` names the case where they are not).
inline void expect_same_bits(const Image &a, const Image &b, const std::string &what = "") {
    ASSERT_EQ(a.pixels.size(), b.pixels.size()) << what;
    int differing = 0;
    for (size_t n = 0; n < a.pixels.size(); ++n)
        for (int c = 0; c < 4; ++c) differing += a.pixels[n][c] != b.pixels[n][c];
    EXPECT_EQ(differing, 0) << what;
}

}  // namespace dvr::test
