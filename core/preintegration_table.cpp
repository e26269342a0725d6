#include "core/preintegration_table.h"

#include "core/gauss_legendre.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>

namespace dvr {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// G(u) = (1 - u)(ln(1 - u) - 1): dG/du = -ln(1 - u).
double capital_g(double u) { return u >= 1.0 ? 0.0 : (1.0 - u) * (std::log1p(-u) - 1.0); }

// The mean of -ln(1 - o) for o uniform over [o0, o1] (both < 1).
double mean_log_transparency(double o0, double o1) {
    const double m = 0.5 * (o0 + o1), r = 0.5 * std::abs(o1 - o0) / (1.0 - m);
    // Around the midpoint: -ln(1 - m) + sum_k r^2k / (2k (2k + 1)), r = half-width / (1 - m), whose
    // terms beyond r^8 are below r^10 / 110 (< 1e-11 for r < 1/8), relative to -ln(1 - m) >= m >=
    // half-width: one log in place of two and no cancellation for a small width. Wider: the closed
    // form (G(o1) - G(o0)) / (o1 - o0), whose difference then loses at most 2e-15 relative.
    if (r < 0.125) {
        const double r2 = r * r;
        return -std::log1p(-m) + r2 * (1.0 / 6.0 + r2 * (1.0 / 20.0 + r2 * (1.0 / 42.0 + r2 * (1.0 / 72.0))));
    }
    return (capital_g(o1) - capital_g(o0)) / (o1 - o0);
}

// (1 - e^-D (1 + D)) / D: the integral over theta in [0, D] of (theta / D) e^-theta; e = e^-D.
double first_moment_weight(double d, double e) {
    if (!(d < kInf)) return 0.0;
    // The series below 1/16 (the first omitted term, D^7 / 5760, is below 1e-11 of the sum there).
    if (d < 0.0625)
        return d * (0.5 - d * (1.0 / 3.0 - d * (1.0 / 8.0 - d * (1.0 / 30.0 - d * (1.0 / 144.0 - d * (1.0 / 840.0))))));
    return (1.0 - e * (1.0 + d)) / d;
}

// (2 - e^-D (2 + 2 D + D^2)) / D^2: the integral over theta in [0, D] of (theta / D)^2 e^-theta.
double second_moment_weight(double d, double e) {
    if (!(d < kInf)) return 0.0;
    // The series below 1/16 (the first omitted term, D^7 / 6480, is below 1e-11 of the sum there).
    if (d < 0.0625)
        return d * (1.0 / 3.0 - d * (0.25 - d * (0.1 - d * (1.0 / 36.0 - d * (1.0 / 168.0 - d * (1.0 / 960.0))))));
    return (2.0 - e * (2.0 + d * (2.0 + d))) / (d * d);
}

// Four floats in one register (GCC's and Clang's vector extension), for the float path.
using Float4 = float __attribute__((vector_size(16)));
inline Float4 load4(const float *p) {
    Float4 v;
    std::memcpy(&v, p, sizeof v);
    return v;
}
// The series' coefficients of (-D)^j, j = 0..7, for alpha / D, w1 / D and w2 / D in lanes 0, 1, 2:
// 1 / (j + 1)!, 1 / (j! (j + 2)) and 1 / (j! (j + 3)).
constexpr Float4 kSeries[8] = {
    {1.0f, 1.0f / 2.0f, 1.0f / 3.0f, 0.0f},          {1.0f / 2.0f, 1.0f / 3.0f, 1.0f / 4.0f, 0.0f},
    {1.0f / 6.0f, 1.0f / 8.0f, 1.0f / 10.0f, 0.0f},  {1.0f / 24.0f, 1.0f / 30.0f, 1.0f / 36.0f, 0.0f},
    {1.0f / 120.0f, 1.0f / 144.0f, 1.0f / 168.0f, 0.0f}, {1.0f / 720.0f, 1.0f / 840.0f, 1.0f / 960.0f, 0.0f},
    {1.0f / 5040.0f, 1.0f / 5760.0f, 1.0f / 6480.0f, 0.0f}, {1.0f / 40320.0f, 1.0f / 45360.0f, 1.0f / 50400.0f, 0.0f}};

}  // namespace

