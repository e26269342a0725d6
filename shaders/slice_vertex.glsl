// Texture slicing: slice polygon vertices with clip coordinates computed on the CPU (from the
// same projection as the software path) and their world positions, interpolated
// perspective-correctly into the fragment shader as hardware slicing does.
layout(location = 0) in vec4 a_clip;
layout(location = 1) in vec3 a_world;
out vec3 v_world;
void main() {
    gl_Position = a_clip;
    v_world = a_world;
}
