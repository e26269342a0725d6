#include "core/classification.h"

#include "core/cell_geometry.h"
#include "core/gauss_legendre.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <type_traits>
#include <vector>

namespace dvr {

void Classifier::classify_corners(CellCorners &corners) const {
    for (int c = 0; c < 8; ++c) {
        glm::vec4 s = tf_->evaluate(corners.values[c]);
        if (color_interpolation_ == ColorInterpolation::associated)
            corners.classified[c] = glm::vec4(glm::vec3(s) * s.a, s.a);
        else
            corners.classified[c] = s;
    }
}

template <typename Real>
Sample<Real> Classifier::at(const CellCorners &corners, const glm::vec<3, Real> &p) const {
    if (interpolation_ == Interpolation::data) {
        if constexpr (std::is_same_v<Real, float>) return classify(trilinear(corners.values, p));
        Real v[8];
        for (int c = 0; c < 8; ++c) v[c] = Real(corners.values[c]);
        return classify(trilinear(v, p));
    }
    Real ch[4][8];
    for (int c = 0; c < 8; ++c)
        for (int k = 0; k < 4; ++k) ch[k][c] = Real(corners.classified[c][k]);
    Real r = trilinear(ch[0], p), g = trilinear(ch[1], p), b = trilinear(ch[2], p), o = trilinear(ch[3], p);
    Sample<Real> s;
    s.opacity = o;
    if (color_interpolation_ == ColorInterpolation::associated)
        s.rgb = o > Real(0) ? glm::vec<3, Real>(r, g, b) / o : glm::vec<3, Real>(Real(0));
    else
        s.rgb = glm::vec<3, Real>(r, g, b);
    return s;
}

template Sample<float> Classifier::at(const CellCorners &, const glm::vec<3, float> &) const;
template Sample<double> Classifier::at(const CellCorners &, const glm::vec<3, double> &) const;

namespace {

// A piece of a segment along which rgb and the unit-slab opacity are linear in s.
struct Piece {
    double length;
    glm::dvec3 rgb0, rgb1;
    double o0, o1;
};

// G(u) = (1 - u)(ln(1 - u) - 1): d/du G = -ln(1 - u), so the optical depth of a piece with
// opacity linear in s is unit^-1 * (G(o(s)) - G(o0)) / (do/ds).
double capital_g(double u) { return u >= 1.0 ? 0.0 : (1.0 - u) * (std::log1p(-u) - 1.0); }

double piece_optical_depth(const Piece &p, double s, double unit) {
    double k = (p.o1 - p.o0) / p.length;
    double os = p.o0 + k * s;
    if (std::max(p.o0, os) >= 1.0 && s > 0.0) return std::numeric_limits<double>::infinity();
    // Opacity all but constant on the piece: (G(os) - G(o0)) / k cancels catastrophically (G is
    // of order 1, rounded to eps = 2.2e-16, so the difference loses about eps / |os - o0| of its
    // value: 2e-9 relative at |o1 - o0| = 1e-7), while the midpoint rule -ln(1 - o_mid) s is
    // exact for constant opacity and off by s (o1 - o0)^2 / (24 (1 - o)^2) for linear opacity
    // (below 2e-15 s at 1e-7, for o < 1/2): below 1e-7 the midpoint rule is the accurate one.
    if (std::abs(p.o1 - p.o0) < 1e-7) return -std::log1p(-0.5 * (p.o0 + os)) * s / unit;
    return (capital_g(os) - capital_g(p.o0)) / k / unit;
}

glm::dvec4 integrate_pieces(const std::vector<Piece> &pieces, double unit) {
    glm::dvec3 color(0.0);
    double transmittance = 1.0;
    for (const Piece &p : pieces) {
        if (!(p.length > 0.0)) continue;
        double od_total = piece_optical_depth(p, p.length, unit);
        double t_end = transmittance * std::exp(-od_total);
        // integral of T over the piece, Gauss-Legendre
        double half = 0.5 * p.length, integral = 0.0;
        for (size_t n = 0; n < kGaussNodes.size(); ++n)
            for (double sign : {-1.0, 1.0}) {
                double s = half * (1.0 + sign * kGaussNodes[n]);
                integral += kGaussWeights[n] * std::exp(-piece_optical_depth(p, s, unit));
            }
        integral *= half * transmittance;
        glm::dvec3 slope = (p.rgb1 - p.rgb0) / p.length;
        color += p.rgb0 * transmittance - p.rgb1 * t_end + slope * integral;
        transmittance = t_end;
    }
    return glm::dvec4(color, 1.0 - transmittance);
}

}  // namespace

glm::dvec4 preintegrated_segment(const TransferFunction &tf, double f0, double f1, double length) {
    std::vector<Piece> pieces;
    if (!(length > 0.0)) return glm::dvec4(0.0);
    // Split at the transfer function's control points between f0 and f1.
    std::vector<double> cuts{0.0};
    if (f1 != f0) {
        for (const ControlPoint &cp : tf.points()) {
            double w = (cp.scalar - f0) / (f1 - f0);
            if (w > 0.0 && w < 1.0) cuts.push_back(w);
        }
    }
    cuts.push_back(1.0);
    std::sort(cuts.begin(), cuts.end());
    for (size_t n = 0; n + 1 < cuts.size(); ++n) {
        double w0 = cuts[n], w1 = cuts[n + 1];
        if (w1 <= w0) continue;
        // Evaluate just inside the piece so a step at its end belongs to the next piece.
        double fa = f0 + (f1 - f0) * w0, fb = f0 + (f1 - f0) * w1;
        glm::dvec4 a = tf.evaluate(fa), b = tf.evaluate(fb);
        if (f1 != f0) {
            // At a step the two sides differ: take the limits from inside the piece.
            double inside_a = f0 + (f1 - f0) * (w0 + 1e-12 * (w1 - w0));
            double inside_b = f0 + (f1 - f0) * (w1 - 1e-12 * (w1 - w0));
            glm::dvec4 ia = tf.evaluate(inside_a), ib = tf.evaluate(inside_b);
            if (glm::length(ia - a) > 1e-9) a = ia;
            if (glm::length(ib - b) > 1e-9) b = ib;
        }
        pieces.push_back({(w1 - w0) * length, glm::dvec3(a), glm::dvec3(b), a.a, b.a});
    }
    return integrate_pieces(pieces, tf.opacity_unit_length());
}

glm::dvec4 cell_face_segment(CellFaceRule rule, const Classifier &classifier, const SegmentEnds &ends, double length) {
    const double unit = classifier.transfer_function().opacity_unit_length();
    switch (rule) {
        case CellFaceRule::average_data: {
            Sample<double> s = classifier.classify(0.5 * (ends.data_front + ends.data_back));
            double alpha = segment_alpha(s.opacity, length, unit);
            return glm::dvec4(s.rgb * alpha, alpha);
        }
        case CellFaceRule::average_color: {
            double tau_f = extinction(ends.front.opacity, unit), tau_b = extinction(ends.back.opacity, unit);
            double tau = 0.5 * (tau_f + tau_b);
            double alpha = length > 0.0 ? (std::isinf(tau) ? 1.0 : -std::expm1(-tau * length)) : 0.0;
            glm::dvec3 rgb = 0.5 * (ends.front.rgb + ends.back.rgb);
            return glm::dvec4(rgb * alpha, alpha);
        }
        case CellFaceRule::preintegrated: {
            if (classifier.interpolation() == Interpolation::data)
                return preintegrated_segment(classifier.transfer_function(), ends.data_front, ends.data_back, length);
            std::vector<Piece> one{{length, ends.front.rgb, ends.back.rgb, ends.front.opacity, ends.back.opacity}};
            return integrate_pieces(one, unit);
        }
        case CellFaceRule::preintegrated_table:
            // The table is built per render (core/preintegration_table.h); the capability table
            // refuses the rule where no table is made.
            throw std::logic_error("cell_face_rule preintegrated_table needs a PreintegrationTable");
    }
    return glm::dvec4(0.0);
}

}  // namespace dvr