ExtinctionIntegral::ExtinctionIntegral(const TransferFunction &tf, double max_opacity)
    : unit_(tf.opacity_unit_length()) {
    for (const ControlPoint &p : tf.points()) {
        scalars_.push_back(p.scalar);
        opacities_.push_back(std::min(p.opacity, max_opacity));
    }
}

int ExtinctionIntegral::piece_of(double f) const {
    // The last control point with scalar <= f (-1 below the first), as TransferFunction's pieces.
    return int(std::upper_bound(scalars_.begin(), scalars_.end(), f) - scalars_.begin()) - 1;
}

double ExtinctionIntegral::opacity(int p, double f) const {
    const int n = int(scalars_.size());
    if (n == 0) return 0.0;
    if (p < 0) return opacities_.front();
    if (p + 1 >= n) return opacities_.back();
    const double w = (f - scalars_[p]) / (scalars_[p + 1] - scalars_[p]);
    return opacities_[p] + (opacities_[p + 1] - opacities_[p]) * w;
}

double ExtinctionIntegral::piece_integral(int p, double x0, double x1) const {
    if (!(x1 > x0)) return 0.0;
    const double o0 = opacity(p, x0), o1 = opacity(p, x1);
    if (std::max(o0, o1) >= 1.0) return kInf;
    return mean_log_transparency(o0, o1) * (x1 - x0) / unit_;
}

double ExtinctionIntegral::integral(double a, double b) const {
    if (!(b > a)) return 0.0;
    const int n = int(scalars_.size());
    double sum = 0.0, x = a;
    for (int p = piece_of(a);; ++p) {
        const double next = p + 1 < n ? scalars_[p + 1] : kInf;
        const double end = std::min(b, next);
        sum += piece_integral(p, x, end);
        if (end >= b) break;
        x = std::max(x, end);
    }
    return sum;
}

double ExtinctionIntegral::mean_in_piece(int piece, double f0, double f1) const {
    const double o0 = opacity(piece, f0), o1 = opacity(piece, f1);
    if (std::max(o0, o1) >= 1.0) return kInf;
    return mean_log_transparency(o0, o1) / unit_;
}

double ExtinctionIntegral::mean(double f0, double f1, int piece) const {
    const double a = std::min(f0, f1), b = std::max(f0, f1);
    if (piece == TransferFunction::kNoPiece) {
        const int pa = piece_of(a);
        if (pa == piece_of(b)) piece = pa;
    }
    if (piece != TransferFunction::kNoPiece) return mean_in_piece(piece, a, b);
    return integral(a, b) / (b - a);  // b > a: a and b lie in different pieces
}

