// Polygon scan conversion's per-vertex data (docs/rendering-model.md (9)), written once for the software coherent
// projection and the GL path: at every vertex of every projected polygon of a cell, the front and
// back depths and data values, the thickness and the vertex colour by the cell-face rule over that
// thickness. Silhouette vertices (corners on both the front and the back face) have thickness 0,
// hence alpha 0. Also the polygonalization policies that split the polygons into triangles.
#pragma once

#include "core/cell_geometry.h"
#include "core/classification.h"
#include "core/frame.h"
#include "core/spec.h"

#include <array>
#include <vector>

namespace dvr {

struct ShadedVertex {
    int id = 0;  // the CellProjection vertex id (corner 0..7, crossing 8+)
    glm::dvec2 screen{0.0};
    double t_front = 0.0, t_back = 0.0;
    double data_front = 0.0, data_back = 0.0;
    double thickness = 0.0;
    glm::dvec4 rgba{0.0};  // associated
};

struct ShadedPolygon {
    int front_face = -1, back_face = -1;
    std::vector<ShadedVertex> vertices;
};

// Shades one polygon of a cell's projection (each polygon's shading depends on that polygon alone).
ShadedPolygon shade_polygon(const CellProjection &projection, const ProjectedPolygon &polygon, const View &view,
                            const CellBox &box, const CellCorners &corners, const Classifier &classifier,
                            CellFaceRule rule);
// Shades every polygon of a cell's projection.
std::vector<ShadedPolygon> shade_cell(const CellProjection &projection, const View &view, const CellBox &box,
                                      const CellCorners &corners, const Classifier &classifier, CellFaceRule rule);

// Triangles (vertex indices into the polygon) by polygonalization policy; empty for `quad`, which
// is scan converted as a whole:
//   tri_diag_02  fan from vertex 0 (a quad splits along its 0-2 diagonal)
//   tri_diag_13  fan from vertex 1 (a quad splits along its 1-3 diagonal)
//   coherent     fan from the thickest vertex (Wilhelms & Van Gelder: triangles share the vertex
//                where front and back are farthest apart), ties to the lowest index
//   hardware     what OpenGL draws for a GL_TRIANGLE_FAN of the vertices in order: (0, n, n+1)
std::vector<std::array<int, 3>> triangulate(const ShadedPolygon &polygon, Polygonalization policy);

// The vertex records of one cell's shaded polygons (for verification against the GL path).
void append_vertex_records(const glm::ivec3 &cell, const std::vector<ShadedPolygon> &polygons,
                           std::vector<VertexRecord> &out);

}  // namespace dvr
