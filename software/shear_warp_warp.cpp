#include "software/shear_warp_warp.h"

#include "core/cancellation.h"
#include "core/classification.h"
#include "core/error.h"
#include "core/progress.h"
#include "software/compositor.h"
#include "software/integrators.h"

#include <tbb/parallel_for.h>

#include <chrono>
#include <cmath>
#include <stdexcept>

namespace dvr {

IntermediateImage render_intermediate_image(const RenderSpec &spec, const Volume &volume) {
    // The capability table refuses other views when the spec is resolved (core/backend_capabilities.h).
    if (spec.view.projection != Projection::orthographic)
        throw std::logic_error("render_intermediate_image: the intermediate image needs an orthographic view");
    const glm::dvec3 d = spec.view.direction();
    IntermediateImage ii;
    const int a = ObjectSliceSampling::principal_axis(d, volume.spacing);
    const int b = (a + 1) % 3, c = (a + 2) % 3;
    ii.axis = a;
    const glm::ivec3 n = volume.dims;
    const glm::dvec3 s = volume.spacing, o = volume.origin;
    ii.first_slice = d[a] > 0.0 ? o[a] : o[a] + (n[a] - 1) * s[a];
    // Shear per slice and over the whole depth, in world units.
    const double per_slice = s[a] / std::abs(d[a]);
    const double depth = (n[a] - 1) * per_slice;
    const double shift_b = depth * d[b], shift_c = depth * d[c];
    // Pixels on the first slice's grid, extended so that every ray through the volume starts on one.
    const int lo_b = int(std::floor(std::min(0.0, -shift_b / s[b]))), hi_b = int(std::ceil(std::max(0.0, -shift_b / s[b]))) + n[b] - 1;
    const int lo_c = int(std::floor(std::min(0.0, -shift_c / s[c]))), hi_c = int(std::ceil(std::max(0.0, -shift_c / s[c]))) + n[c] - 1;
    ii.origin = {o[b] + lo_b * s[b], o[c] + lo_c * s[c]};
    ii.image = Image(hi_b - lo_b + 1, hi_c - lo_c + 1);

    const AlgorithmSpec &alg = spec.algorithm;
    Classifier classifier(spec.transfer_function, alg.interpolation, alg.color_interpolation);
    const float unit = float(spec.transfer_function.opacity_unit_length());
    Compositor compositor;
    compositor.early_termination = alg.early_termination;
    Progress progress("render shear_warp · intermediate image", ii.image.height);
    tbb::parallel_for(0, ii.image.height, [&](int row) {
        if (cancellation_requested()) return;
        progress.advance();
        for (int col = 0; col < ii.image.width; ++col) {
            PixelState<float> px;
            // The intermediate pixel's ray, from the first slice's plane along d; samples with
            // t_entry <= t < t_exit, as in the ideal shear-warp.
            glm::dvec3 start(0.0);
            start[a] = ii.first_slice;
            start[b] = ii.origin.x + col * s[b];
            start[c] = ii.origin.y + row * s[c];
            std::optional<Interval> inside = intersect_box(Ray{start, d}, volume.box(DataModel::cell));
            if (!inside) continue;
            for (int k = 0; k < n[a]; ++k) {
                int slice = d[a] > 0.0 ? k : n[a] - 1 - k;
                double t = k * per_slice;
                if (t < inside->t_entry || !(t < inside->t_exit)) continue;
                double pb = ii.origin.x + col * s[b] + t * d[b], pc = ii.origin.y + row * s[c] + t * d[c];
                double ub = (pb - o[b]) / s[b], uc = (pc - o[c]) / s[c];
                if (ub < 0.0 || uc < 0.0 || ub > n[b] - 1 || uc > n[c] - 1) continue;
                glm::ivec3 cell(0);
                cell[a] = std::min(slice, n[a] - 2);
                cell[b] = std::min(int(ub), n[b] - 2);
                cell[c] = std::min(int(uc), n[c] - 2);
                CellCorners corners;
                for (int m = 0; m < 8; ++m)
                    corners.values[m] = volume.at(cell.x + (m & 1), cell.y + ((m >> 1) & 1), cell.z + ((m >> 2) & 1));
                if (alg.interpolation == Interpolation::color) classifier.classify_corners(corners);
                glm::vec3 local(0.0f);
                local[a] = float(slice - cell[a]);
                local[b] = float(ub - cell[b]);
                local[c] = float(uc - cell[c]);
                Sample<float> smp = classifier.at(corners, local);
                float alpha = segment_alpha(smp.opacity, float(per_slice), unit);
                Step step;
                step.t = t;
                step.color = glm::dvec4(glm::dvec3(smp.rgb * alpha), alpha);
                if (!compositor.composite(px, col, row, cell, step)) break;
            }
            ii.image.at(col, row) = px.accumulated;
        }
    });
    throw_if_cancelled();
    return ii;
}

Frame render_shear_warp_intermediate(const RenderSpec &spec, const Volume &volume) {
    auto start = std::chrono::steady_clock::now();
    IntermediateImage ii = render_intermediate_image(spec, volume);
    const int a = ii.axis, b = (a + 1) % 3, c = (a + 2) % 3;
    const View &view = spec.view;
    const glm::dvec3 d = view.direction();
    Frame frame;
    frame.image = Image(view.width, view.height);
    const glm::dvec3 s = volume.spacing;
    // The warp: each screen pixel's ray meets the first slice's plane at (b, c); bilinear there.
    tbb::parallel_for(0, view.height, [&](int y) {
        for (int x = 0; x < view.width; ++x) {
            Ray ray = view.pixel_ray(x, y);
            double t = (ii.first_slice - ray.origin[a]) / d[a];
            double u = (ray.origin[b] + t * d[b] - ii.origin.x) / s[b];
            double v = (ray.origin[c] + t * d[c] - ii.origin.y) / s[c];
            int u0 = int(std::floor(u)), v0 = int(std::floor(v));
            double fu = u - u0, fv = v - v0;
            glm::dvec4 sum(0.0);
            for (int m = 0; m < 4; ++m) {
                int uu = u0 + (m & 1), vv = v0 + (m >> 1);
                if (uu < 0 || vv < 0 || uu >= ii.image.width || vv >= ii.image.height) continue;
                double w = ((m & 1) ? fu : 1.0 - fu) * ((m >> 1) ? fv : 1.0 - fv);
                sum += w * glm::dvec4(ii.image.at(uu, vv));
            }
            frame.image.at(x, y) = glm::vec4(sum);
        }
    });
    frame.stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    frame.backend_info = {{"intermediate_image", {{"width", ii.image.width}, {"height", ii.image.height},
                                                  {"principal_axis", a}}}};
    return frame;
}

}  // namespace dvr