PreintegrationTable::PreintegrationTable(const TransferFunction &tf, double lo, double hi, int size)
    : extinction_(tf), size_(std::max(size, 2)) {
    if (!(hi > lo)) hi = lo + 1.0;
    // The grid's nodes: the control points inside (lo, hi) and lo and hi, with the intervals between
    // them cut into parts (see below), so that every grid
    // interval lies inside one transfer-function piece, where the table's entries are smooth.
    breaks_ = {lo};
    for (const ControlPoint &p : tf.points())
        if (p.scalar > breaks_.back() && p.scalar < hi) breaks_.push_back(p.scalar);
    breaks_.push_back(hi);
    // A breakpoint is two nodes, the end of one gap and the start of the next, so that a step of the
    // transfer function there (two control points at one scalar) is a jump between them, and
    // each node's own colour is its gap's limit.
    std::vector<double> node_scalars;
    std::vector<glm::dvec3> node_colours;
    for (size_t g = 0; g + 1 < breaks_.size(); ++g) {
        const double w = breaks_[g + 1] - breaks_[g];
        // In proportion to the width, but at least a sixteenth of the size: a narrow piece may
        // hold a steep ramp of colour and opacity.
        const int parts = std::max(std::max(1, size_ / 16), int(std::lround((size_ - 1) * w / (hi - lo))));
        first_node_.push_back(int(node_scalars.size()));
        scale_.push_back(parts / w);
        for (int k = 0; k <= parts; ++k) {
            const double f = k == parts ? breaks_[g + 1] : breaks_[g] + w * k / parts;
            node_scalars.push_back(f);
            // evaluate() takes the later point at a step: the gap's end takes the limit from below.
            node_colours.push_back(glm::dvec3(tf.evaluate(k == parts ? std::nextafter(f, lo) : f)));
        }
    }
    size_ = int(node_scalars.size());
    // Each piece's gap (a piece outside [lo, hi] takes the nearest; a piece of zero width, never
    // asked for, the gap at its scalar).
    const std::vector<double> &scalars = extinction_.scalars();
    const int points = int(scalars.size());
    for (int p = -1; p < points; ++p) {
        const double a = std::max(lo, p >= 0 ? scalars[p] : lo), b = std::min(hi, p + 1 < points ? scalars[p + 1] : hi);
        piece_gap_.push_back(gap_of(a < b ? 0.5 * (a + b) : std::clamp(a, lo, hi)));
    }
    // The float path's per-piece constants.
    inverse_unit_ = float(1.0 / tf.opacity_unit_length());
    for (double x : scalars) scalars_f_.push_back(float(x));
    for (int p = -1; p < points; ++p) {
        FloatPiece fp;
        const std::vector<ControlPoint> &cps = tf.points();
        if (p >= 0 && p + 1 < points && scalars[p + 1] > scalars[p]) {
            fp.scalar = float(scalars[p]);
            fp.opacity = float(cps[p].opacity);
            fp.slope = float((cps[p + 1].opacity - cps[p].opacity) / (scalars[p + 1] - scalars[p]));
        } else if (points > 0) {  // constant below the first point and from the last
            fp.opacity = float(p < 0 ? cps.front().opacity : cps[std::min(p, points - 1)].opacity);
        }
        const int g = piece_gap_[size_t(p + 1)];
        fp.gap_start = float(breaks_[g]);
        fp.gap_scale = float(scale_[g]);
        fp.gap_parts = float((breaks_[g + 1] - breaks_[g]) * scale_[g]);
        fp.first_node = float(first_node_[g]);
        float_pieces_.push_back(fp);
    }
    const int n = size_;
    const double unit = tf.opacity_unit_length();
    auto node = [&](int k) { return node_scalars[k]; };
    auto colour = [&](double f) { return glm::dvec3(tf.evaluate(f)); };
    // For the moments, opacity 1 is capped as the reference does (the optical depth of a segment
    // stays exact: extinction_), so that the moments stay finite.
    constexpr double kMaxOpacity = 1.0 - 1e-15;
    auto tau = [&](double o) { return -std::log1p(-std::min(o, kMaxOpacity)) / unit; };
    const ExtinctionIntegral capped(tf, kMaxOpacity);

    // Per grid interval m = [f_m, f_m+1], by Gauss-Legendre on the parts between the control points
    // (each integrand smooth there), the integrals of tau, c tau, c tau theta and c tau theta^2 with
    // theta(f) = T(f) - T(f_m), T the integral of tau.
    std::vector<double> t_local(n - 1, 0.0);
    std::vector<glm::dvec3> k_local(n - 1, glm::dvec3(0.0)), j1_local(n - 1, glm::dvec3(0.0)),
        j2_local(n - 1, glm::dvec3(0.0));
    for (int m = 0; m + 1 < n; ++m) {
        const double f0 = node(m), f1 = node(m + 1);
        std::vector<double> cuts{f0};
        for (const ControlPoint &p : tf.points())
            if (p.scalar > f0 && p.scalar < f1) cuts.push_back(p.scalar);
        cuts.push_back(f1);
        double t_before = 0.0;  // theta at the part's start
        for (size_t c = 0; c + 1 < cuts.size(); ++c) {
            const double a = cuts[c], b = cuts[c + 1];
            if (!(b > a)) continue;
            const double half = 0.5 * (b - a), mid = 0.5 * (a + b);
            double t_part = 0.0;
            for (size_t q = 0; q < kGaussNodes.size(); ++q)
                for (double sign : {-1.0, 1.0}) {
                    const double f = mid + sign * half * kGaussNodes[q], w = kGaussWeights[q] * half;
                    const glm::dvec4 v = tf.evaluate(f);
                    const double t = tau(v.a);
                    const double theta = t_before + capped.integral(a, f);
                    const glm::dvec3 ct = w * t * glm::dvec3(v);
                    t_part += w * t;
                    k_local[m] += ct;
                    j1_local[m] += ct * theta;
                    j2_local[m] += ct * (theta * theta);
                }
            t_before += t_part;
        }
        t_local[m] = t_before;
    }

    // Each pair of nodes: the moments m_k = int_0^1 c(u) u^k du of the colour over the fraction u
    // of the optical depth, m_k = int c tau (T - T_front)^k / (int tau)^(k + 1), from sums of
    // non-negative terms (no cancellation); the reversed segment has c(1 - u): m0' = m0,
    // m1' = m0 - m1, m2' = m0 - 2 m1 + m2. The entry is the quadratic with those moments, in shifted
    // Legendre polynomials: coefficients (2k + 1) int c P_k.
    entries_.assign(size_t(n) * n, Entry{});
    auto quadratic = [](const glm::dvec3 &m0, const glm::dvec3 &m1, const glm::dvec3 &m2) {
        const glm::dvec3 c0 = m0, c1 = 3.0 * (2.0 * m1 - m0), c2 = 5.0 * (6.0 * m2 - 6.0 * m1 + m0);
        // c0 + c1 (2u - 1) + c2 (6u^2 - 6u + 1)
        return Entry{glm::vec3(c0 - c1 + c2), glm::vec3(2.0 * c1 - 6.0 * c2), glm::vec3(6.0 * c2)};
    };
    for (int i = 0; i < n; ++i) {
        entries_[size_t(i) * n + i] = Entry{glm::vec3(node_colours[i]), glm::vec3(0.0f), glm::vec3(0.0f)};
        double s_t = 0.0;
        glm::dvec3 s_k(0.0), s_1(0.0), s_2(0.0);
        for (int m = i; m + 1 < n; ++m) {
            // theta from node i = s_t + theta from node m
            s_2 += j2_local[m] + 2.0 * s_t * j1_local[m] + (s_t * s_t) * k_local[m];
            s_1 += j1_local[m] + s_t * k_local[m];
            s_k += k_local[m];
            s_t += t_local[m];
            const int j = m + 1;
            glm::dvec3 m0, m1, m2;
            if (s_t > 0.0 && s_t < kInf) {
                m0 = s_k / s_t;
                m1 = s_1 / (s_t * s_t);
                m2 = s_2 / (s_t * s_t * s_t);
            } else {  // transparent throughout: any colour (alpha is 0); the midpoint's, constant
                m0 = colour(0.5 * (node(i) + node(j)));
                m1 = 0.5 * m0;
                m2 = m0 / 3.0;
            }
            entries_[size_t(i) * n + j] = quadratic(m0, m1, m2);
            entries_[size_t(j) * n + i] = quadratic(m0, m0 - m1, m0 - 2.0 * m1 + m2);
        }
    }
    // The float path's copy: each entry's a, b and c padded to four floats, for 4-wide arithmetic.
    float_entries_.assign(entries_.size() * 12, 0.0f);
    for (size_t k = 0; k < entries_.size(); ++k)
        for (int ch = 0; ch < 3; ++ch) {
            float_entries_[12 * k + ch] = entries_[k].a[ch];
            float_entries_[12 * k + 4 + ch] = entries_[k].b[ch];
            float_entries_[12 * k + 8 + ch] = entries_[k].c[ch];
        }
}

