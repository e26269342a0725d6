// Coherent projection (polygon scan conversion, docs/rendering-model.md (9)): the vertices of the triangles of each
// cell's projected polygons, positioned on the CPU (NDC from the double screen position, w = 1,
// so the colour is interpolated linearly in screen space: Gouraud) with their associated RGBA.
// The record attributes (a_screen .. a_thickness) are passed through unchanged, so transform
// feedback captures exactly what GL received (float32) for verification against the software.
layout(location = 0) in vec2 a_position;  // normalized device coordinates in the tile
layout(location = 1) in vec4 a_rgba;      // associated vertex colour
layout(location = 2) in vec2 a_screen;    // screen position (pixels, row 0 at the top)
layout(location = 3) in vec2 a_t;         // t_front, t_back
layout(location = 4) in vec2 a_data;      // data_front, data_back
layout(location = 5) in float a_thickness;

out vec4 v_rgba;
out vec2 r_screen;
out vec2 r_t;
out vec2 r_data;
out float r_thickness;
out vec4 r_rgba;

void main() {
    gl_Position = vec4(a_position, 0.0, 1.0);
    v_rgba = a_rgba;
    r_screen = a_screen;
    r_t = a_t;
    r_data = a_data;
    r_thickness = a_thickness;
    r_rgba = a_rgba;
}
