// Integrators: one small type per sampling pattern, the only place where the volume rendering
// integral is approximated (the rest of software/ only walks cells and composites). Each turns the
// front and back points of one pixel's ray in one cell (a Fragment, from volume scan conversion) into
// composite steps, front to back.
#pragma once

#include "core/cell_geometry.h"
#include "core/classification.h"
#include "core/opacity_correction_table.h"
#include "core/preintegration_table.h"
#include "core/spec.h"
#include "software/compositor.h"

#include <glm/glm.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>

namespace dvr {

// What volume scan conversion knows at one pixel of one projected polygon of one cell, for the
// duration of one call (the ray and the points are the caller's, not copies).
struct Fragment {
    Fragment(const Ray &r, const FrontBack &fb) : ray(r), front_back(fb) {}
    int x = 0, y = 0;
    const Ray &ray;
    double t_entry = 0.0;  // the ray's entry into the volume box
    double t_exit = 0.0;   // and its exit
    const FrontBack &front_back;
    glm::ivec3 cell{0};
    const CellBox *box = nullptr;
    const CellCorners *corners = nullptr;
    // Data interpolation: the transfer-function piece holding over the cell's corner range
    // (TransferFunction::float_piece), or kNoPiece (then each sample searches for its piece).
    int tf_piece = TransferFunction::kNoPiece;
};

// The associated colour of a point sample whose opacity, corrected to the length it stands for,
// is alpha: C = rgb * alpha.
inline glm::dvec4 sample_color(const Sample<float> &s, float alpha) {
    return glm::dvec4(glm::dvec3(s.rgb * alpha), alpha);
}
// The same with the opacity corrected to `length` by the formula: alpha = 1 - (1 - o)^(length / unit).
inline glm::dvec4 sample_color(const Sample<float> &s, float length, float unit) {
    return sample_color(s, segment_alpha(s.opacity, length, unit));
}

// The step of one point sample at t standing for [t_front, t_back], of associated colour `color`
// (sample_color's: alpha is a float, so the double holds it exactly).
inline Step interval_sample_step(double t, double t_front, double t_back, const Sample<float> &s,
                                 const glm::dvec4 &color) {
    Step step;
    step.t = t;
    step.t_front = t_front;
    step.t_back = t_back;
    step.color = color;
    step.sample = glm::vec4(s.rgb, float(step.color.a));
    return step;
}

// The step of one ray segment [t_front, t_back] with associated colour c; its position is the back
// point, its sample the colour c / alpha (0 where alpha is 0) and alpha, made when observed.
inline Step segment_step(double t_front, double t_back, const glm::dvec4 &c) {
    Step step;
    step.t = t_back;
    step.t_front = t_front;
    step.t_back = t_back;
    step.color = c;
    step.sample_from_color = true;
    return step;
}

// Regular sampling (raycast, volume texture slices): samples at t_k = t_0 + k dt_ray with
// t_front <= t_k < t_back, each standing for a segment of `length` after it (left Riemann sum); under
// sampling_origin midpoint, t_0 = t_entry + dt / 2 (or the chord's midpoint, for a chord shorter than
// dt) and each sample stands for [t_k - dt / 2,
// t_k + dt / 2], the last one for [t_k - dt / 2, t_exit] (the midpoint rule: the segments tile the
// ray from its entry to its exit, so its error is second order in dt even where the volume's faces
// are not transparent, where the left sum's is first order).
class RegularSampling {
  public:
    RegularSampling(const Classifier &classifier, const View &view, const AlgorithmSpec &algorithm)
        : classifier_(classifier), view_(view), dt_(algorithm.step), origin_(algorithm.sampling_origin),
          slices_(algorithm.sampling == Sampling::slices), correction_(algorithm.opacity_correction),
          unit_(float(classifier.transfer_function().opacity_unit_length())),
          inverse_dt_(std::isnormal(1.0 / algorithm.step) ? 1.0 / algorithm.step : 0.0) {
        if (algorithm.opacity_correction_table && std::isfinite(float(dt_)) && float(dt_) > 0.0f)
            table_.emplace(float(dt_), unit_);
    }