int PreintegrationTable::gap_of(double f) const {
    const int gaps = int(scale_.size());
    return std::clamp(int(std::upper_bound(breaks_.begin(), breaks_.end(), f) - breaks_.begin()) - 1, 0, gaps - 1);
}

double PreintegrationTable::coordinate(double f, int g) const {
    const double x = (f - breaks_[g]) * scale_[g];
    const double parts = (breaks_[g + 1] - breaks_[g]) * scale_[g];
    return first_node_[g] + (x > 0.0 ? std::min(x, parts) : 0.0);  // NaN to the gap's start
}

glm::dvec4 PreintegrationTable::piece_segment(double f_front, double f_back, double length, int piece) const {
    const double d = length * extinction_.mean_in_piece(piece, f_front, f_back);
    if (!(d > 0.0)) return glm::dvec4(0.0);
    // One exponential: e^-D = 1 - alpha, used only where D >= 1/16 (alpha > 0.06: its rounding is
    // at most 1.1e-16 absolute, harmless in the weights' closed forms).
    const double alpha = -std::expm1(-d), e = 1.0 - alpha;
    const double w1 = first_moment_weight(d, e), w2 = second_moment_weight(d, e);
    // Bilinear lookup of the quadratic at (f_front, f_back), both in the gap of the piece (at a
    // step, f may be the end of one gap and the start of the next).
    const int g = piece_gap_[size_t(piece + 1)];
    const double x = coordinate(f_front, g), y = coordinate(f_back, g);
    const int i = std::min(int(x), size_ - 2), j = std::min(int(y), size_ - 2);
    const float wx = float(x - i), wy = float(y - j);
    const Entry &e00 = entry(i, j), &e01 = entry(i, j + 1), &e10 = entry(i + 1, j), &e11 = entry(i + 1, j + 1);
    const glm::vec3 a0 = e00.a + wy * (e01.a - e00.a), a1 = e10.a + wy * (e11.a - e10.a);
    const glm::vec3 b0 = e00.b + wy * (e01.b - e00.b), b1 = e10.b + wy * (e11.b - e10.b);
    const glm::vec3 q0 = e00.c + wy * (e01.c - e00.c), q1 = e10.c + wy * (e11.c - e10.c);
    const glm::dvec3 a(a0 + wx * (a1 - a0)), b(b0 + wx * (b1 - b0)), q(q0 + wx * (q1 - q0));
    const glm::dvec3 c = glm::clamp(a * alpha + b * w1 + q * w2, 0.0, alpha);
    return glm::dvec4(c, alpha);
}

