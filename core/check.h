// Checks of invariants (programming errors, never bad input: that is InputError). A failed check
// prints the condition, both operands and where, then aborts. DVR_CHECK* always run; DVR_DCHECK*
// run in Debug and Sanitize builds (DVR_ENABLE_DCHECKS) and compile to nothing that executes in
// Release, so they may sit in inner loops.
#pragma once

#include <fmt/format.h>

#include <cstdio>
#include <cstdlib>
#include <string>

namespace dvr::check_detail {

[[noreturn]] inline void fail(const char *file, int line, const char *condition, const std::string &values) {
    std::fprintf(stderr, "%s:%d: check failed: %s%s\n", file, line, condition, values.c_str());
    std::fflush(stderr);
    std::abort();
}

template <typename A, typename B>
[[noreturn]] void fail_op(const char *file, int line, const char *condition, const A &a, const B &b) {
    fail(file, line, condition, fmt::format(" (with {} and {})", a, b));
}

}  // namespace dvr::check_detail

#define DVR_CHECK(condition)                                                          \
    do {                                                                              \
        if (!(condition)) ::dvr::check_detail::fail(__FILE__, __LINE__, #condition, ""); \
    } while (false)

// Evaluates each operand once; on failure prints "a op b (with <a> and <b>)".
#define DVR_CHECK_OP(a, op, b)                                                                   \
    do {                                                                                         \
        const auto &dvr_check_a_ = (a);                                                          \
        const auto &dvr_check_b_ = (b);                                                          \
        if (!(dvr_check_a_ op dvr_check_b_))                                                     \
            ::dvr::check_detail::fail_op(__FILE__, __LINE__, #a " " #op " " #b, dvr_check_a_, dvr_check_b_); \
    } while (false)

#define DVR_CHECK_EQ(a, b) DVR_CHECK_OP(a, ==, b)
#define DVR_CHECK_NE(a, b) DVR_CHECK_OP(a, !=, b)
#define DVR_CHECK_LT(a, b) DVR_CHECK_OP(a, <, b)
#define DVR_CHECK_LE(a, b) DVR_CHECK_OP(a, <=, b)
#define DVR_CHECK_GT(a, b) DVR_CHECK_OP(a, >, b)
#define DVR_CHECK_GE(a, b) DVR_CHECK_OP(a, >=, b)
// lo <= x <= hi; a NaN x fails.
#define DVR_CHECK_IN_RANGE(x, lo, hi) \
    do {                              \
        DVR_CHECK_GE(x, lo);          \
        DVR_CHECK_LE(x, hi);          \
    } while (false)

#if defined(DVR_ENABLE_DCHECKS) || !defined(NDEBUG)
#define DVR_DCHECKS_ON 1
#define DVR_DCHECK(condition) DVR_CHECK(condition)
#define DVR_DCHECK_EQ(a, b) DVR_CHECK_EQ(a, b)
#define DVR_DCHECK_NE(a, b) DVR_CHECK_NE(a, b)
#define DVR_DCHECK_LT(a, b) DVR_CHECK_LT(a, b)
#define DVR_DCHECK_LE(a, b) DVR_CHECK_LE(a, b)
#define DVR_DCHECK_GT(a, b) DVR_CHECK_GT(a, b)
#define DVR_DCHECK_GE(a, b) DVR_CHECK_GE(a, b)
#define DVR_DCHECK_IN_RANGE(x, lo, hi) DVR_CHECK_IN_RANGE(x, lo, hi)
#else
#define DVR_DCHECKS_ON 0
// Still compiled (names stay checked), never evaluated.
#define DVR_DCHECK(condition) \
    do {                      \
        if (false) (void)(condition); \
    } while (false)
#define DVR_DCHECK_OP_OFF_(a, b) \
    do {                         \
        if (false) {             \
            (void)(a);           \
            (void)(b);           \
        }                        \
    } while (false)
#define DVR_DCHECK_EQ(a, b) DVR_DCHECK_OP_OFF_(a, b)
#define DVR_DCHECK_NE(a, b) DVR_DCHECK_OP_OFF_(a, b)
#define DVR_DCHECK_LT(a, b) DVR_DCHECK_OP_OFF_(a, b)
#define DVR_DCHECK_LE(a, b) DVR_DCHECK_OP_OFF_(a, b)
#define DVR_DCHECK_GT(a, b) DVR_DCHECK_OP_OFF_(a, b)
#define DVR_DCHECK_GE(a, b) DVR_DCHECK_OP_OFF_(a, b)
#define DVR_DCHECK_IN_RANGE(x, lo, hi) \
    do {                               \
        if (false) {                   \
            (void)(x);                 \
            (void)(lo);                \
            (void)(hi);                \
        }                              \
    } while (false)
#endif
