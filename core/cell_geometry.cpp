#include "core/cell_geometry.h"

#include <algorithm>
#include <cmath>

namespace dvr {

std::array<int, 4> face_corners(int face) {
    int a = face_axis(face), side = face_side(face);
    int b = (a + 1) % 3, c = (a + 2) % 3;
    std::array<int, 4> out{};
    const int pattern[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    for (int n = 0; n < 4; ++n)
        out[n] = (side << a) | (pattern[n][0] << b) | (pattern[n][1] << c);
    return out;
}

std::array<FaceClass, kCellFaces> classify_faces(const View &view, const CellBox &box) {
    std::array<FaceClass, kCellFaces> faces{};
    for (int f = 0; f < kCellFaces; ++f) {
        int a = face_axis(f);
        double outward = face_side(f) ? 1.0 : -1.0;
        double facing;  // > 0: the eye sees the outside of the face
        if (view.projection == Projection::orthographic)
            facing = -outward * view.direction()[a];
        else
            facing = outward * (view.eye[a] - box.planes[f]);
        faces[f] = facing > 0.0 ? FaceClass::front : facing < 0.0 ? FaceClass::back : FaceClass::edge_on;
    }
    return faces;
}

bool owns_ray_on_face_planes(const View &view, const Ray &ray, const CellBox &box) {
    for (int a = 0; a < 3; ++a) {
        if (ray.direction[a] != 0.0) continue;
        const double ra = view.right()[a], ua = view.upward()[a];
        const bool plus_side_owns = ra > 0.0 || (ra == 0.0 && ua < 0.0);
        if (ray.origin[a] == box.planes[2 * a] && !plus_side_owns) return false;      // cell on the + side
        if (ray.origin[a] == box.planes[2 * a + 1] && plus_side_owns) return false;  // cell on the - side
    }
    return true;
}

namespace {

struct LabelledPoint {
    glm::dvec2 p;
    int label;  // corner id, or -1 for a point made by clipping
};

double orient(const glm::dvec2 &a, const glm::dvec2 &b, const glm::dvec2 &c) {
    return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
}

// A polygon of at most kMaxPoints points, without the heap. Clipping a convex polygon against a
// line adds at most one point, 4 + 4 for a quad against a quad; with rounding the signs along a
// nearly collinear outline may alternate, and one clip turns n points into at most 3n/2 (n/2
// inside, n sign changes): 4, 6, 9, 13, 19 after four edges, under 24.
template <typename Point>
struct SmallPolygon {
    static constexpr int kMaxPoints = 24;
    Point points[kMaxPoints];
    int size = 0;
    void push_back(const Point &p) {
        DVR_CHECK_LT(size, kMaxPoints);
        points[size++] = p;
    }
    const Point &operator[](int n) const { return points[n]; }
};
const glm::dvec2 &position(const glm::dvec2 &p) { return p; }

template <typename Point>
double signed_area(const SmallPolygon<Point> &poly) {
    double area = 0.0;
    for (int n = 0; n < poly.size; ++n) {
        const glm::dvec2 &a = position(poly[n]), &b = position(poly[(n + 1) % poly.size]);
        area += a.x * b.y - a.y * b.x;
    }
    return 0.5 * area;
}

// Sutherland-Hodgman: clips a convex polygon (in place) against the convex polygon `clip`. Points
// exactly on a clip edge (shared corners give exact zeros) count as inside.
void clip_convex(SmallPolygon<LabelledPoint> &subject, const SmallPolygon<glm::dvec2> &clip) {
    double orientation = signed_area(clip) >= 0.0 ? 1.0 : -1.0;
    SmallPolygon<LabelledPoint> scratch;
    SmallPolygon<LabelledPoint> *in = &subject, *out = &scratch;
    for (int e = 0; e < clip.size && in->size > 0; ++e) {
        const glm::dvec2 &q0 = clip[e], &q1 = clip[e + 1 == clip.size ? 0 : e + 1];
        out->size = 0;
        for (int n = 0; n < in->size; ++n) {
            const LabelledPoint &s = (*in)[n];
            const LabelledPoint &t = (*in)[n + 1 == in->size ? 0 : n + 1];
            double ds = orientation * orient(q0, q1, s.p), dt = orientation * orient(q0, q1, t.p);
            bool s_in = ds >= 0.0, t_in = dt >= 0.0;
            if (s_in) out->push_back(s);
            if (s_in != t_in) {
                double w = ds / (ds - dt);
                out->push_back({s.p + w * (t.p - s.p), -1});
            }
        }
        std::swap(in, out);
    }
    if (in != &subject) {
        std::copy_n(in->points, in->size, subject.points);
        subject.size = in->size;
    }
}

}  // namespace

CellProjection decompose_cell(const std::array<glm::dvec2, kCellCorners> &corners,
                              const std::array<FaceClass, kCellFaces> &faces) {
    CellProjection cp;
    cp.corners = corners;
    cp.faces = faces;

    glm::dvec2 lo = corners[0], hi = corners[0];
    for (const glm::dvec2 &c : corners) {
        lo = glm::min(lo, c);
        hi = glm::max(hi, c);
    }
    double scale = std::max(hi.x - lo.x, hi.y - lo.y);
    if (!(scale > 0.0)) return cp;
    // Points closer than `weld` are one vertex: clipping coincident edges (a face and the face
    // opposite it projected onto each other) makes points that differ only by rounding. A clipped
    // point comes from orient() values, differences of products of coordinate differences, each
    // rounded to about eps M (M: the largest screen coordinate, eps = 2^-52); a point that should
    // coincide with a corner lands about eps M / sin(angle between the edges) away. For cells up
    // to 10^3 of their own size from the screen origin (M / scale <= 10^3) and edges meeting at
    // more than 10^-3 rad that is below 2.2e-16 * 10^6 = 2.2e-10 scale, under the 1e-9 scale
    // welded here; two genuinely distinct vertices of one cell closer than 1e-9 of its size bound
    // a sliver that holds no pixel centre apart from exact ties, so welding them loses nothing.
    const double weld = 1e-9 * scale;
    // Polygons below (1e-6 scale)^2 are dropped: the signed area of a polygon that is truly empty
    // (a front face clipped against the back face it is edge-on to) computes as rounding noise of
    // about 8 eps M scale, 2e-12 scale^2 at M / scale = 10^3; anything that small covers no pixel
    // centre of a cell larger than a thousandth of a pixel except by ties on its edges.
    const double min_area = 1e-12 * scale * scale;

    int front[kCellFaces], back[kCellFaces], fronts = 0, backs = 0;
    for (int f = 0; f < kCellFaces; ++f) {
        if (faces[f] == FaceClass::front) front[fronts++] = f;
        if (faces[f] == FaceClass::back) back[backs++] = f;
    }
    cp.front_face_count = fronts;
    // A box shows at most three faces to any eye (at most one per axis); it can have up to six back
    // faces (a perspective eye between a pair of face planes sees both from behind).
    DVR_DCHECK_LE(cp.front_face_count, 3);

    auto weld_point = [&](const LabelledPoint &q, const std::array<int, 4> &preferred) -> int {
        if (q.label >= 0) return q.label;
        for (int c : preferred)
            if (glm::length(corners[c] - q.p) <= weld) return c;
        for (int c = 0; c < kCellCorners; ++c)
            if (glm::length(corners[c] - q.p) <= weld) return c;
        for (size_t n = 0; n < cp.crossings.size(); ++n)
            if (glm::length(cp.crossings[n] - q.p) <= weld) return kCellCorners + static_cast<int>(n);
        cp.crossings.push_back(q.p);
        return kCellCorners + static_cast<int>(cp.crossings.size()) - 1;
    };

    for (int fi = 0; fi < fronts; ++fi) {
        const int f = front[fi];
        std::array<int, 4> fc = face_corners(f);
        for (int bi = 0; bi < backs; ++bi) {
            const int b = back[bi];
            std::array<int, 4> bc = face_corners(b);
            SmallPolygon<LabelledPoint> subject;
            for (int c : fc) subject.push_back({corners[c], c});
            SmallPolygon<glm::dvec2> clip;
            for (int c : bc) clip.push_back(corners[c]);
            clip_convex(subject, clip);
            const SmallPolygon<LabelledPoint> &clipped = subject;
            if (clipped.size < 3) continue;

            // The clipped points' ids, consecutive repeats (welded points) merged.
            SmallPolygon<int> ids;
            for (int n = 0; n < clipped.size; ++n) {
                int id = weld_point(clipped[n], fc);
                if (ids.size == 0 || ids[ids.size - 1] != id) ids.push_back(id);
            }
            while (ids.size > 1 && ids[0] == ids[ids.size - 1]) --ids.size;
            // Drop repeated ids (a polygon pinched at a welded point) and degenerate slivers.
            SmallPolygon<int> unique;
            for (int n = 0; n < ids.size; ++n)
                if (std::find(unique.points, unique.points + unique.size, ids[n]) == unique.points + unique.size)
                    unique.push_back(ids[n]);
            if (unique.size < 3) continue;
            SmallPolygon<glm::dvec2> pts;
            for (int n = 0; n < unique.size; ++n) pts.push_back(cp.vertex(unique[n]));
            if (std::abs(signed_area(pts)) <= min_area) continue;
            ProjectedPolygon poly;
            poly.front_face = f;
            poly.back_face = b;
            poly.vertices.assign(unique.points, unique.points + unique.size);
            // Every ray through the polygon enters through a front face and leaves through a back one.
            DVR_DCHECK(faces[poly.front_face] == FaceClass::front && faces[poly.back_face] == FaceClass::back);
            cp.polygons.push_back(std::move(poly));
        }
    }
    return cp;
}

glm::dvec3 local_point(const Ray &ray, double t, const CellBox &box) {
    glm::dvec3 p = ray.origin + t * ray.direction;
    glm::dvec3 lower = box.lower(), size = box.upper() - lower;
    return glm::clamp((p - lower) / size, glm::dvec3(0.0), glm::dvec3(1.0));
}

namespace {

// local_point(ray, t, box) on a face: the face's own coordinate is exactly its side, the other two
// computed as local_point does (the same operations, so the same bits), without the division
// whose result would be overwritten.
glm::dvec3 local_point_on_face(const Ray &ray, double t, int face, const CellBox &box) {
    const int own = face_axis(face);
    glm::dvec3 local;
    for (int a = 0; a < 3; ++a) {
        if (a == own) {
            local[a] = face_side(face);
            continue;
        }
        const double lower = box.planes[2 * a], size = box.planes[2 * a + 1] - lower;
        const double p = ray.origin[a] + t * ray.direction[a];
        local[a] = glm::clamp((p - lower) / size, 0.0, 1.0);
    }
    return local;
}

}  // namespace

FrontBack front_back(const Ray &ray, int front_face, int back_face, const CellBox &box) {
    FrontBack fb;
    fb.t_front = face_t(ray, front_face, box);
    fb.t_back = face_t(ray, back_face, box);
    fb.local_front = local_point_on_face(ray, fb.t_front, front_face, box);
    fb.local_back = local_point_on_face(ray, fb.t_back, back_face, box);
    DVR_DCHECK_NE(front_face, back_face);
    return fb;
}

}  // namespace dvr