    static std::string to_string() { return "regular"; }

    template <typename Emit>
    void integrate(const Fragment &f, Emit &&emit) const {
        for_each_sample(f, [&](double t, double t_front, double t_back, const Sample<float> &s, float length) {
            return emit(interval_sample_step(t, t_front, t_back, s, color(s, length)));
        });
    }

    // The associated colour of a sample standing for `length`: its opacity corrected by the formula,
    // or from the table where the spec asks for it (opacity_correction_table, for samples of the
    // step's length). Volume scan conversion composites it directly where no observer looks.
    glm::dvec4 color(const Sample<float> &s, float length) const {
        return sample_color(s, table_ ? table_->alpha(s.opacity, length) : segment_alpha(s.opacity, length, unit_));
    }
    // The table of opacity_correction_table, or null; the opacity unit length of the formula.
    const OpacityCorrectionTable *table() const { return table_ ? &*table_ : nullptr; }
    float unit() const { return unit_; }

    // The samples of integrate(), each as visit(t, t_front, t_back, sample, length): the ray
    // interval it stands for and the length its opacity is corrected to; visit returns false to
    // stop. Volume scan conversion composites them directly where no observer looks at the steps.
    template <typename Visit>
    void for_each_sample(const Fragment &f, Visit &&visit) const {
        const FrontBack &fb = f.front_back;
        if (!(fb.t_back > fb.t_front)) return;
        const bool midpoint = origin_ == SamplingOrigin::midpoint;
        double t0 = origin_ == SamplingOrigin::eye ? 0.0 : f.t_entry;
        double dt = dt_, length = dt_;
        // (Rays only: the spec refuses midpoint for slices.) A chord shorter than dt: one sample at
        // its midpoint, standing for all of it.
        if (midpoint) t0 += 0.5 * std::min(dt, f.t_exit - f.t_entry);
        if (slices_ && view_.projection == Projection::perspective) {
            // Slices are planes perpendicular to d at k*dt from the eye: dt / cos(theta) apart
            // along this ray.
            dt = dt_ / glm::dot(f.ray.direction, view_.direction());
            if (correction_ == OpacityCorrection::per_ray) length = dt;
        }
        // The first sample's index, estimated by the reciprocal of the step where it is normal (a
        // multiply, not a division, per fragment), then made exact: whatever the estimate, the
        // half-open rule below leaves the one index with t_k >= t_front > t_{k-1} (t0 + k dt
        // rounds monotonically in k).
        const double inverse = dt == dt_ ? inverse_dt_ : 0.0;
        double kf = std::ceil(inverse != 0.0 ? (fb.t_front - t0) * inverse : (fb.t_front - t0) / dt);
        // Make the half-open rule exact: t_k >= t_front, t_{k-1} < t_front.
        while (t0 + kf * dt < fb.t_front) kf += 1.0;
        while (t0 + (kf - 1.0) * dt >= fb.t_front) kf -= 1.0;
        const double inv_span = 1.0 / (fb.t_back - fb.t_front);
        const glm::dvec3 dl = fb.local_back - fb.local_front;
        for (;; kf += 1.0) {
            double t = t0 + kf * dt;
            if (!(t < fb.t_back)) break;
            glm::vec3 p(fb.local_front + ((t - fb.t_front) * inv_span) * dl);
            Sample<float> s = f.tf_piece != TransferFunction::kNoPiece
                                  ? classifier_.classify_in_piece(trilinear(f.corners->values, p), f.tf_piece)
                                  : classifier_.at_in_pieces(*f.corners, p);
            if (midpoint) {
                // The last sample (the next would be at or past the exit) stands for the rest of the ray.
                const double front = std::max(t - 0.5 * dt, f.t_entry);
                const bool last = !(t0 + (kf + 1.0) * dt < f.t_exit);  // as the next sample's t
                const double back = last ? f.t_exit : t + 0.5 * dt;
                const float len = last ? float(f.t_exit - front) : float(length);
                if (!visit(t, front, back, s, len)) return;
                continue;
            }
            if (!visit(t, t, t + dt, s, float(length))) return;
        }
    }

