// GridPlanes, the renderers' per-cell boxes from a table of grid lines, against cell_box, which
// computes each box from its indices: the same bits for every cell (neighbouring cells must share
// their face planes exactly, and the front and back points are computed from them).
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "core/cell_geometry.h"

namespace dvr {
namespace {

TEST(GridPlanes, EveryCellsBoxHasCellBoxsBits) {
    std::mt19937 rng(31);
    std::uniform_int_distribution<int> side(2, 40);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    // Origins far from zero and spacings that are not dyadic, where origin + i * spacing rounds.
    const double origins[] = {0.0, -17.3, 1.0e6 + 1.0 / 3.0, -2.5e-3};
    const double spacings[] = {1.0, 0.3, 1.0 / 3.0, 7.77, 1.0e-3};
    int cells = 0;
    for (double origin : origins)
        for (double spacing : spacings) {
            Volume volume;
            volume.dims = {side(rng), side(rng), side(rng)};
            volume.origin = {origin, -origin * unit(rng), origin + unit(rng)};
            volume.spacing = {spacing, spacing * (0.5 + unit(rng)), spacing * 3.0};
            const GridPlanes planes(volume);
            for (int k = 0; k + 1 < volume.dims.z; ++k)
                for (int j = 0; j + 1 < volume.dims.y; ++j)
                    for (int i = 0; i + 1 < volume.dims.x; ++i, ++cells) {
                        const CellBox a = planes.box({i, j, k}), b = cell_box(volume, {i, j, k});
                        ASSERT_EQ(std::memcmp(a.planes.data(), b.planes.data(), sizeof a.planes), 0)
                            << "cell (" << i << ", " << j << ", " << k << "), origin " << origin << ", spacing "
                            << spacing;
                    }
        }
    EXPECT_GT(cells, 10000);
}

}  // namespace
}  // namespace dvr
