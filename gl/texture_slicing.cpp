#include "gl/texture_slicing.h"

#include <shaders/shader_sources.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>

#include "core/error.h"
#include "gl/edge_distance.h"
#include "gl/framebuffer.h"
#include "gl/objects.h"
#include "gl/occupancy.h"
#include "gl/program_cache.h"
#include "gl/screen_mapping.h"
#include "gl/volume_residency.h"
#include "gl/volume_textures.h"

namespace dvr::gl {

namespace {
constexpr int kVolumeUnit = 0, kScalarUnit = 1, kValueUnit = 2;

glm::dvec3 corner(const Box &box, int c) {
    return {c & 1 ? box.upper.x : box.lower.x, c & 2 ? box.upper.y : box.lower.y,
            c & 4 ? box.upper.z : box.lower.z};
}
}  // namespace

PixelBounds PixelBounds::intersect(const PixelBounds &o) const {
    return {std::max(x0, o.x0), std::max(y0, o.y0), std::min(x1, o.x1), std::min(y1, o.y1)};
}

void PixelBounds::add(const PixelBounds &o) {
    if (o.empty()) return;
    if (empty()) {
        *this = o;
        return;
    }
    x0 = std::min(x0, o.x0);
    y0 = std::min(y0, o.y0);
    x1 = std::max(x1, o.x1);
    y1 = std::max(y1, o.y1);
}

OccupiedSliceBounds::OccupiedSliceBounds(const View &view, const Volume &volume, const Occupancy &occupancy,
                                         double step)
    : image_{0, 0, view.width, view.height} {
    const BrickGrid &grid = occupancy.grid;
    const glm::ivec3 n = grid.bricks(), cells = volume.cell_dims();
    const int B = grid.brick_cells();
    const glm::dvec3 &d = view.direction();
    const double pc = view.pixel_center;
    for (int bk = 0; bk < n.z; ++bk)
        for (int bj = 0; bj < n.y; ++bj)
            for (int bi = 0; bi < n.x; ++bi) {
                const glm::ivec3 b(bi, bj, bk);
                if (grid.transparent()[(std::size_t(bk) * n.y + bj) * n.x + bi]) continue;
                // The brick's cells, corner to corner.
                const glm::ivec3 lo = b * B, hi = glm::min((b + 1) * B, cells);
                double depth_min = INFINITY, depth_max = -INFINITY;
                double xmin = INFINITY, xmax = -INFINITY, ymin = INFINITY, ymax = -INFINITY;
                bool behind = false;
                for (int c = 0; c < 8; ++c) {
                    const glm::dvec3 p = volume.grid_point(c & 1 ? hi.x : lo.x, c & 2 ? hi.y : lo.y, c & 4 ? hi.z : lo.z);
                    const double depth = glm::dot(p - view.eye, d);
                    depth_min = std::min(depth_min, depth);
                    depth_max = std::max(depth_max, depth);
                    if (view.projection == Projection::perspective && !(depth > 0.0)) {
                        behind = true;
                        continue;
                    }
                    const ScreenPoint s = view.project(p);
                    xmin = std::min(xmin, s.x);
                    xmax = std::max(xmax, s.x);
                    ymin = std::min(ymin, s.y);
                    ymax = std::max(ymax, s.y);
                }
                // The pixels whose centres lie within the corners' box grown by one pixel (far
                // more than the float rounding of a sample's position), or every pixel for a
                // brick reaching behind a perspective eye (its image is unbounded).
                PixelBounds pixels = image_;
                if (!behind) {
                    auto first = [&](double v) { return std::floor(v - pc) - 1.0; };
                    auto end = [&](double v) { return std::ceil(v - pc) + 2.0; };
                    auto clamp = [](double v, int hi_) { return int(std::clamp(v, 0.0, double(hi_))); };
                    pixels = {clamp(first(xmin), view.width), clamp(first(ymin), view.height),
                              clamp(end(xmax), view.width), clamp(end(ymax), view.height)};
                }
                // The slices k step of the brick's depth range, one more on either side.
                const long long k0 = static_cast<long long>(std::floor(depth_min / step)) - 1;
                const long long k1 = static_cast<long long>(std::ceil(depth_max / step)) + 1;
                constexpr std::size_t R2 = std::size_t(kRegions) * kRegions;
                if (bounds_.empty()) first_k_ = k0;
                if (k0 < first_k_) {
                    bounds_.insert(bounds_.begin(), std::size_t(first_k_ - k0) * R2, PixelBounds{});
                    first_k_ = k0;
                }
                if (std::size_t(k1 - first_k_) >= bounds_.size() / R2)
                    bounds_.resize((std::size_t(k1 - first_k_) + 1) * R2);
                for (int r = 0; r < int(R2); ++r) {
                    const PixelBounds part = pixels.intersect(region(r));
                    if (part.empty()) continue;
                    for (long long k = k0; k <= k1; ++k) bounds_[std::size_t(k - first_k_) * R2 + r].add(part);
                }
            }
}

PixelBounds OccupiedSliceBounds::region(int r) const {
    const int w = (image_.x1 + kRegions - 1) / kRegions, h = (image_.y1 + kRegions - 1) / kRegions;
    const int rx = r % kRegions, ry = r / kRegions;
    return {rx * w, ry * h, std::min(image_.x1, (rx + 1) * w), std::min(image_.y1, (ry + 1) * h)};
}

PixelBounds OccupiedSliceBounds::bounds(long long k, int region) const {
    constexpr long long R2 = static_cast<long long>(kRegions) * kRegions;
    if (k < first_k_ || (k - first_k_) * R2 >= static_cast<long long>(bounds_.size())) return {};
    return bounds_[std::size_t((k - first_k_) * R2 + region)];
}

std::vector<SlicePolygon> slice_polygons(const View &view, const Box &box, double step) {
    const glm::dvec3 &d = view.direction();
    glm::dvec3 corners[8];
    double depth[8];
    double depth_min = INFINITY, depth_max = -INFINITY;
    for (int c = 0; c < 8; ++c) {
        corners[c] = corner(box, c);
        depth[c] = glm::dot(corners[c] - view.eye, d);
        depth_min = std::min(depth_min, depth[c]);
        depth_max = std::max(depth_max, depth[c]);
    }
    std::vector<SlicePolygon> polygons;
    if (!(step > 0.0) || !(depth_max > depth_min)) return polygons;
    long long k_min = view.projection == Projection::perspective ? 1 : 0;
    long long k = std::max(k_min, static_cast<long long>(std::ceil(depth_min / step)));
    while (k > k_min && double(k - 1) * step >= depth_min) --k;
    while (double(k) * step < depth_min) ++k;
    for (; double(k) * step < depth_max; ++k) {
        double z = double(k) * step;
        SlicePolygon polygon{k, z, {}};
        for (int c = 0; c < 8; ++c)
            if (depth[c] == z) polygon.vertices.push_back(corners[c]);
        for (int axis = 0; axis < 3; ++axis)
            for (int c0 = 0; c0 < 8; ++c0) {
                if (c0 & (1 << axis)) continue;
                int c1 = c0 | (1 << axis);
                double z0 = depth[c0], z1 = depth[c1];
                if (!((z0 < z && z < z1) || (z1 < z && z < z0))) continue;
                double s = (z - z0) / (z1 - z0);
                polygon.vertices.push_back(corners[c0] + s * (corners[c1] - corners[c0]));
            }
        if (polygon.vertices.size() < 3) continue;
        // Cyclic order: by angle around the centroid in the image plane's (r, u) frame.
        glm::dvec3 centroid(0.0);
        for (const glm::dvec3 &v : polygon.vertices) centroid += v;
        centroid /= double(polygon.vertices.size());
        auto angle = [&](const glm::dvec3 &v) {
            glm::dvec3 w = v - centroid;
            return std::atan2(glm::dot(w, view.upward()), glm::dot(w, view.right()));
        };
        std::sort(polygon.vertices.begin(), polygon.vertices.end(),
                  [&](const glm::dvec3 &a, const glm::dvec3 &b) { return angle(a) < angle(b); });
        polygons.push_back(std::move(polygon));
    }
    return polygons;
}

Layer texture_slicing_edge_distance(const RenderSpec &spec, const Volume &volume, double cap) {
    EdgeDistanceMap map(spec.view.width, spec.view.height, spec.view.pixel_center, cap);
    std::vector<glm::dvec2> outline;
    for (const SlicePolygon &polygon : slice_polygons(spec.view, volume.box(DataModel::cell), spec.algorithm.step)) {
        outline.clear();
        for (const glm::dvec3 &v : polygon.vertices) {
            ScreenPoint s = spec.view.project(v);
            outline.push_back({s.x, s.y});
        }
        map.add_outline(outline);
    }
    return map.layer();
}

void render_texture_slicing(const RenderSpec &spec, const Volume &volume, Frame &frame) {
    const AlgorithmSpec &algorithm = spec.algorithm;
    // Sampling on slices from the eye, no early termination: core/backend_capabilities.h (render_gl).
    const View &view = spec.view;
    GlLimits limits = query_limits();
    std::vector<Tile> tiles = plan_tiles(view.width, view.height, limits);
    std::vector<Brick> bricks = plan_bricks(volume, view, limits.max_3d_texture_size);
    TextureContent content = texture_content(algorithm);

    // Skipping needs a grid of at least one cell per axis (a flat volume has no bricks).
    const bool skipping =
        spec.backend.empty_space_skipping && glm::all(glm::greaterThan(volume.cell_dims(), glm::ivec3(0)));
    // A volume small enough is kept in the context with its texture and grid (gl/volume_residency.h).
    VolumeResidency *kept = &current_volume_residency();
    if (!kept->keeps(volume)) kept = nullptr;
    if (kept) kept->use(volume);
    std::optional<OccupiedSliceBounds> occupied;
    if (skipping) {
        // The grid only decides on the CPU here: no uniform block to fit.
        const long long no_limit = std::numeric_limits<long long>::max();
        std::optional<Occupancy> made;
        const Occupancy &occupancy =
            kept ? kept->occupancy(spec, no_limit) : made.emplace(classify_occupancy(spec, volume, no_limit));
        occupied.emplace(view, volume, occupancy, algorithm.step);
        frame.backend_info["empty_space_skipping"] = occupancy.to_json();
    }
    GLuint p = current_program_cache().get("texture_slicing", {shaders::slice_vertex},
                                           {shaders::transfer_function, shaders::slice_fragment});
    glUseProgram(p);
    TransferFunctionTextures tf =
        upload_transfer_function(spec.transfer_function, limits, kScalarUnit, kValueUnit);
    glUniform1i(glGetUniformLocation(p, "u_per_ray"),
                algorithm.opacity_correction == OpacityCorrection::per_ray);
    glUniform1f(glGetUniformLocation(p, "u_step"), float(algorithm.step));

    // The slice polygons of each brick, fanned into triangles; world positions and their
    // projections (double) are kept, clip coordinates are made per tile.
    struct SliceRange {
        long long k = 0;
        std::size_t first = 0, count = 0;  // vertices of the slice's triangles
    };
    struct BrickGeometry {
        std::vector<glm::dvec3> world;
        std::vector<ScreenPoint> screen;
        std::vector<SliceRange> slices;
    };
    std::vector<BrickGeometry> geometry(bricks.size());
    std::size_t largest = 0;
    for (std::size_t b = 0; b < bricks.size(); ++b) {
        for (const SlicePolygon &polygon : slice_polygons(view, bricks[b].box, algorithm.step)) {
            const std::size_t first = geometry[b].world.size();
            for (std::size_t i = 1; i + 1 < polygon.vertices.size(); ++i)
                for (std::size_t v : {std::size_t(0), i, i + 1})
                    geometry[b].world.push_back(polygon.vertices[v]);
            geometry[b].slices.push_back({polygon.k, first, geometry[b].world.size() - first});
        }
        for (const glm::dvec3 &w : geometry[b].world) geometry[b].screen.push_back(view.project(w));
        largest = std::max(largest, geometry[b].world.size());
    }

    struct Vertex {
        glm::vec4 clip;
        glm::vec3 world;
    };
    VertexArray vertex_array = make_vertex_array();
    Buffer buffer = make_buffer();
    glBindVertexArray(vertex_array.get());
    glBindBuffer(GL_ARRAY_BUFFER, buffer.get());
    glBufferData(GL_ARRAY_BUFFER, std::max<std::size_t>(largest, 1) * sizeof(Vertex), nullptr,
                 GL_STREAM_DRAW);
    check_gl("the slice polygon buffer");
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 4, GL_FLOAT, GL_FALSE, sizeof(Vertex),
                          reinterpret_cast<void *>(offsetof(Vertex, clip)));
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex),
                          reinterpret_cast<void *>(offsetof(Vertex, world)));

    set_front_to_back_blending();

    GlFramebuffer target(tiles.front().width, tiles.front().height, spec.backend.framebuffer);
    Texture resident;
    if (bricks.size() == 1) {
        if (kept)
            kept->brick_texture(bricks[0], content, spec.transfer_function, kVolumeUnit);
        else
            resident = upload_brick(volume, bricks[0], content, spec.transfer_function, kVolumeUnit);
    }
    GLuint query = 0;
    glGenQueries(1, &query);
    std::int64_t fragments = 0, slices_skipped = 0, draws = 0;

    frame.image = Image(view.width, view.height);
    std::vector<Vertex> vertices;
    for (const Tile &tile : tiles) {
        set_view_uniforms(p, view, tile);
        target.clear();
        target.bind(tile);
        for (std::size_t b = 0; b < bricks.size(); ++b) {
            if (geometry[b].world.empty()) continue;
            Texture streamed;
            if (bricks.size() > 1)
                streamed = upload_brick(volume, bricks[b], content, spec.transfer_function, kVolumeUnit);
            set_classification_uniforms(p, content, texel_mapping(volume, bricks[b]), spec.transfer_function,
                                        kVolumeUnit, tf, kScalarUnit, kValueUnit);
            vertices.resize(geometry[b].world.size());
            for (std::size_t v = 0; v < vertices.size(); ++v)
                vertices[v] = Vertex{clip_of_screen(view, tile, geometry[b].screen[v]),
                                     glm::vec3(geometry[b].world[v])};
            glBufferSubData(GL_ARRAY_BUFFER, 0, vertices.size() * sizeof(Vertex), vertices.data());
            glBeginQuery(GL_SAMPLES_PASSED, query);
            if (!occupied) {
                glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(vertices.size()));
            } else {
                // Each slice scissored to the pixels whose samples may lie in an occupied brick:
                // the same triangles, so every pixel drawn takes the same sample; the pixels cut
                // away would each have added 0.
                glEnable(GL_SCISSOR_TEST);
                const PixelBounds in_tile{tile.x0, tile.y0, tile.x0 + tile.width, tile.y0 + tile.height};
                for (const SliceRange &slice : geometry[b].slices) {
                    bool drawn = false;
                    for (int region = 0; region < OccupiedSliceBounds::kRegions * OccupiedSliceBounds::kRegions;
                         ++region) {
                        const PixelBounds r = occupied->bounds(slice.k, region).intersect(in_tile);
                        if (r.empty()) continue;
                        // Window rows count from the tile's bottom, screen rows from the image's top.
                        glScissor(r.x0 - tile.x0, tile.y0 + tile.height - r.y1, r.x1 - r.x0, r.y1 - r.y0);
                        glDrawArrays(GL_TRIANGLES, static_cast<GLint>(slice.first),
                                     static_cast<GLsizei>(slice.count));
                        ++draws;
                        drawn = true;
                    }
                    slices_skipped += !drawn;
                }
                glDisable(GL_SCISSOR_TEST);
            }
            glEndQuery(GL_SAMPLES_PASSED);
            GLuint64 passed = 0;
            glGetQueryObjectui64v(query, GL_QUERY_RESULT, &passed);
            fragments += static_cast<std::int64_t>(passed);
            check_gl("drawing the slices");
        }
        target.read(tile, frame.image);
    }
    glDeleteQueries(1, &query);
    glDisable(GL_BLEND);
    std::size_t triangles = 0;
    for (const BrickGeometry &g : geometry) triangles += g.world.size() / 3;
    frame.backend_info["tiles"] = tiles.size();
    frame.backend_info["bricks"] = bricks.size();
    frame.backend_info["slice_triangles"] = triangles;
    if (occupied) {
        frame.backend_info["empty_space_skipping"]["slices_skipped"] = slices_skipped;
        frame.backend_info["empty_space_skipping"]["scissored_draws"] = draws;
    }
    frame.stats.fragments = fragments;
    frame.stats.steps = fragments;
}

}  // namespace dvr::gl