  private:
    const Classifier &classifier_;
    const View &view_;
    double dt_;
    SamplingOrigin origin_;
    bool slices_;
    OpacityCorrection correction_;
    float unit_;
    double inverse_dt_;  // 1 / dt_ where that is a normal number, else 0
    std::optional<OpacityCorrectionTable> table_;  // opacity_correction_table: for samples of length dt_
};

// Cell-face sampling (raycast_cellface, and the rule coherent projection applies at its vertices):
// one step per cell, the segment from the front to the back point (docs/rendering-model.md (7)).
class CellFaceSampling {
  public:
    // `table`: the pre-integration table of rule preintegrated_table (data interpolation), else null.
    CellFaceSampling(const Classifier &classifier, const AlgorithmSpec &algorithm,
                     const PreintegrationTable *table = nullptr)
        : classifier_(classifier), rule_(algorithm.cell_face_rule), table_(table),
          float_table_(algorithm.preintegration_arithmetic == PreintegrationArithmetic::float32) {}

    static std::string to_string() { return "cell_face"; }
    // Whether segments come from the table's float path (preintegration_arithmetic float32).
    bool float_table() const { return table_ && float_table_; }

    template <typename Emit>
    void integrate(const Fragment &f, Emit &&emit) const {
        const FrontBack &fb = f.front_back;
        double length = fb.t_back - fb.t_front;
        if (!(length > 0.0)) return;
        emit(segment_step(fb.t_front, fb.t_back, segment_color(*f.corners, fb, length, f.tf_piece)));
    }

    // The associated RGBA of the segment of length > 0 from the front to the back point, as
    // integrate() composites it: the pre-integration table's (table_segment) or the rule's.
    // Volume scan conversion calls it directly where no observer looks at the steps.
    glm::dvec4 segment_color(const CellCorners &corners, const FrontBack &fb, double length, int tf_piece) const {
        if (table_) return table_segment(corners, fb, length, tf_piece);
        return cell_face_segment(rule_, classifier_, segment_ends(corners, fb.local_front, fb.local_back), length);
    }

    // The associated RGBA of a segment of length > 0 under the pre-integration table (float_table()
    // or not). The scalar at the two ends in float, as the regular samples:
    // within the cell's corner range, so the cell's transfer-function piece (tf_piece) holds for both,
    // or where none does, they lie in the pieces of the range (corners.pieces, for the float path).
    glm::dvec4 table_segment(const CellCorners &corners, const FrontBack &fb, double length, int tf_piece) const {
        const float f0 = trilinear(corners.values, glm::vec3(fb.local_front));
        const float f1 = trilinear(corners.values, glm::vec3(fb.local_back));
        if (float_table_) {
            const TransferFunction::FloatPieces pieces =
                tf_piece != TransferFunction::kNoPiece ? TransferFunction::FloatPieces{tf_piece, tf_piece} : corners.pieces;
            return glm::dvec4(table_->segment_float(f0, f1, float(length), pieces));
        }
        return table_->segment(f0, f1, length, tf_piece);
    }

    SegmentEnds segment_ends(const CellCorners &corners, const glm::dvec3 &front, const glm::dvec3 &back) const {
        SegmentEnds ends;
        double v[8];
        for (int n = 0; n < 8; ++n) v[n] = corners.values[n];
        ends.data_front = trilinear(v, front);
        ends.data_back = trilinear(v, back);
        ends.front = classifier_.at(corners, front);
        ends.back = classifier_.at(corners, back);
        return ends;
    }

