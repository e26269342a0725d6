// The speed/accuracy front of a study: which points no other point beats in both time and error.
// Times on a shared machine vary, so a point is faster than another only when its slowest timed run
// is faster than the other's fastest (their [min, max] spreads do not overlap); within the spread two
// points count as equally fast, and the one with the smaller error wins. Points with equal error and
// overlapping spreads are ties: both stay on the front.
#pragma once

#include <cstddef>
#include <vector>

namespace dvr {

struct TradeoffPoint {
    double seconds = 0.0;      // median render time
    double seconds_min = 0.0;  // the fastest timed render
    double seconds_max = 0.0;  // the slowest timed render
    double error = 0.0;        // against the reference, smaller is better
};

// Whether `a` is faster than `b` beyond the spread of both.
bool clearly_faster(const TradeoffPoint &a, const TradeoffPoint &b);

// Whether `a` dominates `b`: not clearly slower, not less accurate, and better in one of the two
// (clearly faster, or a smaller error).
bool dominates(const TradeoffPoint &a, const TradeoffPoint &b);

// One flag per point: on the front (dominated by no other point).
std::vector<bool> pareto_front(const std::vector<TradeoffPoint> &points);

}  // namespace dvr
