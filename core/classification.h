// Classification (docs/rendering-model.md (3), (4), (7)): how a point of a cell gets its emission colour
// and unit-slab opacity, and how one ray segment becomes an associated RGBA. Shared by the software
// integrators, the coherent-projection vertex colours and the GL path, so each rule exists once.
#pragma once

#include "core/cell_geometry.h"
#include "core/spec.h"
#include "core/transfer_function.h"

#include <glm/glm.hpp>

#include <algorithm>
#include <cmath>

namespace dvr {

// A classified point: emission rgb and the opacity of a unit slab (opacity_unit_length).
template <typename Real>
struct Sample {
    glm::vec<3, Real> rgb{Real(0)};
    Real opacity = Real(0);
};

// The 8 corners of one cell: their scalars and, for colour interpolation, their classified values:
// associated (r*o, g*o, b*o, o) or, for `separate`, (r, g, b, o).
struct CellCorners {
    float values[8];
    glm::vec4 classified[8];
    // Data interpolation: the transfer function's pieces over the values' range
    // (TransferFunction::float_pieces), where the renderer found them; kNoPiece: not known.
    TransferFunction::FloatPieces pieces;
};

class Classifier {
  public:
    Classifier(const TransferFunction &tf, Interpolation interpolation, ColorInterpolation color_interpolation)
        : tf_(&tf), interpolation_(interpolation), color_interpolation_(color_interpolation) {}

    const TransferFunction &transfer_function() const { return *tf_; }
    Interpolation interpolation() const { return interpolation_; }
    ColorInterpolation color_interpolation() const { return color_interpolation_; }

    // Fills corners.classified from corners.values (needed for colour interpolation only).
    void classify_corners(CellCorners &corners) const;

    // Classified point at cell-local coordinates p (trilinear in the data or in the colours).
    template <typename Real>
    Sample<Real> at(const CellCorners &corners, const glm::vec<3, Real> &p) const;

    // Classified scalar (data interpolation, or any scalar such as a face average).
    template <typename Real>
    Sample<Real> classify(Real f) const {
        glm::vec<4, Real> c = tf_->evaluate(f);
        return {glm::vec<3, Real>(c), c.a};
    }

    // classify(f) for f in the range TransferFunction::float_piece(lo, hi) was given `piece`
    // for: the same bits without the search for the piece.
    [[gnu::always_inline]] Sample<float> classify_in_piece(float f, int piece) const {
        glm::vec4 c = tf_->evaluate_in_piece(f, piece);
        return {glm::vec3(c), c.a};
    }
    // at(corners, p) in float, the same bits, where a renderer found the transfer function's
    // pieces over the cell's corner range (corners.pieces, data interpolation) and no one piece
    // holds there (else classify_in_piece): each sample's piece searched among those only; with
    // none known, at().
    Sample<float> at_in_pieces(const CellCorners &corners, const glm::vec3 &p) const {
        if (corners.pieces.first == TransferFunction::kNoPiece) return at(corners, p);
        const glm::vec4 c = tf_->evaluate_in_pieces(trilinear(corners.values, p), corners.pieces);
        return {glm::vec3(c), c.a};
    }

  private:
    const TransferFunction *tf_;
    Interpolation interpolation_;
    ColorInterpolation color_interpolation_;
};

// The opacity of a segment of length L for unit-slab opacity o: 1 - (1 - o)^(L / unit), with
// o = 1 giving 1 for L > 0 and 0 for L = 0 (docs/rendering-model.md (3)).
template <typename Real>
inline Real segment_alpha(Real opacity, Real length, Real unit) {
    if (!(length > Real(0)) || !(opacity > Real(0))) return Real(0);
    if (opacity >= Real(1)) return Real(1);
    return -std::expm1(std::log1p(-opacity) * (length / unit));
}
// The float path of the renderers' inner loops, to float precision at a fraction of the cost of
// log1pf + expm1f. alpha = -expm1(x), x = p ln(1 - o), p = L / unit. ln(1 - o): the series
// -(o + o^2/2 + ... + o^6/6) for o < 1/32 (truncation below 1e-10 relative), else log2(1 - o) ln 2
// (1 - o is then not small and its rounding is harmless). -expm1(x): the series for |x| < 1/32
// (truncation below 1e-12 relative), else 1 - 2^(x log2 e) (alpha > 0.03: no cancellation to fear).
// Measured against the double formula over o in [1e-7, 1], p in [0.01, 4]: below 2e-7 absolute and
// 2e-6 relative.
template <>
inline float segment_alpha<float>(float opacity, float length, float unit) {
    if (!(length > 0.0f) || !(opacity > 0.0f)) return 0.0f;
    if (opacity >= 1.0f) return 1.0f;
    const float p = length / unit, o = opacity;
    float ln_transparency;
    if (o < 1.0f / 32.0f)
        ln_transparency = -o * (1.0f + o * (0.5f + o * (1.0f / 3.0f + o * (0.25f + o * (0.2f + o * (1.0f / 6.0f))))));
    else
        ln_transparency = std::log2(1.0f - o) * 0.69314718f;
    const float x = p * ln_transparency;
    if (x > -1.0f / 32.0f)
        return -x * (1.0f + x * (0.5f + x * (1.0f / 6.0f + x * (1.0f / 24.0f + x * (1.0f / 120.0f)))));
    return 1.0f - std::exp2(x * 1.44269504f);
}

// Extinction per world unit: -ln(1 - o) / unit (infinite for o = 1).
template <typename Real>
inline Real extinction(Real opacity, Real unit) {
    if (opacity >= Real(1)) return std::numeric_limits<Real>::infinity();
    return -std::log1p(-opacity) / unit;
}

// Associated RGBA of a ray segment of length L between a front and a back point, by the cell-face
// rule (docs/rendering-model.md (7)): average_data classifies (f_front + f_back) / 2 (data interpolation only);
// average_color averages the two samples' colours and extinctions; preintegrated integrates the
// emission-absorption model exactly for f linear along the segment (data interpolation; with
// colour interpolation it integrates the linearly varying classified colour and extinction).
struct SegmentEnds {
    double data_front = 0.0, data_back = 0.0;
    Sample<double> front, back;  // classified front and back points
};
glm::dvec4 cell_face_segment(CellFaceRule rule, const Classifier &classifier, const SegmentEnds &ends, double length);

// Preintegration of one segment along which the scalar varies linearly from f0 to f1: exact
// optical depth per transfer-function piece (closed form), emission by integration by parts with
// Gauss-Legendre quadrature of the transmittance (relative error below 1e-12 for smooth pieces).
glm::dvec4 preintegrated_segment(const TransferFunction &tf, double f0, double f1, double length);

}  // namespace dvr
