#include "gl/texture_slicing.h"

#include <shaders/shader_sources.h>

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "gl/edge_distance.h"
#include "gl/framebuffer.h"
#include "gl/objects.h"
#include "gl/program_cache.h"
#include "gl/screen_mapping.h"
#include "gl/volume_textures.h"

namespace dvr::gl {

namespace {
constexpr int kVolumeUnit = 0, kScalarUnit = 1, kValueUnit = 2;

glm::dvec3 corner(const Box &box, int c) {
    return {c & 1 ? box.upper.x : box.lower.x, c & 2 ? box.upper.y : box.lower.y,
            c & 4 ? box.upper.z : box.lower.z};
}
}  // namespace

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
    struct BrickGeometry {
        std::vector<glm::dvec3> world;
        std::vector<ScreenPoint> screen;
    };
    std::vector<BrickGeometry> geometry(bricks.size());
    std::size_t largest = 0;
    for (std::size_t b = 0; b < bricks.size(); ++b) {
        for (const SlicePolygon &polygon : slice_polygons(view, bricks[b].box, algorithm.step))
            for (std::size_t i = 1; i + 1 < polygon.vertices.size(); ++i)
                for (std::size_t v : {std::size_t(0), i, i + 1})
                    geometry[b].world.push_back(polygon.vertices[v]);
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
    if (bricks.size() == 1)
        resident = upload_brick(volume, bricks[0], content, spec.transfer_function, kVolumeUnit);
    GLuint query = 0;
    glGenQueries(1, &query);
    std::int64_t fragments = 0;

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
            glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(vertices.size()));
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
    frame.stats.fragments = fragments;
    frame.stats.steps = fragments;
}

}  // namespace dvr::gl
