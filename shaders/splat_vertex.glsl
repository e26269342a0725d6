// Splatting (preset splatting on backend gl): one screen-aligned quad per voxel, instanced in the
// software's splat order, covering the bounding box of the projected kernel (computed on the CPU,
// with a pixel of margin: fragments whose ray misses the kernel are discarded). The quad's corner
// comes from gl_VertexID (a 4-vertex triangle strip); screen (pixels, row 0 at the top) to NDC of
// the tile with the view's pixel-centre convention, as gl/screen_mapping.h does on the CPU.
layout(location = 0) in vec4 a_box;     // screen x0, y0, x1, y1 (pixels)
layout(location = 1) in vec3 a_centre;  // voxel centre relative to the target (orthographic) or the eye
layout(location = 2) in vec4 a_color;   // transfer function at the voxel value: r, g, b, opacity

uniform vec2 u_image_size;
uniform ivec2 u_tile_origin;
uniform ivec2 u_tile_size;
uniform float u_pixel_center;

flat out vec3 v_centre;
flat out vec4 v_color;

void main() {
    float sx = (gl_VertexID & 1) != 0 ? a_box.z : a_box.x;
    float sy = (gl_VertexID & 2) != 0 ? a_box.w : a_box.y;
    float shift = 0.5 - u_pixel_center;
    vec2 w = vec2(sx - float(u_tile_origin.x) + shift,
                  float(u_tile_origin.y + u_tile_size.y) - sy - shift);
    gl_Position = vec4(2.0 * w / vec2(u_tile_size) - 1.0, 0.0, 1.0);
    v_centre = a_centre;
    v_color = a_color;
}
