#include "gl/screen_mapping.h"

namespace dvr::gl {

glm::dvec2 window_of_screen(const View &view, const Tile &tile, double sx, double sy) {
    double shift = 0.5 - view.pixel_center;
    return {sx - tile.x0 + shift, (tile.y0 + tile.height) - sy - shift};
}

glm::vec2 ndc_of_screen(const View &view, const Tile &tile, double sx, double sy) {
    glm::dvec2 w = window_of_screen(view, tile, sx, sy);
    return glm::vec2(glm::dvec2(2.0 * w.x / tile.width - 1.0, 2.0 * w.y / tile.height - 1.0));
}

glm::vec4 clip_of_screen(const View &view, const Tile &tile, const ScreenPoint &point) {
    glm::dvec2 w = window_of_screen(view, tile, point.x, point.y);
    glm::dvec2 ndc(2.0 * w.x / tile.width - 1.0, 2.0 * w.y / tile.height - 1.0);
    if (view.projection == Projection::orthographic) return glm::vec4(glm::vec2(ndc), 0.0f, 1.0f);
    double z = point.view_depth;
    return glm::vec4(float(ndc.x * z), float(ndc.y * z), 0.0f, float(z));
}

void set_view_uniforms(GLuint program, const View &view, const Tile &tile) {
    auto vec3 = [&](const char *name, const glm::dvec3 &v) {
        glUniform3f(glGetUniformLocation(program, name), float(v.x), float(v.y), float(v.z));
    };
    glUniform1i(glGetUniformLocation(program, "u_perspective"), view.projection == Projection::perspective);
    vec3("u_eye", view.eye);
    vec3("u_target", view.target);
    vec3("u_right", view.right());
    vec3("u_upward", view.upward());
    vec3("u_direction", view.direction());
    glUniform1f(glGetUniformLocation(program, "u_pixel_size"), float(view.pixel_size()));
    glUniform1f(glGetUniformLocation(program, "u_target_distance"), float(view.target_distance()));
    glUniform1f(glGetUniformLocation(program, "u_pixel_center"), float(view.pixel_center));
    glUniform2f(glGetUniformLocation(program, "u_image_size"), float(view.width), float(view.height));
    glUniform2i(glGetUniformLocation(program, "u_tile_origin"), tile.x0, tile.y0);
    glUniform1i(glGetUniformLocation(program, "u_tile_height"), tile.height);
}

}  // namespace dvr::gl
