// From the screen of docs/rendering-model.md (2) (continuous pixel coordinates, row 0 at the top, pixel centres at
// +pixel_center) to GL's clip and window coordinates of one framebuffer tile, and the view
// uniforms every shader shares. GL samples pixel centres at +0.5 with row 0 at the bottom.
#pragma once

#include <glm/glm.hpp>

#include "core/view.h"
#include "gl/framebuffer.h"
#include "gl/gl_api.h"

namespace dvr::gl {

// Window coordinates within the tile of the screen point (sx, sy): the view's pixel centre c
// lands on GL's (x + 0.5, y + 0.5) (a shift by 0.5 - c), rows counted from the tile's bottom.
glm::dvec2 window_of_screen(const View &view, const Tile &tile, double sx, double sy);

// Normalized device coordinates of the screen point (sx, sy) in the tile, computed in double and
// rounded to float once: polygon scan conversion draws with w = 1, so GL interpolates its vertex
// colours linearly in screen space (Gouraud, docs/rendering-model.md (9)).
glm::vec2 ndc_of_screen(const View &view, const Tile &tile, double sx, double sy);

// Clip coordinates of a projected point: orthographic (ndc, 0, 1); perspective (ndc * z, 0, z)
// with z the view depth (> 0), so that GL interpolates varyings perspective-correctly.
glm::vec4 clip_of_screen(const View &view, const Tile &tile, const ScreenPoint &point);

// Sets u_perspective, u_eye, u_target, u_right, u_upward, u_direction, u_pixel_size,
// u_target_distance, u_pixel_center, u_image_size, u_tile_origin, u_tile_height where the program
// has them.
void set_view_uniforms(GLuint program, const View &view, const Tile &tile);

}  // namespace dvr::gl
