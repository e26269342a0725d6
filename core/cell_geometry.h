// Cell decomposition (docs/rendering-model.md (8)), written once for the software base and the GL path: a cell's faces
// are classified front / back / edge-on for the view, and its projection is split into the convex
// polygons proj(F) ∩ proj(B) of one front face F and one back face B, inside each of which every ray
// enters through F and leaves through B. Vertices are labelled (a cell corner, or the crossing of a
// front edge and a back edge inside the outline), so polygons that share an edge share its vertices
// exactly, within a cell and, through the corners, between neighbouring cells.
#pragma once

#include "core/check.h"
#include "core/view.h"
#include "core/volume.h"

#include <glm/glm.hpp>

#include <algorithm>
#include <array>
#include <cstddef>
#include <vector>

namespace dvr {

// Corner c of a cell is at lower + (c&1, (c>>1)&1, (c>>2)&1) * size. Face f = 2*axis + side
// (side 0 at the lower coordinate, 1 at the upper).
constexpr int kCellCorners = 8;
constexpr int kCellFaces = 6;
inline int face_axis(int face) { return face >> 1; }
inline int face_side(int face) { return face & 1; }
// The four corners of a face, in cyclic order.
std::array<int, 4> face_corners(int face);

enum class FaceClass { front, back, edge_on };

// A projected polygon of a cell: convex, vertices in cyclic order (either orientation).
// Vertex ids 0..7 are cell corners; ids 8 + n are CellProjection::crossings[n].
struct ProjectedPolygon {
    int front_face = -1;
    int back_face = -1;
    std::vector<int> vertices;
};

struct CellProjection {
    std::array<glm::dvec2, kCellCorners> corners{};  // screen positions of the corners
    std::array<FaceClass, kCellFaces> faces{};
    std::vector<glm::dvec2> crossings;               // interior vertices
    std::vector<ProjectedPolygon> polygons;
    int front_face_count = 0;                        // 1, 2 or 3 visible faces (0: no area)

    const glm::dvec2 &vertex(int id) const { return id < kCellCorners ? corners[id] : crossings[id - kCellCorners]; }
};


// Decomposes a cell given its corners' screen positions (computed by the caller, so that neighbours
// share them bit for bit) and its face classes.
CellProjection decompose_cell(const std::array<glm::dvec2, kCellCorners> &corners,
                              const std::array<FaceClass, kCellFaces> &faces);

// The six face planes of a cell, computed from grid indices (origin + index * spacing) so that
// neighbouring cells share a face plane bit for bit: planes[f] is the coordinate along face_axis(f).
struct CellBox {
    std::array<double, kCellFaces> planes{};
    glm::dvec3 lower() const { return {planes[0], planes[2], planes[4]}; }
    glm::dvec3 upper() const { return {planes[1], planes[3], planes[5]}; }
};
// (The renderers' per-cell set-up takes the same planes from GridPlanes below.)
inline CellBox cell_box(const Volume &volume, const glm::ivec3 &cell) {
    CellBox b;
    for (int a = 0; a < 3; ++a) {
        b.planes[2 * a] = volume.origin[a] + cell[a] * volume.spacing[a];
        b.planes[2 * a + 1] = volume.origin[a] + (cell[a] + 1) * volume.spacing[a];
    }
    return b;
}
// Every grid line's coordinate per axis, origin + i spacing for i = 0 .. dims (cell_box's
// expressions, evaluated once each): box(cell) gives cell_box's bits from six loads, for a
// renderer that sets up millions of cells.
class GridPlanes {
  public:
    explicit GridPlanes(const Volume &volume) {
        for (int a = 0; a < 3; ++a) {
            lines_[a].resize(std::size_t(std::max(volume.dims[a], 0)) + 1);
            for (int i = 0; i < int(lines_[a].size()); ++i) lines_[a][std::size_t(i)] = volume.origin[a] + i * volume.spacing[a];
        }
    }
    // cell_box(volume, cell) for a cell of the grid (0 <= cell[a] < dims[a]).
    CellBox box(const glm::ivec3 &cell) const {
        CellBox b;
        for (int a = 0; a < 3; ++a) {
            DVR_DCHECK_LT(std::size_t(cell[a]) + 1, lines_[a].size());
            b.planes[2 * a] = lines_[a][std::size_t(cell[a])];
            b.planes[2 * a + 1] = lines_[a][std::size_t(cell[a]) + 1];
        }
        return b;
    }

  private:
    std::array<std::vector<double>, 3> lines_;
};

// Front and back points of the ray through one screen position of a polygon: t on the polygon's
// front and back face planes, and the points in cell-local coordinates ([0,1]^3; the coordinate
// of each face's own axis is exactly 0 or 1).
struct FrontBack {
    double t_front = 0.0, t_back = 0.0;
    glm::dvec3 local_front{0.0}, local_back{0.0};
};
// t where the ray meets the plane of face f.
inline double face_t(const Ray &ray, int face, const CellBox &box) {
    int a = face_axis(face);
    return (box.planes[face] - ray.origin[a]) / ray.direction[a];
}
FrontBack front_back(const Ray &ray, int front_face, int back_face, const CellBox &box);

// Whether a ray that lies exactly in a plane of the cell's faces (direction[a] == 0 and origin[a]
// on lower or upper) belongs to this cell rather than to the neighbour across that plane; true for
// rays in no face plane. The rule is the scan converter's top-left rule carried to 3D, so a cell
// clipped per ray (cut by a perspective eye plane) splits a shared face with its neighbours as
// projected cells split a shared edge: the plane's image is a line, moving along +a moves the image
// by (r_a, -u_a) (y down), and the cell on the +a side owns the line's pixel centres when that
// points right (a left edge of its projection) or straight down (a top edge).
bool owns_ray_on_face_planes(const View &view, const Ray &ray, const CellBox &box);

// Front/back/edge-on classification of the faces of a cell for a view.
std::array<FaceClass, kCellFaces> classify_faces(const View &view, const CellBox &box);
// Cell-local coordinates of the ray point at t.
glm::dvec3 local_point(const Ray &ray, double t, const CellBox &box);

// Slack of the check below: sample points interpolated between a segment's front and back points
// (and rounded to float) may leave [0, 1] by a few ulps of float (1.2e-7 at 1); a point in the wrong
// cell is off by a whole cell.
constexpr double kLocalCoordinateSlack = 1e-5;

// Trilinear interpolation of the 8 corner values at cell-local coordinates (each in [0, 1]: the
// weights are then in [0, 1] and the result lies between the corner values).
template <typename Real, typename Vec>
inline Real trilinear(const Real (&v)[8], const Vec &p) {
    DVR_DCHECK_IN_RANGE(p.x, -kLocalCoordinateSlack, 1 + kLocalCoordinateSlack);
    DVR_DCHECK_IN_RANGE(p.y, -kLocalCoordinateSlack, 1 + kLocalCoordinateSlack);
    DVR_DCHECK_IN_RANGE(p.z, -kLocalCoordinateSlack, 1 + kLocalCoordinateSlack);
    Real x = Real(p.x), y = Real(p.y), z = Real(p.z);
    Real c00 = v[0] + (v[1] - v[0]) * x, c10 = v[2] + (v[3] - v[2]) * x;
    Real c01 = v[4] + (v[5] - v[4]) * x, c11 = v[6] + (v[7] - v[6]) * x;
    Real c0 = c00 + (c10 - c00) * y, c1 = c01 + (c11 - c01) * y;
    return c0 + (c1 - c0) * z;
}

}  // namespace dvr
