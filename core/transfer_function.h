// TransferFunction: piecewise linear (r, g, b, opacity) over the scalar, held constant beyond the end
// points; two control points at one scalar make a step, the later one holding at that scalar.
// `opacity` is the opacity of a slab of thickness opacity_unit_length (world units): the extinction is
// tau(f) = -ln(1 - opacity(f)) / unit, and a segment of length L has alpha = 1 - exp(-tau L).
#pragma once

#include <glm/glm.hpp>

#include <cstddef>
#include <limits>
#include <vector>

namespace dvr {

struct ControlPoint {
    double scalar = 0.0;
    glm::dvec3 rgb{0.0};
    double opacity = 0.0;
};

class TransferFunction {
  public:
    TransferFunction() = default;
    // points must be sorted by scalar (the spec parser checks and reports); unit > 0.
    TransferFunction(std::vector<ControlPoint> points, double opacity_unit_length);

    const std::vector<ControlPoint> &points() const { return points_; }
    double opacity_unit_length() const { return unit_; }

    // (r, g, b, opacity) at scalar f, in double (the reference) or float (the renderers).
    glm::dvec4 evaluate(double f) const;
    glm::vec4 evaluate(float f) const;

    // The piece of evaluate(float) that holds for every scalar in [lo, hi] widened by 2^-18 of
    // max(|lo|, |hi|) (far more than the float rounding of a trilinear interpolation of values in
    // [lo, hi], about 10 ulp), or kNoPiece when that range reaches a control point (or is NaN).
    // -1 is the constant below the first point, size - 1 the constant from the last. A renderer
    // finds it once per cell from the corner range and then skips the search per sample.
    static constexpr int kNoPiece = std::numeric_limits<int>::min();
    int float_piece(float lo, float hi) const;
    // The pieces of evaluate(float) over that widened range: the first and the last (the same
    // piece when float_piece finds one, and then that piece), or kNoPiece twice where float_piece's
    // range is NaN or unbounded. Every scalar of the range lies in a piece from first to last, so
    // the pre-integration table searches only the control points between them for a segment's ends.
    struct FloatPieces {
        int first = kNoPiece, last = kNoPiece;
    };
    FloatPieces float_pieces(float lo, float hi) const;
    // evaluate(f) for f in the range float_piece was given: the same arithmetic, the same bits.
    [[gnu::always_inline]] glm::vec4 evaluate_in_piece(float f, int piece) const {
        if (piece < 0) return values_f_.front();
        if (piece + 1 >= static_cast<int>(scalars_f_.size())) return values_f_.back();
        return values_f_[piece] + slopes_f_[piece] * (f - scalars_f_[piece]);
    }
    // evaluate(f) for f in the range float_pieces was given `pieces` for (first != kNoPiece): f's
    // piece searched among first to last only (every scalar of the range lies in one of them), so
    // the same piece and the same bits; a NaN, which evaluate gives the first point's value, too.
    glm::vec4 evaluate_in_pieces(float f, FloatPieces pieces) const {
        if (!(f == f)) return evaluate(f);
        int piece = pieces.first;
        while (piece < pieces.last && scalars_f_[static_cast<std::size_t>(piece + 1)] <= f) ++piece;
        return evaluate_in_piece(f, piece);
    }

    // Extinction per world unit for a unit-slab opacity o: -ln(1 - o) / unit; +inf for o = 1.
    double extinction_of_opacity(double o) const;
    // The opacity of a segment of length L for a unit-slab opacity o: 1 - (1 - o)^(L / unit),
    // with the limits of the rendering model: o = 1 gives 1 for L > 0 and 0 for L = 0.
    double segment_alpha(double o, double length) const;

    // The largest opacity over scalars in [lo, hi]; 0 means every scalar there is fully transparent,
    // so a cell whose corner values lie in [lo, hi] contributes nothing under data interpolation.
    double max_opacity(double lo, double hi) const;
    // Whether opacity is 0 for every scalar in [lo, hi] (the same answer as max_opacity == 0, from
    // precomputed zero-opacity intervals: the renderers ask once per cell).
    bool transparent_over(double lo, double hi) const;
    // Whether some scalar in [lo, hi] has opacity 0 (the range meets a zero-opacity interval). When
    // it does not, no sub-range is transparent_over: a brick of such a range holds no transparent cell.
    bool meets_zero_opacity(double lo, double hi) const;

  private:
    void prepare();

    std::vector<ControlPoint> points_;
    double unit_ = 1.0;
    // float copies for the renderers' inner loops
    std::vector<float> scalars_f_;
    std::vector<glm::vec4> values_f_;
    std::vector<glm::vec4> slopes_f_;  // (value[n+1] - value[n]) / (scalar[n+1] - scalar[n]), in double then rounded
    // maximal closed scalar intervals with opacity 0 (infinite ends beyond the end points)
    struct ZeroInterval {
        double lo, hi;
        bool hi_open;
    };
    std::vector<ZeroInterval> zero_intervals_;
};

}  // namespace dvr
