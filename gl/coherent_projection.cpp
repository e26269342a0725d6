#include "gl/coherent_projection.h"

#include <shaders/shader_sources.h>

#include <algorithm>
#include <cstdint>
#include <vector>

#include "core/cell_shading.h"
#include "core/cell_walk.h"
#include "core/error.h"
#include "gl/framebuffer.h"
#include "gl/objects.h"
#include "gl/screen_mapping.h"

namespace dvr::gl {

namespace {

// Vertices per draw call: large enough that the per-draw overhead vanishes (about 65 000
// triangles), small enough to keep the buffers a few MB. Each draw keeps submission order.
constexpr std::size_t kBatchVertices = 3 * 65536;

struct DrawVertex {
    glm::vec2 position;  // NDC in the tile
    glm::vec4 rgba;      // associated
};
// The attributes that only verification needs, in their own buffer.
struct RecordVertex {
    glm::vec2 screen;
    glm::vec2 t;     // front, back
    glm::vec2 data;  // front, back
    float thickness;
};
// What transform feedback writes per vertex (the r_* outputs, interleaved in this order).
struct CapturedVertex {
    glm::vec2 screen;
    glm::vec2 t;
    glm::vec2 data;
    float thickness;
    glm::vec4 rgba;
};
static_assert(sizeof(CapturedVertex) == 11 * sizeof(float));


}  // namespace

Polygonalization drawn_polygonalization(Polygonalization policy) {
    return policy == Polygonalization::quad ? Polygonalization::hardware : policy;
}

void render_coherent_projection(const RenderSpec &spec, const Volume &volume, Frame &frame) {
    // What GL coherent projection takes is checked by core/backend_capabilities.h (render_gl).
    const View &view = spec.view;
    const AlgorithmSpec &algorithm = spec.algorithm;
    const bool keep_records = spec.metrics.vertex_records;
    const Polygonalization policy = drawn_polygonalization(algorithm.polygonalization);
    std::vector<Tile> tiles = plan_tiles(view.width, view.height, query_limits());

    Program program = keep_records ? build_program("coherent_projection (vertex records)",
                                                   {shaders::polygon_vertex}, {shaders::polygon_fragment},
                                                   {"r_screen", "r_t", "r_data", "r_thickness", "r_rgba"})
                                   : build_program("coherent_projection", {shaders::polygon_vertex},
                                                   {shaders::polygon_fragment});
    glUseProgram(program.get());

    VertexArray vertex_array = make_vertex_array();
    Buffer draw_buffer = make_buffer(), record_buffer = make_buffer(), feedback_buffer = make_buffer();
    glBindVertexArray(vertex_array.get());
    glBindBuffer(GL_ARRAY_BUFFER, draw_buffer.get());
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, sizeof(DrawVertex),
                          reinterpret_cast<void *>(offsetof(DrawVertex, position)));
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, sizeof(DrawVertex),
                          reinterpret_cast<void *>(offsetof(DrawVertex, rgba)));
    if (keep_records) {
        glBindBuffer(GL_ARRAY_BUFFER, record_buffer.get());
        const std::pair<int, std::size_t> attributes[] = {{2, offsetof(RecordVertex, screen)},
                                                          {3, offsetof(RecordVertex, t)},
                                                          {4, offsetof(RecordVertex, data)}};
        for (auto [location, offset] : attributes) {
            glEnableVertexAttribArray(location);
            glVertexAttribPointer(location, 2, GL_FLOAT, GL_FALSE, sizeof(RecordVertex),
                                  reinterpret_cast<void *>(offset));
        }
        glEnableVertexAttribArray(5);
        glVertexAttribPointer(5, 1, GL_FLOAT, GL_FALSE, sizeof(RecordVertex),
                              reinterpret_cast<void *>(offsetof(RecordVertex, thickness)));
    }
    check_gl("the coherent projection vertex buffers");

    set_front_to_back_blending();

    GlFramebuffer target(tiles.front().width, tiles.front().height, spec.backend.framebuffer);
    GLuint query = 0;
    glGenQueries(1, &query);
    std::int64_t fragments = 0, triangles = 0, cells = 0;

    Classifier classifier(spec.transfer_function, algorithm.interpolation, algorithm.color_interpolation);
    frame.image = Image(view.width, view.height);
    frame.vertex_records.clear();
    std::vector<bool> captured;     // per record: GL has returned it
    std::vector<DrawVertex> batch;  // this batch's vertices, in submission order
    std::vector<RecordVertex> record_batch;
    std::vector<std::size_t> batch_keys;  // per batch vertex: its record's index
    std::vector<CapturedVertex> feedback;
    batch.reserve(kBatchVertices + 256);

    for (std::size_t t = 0; t < tiles.size(); ++t) {
        const Tile &tile = tiles[t];
        // The records do not depend on the tile: capture them while drawing the first.
        const bool capture = keep_records && t == 0;
        target.clear();
        target.bind(tile);
        glBeginQuery(GL_SAMPLES_PASSED, query);
        auto flush = [&] {
            if (batch.empty()) return;
            const auto count = static_cast<GLsizei>(batch.size());
            glBindBuffer(GL_ARRAY_BUFFER, draw_buffer.get());
            glBufferData(GL_ARRAY_BUFFER, batch.size() * sizeof(DrawVertex), batch.data(), GL_STREAM_DRAW);
            if (capture) {
                glBindBuffer(GL_ARRAY_BUFFER, record_buffer.get());
                glBufferData(GL_ARRAY_BUFFER, record_batch.size() * sizeof(RecordVertex), record_batch.data(),
                             GL_STREAM_DRAW);
                glBindBuffer(GL_TRANSFORM_FEEDBACK_BUFFER, feedback_buffer.get());
                glBufferData(GL_TRANSFORM_FEEDBACK_BUFFER, batch.size() * sizeof(CapturedVertex), nullptr,
                             GL_STREAM_READ);
                glBindBufferBase(GL_TRANSFORM_FEEDBACK_BUFFER, 0, feedback_buffer.get());
                glBeginTransformFeedback(GL_TRIANGLES);
            }
            check_gl("uploading a batch of coherent projection triangles");
            glDrawArrays(GL_TRIANGLES, 0, count);
            if (capture) {
                glEndTransformFeedback();
                feedback.resize(batch.size());
                glGetBufferSubData(GL_TRANSFORM_FEEDBACK_BUFFER, 0, feedback.size() * sizeof(CapturedVertex),
                                   feedback.data());
                for (std::size_t v = 0; v < feedback.size(); ++v) {
                    std::size_t key = batch_keys[v];
                    if (captured[key]) continue;
                    const CapturedVertex &c = feedback[v];
                    VertexRecord &r = frame.vertex_records[key];
                    r.screen = glm::dvec2(c.screen);
                    r.t_front = c.t.x;
                    r.t_back = c.t.y;
                    r.data_front = c.data.x;
                    r.data_back = c.data.y;
                    r.thickness = c.thickness;
                    r.rgba = glm::dvec4(c.rgba);
                    captured[key] = true;
                }
            }
            check_gl("drawing coherent projection triangles");
            batch.clear();
            record_batch.clear();
            batch_keys.clear();
        };
        for_each_projected_cell(
            spec, volume,
            [&](const glm::ivec3 &c, const CellBox &box, const CellCorners &corners,
                const CellProjection &projection) {
                std::vector<ShadedPolygon> shaded =
                    shade_cell(projection, view, box, corners, classifier, algorithm.cell_face_rule);
                std::size_t first_record = frame.vertex_records.size();
                if (capture) {
                    // The keys (cell, polygon, vertex) in the software's order; the values are
                    // replaced by what transform feedback returns.
                    append_vertex_records(c, shaded, frame.vertex_records);
                    captured.resize(frame.vertex_records.size(), false);
                }
                if (t == 0) ++cells;
                for (const ShadedPolygon &polygon : shaded) {
                    for (const std::array<int, 3> &triangle : triangulate(polygon, policy)) {
                        for (int v : triangle) {
                            const ShadedVertex &sv = polygon.vertices[v];
                            batch.push_back(
                                {ndc_of_screen(view, tile, sv.screen.x, sv.screen.y), glm::vec4(sv.rgba)});
                            if (capture) {
                                record_batch.push_back(
                                    {glm::vec2(sv.screen), glm::vec2(sv.t_front, sv.t_back),
                                     glm::vec2(sv.data_front, sv.data_back), float(sv.thickness)});
                                batch_keys.push_back(first_record + std::size_t(v));
                            }
                        }
                        if (t == 0) ++triangles;
                    }
                    first_record += polygon.vertices.size();
                }
                if (batch.size() >= kBatchVertices) flush();
            });
        flush();
        glEndQuery(GL_SAMPLES_PASSED);
        GLuint64 passed = 0;
        glGetQueryObjectui64v(query, GL_QUERY_RESULT, &passed);
        fragments += static_cast<std::int64_t>(passed);
        target.read(tile, frame.image);
    }
    glDeleteQueries(1, &query);
    glDisable(GL_BLEND);
    glBindBuffer(GL_TRANSFORM_FEEDBACK_BUFFER, 0);

    if (keep_records) {
        // A polygon of fewer than three vertices has no triangle, so GL never received its vertices.
        std::size_t kept = 0;
        for (std::size_t r = 0; r < frame.vertex_records.size(); ++r)
            if (captured[r]) frame.vertex_records[kept++] = frame.vertex_records[r];
        frame.vertex_records.resize(kept);
    }
    frame.stats.cells_visited = cells;
    frame.stats.fragments = fragments;
    frame.stats.steps = fragments;
    frame.backend_info["tiles"] = tiles.size();
    frame.backend_info["triangles"] = triangles;
    frame.backend_info["polygonalization_drawn"] = to_string(policy);
}

}  // namespace dvr::gl
