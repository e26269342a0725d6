// Texture slicing (preset volume_texture on backend gl): one sample per fragment of a slice
// polygon, a plane perpendicular to d at view depth k*step; the sample stands for step along d,
// i.e. step / cos(theta) along a perspective ray (opacity_correction per_ray) or step (none).
// Blended front to back by glBlendFunc(GL_ONE_MINUS_DST_ALPHA, GL_ONE) ("under").
uniform int u_perspective;
uniform int u_per_ray;
uniform vec3 u_eye, u_direction;
uniform vec3 u_texture_scale, u_texture_offset;
uniform float u_step;

in vec3 v_world;
out vec4 o_color;

void main() {
    float L = u_step;
    if (u_perspective != 0 && u_per_ray != 0) {
        vec3 dir = normalize(v_world - u_eye);
        L = u_step / dot(dir, u_direction);
    }
    o_color = classify_sample(v_world * u_texture_scale + u_texture_offset, L);
}
