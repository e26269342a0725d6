// The base's restructured inner loops give the same bits as the plain ones they replaced:
// the transfer-function piece found once per cell against the per-sample search (and the
// pre-integration table's search between a cell's pieces against its search over all, and the
// samples' search between them against evaluate()), and the scan converter's small-polygon path
// against its active edge table.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "core/cell_geometry.h"
#include "core/classification.h"
#include "core/preintegration_table.h"
#include "core/transfer_function.h"
#include "software/scan_converter.h"

namespace dvr {
namespace {

bool same_bits(const glm::vec4 &a, const glm::vec4 &b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// A transfer function with a step (two points at 0.5), a flat piece and steep ramps.
TransferFunction stepped_transfer_function() {
    std::vector<ControlPoint> points = {{0.1, {1.0, 0.0, 0.0}, 0.0},   {0.3, {1.0, 0.5, 0.0}, 0.2},
                                        {0.5, {0.2, 0.5, 0.9}, 0.2},   {0.5, {0.9, 0.9, 0.9}, 0.8},
                                        {0.52, {0.1, 0.3, 0.2}, 0.05}, {0.9, {0.0, 1.0, 1.0}, 1.0}};
    return TransferFunction(points, 1.0);
}

TEST(TransferFunctionPiece, OncePerCellGivesTheSameBitsAsTheSearchPerSample) {
    const TransferFunction tf = stepped_transfer_function();
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> centre(-0.1f, 1.1f), spread(0.0f, 0.05f), unit(0.0f, 1.0f);
    int with_piece = 0, samples = 0;
    for (int cell = 0; cell < 20000; ++cell) {
        float v[8];
        const float c = centre(rng), s = cell % 4 == 0 ? 0.0f : spread(rng);
        for (float &x : v) x = c + s * (2.0f * unit(rng) - 1.0f);
        if (cell % 7 == 0) v[cell % 8] = 0.5f;  // a corner exactly on the step
        float lo = v[0], hi = v[0];
        for (float x : v) lo = std::min(lo, x), hi = std::max(hi, x);
        const int piece = tf.float_piece(lo, hi);
        if (piece == TransferFunction::kNoPiece) continue;
        ++with_piece;
        for (int k = 0; k < 16; ++k) {
            // Corners and points just inside the faces, where trilinear rounding is largest.
            glm::vec3 p(unit(rng), unit(rng), unit(rng));
            if (k < 8) p = glm::vec3(k & 1, (k >> 1) & 1, (k >> 2) & 1);
            const float f = trilinear(v, p);
            ASSERT_TRUE(same_bits(tf.evaluate_in_piece(f, piece), tf.evaluate(f)))
                << "cell " << cell << " f " << f << " piece " << piece;
            ++samples;
        }
    }
    // Most cells lie inside one piece: the fast path is taken, not just always refused.
    EXPECT_GT(with_piece, 10000);
    EXPECT_GT(samples, 160000);
}

TEST(TransferFunctionPiece, RangesReachingAControlPointHaveNone) {
    const TransferFunction tf = stepped_transfer_function();
    EXPECT_EQ(tf.float_piece(0.0f, 0.05f), -1);  // below the first point: its constant
    EXPECT_EQ(tf.float_piece(0.95f, 2.0f), 5);   // from the last point: its constant
    EXPECT_EQ(tf.float_piece(0.35f, 0.45f), 1);
    EXPECT_EQ(tf.float_piece(0.505f, 0.51f), 3);  // after the step
    EXPECT_EQ(tf.float_piece(0.45f, 0.5f), TransferFunction::kNoPiece);  // touches the step
    EXPECT_EQ(tf.float_piece(0.2f, 0.4f), TransferFunction::kNoPiece);   // crosses 0.3
    // Within the margin (2^-18 relative) of a point counts as reaching it.
    EXPECT_EQ(tf.float_piece(0.35f, 0.5f * (1.0f - 1e-6f)), TransferFunction::kNoPiece);
    const float nan = std::numeric_limits<float>::quiet_NaN();
    EXPECT_EQ(tf.float_piece(nan, 0.4f), TransferFunction::kNoPiece);
    EXPECT_EQ(TransferFunction().float_piece(0.0f, 1.0f), TransferFunction::kNoPiece);
}

TEST(TransferFunctionPiece, CountedForAFewPointsAndSearchedForManyTheSamePieces) {
    // float_pieces counts the points at or below each end of the widened range without a branch
    // for up to 16 points and searches beyond that: both against the count written out here (the
    // margin as documented, 2^-18 of the larger magnitude), for 12 and 40 points with a step (two
    // points at one scalar) and ranges that start or end on a point.
    for (int count : {12, 40}) {
        std::vector<ControlPoint> points;
        for (int p = 0; p < count; ++p) {
            const double x = p < count / 2 ? 0.05 * p : 0.05 * (p - 1);  // points count/2 - 1 and count/2 coincide
            points.push_back({x, {0.5, 0.5, 0.5}, 0.01 * (p % 5)});
        }
        const TransferFunction tf(points, 1.0);
        std::vector<float> scalars;
        for (const ControlPoint &q : tf.points()) scalars.push_back(float(q.scalar));
        auto count_at_or_below = [&](float f) {
            int n = -1;
            for (float x : scalars) n += x <= f ? 1 : 0;
            return n;
        };
        std::mt19937 rng(20 + count);
        std::uniform_real_distribution<float> centre(-0.2f, 2.2f), spread(0.0f, 0.2f);
        for (int k = 0; k < 20000; ++k) {
            float lo = centre(rng), hi = lo + spread(rng);
            if (k % 5 == 0) lo = scalars[std::size_t(k / 5) % scalars.size()], hi = std::max(hi, lo);
            if (k % 7 == 0) hi = std::max(lo, scalars[std::size_t(k / 7) % scalars.size()]);
            const float margin = std::max(std::abs(lo), std::abs(hi)) * 0x1p-18f;
            const TransferFunction::FloatPieces pieces = tf.float_pieces(lo, hi);
            ASSERT_EQ(pieces.first, count_at_or_below(lo - margin)) << count << " points, [" << lo << ", " << hi << "]";
            ASSERT_EQ(pieces.last, count_at_or_below(hi + margin)) << count << " points, [" << lo << ", " << hi << "]";
        }
        const float nan = std::numeric_limits<float>::quiet_NaN();
        EXPECT_EQ(tf.float_pieces(nan, 1.0f).first, TransferFunction::kNoPiece);
        EXPECT_EQ(tf.float_pieces(1.0f, 0.5f).first, TransferFunction::kNoPiece);  // lo > hi
    }
}

TEST(TransferFunctionPiece, PiecesOfACellHoldItsValuesAndTheTableFindsTheSameParts) {
    // float_pieces agrees with float_piece, holds the piece of every trilinear value of the cell,
    // and the pre-integration table's float path searching only between them gives the bits of its
    // search over all the control points.
    const TransferFunction tf = stepped_transfer_function();
    const PreintegrationTable table(tf, 0.0, 1.0, 64);
    std::mt19937 rng(12);
    std::uniform_real_distribution<float> centre(-0.1f, 1.1f), spread(0.0f, 0.2f), unit(0.0f, 1.0f);
    const std::vector<ControlPoint> &points = tf.points();
    auto piece_of = [&](float f) {
        int p = -1;
        for (const ControlPoint &q : points) p += float(q.scalar) <= f ? 1 : 0;
        return p;
    };
    int crossing = 0;
    for (int cell = 0; cell < 20000; ++cell) {
        float v[8];
        const float c = centre(rng), s = spread(rng);
        for (float &x : v) x = c + s * (2.0f * unit(rng) - 1.0f);
        if (cell % 7 == 0) v[cell % 8] = 0.5f;  // a corner exactly on the step
        float lo = v[0], hi = v[0];
        for (float x : v) lo = std::min(lo, x), hi = std::max(hi, x);
        const TransferFunction::FloatPieces pieces = tf.float_pieces(lo, hi);
        ASSERT_EQ(pieces.first == pieces.last ? pieces.first : TransferFunction::kNoPiece, tf.float_piece(lo, hi));
        ASSERT_LE(pieces.first, pieces.last);
        if (pieces.first != pieces.last) ++crossing;
        for (int k = 0; k < 16; ++k) {
            // Corners and points on the faces, where trilinear rounding is largest.
            glm::vec3 a(unit(rng), unit(rng), unit(rng)), b(unit(rng), unit(rng), unit(rng));
            if (k < 8) a = glm::vec3(k & 1, (k >> 1) & 1, (k >> 2) & 1);
            a[k % 3] = float(k & 1), b[(k + 1) % 3] = float((k >> 1) & 1);
            const float f0 = trilinear(v, a), f1 = trilinear(v, b);
            for (float f : {f0, f1}) {
                ASSERT_GE(piece_of(f), pieces.first) << "cell " << cell << " f " << f;
                ASSERT_LE(piece_of(f), pieces.last) << "cell " << cell << " f " << f;
            }
            const float length = 1.7f * unit(rng);
            ASSERT_TRUE(same_bits(table.segment_float(f0, f1, length, pieces), table.segment_float(f0, f1, length)))
                << "cell " << cell << ": " << f0 << " -> " << f1;
        }
    }
    EXPECT_GT(crossing, 5000);  // the search between pieces is taken, not only one piece
}

TEST(TransferFunctionPiece, SearchBetweenACellsPiecesGivesTheSameBitsAsTheSearchOverAll) {
    // Regular sampling of a cell whose corner range crosses control points searches each sample's
    // piece among the range's pieces only (Classifier::at_in_pieces): the same piece, the same bits
    // as evaluate() and Classifier::at, also for the values of the corners themselves and a NaN.
    const TransferFunction tf = stepped_transfer_function();
    const Classifier classifier(tf, Interpolation::data, ColorInterpolation::associated);
    std::mt19937 rng(13);
    std::uniform_real_distribution<float> centre(-0.1f, 1.1f), spread(0.0f, 0.3f), unit(0.0f, 1.0f);
    int crossing = 0, samples = 0;
    for (int cell = 0; cell < 20000; ++cell) {
        CellCorners corners{};
        const float c = centre(rng), s = spread(rng);
        for (float &x : corners.values) x = c + s * (2.0f * unit(rng) - 1.0f);
        if (cell % 7 == 0) corners.values[cell % 8] = 0.5f;  // a corner exactly on the step
        float lo = corners.values[0], hi = lo;
        for (float x : corners.values) lo = std::min(lo, x), hi = std::max(hi, x);
        corners.pieces = tf.float_pieces(lo, hi);
        if (corners.pieces.first == corners.pieces.last) continue;
        ++crossing;
        for (int k = 0; k < 16; ++k) {
            glm::vec3 p(unit(rng), unit(rng), unit(rng));
            if (k < 8) p = glm::vec3(k & 1, (k >> 1) & 1, (k >> 2) & 1);
            const float f = trilinear(corners.values, p);
            ASSERT_TRUE(same_bits(tf.evaluate_in_pieces(f, corners.pieces), tf.evaluate(f)))
                << "cell " << cell << " f " << f << " pieces " << corners.pieces.first << ".." << corners.pieces.last;
            const Sample<float> a = classifier.at_in_pieces(corners, p), b = classifier.at(corners, p);
            ASSERT_TRUE(same_bits(glm::vec4(a.rgb, a.opacity), glm::vec4(b.rgb, b.opacity))) << "cell " << cell;
            ++samples;
        }
    }
    EXPECT_GT(crossing, 5000);  // cells crossing control points are common: the search is exercised
    EXPECT_GT(samples, 80000);
    const float nan = std::numeric_limits<float>::quiet_NaN();
    EXPECT_TRUE(same_bits(tf.evaluate_in_pieces(nan, {2, 4}), tf.evaluate(nan)));
}

TEST(CentreOffset, RowAndColumnOfEveryBitOfASmallCandidateBox) {
    // The table that replaces at / columns and at % columns for coverage bits.
    for (int columns = 1; columns <= 16; ++columns)
        for (int at = 0; at < 16; ++at) {
            const CentreOffset o = centre_offset(at, columns);
            EXPECT_EQ(o.row, at / columns) << at << " " << columns;
            EXPECT_EQ(o.column, at % columns) << at << " " << columns;
        }
}

// A convex polygon of 3 to 6 vertices around a random centre, counter-clockwise or clockwise.
std::vector<glm::dvec2> random_convex_polygon(std::mt19937 &rng) {
    std::uniform_real_distribution<double> centre(-3.0, 20.0), radius(0.2, 6.0), jitter(0.0, 1.0);
    const int n = 3 + int(rng() % 4);
    const glm::dvec2 c(centre(rng), centre(rng));
    const double r = radius(rng);
    std::vector<double> angles;
    for (int k = 0; k < n; ++k) angles.push_back((k + 0.8 * jitter(rng)) * 2.0 * 3.14159265358979 / n);
    std::vector<glm::dvec2> polygon;
    for (double a : angles) {
        glm::dvec2 p = c + r * glm::dvec2(std::cos(a), std::sin(a));
        if (rng() % 5 == 0) p = glm::round(p * 4.0) / 4.0;  // on pixel centres and sub-pixel lines
        polygon.push_back(p);
    }
    if (rng() % 2) std::reverse(polygon.begin(), polygon.end());
    return polygon;
}

TEST(ScanConverterSmallPolygons, SameSpansAsTheActiveEdgeTable) {
    // Each vertex doubled: the same edges plus zero-length ones (skipped as horizontal), and more
    // than 8 vertices, so the general active-edge-table path runs on the same polygon.
    std::mt19937 rng(5);
    for (FillRule rule : {FillRule::top_left, FillRule::exact}) {
        const ScanConverter scan(rule, 0.5);
        const PixelRect clip{0, 2, 16, 14};
        int covered = 0;
        for (int trial = 0; trial < 4000; ++trial) {
            std::vector<glm::dvec2> polygon = random_convex_polygon(rng);
            std::vector<glm::dvec2> doubled;
            for (const glm::dvec2 &p : polygon) doubled.insert(doubled.end(), {p, p});
            while (doubled.size() <= 8) doubled.push_back(polygon.back());
            std::vector<Span> small, general;
            scan.spans(polygon, clip, small);
            scan.spans(doubled, clip, general);
            ASSERT_EQ(small.size(), general.size()) << "trial " << trial;
            for (size_t k = 0; k < small.size(); ++k) {
                EXPECT_EQ(small[k].y, general[k].y);
                EXPECT_EQ(small[k].x_begin, general[k].x_begin);
                EXPECT_EQ(small[k].x_end, general[k].x_end);
                covered += small[k].x_end - small[k].x_begin;
            }
        }
        EXPECT_GT(covered, 10000);  // the polygons cover pixels: the comparison is not vacuous
    }
}

}  // namespace
}  // namespace dvr