  private:
    const Classifier &classifier_;
    CellFaceRule rule_;
    const PreintegrationTable *table_;
    bool float_table_;  // preintegration_arithmetic float32: the table's float path
};

// Object-aligned slices (shear-warp, docs/rendering-model.md (15)): samples where the ray crosses the grid planes
// perpendicular to the principal axis, t_front <= t < t_back, each standing for s_a / |d_a|.
class ObjectSliceSampling {
  public:
    ObjectSliceSampling(const Classifier &classifier, int principal_axis, const glm::dvec3 &spacing)
        : classifier_(classifier), axis_(principal_axis), spacing_(spacing[principal_axis]),
          unit_(float(classifier.transfer_function().opacity_unit_length())) {}

    static std::string to_string() { return "object_slices"; }
    // The axis of the largest component of d in voxel units (d / spacing); ties x, then y, then z.
    static int principal_axis(const glm::dvec3 &direction, const glm::dvec3 &spacing);

    template <typename Emit>
    void integrate(const Fragment &f, Emit &&emit) const {
        for_each_sample(f, [&](double t, double t_front, double t_back, const Sample<float> &s, float length) {
            return emit(interval_sample_step(t, t_front, t_back, s, color(s, length)));
        });
    }

    // The associated colour of a sample standing for `length` (the formula's correction).
    glm::dvec4 color(const Sample<float> &s, float length) const { return sample_color(s, length, unit_); }
    float unit() const { return unit_; }

    // The samples of integrate(), as RegularSampling::for_each_sample gives them.
    template <typename Visit>
    void for_each_sample(const Fragment &f, Visit &&visit) const {
        const FrontBack &fb = f.front_back;
        if (!(fb.t_back > fb.t_front)) return;
        double dir = f.ray.direction[axis_];
        if (dir == 0.0) return;
        float length = float(spacing_ / std::abs(dir));
        // The two planes of the principal axis bounding the cell, in the ray's order.
        int first = dir > 0.0 ? 2 * axis_ : 2 * axis_ + 1;
        for (int face : {first, first ^ 1}) {
            double t = face_t(f.ray, face, *f.box);
            if (t < fb.t_front || !(t < fb.t_back) || t < f.t_entry) continue;
            glm::dvec3 local = local_point(f.ray, t, *f.box);
            local[axis_] = face_side(face);
            Sample<float> s = f.tf_piece != TransferFunction::kNoPiece
                                  ? classifier_.classify_in_piece(trilinear(f.corners->values, glm::vec3(local)), f.tf_piece)
                                  : classifier_.at_in_pieces(*f.corners, glm::vec3(local));
            if (!visit(t, t, t + length, s, length)) return;
        }
    }

  private:
    const Classifier &classifier_;
    int axis_;
    double spacing_;
    float unit_;
};

// The reference: the emission-absorption integral along the ray in double precision with the
// scalar trilinear along the segment (data interpolation), by adaptive RK4 with step doubling.
// Each cell's segment gets an absolute error budget of tolerance * L / L_box (L_box: the volume
// box diagonal), so a pixel's error is below `tolerance` per channel.
class ReferenceIntegration {
  public:
    ReferenceIntegration(const Classifier &classifier, double tolerance, double box_diagonal)
        : classifier_(classifier), tolerance_per_length_(tolerance / box_diagonal) {}

    static std::string to_string() { return "reference"; }

    template <typename Emit>
    void integrate(const Fragment &f, Emit &&emit) const {
        const FrontBack &fb = f.front_back;
        double length = fb.t_back - fb.t_front;
        if (!(length > 0.0)) return;
        emit(segment_step(fb.t_front, fb.t_back, integrate_segment(*f.corners, fb.local_front, fb.local_back, length)));
    }

    // Associated RGBA of the segment from local point a to b (world length L).
    glm::dvec4 integrate_segment(const CellCorners &corners, const glm::dvec3 &a, const glm::dvec3 &b,
                                 double length) const;

  private:
    const Classifier &classifier_;
    double tolerance_per_length_;
};

}  // namespace dvr
