#include "core/cell_walk.h"

#include "core/cell_shading.h"
#include "core/grid_projection.h"
#include "core/visibility_order.h"

#include <algorithm>

namespace dvr {

std::vector<VertexRecord> coherent_projection_vertex_records(const RenderSpec &spec, const Volume &volume) {
    const AlgorithmSpec &alg = spec.algorithm;
    Classifier classifier(spec.transfer_function, alg.interpolation, alg.color_interpolation);
    std::vector<VertexRecord> records;
    for_each_projected_cell(spec, volume, [&](const glm::ivec3 &c, const CellBox &box, const CellCorners &corners,
                                              const CellProjection &projection) {
        append_vertex_records(c, shade_cell(projection, spec.view, box, corners, classifier, alg.cell_face_rule),
                              records);
    });
    return records;
}

void for_each_projected_cell(const RenderSpec &spec, const Volume &volume, const ProjectedCellVisitor &visit) {
    const AlgorithmSpec &alg = spec.algorithm;
    Classifier classifier(spec.transfer_function, alg.interpolation, alg.color_interpolation);
    const TransferFunction &tf = spec.transfer_function;
    GridProjection grid(spec.view, volume);
    VisibilityOrder order = cell_visibility_order(spec.view, volume);
    CellCorners corners;
    for (int k : order.axis[2])
        for (int j : order.axis[1])
            for (int i : order.axis[0]) {
                glm::ivec3 c(i, j, k);
                for (int n = 0; n < 8; ++n)
                    corners.values[n] = volume.at(i + (n & 1), j + ((n >> 1) & 1), k + ((n >> 2) & 1));
                bool transparent = true;
                if (alg.interpolation == Interpolation::data) {
                    float lo = *std::min_element(corners.values, corners.values + 8);
                    float hi = *std::max_element(corners.values, corners.values + 8);
                    transparent = tf.transparent_over(lo, hi);
                } else {
                    for (int n = 0; n < 8; ++n) transparent = transparent && tf.evaluate(corners.values[n]).a <= 0.0f;
                }
                if (transparent) continue;
                std::array<glm::dvec2, kCellCorners> cs;
                bool near = false;
                for (int n = 0; n < kCellCorners; ++n) {
                    glm::dvec3 s = grid(i + (n & 1), j + ((n >> 1) & 1), k + ((n >> 2) & 1));
                    if (!(s.z > 0.0)) near = true;
                    cs[n] = {s.x, s.y};
                }
                if (near) continue;
                if (alg.interpolation == Interpolation::color) classifier.classify_corners(corners);
                CellBox box = cell_box(volume, c);
                visit(c, box, corners, decompose_cell(cs, classify_faces(spec.view, box)));
            }
}

}  // namespace dvr
