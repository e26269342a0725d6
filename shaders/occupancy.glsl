// The occupancy grid of GL's empty-space skipping (gl/occupancy.h), shared by the ray caster and
// texture slicing: bricks of B^3 cells (core/brick_grid.h, with a margin of one layer of points and
// a relative value margin), one bit per brick, i fastest: 1 = every sample that rounds into the
// brick is transparent. A uniform block: a bit from it costs a load, a texel a texture fetch (on
// llvmpipe about as much as the sample's own trilinear fetch). The program defines DVR_SKIPPING
// and DVR_OCCUPANCY_VECTORS (gl/occupancy.h: occupancy_defines).
#if DVR_SKIPPING
layout(std140) uniform Occupancy {
    uvec4 u_occupancy_bits[DVR_OCCUPANCY_VECTORS];
};
uniform ivec3 u_occupancy_dims;     // bricks per axis
uniform vec3 u_occupancy_scale, u_occupancy_offset;  // p * scale + offset = brick coordinate
uniform vec3 u_occupancy_origin, u_occupancy_size;    // brick b's box: origin + b * size, + size

bool brick_transparent(ivec3 b) {
    int i = (b.z * u_occupancy_dims.y + b.y) * u_occupancy_dims.x + b.x;
    uint word = u_occupancy_bits[i >> 7][(i >> 5) & 3];
    return ((word >> uint(i & 31)) & 1u) != 0u;
}

// The brick that world position p rounds into, clamped to the grid.
ivec3 brick_of(vec3 p) {
    return clamp(ivec3(floor(p * u_occupancy_scale + u_occupancy_offset)), ivec3(0), u_occupancy_dims - 1);
}
#endif
