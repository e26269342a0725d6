// Coherent projection: the Gouraud-interpolated associated colour of the cell's polygon, clamped
// to [0, 1] as the software compositor clamps it, blended front to back "under"
// (glBlendFunc(GL_ONE_MINUS_DST_ALPHA, GL_ONE)).
in vec4 v_rgba;
out vec4 o_color;

void main() { o_color = clamp(v_rgba, 0.0, 1.0); }
