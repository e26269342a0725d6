#include "core/cell_walk.h"

#include "core/cell_shading.h"

#include <algorithm>

namespace dvr {

namespace {

// Cells per run, about: enough that a run's work dwarfs the cost of handing it to a thread, few
// enough that a run's triangles stay a few MB and the runs spread over the threads.
constexpr std::size_t kCellsPerRun = 16384;

}  // namespace

CellWalk::CellWalk(const RenderSpec &spec, const Volume &volume)
    : spec_(spec), volume_(volume),
      classifier_(spec.transfer_function, spec.algorithm.interpolation, spec.algorithm.color_interpolation),
      grid_(spec.view, volume), planes_(volume), order_(cell_visibility_order(spec.view, volume)), bricks_(volume) {
    const std::size_t ni = order_.axis[0].size(), rows = order_.axis[1].size() * order_.axis[2].size();
    if (ni == 0 || rows == 0) return;
    rows_per_run_ = std::max<std::size_t>(1, kCellsPerRun / ni);
    runs_ = (rows + rows_per_run_ - 1) / rows_per_run_;
}

void CellWalk::decide_bricks(int bk) {
    bricks_.compute_slab(bk, spec_.transfer_function, spec_.algorithm.interpolation);
}

CellWalk::RunCounts CellWalk::walk_run(std::size_t r, const ProjectedCellVisitor &visit,
                                       const PixelCentreCulling *culling) const {
    const AlgorithmSpec &alg = spec_.algorithm;
    const TransferFunction &tf = spec_.transfer_function;
    const std::size_t nj = order_.axis[1].size();
    const std::size_t rows = nj * order_.axis[2].size();
    RunCounts counts;
    CellCorners corners;
    for (std::size_t row = r * rows_per_run_, end = std::min(rows, (r + 1) * rows_per_run_); row < end; ++row) {
        const int k = order_.axis[2][row / nj], j = order_.axis[1][row % nj];
        for (int i : order_.axis[0]) {
            if (bricks_.transparent_cell(i, j, k)) continue;
            glm::ivec3 c(i, j, k);
            for (int n = 0; n < 8; ++n)
                corners.values[n] = volume_.at(i + (n & 1), j + ((n >> 1) & 1), k + ((n >> 2) & 1));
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
                glm::dvec3 s = grid_(i + (n & 1), j + ((n >> 1) & 1), k + ((n >> 2) & 1));
                if (!(s.z > 0.0)) near = true;
                cs[n] = {s.x, s.y};
            }
            if (near) continue;
            ++counts.cells;
            if (culling) {
                double xmin = cs[0].x, xmax = cs[0].x, ymin = cs[0].y, ymax = cs[0].y;
                for (const glm::dvec2 &p : cs) {
                    xmin = std::min(xmin, p.x);
                    xmax = std::max(xmax, p.x);
                    ymin = std::min(ymin, p.y);
                    ymax = std::max(ymax, p.y);
                }
                if (!culling->box_may_cover(xmin, xmax, ymin, ymax)) {
                    ++counts.culled;
                    continue;
                }
            }
            CellBox box = planes_.box(c);
            const std::array<FaceClass, kCellFaces> faces = classify_faces(spec_.view, box);
            if (culling) {
                // The front faces' projections make up the cell's: each ray through the cell enters
                // through one, and every projected polygon lies inside one.
                bool covers = false;
                for (int f = 0; f < kCellFaces && !covers; ++f) {
                    if (faces[f] != FaceClass::front) continue;
                    const std::array<int, 4> fc = face_corners(f);
                    const glm::dvec2 quad[4] = {cs[fc[0]], cs[fc[1]], cs[fc[2]], cs[fc[3]]};
                    covers = culling->polygon_may_cover(quad, 4);
                }
                if (!covers) {
                    ++counts.culled;
                    continue;
                }
            }
            if (alg.interpolation == Interpolation::color) classifier_.classify_corners(corners);
            visit(c, box, corners, decompose_cell(cs, faces));
        }
    }
    return counts;
}

void for_each_projected_cell(const RenderSpec &spec, const Volume &volume, const ProjectedCellVisitor &visit) {
    CellWalk walk(spec, volume);
    for (int bk = 0; bk < walk.brick_slabs(); ++bk) walk.decide_bricks(bk);
    for (std::size_t r = 0; r < walk.runs(); ++r) walk.walk_run(r, visit);
}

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

}  // namespace dvr
