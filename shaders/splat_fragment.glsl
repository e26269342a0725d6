// Splatting: per fragment, the pixel's ray of docs/rendering-model.md (2) and its distance rho from
// the voxel centre in voxel units (u0 = S^-1 (o - c), w = S^-1 d, rho = |u0 x w| / |w|); the
// footprint F(rho) / |w| (world length) from the radial table (linear in rho, as
// software/splat_kernel.h's FootprintTable) or in closed form (exact); alpha = 1 - (1 - o)^(F /
// unit) = 1 - exp(-tau F), colour premultiplied, blended front to back "under".
uniform int u_perspective;
uniform vec3 u_target_to_eye;  // eye - target
uniform vec3 u_right, u_upward, u_direction;
uniform float u_pixel_size, u_pixel_center;
uniform vec2 u_image_size;
uniform ivec2 u_tile_origin;
uniform ivec2 u_tile_size;
uniform vec3 u_inverse_spacing;
uniform float u_radius, u_sigma, u_normalisation;
uniform int u_exact;
uniform sampler1D u_table;  // R32F: F(R n / (size - 1)), n = 0 .. size - 1
uniform int u_table_size;

flat in vec3 v_centre;
flat in vec4 v_color;
out vec4 o_color;

// erf for x >= 0: Abramowitz & Stegun 7.1.26 (absolute error below 1.5e-7).
float erf_positive(float x) {
    float t = 1.0 / (1.0 + 0.3275911 * x);
    float p = t * (0.254829592 + t * (-0.284496736 + t * (1.421413741 + t * (-1.453152027 + t * 1.061405429))));
    return 1.0 - p * exp(-x * x);
}

float footprint(float rho) {
    if (!(rho < u_radius)) return 0.0;
    if (u_exact != 0) {
        float a = sqrt((u_radius - rho) * (u_radius + rho));
        return u_normalisation * exp(-rho * rho / (2.0 * u_sigma * u_sigma)) * 2.5066282746 * u_sigma *
               erf_positive(a / (1.4142135624 * u_sigma));
    }
    float p = rho * float(u_table_size - 1) / u_radius;
    int n = min(int(p), u_table_size - 2);
    float w = p - float(n);
    float f0 = texelFetch(u_table, n, 0).r, f1 = texelFetch(u_table, n + 1, 0).r;
    return f0 + (f1 - f0) * w;
}

void main() {
    ivec2 f = ivec2(gl_FragCoord.xy);
    float sx = float(u_tile_origin.x + f.x) + u_pixel_center;
    float sy = float(u_tile_origin.y + (u_tile_size.y - 1 - f.y)) + u_pixel_center;
    // q - target, the pixel's point on the image plane relative to the target.
    vec3 q = (sx - 0.5 * u_image_size.x) * u_pixel_size * u_right +
             (0.5 * u_image_size.y - sy) * u_pixel_size * u_upward;
    vec3 u0, w;
    if (u_perspective != 0) {
        // Ray from the eye; v_centre = c - eye.
        w = normalize(q - u_target_to_eye) * u_inverse_spacing;
        u0 = -v_centre * u_inverse_spacing;
    } else {
        // Any point of the ray will do for rho: q itself; v_centre = c - target.
        w = u_direction * u_inverse_spacing;
        u0 = (q - v_centre) * u_inverse_spacing;
    }
    vec3 perpendicular = cross(u0, w);
    float w2 = dot(w, w);
    float rho = sqrt(dot(perpendicular, perpendicular) / w2);
    if (!(rho < u_radius)) discard;
    float F = footprint(rho) / sqrt(w2);
    float alpha = segment_alpha(v_color.a, F);
    o_color = vec4(v_color.rgb * alpha, alpha);
}
