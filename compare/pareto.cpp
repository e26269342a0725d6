#include "compare/pareto.h"

namespace dvr {

bool clearly_faster(const TradeoffPoint &a, const TradeoffPoint &b) { return a.seconds_max < b.seconds_min; }

bool dominates(const TradeoffPoint &a, const TradeoffPoint &b) {
    if (clearly_faster(b, a)) return false;
    if (a.error > b.error) return false;
    return clearly_faster(a, b) || a.error < b.error;
}

std::vector<bool> pareto_front(const std::vector<TradeoffPoint> &points) {
    std::vector<bool> front(points.size(), true);
    for (std::size_t i = 0; i < points.size(); ++i)
        for (std::size_t j = 0; j < points.size() && front[i]; ++j)
            if (j != i && dominates(points[j], points[i])) front[i] = false;
    return front;
}

}  // namespace dvr
