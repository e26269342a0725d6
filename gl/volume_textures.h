// The volume on the GPU: bricks of at most GL_MAX_3D_TEXTURE_SIZE grid points per axis (sharing
// their boundary points, so no cell is split), each a 3D texture of the scalar (R32F, data
// interpolation) or of the pre-classified RGBA at the grid points (RGBA32F, colour
// interpolation), and the transfer function's control points as two 1D textures for exact
// evaluation in the shader (shaders/transfer_function.glsl).
#pragma once

#include <glm/glm.hpp>
#include <vector>

#include "core/spec.h"
#include "core/transfer_function.h"
#include "core/view.h"
#include "core/volume.h"
#include "gl/framebuffer.h"
#include "gl/objects.h"

namespace dvr::gl {

struct Brick {
    glm::ivec3 index{0};  // position in the grid of bricks
    glm::ivec3 first{0};  // first grid point
    glm::ivec3 dims{0};   // grid points (>= 1 per axis)
    Box box;              // [origin + first*s, origin + (first + dims - 1)*s], bit-equal on shared faces
};

// Splits the grid into bricks of at most max_points points per axis, neighbours sharing one
// plane of points, in a front-to-back visibility order for the view (orthographic: by the signs
// of d; perspective: by the distance in bricks from the eye's brick, which every ray leaving the
// eye crosses in increasing order). Throws InputError if max_points < 2 and the grid needs bricks.
std::vector<Brick> plan_bricks(const Volume &volume, const View &view, int max_points);

// What a brick's texture holds at each grid point (docs/rendering-model.md (4)).
enum class TextureContent {
    scalar,      // f (R32F): data interpolation, classified per sample
    associated,  // (r*o, g*o, b*o, o) (RGBA32F): colour interpolation of associated colours
    separate,    // (r, g, b, o) (RGBA32F): the naive colour interpolation
};
TextureContent texture_content(const AlgorithmSpec &algorithm);
// Shader constant u_interpolation for the content: 0 scalar, 1 associated, 2 separate.
int interpolation_mode(TextureContent content);

// Uploads one brick (GL_LINEAR, clamp to edge) to texture unit `unit`; throws std::runtime_error
// when GL cannot allocate it.
Texture upload_brick(const Volume &volume, const Brick &brick, TextureContent content,
                     const TransferFunction &transfer_function, int unit);

// Texel-centre mapping: texture coordinate = ((p - origin)/spacing - first + 0.5) / dims,
// written as p * scale + offset (computed in double).
struct TexelMapping {
    glm::vec3 scale{1.0f};
    glm::vec3 offset{0.0f};
};
TexelMapping texel_mapping(const Volume &volume, const Brick &brick);

// The control points as 1D textures: u_tf_scalars (R32F) and u_tf_values (RGBA32F: r, g, b,
// opacity), read with texelFetch, never filtered. Throws InputError naming
// transfer_function.points when there are more points than GL_MAX_TEXTURE_SIZE.
struct TransferFunctionTextures {
    Texture scalars;
    Texture values;
    int count = 0;
};
TransferFunctionTextures upload_transfer_function(const TransferFunction &transfer_function,
                                                  const GlLimits &limits, int scalar_unit, int value_unit);

// Sets u_volume, u_interpolation, u_texture_scale, u_texture_offset, u_unit, u_tf_* for the
// shaders/transfer_function.glsl functions.
void set_classification_uniforms(GLuint program, TextureContent content, const TexelMapping &mapping,
                                 const TransferFunction &transfer_function, int volume_unit,
                                 const TransferFunctionTextures &tf, int scalar_unit, int value_unit);

}  // namespace dvr::gl
