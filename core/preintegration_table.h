// The pre-integration table (Engel, Kraus and Ertl 2001) behind the cell-face rule
// `preintegrated_table` (docs/rendering-model.md (7)): a segment's associated RGBA from a lookup in
// place of the exact rule's quadrature, built once per render from the transfer function.
//
// For a segment of length L along which the scalar goes linearly from f0 to f1:
// - the optical depth D = L / (f1 - f0) * integral of tau over [f0, f1] is exact (closed form per
//   transfer-function piece, as the exact rule's), so alpha = 1 - exp(-D) is the exact rule's;
// - the emission, written over the optical depth theta in [0, D] along the segment, is
//   C = integral_0^D c(theta / D) e^-theta dtheta, where the colour c(u) at the fraction u of the
//   optical depth depends on (f0, f1) only, not on L. The table holds, on an N x N grid of
//   (f_front, f_back), the quadratic A + B u + Q u^2 with the same moments of order 0, 1 and 2 over
//   u in [0, 1] as c(u); then C = A (1 - e^-D) + B w1(D) + Q w2(D) for every L, with w_k(D) the
//   integral over [0, D] of (theta / D)^k e^-theta in closed form. That is exact where c is a
//   quadratic in u; the rest of the error is that of the quadratic and of the bilinear
//   interpolation between nodes (docs/rendering-model.md states the measured bound).
#pragma once

#include "core/transfer_function.h"

#include <glm/glm.hpp>

#include <vector>

namespace dvr {

// The integral of the extinction tau(f) = -ln(1 - opacity(f)) / unit over scalar intervals, in
// closed form per transfer-function piece (opacity linear in f there).
class ExtinctionIntegral {
  public:
    // Opacities above max_opacity are taken as max_opacity (1: none).
    explicit ExtinctionIntegral(const TransferFunction &tf, double max_opacity = 1.0);

    // The mean extinction over [min(f0, f1), max(f0, f1)] (tau(f0) where f0 == f1); +inf where the
    // opacity reaches 1. `piece` (TransferFunction::float_piece, or kNoPiece): a piece known to
    // hold both f0 and f1, which saves the search.
    double mean(double f0, double f1, int piece = TransferFunction::kNoPiece) const;
    // The mean over [f0, f1] (either order) inside piece `piece`.
    double mean_in_piece(int piece, double f0, double f1) const;
    // The integral over [a, b], a <= b.
    double integral(double a, double b) const;

    // The piece holding f: the last control point with scalar <= f (-1 below the first).
    int piece_of(double f) const;
    const std::vector<double> &scalars() const { return scalars_; }

  private:
    // The opacity of piece p at f, and the integral of tau over [x0, x1] inside piece p.
    double opacity(int p, double f) const;
    double piece_integral(int p, double x0, double x1) const;

    std::vector<double> scalars_, opacities_;
    double unit_;
};

class PreintegrationTable {
  public:
    // The table over scalars [lo, hi] (the volume's range and the control points'), with about
    // `size` nodes per axis (at least 2; each control point inside is one of them).
    PreintegrationTable(const TransferFunction &tf, double lo, double hi, int size);

    int size() const { return size_; }

    // Associated RGBA of a segment of length L along which the scalar goes linearly from f_front to
    // f_back; `piece` as for ExtinctionIntegral::mean. A segment crossing control points is cut at
    // them, and its parts composited front to back.
    glm::dvec4 segment(double f_front, double f_back, double length,
                       int piece = TransferFunction::kNoPiece) const;

    // segment() in float, the fast path of `preintegration_arithmetic: float32`: per piece, the
    // piece's opacity line, its extinction's mean (one log2, none for a small opacity) and the
    // weights of the quadratic (by their series below an optical depth of 1/2, else from one exp2)
    // in float, and the bilinear lookup in float; a segment crossing control points cut at them as
    // segment() cuts it. A part whose opacity changes across it by more than a quarter of its
    // transparency (where the mean's series does not hold) or reaches 1 takes the double path.
    glm::vec4 segment_float(float f_front, float f_back, float length,
                            int piece = TransferFunction::kNoPiece) const;
    // segment_float() of a segment whose ends lie in the pieces `pieces` (TransferFunction::
    // float_pieces of a range holding both ends: a cell's corner range): the same parts, the same
    // bits, each end's piece found among the control points between pieces.first and pieces.last.
    glm::vec4 segment_float(float f_front, float f_back, float length, TransferFunction::FloatPieces pieces) const;

  private:
    struct Entry {
        glm::vec3 a, b, c;  // colour c(u) ~ a + b u + c u^2, u the fraction of the optical depth from the front
    };
    const Entry &entry(int front, int back) const { return entries_[size_t(front) * size_ + back]; }

    // segment() and segment_float() for a segment inside one piece.
    glm::dvec4 piece_segment(double f_front, double f_back, double length, int piece) const;
    struct Colour4 {
        float r, g, b, a;
    };
    Colour4 piece_segment_float(float f_front, float f_back, float length, int piece) const;
    // The piece holding f as ExtinctionIntegral::piece_of, over the control points' scalars in float.
    int piece_of_float(float f) const;
    // The gap (between breakpoints) holding f, and the grid coordinate of f in gap g (clamped to it).
    int gap_of(double f) const;
    double coordinate(double f, int g) const;

    // What piece_segment_float needs of one transfer-function piece, at p + 1: its opacity line
    // o(f) = opacity + slope (f - scalar), and its gap's start, nodes per scalar unit, parts and
    // first node.
    struct FloatPiece {
        float scalar = 0.0f, opacity = 0.0f, slope = 0.0f;
        float gap_start = 0.0f, gap_scale = 0.0f, gap_parts = 0.0f, first_node = 0.0f;
    };

    ExtinctionIntegral extinction_;
    std::vector<FloatPiece> float_pieces_;
    std::vector<float> scalars_f_;
    std::vector<float> float_entries_;  // entries_ for the float path: a, b, c, each padded to 4 floats
    float inverse_unit_ = 1.0f;
    std::vector<double> breaks_, scale_;  // the grid's breakpoints; nodes per scalar unit in each gap
    std::vector<int> first_node_;         // each gap's first node
    std::vector<int> piece_gap_;          // the gap of each transfer-function piece p, at p + 1
    int size_;
    std::vector<Entry> entries_;
};

}  // namespace dvr
