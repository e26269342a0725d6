#include "gl/coherent_projection.h"

#include <shaders/shader_sources.h>

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <tbb/task_group.h>

#include <algorithm>
#include <cstdint>
#include <vector>

#include "core/cell_shading.h"
#include "core/cancellation.h"
#include "core/cell_walk.h"
#include "core/error.h"
#include "core/pixel_centre_culling.h"
#include "gl/framebuffer.h"
#include "gl/objects.h"
#include "gl/program_cache.h"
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

namespace {

// What one run of the cell walk sends to GL, made on any thread and drawn in run order.
struct RunOutput {
    std::vector<DrawVertex> vertices;
    // With vertex records: per vertex its attributes for capture and its record's index in `records`.
    std::vector<RecordVertex> record_vertices;
    std::vector<std::size_t> keys;
    std::vector<VertexRecord> records;
    std::int64_t cells = 0, triangles = 0;
    std::int64_t cells_culled = 0, polygons_culled = 0, triangles_culled = 0;

    void clear() {
        vertices.clear();
        record_vertices.clear();
        keys.clear();
        records.clear();
        cells = triangles = cells_culled = polygons_culled = triangles_culled = 0;
    }
};

// Appends `from` to `to`, taking its storage when `to` is empty (no copy of a large run).
template <typename T>
void append(std::vector<T> &to, std::vector<T> &from) {
    if (to.empty())
        std::swap(to, from);
    else
        to.insert(to.end(), from.begin(), from.end());
}

}  // namespace

