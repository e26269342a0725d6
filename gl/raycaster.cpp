#include "gl/raycaster.h"

#include <cmath>

#include <shaders/shader_sources.h>

#include <fmt/format.h>

#include <optional>
#include <string>
#include <utility>

#include "core/error.h"
#include "gl/compiled_transfer_function.h"
#include "gl/framebuffer.h"
#include "gl/objects.h"
#include "gl/occupancy.h"
#include "gl/program_cache.h"
#include "gl/screen_mapping.h"
#include "gl/volume_residency.h"
#include "gl/volume_textures.h"

namespace dvr::gl {

namespace {
int g_compiled_points = kCompiledTransferFunctionPoints;  // ScopedCompiledTransferFunctionLimit

constexpr int kVolumeUnit = 0, kScalarUnit = 1, kValueUnit = 2, kPreviousUnit = 3;
// The spec's choices as the shader's compile-time constants (shaders/raycast_fragment.glsl).
std::string variant_defines(const RenderSpec &spec, TextureContent content, const Occupancy *occupancy) {
    const AlgorithmSpec &a = spec.algorithm;
    return fmt::format("#define DVR_PERSPECTIVE {}\n#define DVR_FROM_ENTRY {}\n#define DVR_MIDPOINT {}\n"
                       "#define DVR_EARLY_TERMINATION {}\n#define DVR_INTERPOLATION {}\n",
                       int(spec.view.projection == Projection::perspective),
                       int(a.sampling_origin != SamplingOrigin::eye), int(a.sampling_origin == SamplingOrigin::midpoint),
                       int(a.early_termination.has_value()),
                       interpolation_mode(content)) +
           occupancy_defines(occupancy);
}

void set_box(GLuint program, const char *lower, const char *upper, const Box &box) {
    glUniform3f(glGetUniformLocation(program, lower), float(box.lower.x), float(box.lower.y),
                float(box.lower.z));
    glUniform3f(glGetUniformLocation(program, upper), float(box.upper.x), float(box.upper.y),
                float(box.upper.z));
}
}  // namespace

ScopedCompiledTransferFunctionLimit::ScopedCompiledTransferFunctionLimit(int points)
    : previous_(g_compiled_points) {
    g_compiled_points = points;
}
ScopedCompiledTransferFunctionLimit::~ScopedCompiledTransferFunctionLimit() { g_compiled_points = previous_; }

void render_raycast(const RenderSpec &spec, const Volume &volume, Frame &frame) {
    const AlgorithmSpec &algorithm = spec.algorithm;
    // Regular sampling (the preset's): core/backend_capabilities.h (render_gl).
    const View &view = spec.view;
    GlLimits limits = query_limits();
    std::vector<Tile> tiles = plan_tiles(view.width, view.height, limits);
    std::vector<Brick> bricks = plan_bricks(volume, view, limits.max_3d_texture_size);
    TextureContent content = texture_content(algorithm);

    // Skipping needs a grid of at least one cell per axis (a flat volume has no bricks).
    const bool skipping = spec.backend.empty_space_skipping && glm::all(glm::greaterThan(volume.cell_dims(), glm::ivec3(0)));
    // A volume small enough is kept in the context with its texture and grid (gl/volume_residency.h):
    // a frame rendered again uploads and classifies nothing.
    VolumeResidency *kept = &current_volume_residency();
    if (!kept->keeps(volume)) kept = nullptr;
    if (kept) kept->use(volume);
    std::optional<Occupancy> made;
    const Occupancy *occupancy = nullptr;
    if (skipping) {
        GLint max_block = 0;
        glGetIntegerv(GL_MAX_UNIFORM_BLOCK_SIZE, &max_block);
        if (kept)
            occupancy = &kept->occupancy(spec, max_block);
        else
            occupancy = &made.emplace(classify_occupancy(spec, volume, max_block));
    }
    std::string defines = variant_defines(spec, content, occupancy);
    // Under data interpolation each sample evaluates the transfer function: compiled in when small.
    const bool compiled_tf = content == TextureContent::scalar &&
                             int(spec.transfer_function.points().size()) <= g_compiled_points;
    if (compiled_tf) defines += compiled_transfer_function(spec.transfer_function);
    frame.backend_info["transfer_function"] = compiled_tf ? "compiled" : "textures";
    GLuint p = current_program_cache().get("raycast", {shaders::fullscreen_vertex},
                                           {defines.c_str(), shaders::transfer_function, shaders::occupancy,
                                            shaders::raycast_fragment});
    glUseProgram(p);
    Buffer occupancy_buffer;
    if (occupancy) {
        occupancy_buffer = make_buffer();
        set_occupancy_uniforms(p, volume, *occupancy, occupancy_buffer);
        frame.backend_info["empty_space_skipping"] = occupancy->to_json();
    }
    TransferFunctionTextures tf =
        upload_transfer_function(spec.transfer_function, limits, kScalarUnit, kValueUnit);
    VertexArray vertex_array = make_vertex_array();
    glBindVertexArray(vertex_array.get());
    glDisable(GL_BLEND);
    glDisable(GL_DEPTH_TEST);

    set_box(p, "u_box_lower", "u_box_upper", volume.box(DataModel::cell));
    glUniform1f(glGetUniformLocation(p, "u_step"), float(algorithm.step));
    glUniform1i(glGetUniformLocation(p, "u_sampling_from_entry"),
                algorithm.sampling_origin != SamplingOrigin::eye);
    {
        // The shader's orthographic t starts at the target's plane; the samples from the eye lie
        // at k step from the eye plane, i.e. at -phase + k' step there (phase in double here).
        const double distance = spec.view.target_distance();
        glUniform1f(glGetUniformLocation(p, "u_eye_phase"),
                    float(distance - algorithm.step * std::floor(distance / algorithm.step)));
    }
    if (algorithm.early_termination)
        glUniform1f(glGetUniformLocation(p, "u_early_termination"), float(*algorithm.early_termination));
    glUniform1i(glGetUniformLocation(p, "u_previous"), kPreviousUnit);

    int tile_width = tiles.front().width, tile_height = tiles.front().height;
    GlFramebuffer first(tile_width, tile_height, spec.backend.framebuffer);
    std::optional<GlFramebuffer> second;
    if (bricks.size() > 1) second.emplace(tile_width, tile_height, spec.backend.framebuffer);

    // One brick stays uploaded; several are uploaded in turn for each tile (memory for one at a time).
    Texture resident;
    if (bricks.size() == 1) {
        if (kept)
            kept->brick_texture(bricks[0], content, spec.transfer_function, kVolumeUnit);
        else
            resident = upload_brick(volume, bricks[0], content, spec.transfer_function, kVolumeUnit);
    }

    frame.image = Image(view.width, view.height);
    for (const Tile &tile : tiles) {
        set_view_uniforms(p, view, tile);
        GlFramebuffer *target = &first, *previous = nullptr;
        for (const Brick &brick : bricks) {
            Texture streamed;
            if (bricks.size() > 1)
                streamed = upload_brick(volume, brick, content, spec.transfer_function, kVolumeUnit);
            set_classification_uniforms(p, content, texel_mapping(volume, brick), spec.transfer_function,
                                        kVolumeUnit, tf, kScalarUnit, kValueUnit);
            set_box(p, "u_brick_lower", "u_brick_upper", brick.box);
            glUniform1i(glGetUniformLocation(p, "u_has_previous"), previous != nullptr);
            glActiveTexture(GL_TEXTURE0 + kPreviousUnit);
            glBindTexture(GL_TEXTURE_2D, previous ? previous->color_texture() : 0);
            target->bind(tile);
            glDrawArrays(GL_TRIANGLES, 0, 3);
            check_gl("the ray casting pass");
            previous = target;
            target = (target == &first && second) ? &*second : &first;
        }
        previous->read(tile, frame.image);
    }
    glActiveTexture(GL_TEXTURE0);
    frame.backend_info["tiles"] = tiles.size();
    frame.backend_info["bricks"] = bricks.size();
    frame.stats.cells_visited = 0;
}

}  // namespace dvr::gl