namespace {

// -ln(1 - m) in float for m below 1/4 (every mean opacity of a transfer function whose opacity stays
// below a quarter, as those of the bundled volumes): 2 atanh(s), s = m / (2 - m), by its series to
// s^9 (s < 1/7: the omitted terms are below 3.2e-10 of the sum), inline and exact relative to m
// (2 - m rounds by at most half an ulp of 2, 1/7 of an ulp of s). Above 1/4 the library's log2.
inline float minus_log_transparency(float m) {
    if (m < 0.25f) {
        const float s = m / (2.0f - m), s2 = s * s;
        return s * (2.0f + s2 * (2.0f / 3.0f + s2 * (2.0f / 5.0f + s2 * (2.0f / 7.0f + s2 * (2.0f / 9.0f)))));
    }
    // log2(1 - m) ln 2: the rounding of 1 - m (3e-8 absolute) moves it by at most 6e-8 / (1 - m),
    // so D by L / unit times that.
    return -0.69314718f * std::log2(1.0f - m);
}

inline Float4 splat4(float x) { return Float4{x, x, x, x}; }

}  // namespace

[[gnu::always_inline]] inline PreintegrationTable::Colour4 PreintegrationTable::piece_segment_float(float f_front, float f_back, float length, int piece) const {
    const FloatPiece &fp = float_pieces_[size_t(piece + 1)];
    const float o0 = fp.opacity + fp.slope * (f_front - fp.scalar), o1 = fp.opacity + fp.slope * (f_back - fp.scalar);
    // The mean of -ln(1 - o) over [o0, o1], as mean_log_transparency: -ln(1 - m) plus the series in
    // r = half-width / (1 - m), here to r^6 (for r < 1/8 the omitted terms are below 3e-8 of the
    // mean, which is at least the half-width).
    const float m = 0.5f * (o0 + o1), transparency = 1.0f - m;
    const float r = 0.5f * std::abs(o1 - o0) / transparency;
    if (!(r < 0.125f) || !(std::max(o0, o1) < 1.0f)) {
        const glm::vec4 c(piece_segment(f_front, f_back, length, piece));
        return Colour4{c.r, c.g, c.b, c.a};
    }
    const float r2 = r * r;
    const float mean = minus_log_transparency(m) + r2 * (1.0f / 6.0f + r2 * (1.0f / 20.0f + r2 * (1.0f / 42.0f)));
    const float d = length * mean * inverse_unit_;
    if (!(d > 0.0f)) return Colour4{0.0f, 0.0f, 0.0f, 0.0f};
    // W = (alpha, w1, w2): alpha = 1 - e^-D and the weights w_k = D sum_j (-D)^j / (j! (j + k + 1)),
    // k = 1, 2, by these series below D = 1/2, the three in the lanes of one 4-wide polynomial in
    // Estrin's scheme (pairs of terms, then powers of D^2: a third of Horner's chain of dependent
    // operations; the first omitted term, j = 8, is below 1e-8 of each sum there), else from e^-D, where the
    // closed forms' cancellation costs at most 1e-6 of w2.
    Float4 w;
    if (d < 0.5f) {
        const Float4 dv = splat4(d), d2 = dv * dv, d4 = d2 * d2;
        const Float4 p01 = kSeries[0] - kSeries[1] * dv, p23 = kSeries[2] - kSeries[3] * dv;
        const Float4 p45 = kSeries[4] - kSeries[5] * dv, p67 = kSeries[6] - kSeries[7] * dv;
        w = dv * ((p01 + d2 * p23) + d4 * (p45 + d2 * p67));
    } else if (d < std::numeric_limits<float>::infinity()) {
        const float e = std::exp2(-1.44269504f * d);
        w = Float4{1.0f - e, (1.0f - e * (1.0f + d)) / d, (2.0f - e * (2.0f + d * (2.0f + d))) / (d * d), 0.0f};
    } else {
        w = Float4{1.0f, 0.0f, 0.0f, 0.0f};
    }
    // The bilinear lookup, as piece_segment's, in float (a grid coordinate below 2^10 keeps its
    // fraction to 6e-5, whose weight moves the colour by that fraction of a grid interval's change),
    // 4-wide over (r, g, b, -).
    auto coordinate = [&](float f) {
        const float u = (f - fp.gap_start) * fp.gap_scale;
        return fp.first_node + (u > 0.0f ? std::min(u, fp.gap_parts) : 0.0f);  // NaN to the gap's start
    };
    const float x = coordinate(f_front), y = coordinate(f_back);
    const int i = std::min(int(x), size_ - 2), j = std::min(int(y), size_ - 2);
    const float wx = x - float(i), wy = y - float(j);
    const Float4 wa = splat4(w[0]), wb = splat4(w[1]), wc = splat4(w[2]);
    const float *row0 = &float_entries_[(size_t(i) * size_t(size_) + size_t(j)) * 12];
    const float *row1 = row0 + size_t(size_) * 12;
    auto colour = [&](const float *e) { return load4(e) * wa + load4(e + 4) * wb + load4(e + 8) * wc; };
    const Float4 c00 = colour(row0), c01 = colour(row0 + 12), c10 = colour(row1), c11 = colour(row1 + 12);
    const Float4 c0 = c00 + wy * (c01 - c00), c1 = c10 + wy * (c11 - c10), c = c0 + wx * (c1 - c0);
    // Each channel clamped to [0, alpha] (std::clamp's order of tests); lane 3 (0 in the entries)
    // takes alpha.
    const float alpha = w[0];
    const Float4 lo = c < 0.0f ? splat4(0.0f) : c;
    const Float4 out = splat4(alpha) < c ? splat4(alpha) : lo;
    return Colour4{out[0], out[1], out[2], alpha};
}

