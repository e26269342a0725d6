#include "gl/splatting.h"

#include <shaders/shader_sources.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "core/error.h"
#include "gl/edge_distance.h"
#include "gl/framebuffer.h"
#include "gl/objects.h"
#include "gl/program_cache.h"
#include "software/splat_kernel.h"
#include "software/splatting.h"

namespace dvr::gl {

namespace {

constexpr int kTableUnit = 0;
// Splats per draw call (instances); each draw keeps the order of its instances.
constexpr std::size_t kBatchSplats = 65536;

struct SplatInstance {
    glm::vec4 box;     // x0, y0, x1, y1
    glm::vec3 centre;  // c - target (orthographic) or c - eye (perspective), in double then rounded
    glm::vec4 color;   // r, g, b, opacity
};


}  // namespace

std::vector<SplatQuad> splat_quads(const RenderSpec &spec, const Volume &volume) {
    // What GL splatting takes is checked by core/backend_capabilities.h (render_gl).
    const View &view = spec.view;
    const TransferFunction &tf = spec.transfer_function;
    const double radius = spec.algorithm.kernel_radius;
    const glm::dvec3 &s = volume.spacing;
    const bool orthographic = view.projection == Projection::orthographic;
    // The kernel {c + S u : |u| <= R} reaches R |S n| along a unit direction n.
    const double extent_d = radius * glm::length(s * view.direction());
    const double scale = double(view.height) / view.view_height();  // pixels per world unit
    const double half_x = radius * glm::length(s * view.right()) * scale;
    const double half_y = radius * glm::length(s * view.upward()) * scale;
    const double W = view.width, H = view.height;

    std::vector<std::uint32_t> voxels;
    std::vector<SplatQuad> boxes(volume.point_count());
    for (int k = 0; k < volume.dims.z; ++k)
        for (int j = 0; j < volume.dims.y; ++j)
            for (int i = 0; i < volume.dims.x; ++i) {
                const std::uint32_t linear = std::uint32_t(volume.index(i, j, k));
                const double f = volume.values[linear];
                if (tf.transparent_over(f, f)) continue;
                const glm::dvec3 c = volume.grid_point(i, j, k);
                const double depth = glm::dot(c - view.eye, view.direction());
                if (!(depth + extent_d > 0.0)) continue;  // wholly behind the eye plane
                if (!(depth - extent_d > 0.0))
                    throw_input_error(
                        "view.eye",
                        "the kernel of voxel [{}, {}, {}] reaches behind the eye plane; backend gl "
                        "does not cut footprints there (the software base does): move the eye out",
                        i, j, k);
                glm::dvec2 lower, upper;
                if (orthographic) {
                    ScreenPoint p = view.project(c);
                    lower = {p.x - half_x, p.y - half_y};
                    upper = {p.x + half_x, p.y + half_y};
                } else {
                    // The projection of the ellipsoid's bounding box contains the projected kernel.
                    lower = glm::dvec2(INFINITY);
                    upper = glm::dvec2(-INFINITY);
                    bool behind = false;
                    for (int n = 0; n < 8; ++n) {
                        glm::dvec3 corner = c + radius * glm::dvec3(n & 1 ? s.x : -s.x, n & 2 ? s.y : -s.y,
                                                                    n & 4 ? s.z : -s.z);
                        ScreenPoint p = view.project(corner);
                        if (!(p.view_depth > 0.0)) behind = true;
                        lower = glm::min(lower, glm::dvec2(p.x, p.y));
                        upper = glm::max(upper, glm::dvec2(p.x, p.y));
                    }
                    if (behind) {
                        lower = {-1.0, -1.0};
                        upper = {W + 1.0, H + 1.0};
                    }
                }
                lower -= 1.0;
                upper += 1.0;
                if (upper.x < 0.0 || upper.y < 0.0 || lower.x > W || lower.y > H) continue;
                lower = glm::max(lower, glm::dvec2(-1.0));
                upper = glm::min(upper, glm::dvec2(W + 1.0, H + 1.0));
                boxes[linear] = {linear, lower, upper};
                voxels.push_back(linear);
            }
    std::vector<SplatQuad> quads;
    quads.reserve(voxels.size());
    for (std::uint32_t v : splat_order(view, volume, SplatOrder::voxel, std::move(voxels)))
        quads.push_back(boxes[v]);
    return quads;
}

Layer splatting_edge_distance(const RenderSpec &spec, const Volume &volume, double cap) {
    EdgeDistanceMap map(spec.view.width, spec.view.height, spec.view.pixel_center, cap);
    for (const SplatQuad &q : splat_quads(spec, volume))
        map.add_outline({q.lower, {q.upper.x, q.lower.y}, q.upper, {q.lower.x, q.upper.y}});
    return map.layer();
}

void render_splatting(const RenderSpec &spec, const Volume &volume, Frame &frame) {
    const View &view = spec.view;
    const AlgorithmSpec &algorithm = spec.algorithm;
    std::vector<SplatQuad> quads = splat_quads(spec, volume);
    GlLimits limits = query_limits();
    std::vector<Tile> tiles = plan_tiles(view.width, view.height, limits);

    SplatKernel kernel(algorithm.kernel_radius, algorithm.kernel_sigma);
    const bool exact = algorithm.footprint == Footprint::exact;
    std::vector<float> table;
    if (!exact) {
        FootprintTable footprint(kernel, algorithm.footprint_table_size);
        if (int(footprint.samples().size()) > limits.max_texture_size)
            throw_input_error("algorithm.footprint_table_size", "{} samples exceed GL_MAX_TEXTURE_SIZE {}",
                              footprint.samples().size(), limits.max_texture_size);
        table.assign(footprint.samples().begin(), footprint.samples().end());
    }

    GLuint p = current_program_cache().get("splatting", {shaders::splat_vertex},
                                           {shaders::transfer_function, shaders::splat_fragment});
    glUseProgram(p);
    auto uniform = [&](const char *name) { return glGetUniformLocation(p, name); };
    auto vec3 = [&](const char *name, const glm::dvec3 &v) {
        glUniform3f(uniform(name), float(v.x), float(v.y), float(v.z));
    };
    const bool perspective = view.projection == Projection::perspective;
    glUniform1i(uniform("u_perspective"), perspective);
    vec3("u_target_to_eye", view.eye - view.target);
    vec3("u_right", view.right());
    vec3("u_upward", view.upward());
    vec3("u_direction", view.direction());
    vec3("u_inverse_spacing", 1.0 / volume.spacing);
    glUniform1f(uniform("u_pixel_size"), float(view.pixel_size()));
    glUniform1f(uniform("u_pixel_center"), float(view.pixel_center));
    glUniform2f(uniform("u_image_size"), float(view.width), float(view.height));
    glUniform1f(uniform("u_radius"), float(kernel.radius()));
    glUniform1f(uniform("u_sigma"), float(kernel.sigma()));
    glUniform1f(uniform("u_normalisation"), float(kernel.normalisation()));
    glUniform1i(uniform("u_exact"), exact);
    glUniform1f(uniform("u_unit"), float(spec.transfer_function.opacity_unit_length()));

    Texture table_texture = make_texture();
    glActiveTexture(GL_TEXTURE0 + kTableUnit);
    glBindTexture(GL_TEXTURE_1D, table_texture.get());
    if (!exact)
        glTexImage1D(GL_TEXTURE_1D, 0, GL_R32F, GLsizei(table.size()), 0, GL_RED, GL_FLOAT, table.data());
    else
        glTexImage1D(GL_TEXTURE_1D, 0, GL_R32F, 2, 0, GL_RED, GL_FLOAT, std::vector<float>(2, 0.0f).data());
    glTexParameteri(GL_TEXTURE_1D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_1D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glUniform1i(uniform("u_table"), kTableUnit);
    glUniform1i(uniform("u_table_size"), GLint(table.size()));
    check_gl("the footprint table");

    // The instances, in splat order: box, centre relative to the target or eye (double, then
    // rounded once), the transfer function at the voxel value (double, then rounded).
    const glm::dvec3 reference = perspective ? view.eye : view.target;
    std::vector<SplatInstance> instances(quads.size());
    for (std::size_t n = 0; n < quads.size(); ++n) {
        const std::uint32_t v = quads[n].voxel;
        const glm::ivec3 index(int(v % std::uint32_t(volume.dims.x)),
                               int((v / std::uint32_t(volume.dims.x)) % std::uint32_t(volume.dims.y)),
                               int(v / (std::uint64_t(volume.dims.x) * volume.dims.y)));
        glm::dvec4 c = spec.transfer_function.evaluate(double(volume.values[v]));
        instances[n] = {glm::vec4(glm::dvec4(quads[n].lower, quads[n].upper)),
                        glm::vec3(volume.grid_point(index.x, index.y, index.z) - reference), glm::vec4(c)};
    }

    VertexArray vertex_array = make_vertex_array();
    Buffer buffer = make_buffer();
    glBindVertexArray(vertex_array.get());
    glBindBuffer(GL_ARRAY_BUFFER, buffer.get());
    glBufferData(GL_ARRAY_BUFFER, std::max<std::size_t>(instances.size(), 1) * sizeof(SplatInstance),
                 instances.data(), GL_STATIC_DRAW);
    check_gl("the splat instance buffer");
    const std::pair<int, std::pair<int, std::size_t>> attributes[] = {
        {0, {4, offsetof(SplatInstance, box)}},
        {1, {3, offsetof(SplatInstance, centre)}},
        {2, {4, offsetof(SplatInstance, color)}}};
    for (auto [location, layout] : attributes) {
        glEnableVertexAttribArray(location);
        glVertexAttribDivisor(location, 1);
    }

    set_front_to_back_blending();

    GlFramebuffer target(tiles.front().width, tiles.front().height, spec.backend.framebuffer);
    GLuint query = 0;
    glGenQueries(1, &query);
    std::int64_t fragments = 0;
    frame.image = Image(view.width, view.height);
    for (const Tile &tile : tiles) {
        glUniform2i(uniform("u_tile_origin"), tile.x0, tile.y0);
        glUniform2i(uniform("u_tile_size"), tile.width, tile.height);
        target.clear();
        target.bind(tile);
        glBeginQuery(GL_SAMPLES_PASSED, query);
        for (std::size_t first = 0; first < instances.size(); first += kBatchSplats) {
            // Instanced attributes start at the batch's first instance (no base-instance draw in 3.3).
            for (auto [location, layout] : attributes)
                glVertexAttribPointer(
                    location, layout.first, GL_FLOAT, GL_FALSE, sizeof(SplatInstance),
                    reinterpret_cast<void *>(first * sizeof(SplatInstance) + layout.second));
            const auto count = static_cast<GLsizei>(std::min(kBatchSplats, instances.size() - first));
            glDrawArraysInstanced(GL_TRIANGLE_STRIP, 0, 4, count);
        }
        glEndQuery(GL_SAMPLES_PASSED);
        check_gl("drawing the splats");
        GLuint64 passed = 0;
        glGetQueryObjectui64v(query, GL_QUERY_RESULT, &passed);
        fragments += static_cast<std::int64_t>(passed);
        target.read(tile, frame.image);
    }
    glDeleteQueries(1, &query);
    glDisable(GL_BLEND);
    std::int64_t skipped = 0;
    for (float f : volume.values) skipped += spec.transfer_function.transparent_over(f, f);
    frame.stats.cells_visited = std::int64_t(quads.size());
    frame.stats.cells_skipped = skipped;
    frame.stats.fragments = fragments;
    frame.stats.steps = fragments;
    frame.backend_info["tiles"] = tiles.size();
    frame.backend_info["splats"] = quads.size();
    frame.backend_info["footprint"] = to_string(algorithm.footprint);
}

}  // namespace dvr::gl
