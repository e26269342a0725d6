// The occupancy grid that GL's empty-space skipping reads (the ray caster and texture slicing):
// one bit per brick of B^3 cells, set where every sample that rounds into the brick is
// transparent (core/brick_grid.h with a margin of one layer of grid points around the brick and
// the scalar range widened by 1e-5 of its magnitude), kept in a uniform block that
// shaders/occupancy.glsl reads.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/brick_grid.h"
#include "core/spec.h"
#include "core/volume.h"
#include "gl/objects.h"

namespace dvr::gl {

struct Occupancy {
    BrickGrid grid;
    std::vector<std::uint32_t> bits;  // std140 uvec4 array: 4 words per vector
    std::size_t transparent = 0;

    std::size_t vectors() const { return bits.size() / 4; }
    // backend_info.empty_space_skipping: brick size, grid, transparent bricks.
    nlohmann::json to_json() const;
};

// The grid of the smallest bricks, from 4^3 cells up (at step 0.5 one test per 8 samples of a ray;
// 8^3 skip less of the bundled CTs, 2^3 test too often: docs/speed.md), whose bits fit a uniform
// block of max_bytes (GL_MAX_UNIFORM_BLOCK_SIZE).
Occupancy classify_occupancy(const RenderSpec &spec, const Volume &volume, long long max_bytes);
// The same, with the block size queried from the current context.
Occupancy classify_occupancy(const RenderSpec &spec, const Volume &volume);

// The #defines of shaders/occupancy.glsl: DVR_SKIPPING (0 or 1) and DVR_OCCUPANCY_VECTORS.
std::string occupancy_defines(const Occupancy *occupancy);

// Uploads the bits into `buffer`, binds it to the program's block Occupancy and sets the grid's
// uniforms (u_occupancy_*), for the program in use.
void set_occupancy_uniforms(GLuint program, const Volume &volume, const Occupancy &occupancy, const Buffer &buffer);

}  // namespace dvr::gl
