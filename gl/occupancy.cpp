#include "gl/occupancy.h"

#include <algorithm>

#include <fmt/format.h>

namespace dvr::gl {

namespace {

constexpr int kOccupancyBinding = 0;  // uniform buffer binding point

// The relative margin on a brick's scalar range: far above the float rounding of the texture
// unit's trilinear weights (a few 2^-24 of the corner values) and of the control points' float
// copies, so a sample that the double test calls transparent evaluates to opacity 0 in the shader.
constexpr double kOccupancyValueMargin = 1e-5;
// Bricks of 4^3 cells (see classify_occupancy).
constexpr int kOccupancyShift = 2;

}  // namespace

nlohmann::json Occupancy::to_json() const {
    const glm::ivec3 n = grid.bricks();
    return {{"brick_cells", grid.brick_cells()}, {"bricks", {n.x, n.y, n.z}}, {"transparent", transparent}};
}

Occupancy classify_occupancy(const RenderSpec &spec, const Volume &volume, long long max_bytes) {
    int shift = kOccupancyShift;
    auto bytes = [&](int s) {
        const glm::ivec3 n = (volume.cell_dims() + ((1 << s) - 1)) >> s;
        return (static_cast<long long>(n.x) * n.y * n.z + 127) / 128 * 16;
    };
    while (bytes(shift) > max_bytes) ++shift;
    Occupancy o{BrickGrid(volume, BrickGrid::Margin{1, kOccupancyValueMargin}, shift), {}, 0};
    o.grid.compute_by_range(spec.transfer_function);
    const std::vector<std::uint8_t> &t = o.grid.transparent();
    o.bits.assign((t.size() + 127) / 128 * 4, 0u);
    for (std::size_t i = 0; i < t.size(); ++i)
        if (t[i]) {
            o.bits[i >> 5] |= 1u << (i & 31);
            ++o.transparent;
        }
    return o;
}

Occupancy classify_occupancy(const RenderSpec &spec, const Volume &volume) {
    GLint max_block = 0;
    glGetIntegerv(GL_MAX_UNIFORM_BLOCK_SIZE, &max_block);
    return classify_occupancy(spec, volume, max_block);
}

std::string occupancy_defines(const Occupancy *occupancy) {
    return fmt::format("#define DVR_SKIPPING {}\n#define DVR_OCCUPANCY_VECTORS {}\n", int(occupancy != nullptr),
                       std::max<std::size_t>(occupancy ? occupancy->vectors() : 0, 1));
}

void set_occupancy_uniforms(GLuint program, const Volume &volume, const Occupancy &o, const Buffer &buffer) {
    glBindBuffer(GL_UNIFORM_BUFFER, buffer.get());
    glBufferData(GL_UNIFORM_BUFFER, GLsizeiptr(o.bits.size() * sizeof(std::uint32_t)), o.bits.data(),
                 GL_STATIC_DRAW);
    glBindBufferBase(GL_UNIFORM_BUFFER, kOccupancyBinding, buffer.get());
    glUniformBlockBinding(program, glGetUniformBlockIndex(program, "Occupancy"), kOccupancyBinding);
    check_gl(fmt::format("the occupancy bits ({} bytes)", o.bits.size() * sizeof(std::uint32_t)));
    const glm::ivec3 n = o.grid.bricks();
    // Brick b spans grid points [b B, (b + 1) B]: world origin + b B s (in double, rounded once).
    const glm::dvec3 size = volume.spacing * double(o.grid.brick_cells());
    const glm::dvec3 scale = 1.0 / size, offset = -volume.origin / size;
    glUniform3i(glGetUniformLocation(program, "u_occupancy_dims"), n.x, n.y, n.z);
    glUniform3f(glGetUniformLocation(program, "u_occupancy_scale"), float(scale.x), float(scale.y), float(scale.z));
    glUniform3f(glGetUniformLocation(program, "u_occupancy_offset"), float(offset.x), float(offset.y),
                float(offset.z));
    glUniform3f(glGetUniformLocation(program, "u_occupancy_origin"), float(volume.origin.x),
                float(volume.origin.y), float(volume.origin.z));
    glUniform3f(glGetUniformLocation(program, "u_occupancy_size"), float(size.x), float(size.y), float(size.z));
}

}  // namespace dvr::gl