void render_coherent_projection(const RenderSpec &spec, const Volume &volume, Frame &frame) {
    // What GL coherent projection takes is checked by core/backend_capabilities.h (render_gl).
    const View &view = spec.view;
    const AlgorithmSpec &algorithm = spec.algorithm;
    const bool keep_records = spec.metrics.vertex_records;
    // The records are what GL received of every polygon vertex, so with them nothing is culled.
    const bool culling = spec.backend.culling && !keep_records;
    const Polygonalization policy = drawn_polygonalization(algorithm.polygonalization);
    std::vector<Tile> tiles = plan_tiles(view.width, view.height, query_limits());

    ProgramCache &programs = current_program_cache();
    const GLuint program = keep_records
                               ? programs.get("coherent_projection (vertex records)", {shaders::polygon_vertex},
                                              {shaders::polygon_fragment},
                                              {"r_screen", "r_t", "r_data", "r_thickness", "r_rgba"})
                               : programs.get("coherent_projection", {shaders::polygon_vertex},
                                              {shaders::polygon_fragment});
    glUseProgram(program);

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
    std::int64_t cells_culled = 0, polygons_culled = 0, triangles_culled = 0;

    Classifier classifier(spec.transfer_function, algorithm.interpolation, algorithm.color_interpolation);
    // The walk's bricks are decided once for every tile, slabs in parallel.
    CellWalk walk(spec, volume);
    tbb::parallel_for(0, walk.brick_slabs(), [&](int bk) { walk.decide_bricks(bk); });

    frame.image = Image(view.width, view.height);
    frame.vertex_records.clear();
    std::vector<bool> captured;     // per record: GL has returned it
    std::vector<DrawVertex> batch;  // this batch's vertices, in submission order
    std::vector<RecordVertex> record_batch;
    std::vector<std::size_t> batch_keys;  // per batch vertex: its record's index
    std::vector<CapturedVertex> feedback;

    // Runs are made a window at a time, in parallel, while the calling thread (which holds the
    // context) draws the previous window's runs in order: the triangles reach GL in the walk's
    // order whatever the thread count.
    const std::size_t window = std::size_t(std::max(2, 2 * tbb::this_task_arena::max_concurrency()));
    std::vector<RunOutput> made(window), drawing(window);

    for (std::size_t t = 0; t < tiles.size(); ++t) {
        const Tile &tile = tiles[t];
        // The records do not depend on the tile: capture them while drawing the first.
        const bool capture = keep_records && t == 0;
        const PixelCentreCulling tile_culling({tile.x0, tile.y0, tile.x0 + tile.width, tile.y0 + tile.height},
                                              view.pixel_center);
        const PixelCentreCulling *cull = culling ? &tile_culling : nullptr;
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

        // Run r's triangles, culled against this tile, into out (any thread).
        auto make_run = [&](std::size_t r, RunOutput &out) {
            out.clear();
            if (cancellation_requested()) return;  // render_gl throws Cancelled afterwards
            thread_local std::vector<glm::dvec2> points;
            auto emit = [&](const ShadedPolygon &polygon, const std::array<int, 3> &triangle,
                            std::size_t first_record) {
                for (int v : triangle) {
                    const ShadedVertex &sv = polygon.vertices[v];
                    out.vertices.push_back({ndc_of_screen(view, tile, sv.screen.x, sv.screen.y), glm::vec4(sv.rgba)});
                    if (capture) {
                        out.record_vertices.push_back({glm::vec2(sv.screen), glm::vec2(sv.t_front, sv.t_back),
                                                       glm::vec2(sv.data_front, sv.data_back),
                                                       float(sv.thickness)});
                        out.keys.push_back(first_record + std::size_t(v));
                    }
                }
                ++out.triangles;
            };
            CellWalk::RunCounts counts = walk.walk_run(
                r,
                [&](const glm::ivec3 &c, const CellBox &box, const CellCorners &corners,
                    const CellProjection &projection) {
                    if (capture) {
                        std::vector<ShadedPolygon> shaded =
                            shade_cell(projection, view, box, corners, classifier, algorithm.cell_face_rule);
                        // The keys (cell, polygon, vertex) in the software's order; the values are
                        // replaced by what transform feedback returns.
                        std::size_t first_record = out.records.size();
                        append_vertex_records(c, shaded, out.records);
                        for (const ShadedPolygon &polygon : shaded) {
                            for (const std::array<int, 3> &triangle : triangulate(polygon, policy))
                                emit(polygon, triangle, first_record);
                            first_record += polygon.vertices.size();
                        }
                        return;
                    }
                    for (const ProjectedPolygon &poly : projection.polygons) {
                        if (cull) {
                            points.clear();
                            for (int id : poly.vertices) points.push_back(projection.vertex(id));
                            if (!cull->polygon_may_cover(points.data(), points.size())) {
                                ++out.polygons_culled;
                                continue;
                            }
                        }
                        const ShadedPolygon polygon = shade_polygon(projection, poly, view, box, corners, classifier,
                                                                    algorithm.cell_face_rule);
                        for (const std::array<int, 3> &triangle : triangulate(polygon, policy)) {
                            if (cull) {
                                const glm::dvec2 corners3[3] = {polygon.vertices[triangle[0]].screen,
                                                                polygon.vertices[triangle[1]].screen,
                                                                polygon.vertices[triangle[2]].screen};
                                if (!cull->polygon_may_cover(corners3, 3)) {
                                    ++out.triangles_culled;
                                    continue;
                                }
                            }
                            emit(polygon, triangle, 0);
                        }
                    }
                },
                cull);
            out.cells = counts.cells;
            out.cells_culled = counts.culled;
        };
        // Draws a window's runs in order (the context's thread).
        auto draw_runs = [&](std::vector<RunOutput> &runs, std::size_t count) {
            for (std::size_t n = 0; n < count; ++n) {
                RunOutput &out = runs[n];
                if (capture) {
                    const std::size_t base = frame.vertex_records.size();
                    frame.vertex_records.insert(frame.vertex_records.end(), out.records.begin(), out.records.end());
                    captured.resize(frame.vertex_records.size(), false);
                    for (std::size_t key : out.keys) batch_keys.push_back(base + key);
                    append(record_batch, out.record_vertices);
                }
                append(batch, out.vertices);
                if (batch.size() >= kBatchVertices) flush();
                cells += out.cells;
                triangles += out.triangles;
                cells_culled += out.cells_culled;
                polygons_culled += out.polygons_culled;
                triangles_culled += out.triangles_culled;
            }
        };
        auto make_window = [&](std::vector<RunOutput> &runs, std::size_t first) {
            const std::size_t count = std::min(window, walk.runs() - first);
            tbb::parallel_for(std::size_t(0), count, [&](std::size_t n) { make_run(first + n, runs[n]); });
        };

        if (walk.runs() > 0) make_window(made, 0);
        for (std::size_t first = 0; first < walk.runs(); first += window) {
            std::swap(made, drawing);
            const std::size_t next = first + window;
            tbb::task_group group;
            if (next < walk.runs()) group.run([&, next] { make_window(made, next); });
            try {
                draw_runs(drawing, std::min(window, walk.runs() - first));
            } catch (...) {
                group.cancel();
                group.wait();
                throw;
            }
            group.wait();
        }
        flush();
        glEndQuery(GL_SAMPLES_PASSED);
        GLuint64 passed = 0;
        glGetQueryObjectui64v(query, GL_QUERY_RESULT, &passed);
        fragments += static_cast<std::int64_t>(passed);
        target.read(tile, frame.image);
        if (t == 0) frame.stats.cells_visited = cells;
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
    frame.stats.fragments = fragments;
    frame.stats.steps = fragments;
    frame.backend_info["tiles"] = tiles.size();
    frame.backend_info["triangles"] = triangles;
    frame.backend_info["polygonalization_drawn"] = to_string(policy);
    if (culling)
        frame.backend_info["culling"] = {
            {"cells", cells_culled}, {"polygons", polygons_culled}, {"triangles", triangles_culled}};
    else
        frame.backend_info["culling"] = false;
}

}  // namespace dvr::gl