int PreintegrationTable::piece_of_float(float f) const {
    // A count without branches over the few points of a typical transfer function.
    if (scalars_f_.size() <= 16) {
        int count = 0;
        for (float x : scalars_f_) count += x <= f ? 1 : 0;
        return count - 1;
    }
    return int(std::upper_bound(scalars_f_.begin(), scalars_f_.end(), f) - scalars_f_.begin()) - 1;
}

glm::vec4 PreintegrationTable::segment_float(float f_front, float f_back, float length, int piece) const {
    if (piece != TransferFunction::kNoPiece) return segment_float(f_front, f_back, length, {piece, piece});
    return segment_float(f_front, f_back, length, TransferFunction::FloatPieces{});
}

glm::vec4 PreintegrationTable::segment_float(float f_front, float f_back, float length,
                                             TransferFunction::FloatPieces pieces) const {
    if (!(length > 0.0f)) return glm::vec4(0.0f);
    auto result = [](const Colour4 &c) { return glm::vec4(c.r, c.g, c.b, c.a); };
    if (pieces.first == pieces.last && pieces.first != TransferFunction::kNoPiece)
        return result(piece_segment_float(f_front, f_back, length, pieces.first));
    // Each end's piece: the count of control points at or below it, less one, as piece_of_float;
    // every point up to `first` lies at or below both ends and every one past `last` above them,
    // so only those between are counted.
    int first, last;
    if (pieces.first == TransferFunction::kNoPiece) {
        first = piece_of_float(f_front);
        last = piece_of_float(f_back);
    } else {
        first = last = pieces.first;
        for (int k = pieces.first + 1; k <= pieces.last; ++k) {
            const float x = scalars_f_[size_t(k)];
            first += x <= f_front ? 1 : 0;
            last += x <= f_back ? 1 : 0;
        }
    }
    if (first == last) return result(piece_segment_float(f_front, f_back, length, first));
    // As segment(): one part per piece, composited front to back, each part's length in
    // proportion to its scalar range.
    const float per_scalar = length / std::abs(f_back - f_front);
    Float4 sum = splat4(0.0f);
    // Inlined: a call per part cost its spills and reloads (0.3 % of the MRI head's instructions).
    auto add = [&](float a, float b, int p) __attribute__((always_inline)) {
        const Colour4 part = piece_segment_float(a, b, std::abs(b - a) * per_scalar, p);
        sum += (1.0f - sum[3]) * Float4{part.r, part.g, part.b, part.a};
    };
    float x = f_front;
    if (f_back > f_front) {
        for (int p = first; p < last; ++p) {
            const float end = scalars_f_[size_t(p + 1)];
            if (end > x) add(x, end, p);
            x = std::max(x, end);
        }
        if (f_back > x) add(x, f_back, last);
    } else {
        for (int p = first; p > last; --p) {
            const float end = scalars_f_[size_t(p)];
            if (end < x) add(x, end, p);
            x = std::min(x, end);
        }
        if (f_back < x) add(x, f_back, last);
    }
    return glm::vec4(sum[0], sum[1], sum[2], sum[3]);
}

