#include "core/cell_shading.h"

#include <algorithm>

namespace dvr {

ShadedPolygon shade_polygon(const CellProjection &projection, const ProjectedPolygon &poly, const View &view,
                            const CellBox &box, const CellCorners &corners, const Classifier &classifier,
                            CellFaceRule rule) {
    double v[8];
    for (int n = 0; n < 8; ++n) v[n] = corners.values[n];
    ShadedPolygon sp;
    sp.front_face = poly.front_face;
    sp.back_face = poly.back_face;
    sp.vertices.reserve(poly.vertices.size());
    const std::array<int, 4> fc = face_corners(poly.front_face), bc = face_corners(poly.back_face);
    for (int id : poly.vertices) {
        ShadedVertex sv;
        sv.id = id;
        sv.screen = projection.vertex(id);
        Ray ray = view.ray_at(sv.screen.x, sv.screen.y);
        FrontBack fb = front_back(ray, poly.front_face, poly.back_face, box);
        bool silhouette = id < kCellCorners && std::find(fc.begin(), fc.end(), id) != fc.end() &&
                          std::find(bc.begin(), bc.end(), id) != bc.end();
        if (silhouette) {
            // The corner itself: front and back coincide.
            fb.t_back = fb.t_front;
            glm::dvec3 corner(id & 1, (id >> 1) & 1, (id >> 2) & 1);
            fb.local_front = fb.local_back = corner;
        }
        sv.t_front = fb.t_front;
        sv.t_back = fb.t_back;
        sv.thickness = std::max(0.0, fb.t_back - fb.t_front);
        sv.data_front = trilinear(v, fb.local_front);
        sv.data_back = trilinear(v, fb.local_back);
        SegmentEnds ends;
        ends.data_front = sv.data_front;
        ends.data_back = sv.data_back;
        ends.front = classifier.at(corners, fb.local_front);
        ends.back = classifier.at(corners, fb.local_back);
        sv.rgba = cell_face_segment(rule, classifier, ends, sv.thickness);
        sp.vertices.push_back(sv);
    }
    return sp;
}

std::vector<ShadedPolygon> shade_cell(const CellProjection &projection, const View &view, const CellBox &box,
                                      const CellCorners &corners, const Classifier &classifier, CellFaceRule rule) {
    std::vector<ShadedPolygon> out;
    out.reserve(projection.polygons.size());
    for (const ProjectedPolygon &poly : projection.polygons)
        out.push_back(shade_polygon(projection, poly, view, box, corners, classifier, rule));
    return out;
}

std::vector<std::array<int, 3>> triangulate(const ShadedPolygon &polygon, Polygonalization policy) {
    std::vector<std::array<int, 3>> tris;
    const int n = static_cast<int>(polygon.vertices.size());
    if (n < 3 || policy == Polygonalization::quad) return tris;
    int apex = 0;
    switch (policy) {
        case Polygonalization::tri_diag_02:
        case Polygonalization::hardware:
            apex = 0;
            break;
        case Polygonalization::tri_diag_13:
            apex = 1 % n;
            break;
        case Polygonalization::coherent: {
            // The thickest vertex. Thicknesses that are equal in exact arithmetic (a polygon of
            // one visible face has constant thickness) differ by the rounding of t_back - t_front,
            // a few ulps of the ray's t (2.2e-16 t each), which depend on the eye's distance and
            // the screen position: a vertex must be thicker by more than 1e-13 of the largest t
            // (450 ulps) to win, so such ties go to the first vertex whatever the rounding.
            double t_scale = 0.0;
            for (const ShadedVertex &v : polygon.vertices)
                t_scale = std::max({t_scale, std::abs(v.t_front), std::abs(v.t_back)});
            const double tie = 1e-13 * t_scale;
            for (int k = 1; k < n; ++k)
                if (polygon.vertices[k].thickness > polygon.vertices[apex].thickness + tie) apex = k;
            break;
        }
        case Polygonalization::quad:
            break;
    }
    for (int k = 1; k + 1 < n; ++k) tris.push_back({apex, (apex + k) % n, (apex + k + 1) % n});
    return tris;
}

void append_vertex_records(const glm::ivec3 &cell, const std::vector<ShadedPolygon> &polygons,
                           std::vector<VertexRecord> &out) {
    for (size_t p = 0; p < polygons.size(); ++p)
        for (size_t v = 0; v < polygons[p].vertices.size(); ++v) {
            const ShadedVertex &sv = polygons[p].vertices[v];
            VertexRecord r;
            r.cell = cell;
            r.polygon = int(p);
            r.vertex = int(v);
            r.screen = sv.screen;
            r.t_front = sv.t_front;
            r.t_back = sv.t_back;
            r.data_front = sv.data_front;
            r.data_back = sv.data_back;
            r.thickness = sv.thickness;
            r.rgba = sv.rgba;
            out.push_back(r);
        }
}

}  // namespace dvr