glm::dvec4 PreintegrationTable::segment(double f_front, double f_back, double length, int piece) const {
    if (!(length > 0.0)) return glm::dvec4(0.0);
    if (piece == TransferFunction::kNoPiece) {
        const int p = extinction_.piece_of(f_front);
        if (p == extinction_.piece_of(f_back)) piece = p;
    }
    if (piece != TransferFunction::kNoPiece) return piece_segment(f_front, f_back, length, piece);
    // The segment crosses control points: one part per piece (where c(u) is smooth), composited
    // front to back, each part's length in proportion to its scalar range (f linear along it).
    const std::vector<double> &scalars = extinction_.scalars();
    const int n = int(scalars.size());
    const double per_scalar = length / std::abs(f_back - f_front);
    glm::dvec4 sum(0.0);
    auto add = [&](double a, double b, int p) {
        glm::dvec4 part = piece_segment(a, b, std::abs(b - a) * per_scalar, p);
        sum += (1.0 - sum.a) * part;
    };
    double x = f_front;
    if (f_back > f_front) {
        for (int p = extinction_.piece_of(x);; ++p) {
            const double end = std::min(f_back, p + 1 < n ? scalars[p + 1] : kInf);
            if (end > x) add(x, end, p);
            if (end >= f_back) break;
            x = std::max(x, end);
        }
    } else {
        for (int p = extinction_.piece_of(x);; --p) {
            const double end = std::max(f_back, p >= 0 ? scalars[p] : -kInf);
            if (end < x) add(x, end, p);
            if (end <= f_back) break;
            x = std::min(x, end);
        }
    }
    return sum;
}

}  // namespace dvr
