// The GLSL ray caster (preset raycast on backend gl): per fragment the ray of docs/rendering-model.md's view
// model (2), samples t_k = t_0 + k*step for t_entry <= t_k < t_exit (6), trilinear through the
// 3D texture, exact transfer function, alpha = 1 - (1 - o)^(step/unit), front-to-back
// compositing in float (5). A volume split into bricks is cast one brick per pass: each pass
// continues from the previous pass's accumulation (u_previous) with the samples in its brick.
// The spec's choices are compiled in (gl/raycaster.cpp prepends the #defines): llvmpipe runs a
// branch on a uniform masked, both sides, per sample; a compiled-out branch costs nothing.
//   DVR_PERSPECTIVE         1: rays from the eye; 0: orthographic
//   DVR_FROM_ENTRY          1: t_0 = t_entry; 0: t_0 = 0 (the eye)
//   DVR_MIDPOINT            1: the midpoint rule (sampling_origin midpoint): t_0 = t_entry + step/2,
//                           the last sample standing for the rest of the ray to its exit
//   DVR_EARLY_TERMINATION   1: stop once acc.a >= u_early_termination
//   DVR_SKIPPING            1: advance across occupancy bricks marked transparent (u_occupancy)
uniform int u_perspective;
uniform vec3 u_eye, u_target, u_right, u_upward, u_direction;
uniform float u_pixel_size, u_target_distance, u_pixel_center;
uniform vec2 u_image_size;
uniform ivec2 u_tile_origin;
uniform int u_tile_height;

uniform vec3 u_box_lower, u_box_upper;      // the volume's box (cell model)
uniform vec3 u_brick_lower, u_brick_upper;  // this pass's brick
uniform vec3 u_texture_scale, u_texture_offset;
uniform float u_step;
uniform int u_sampling_from_entry;          // 1: t_0 = t_entry (or t_entry + step/2); 0: t_0 = 0 (the eye)
uniform float u_eye_phase;                  // orthographic: D - step floor(D / step), D = |target - eye|
uniform float u_early_termination;          // with DVR_EARLY_TERMINATION
uniform int u_has_previous;
uniform sampler2D u_previous;

// DVR_SKIPPING: the occupancy grid of shaders/occupancy.glsl (prepended).

out vec4 o_color;

// [t0, t1] of the ray in the box, t0 clamped to t_min (the eye plane); false if missed or empty
// (as core/view.cpp).
bool intersect_box(vec3 o, vec3 d, vec3 lower, vec3 upper, float t_min, out float t0, out float t1) {
    t0 = -3.0e38;
    t1 = 3.0e38;
    for (int a = 0; a < 3; ++a) {
        if (d[a] == 0.0) {
            if (o[a] < lower[a] || o[a] > upper[a]) return false;
            continue;
        }
        float inv = 1.0 / d[a];
        float ta = (lower[a] - o[a]) * inv, tb = (upper[a] - o[a]) * inv;
        t0 = max(t0, min(ta, tb));
        t1 = min(t1, max(ta, tb));
    }
    t0 = max(t0, t_min);
    return t1 > t0;
}

// The length sample k stands for: the step; under the midpoint rule, for the last sample (the next
// one at or past the ray's exit), the rest of the ray, from half a step before it (docs/rendering-model.md (6)).
float sample_length(float t0, int k, float t_entry, float t_exit) {
#if DVR_MIDPOINT
    if (!(t0 + float(k + 1) * u_step < t_exit)) return t_exit - max(t0 + float(k) * u_step - 0.5 * u_step, t_entry);
#endif
    return u_step;
}

// acc with sample k at p composited behind it, front to back in float (5).
vec4 composite_sample(vec4 acc, vec3 p, float t0, int k, float t_entry, float t_exit) {
    vec4 c = classify_sample(p * u_texture_scale + u_texture_offset, sample_length(t0, k, t_entry, t_exit));
    acc.rgb += (1.0 - acc.a) * c.rgb;
    acc.a += (1.0 - acc.a) * c.a;
    return acc;
}

void main() {
    ivec2 f = ivec2(gl_FragCoord.xy);
    vec4 acc = u_has_previous != 0 ? texelFetch(u_previous, f, 0) : vec4(0.0);
    o_color = acc;
    float sx = float(u_tile_origin.x + f.x) + u_pixel_center;
    float sy = float(u_tile_origin.y + (u_tile_height - 1 - f.y)) + u_pixel_center;
    vec3 q = u_target + (sx - 0.5 * u_image_size.x) * u_pixel_size * u_right +
             (0.5 * u_image_size.y - sy) * u_pixel_size * u_upward;
    // Orthographic rays are parametrised from q, on the plane through the target, and t here is
    // the distance from the eye plane minus D = |target - eye|: float positions then carry an
    // error of the volume's size times 2^-24, not of D (a far eye would move samples by D 2^-24).
    vec3 origin, dir;
    float t_min, t0_eye;
#if DVR_PERSPECTIVE
    origin = u_eye;
    dir = normalize(q - u_eye);
    t_min = 0.0;
    t0_eye = 0.0;
#else
    dir = u_direction;
    origin = q;
    t_min = -u_target_distance;
    t0_eye = -u_eye_phase;  // a multiple of the step from the eye plane, near q
#endif
    float t_entry, t_exit, b_entry, b_exit;
    if (!intersect_box(origin, dir, u_box_lower, u_box_upper, t_min, t_entry, t_exit)) return;
    if (!intersect_box(origin, dir, u_brick_lower, u_brick_upper, t_min, b_entry, b_exit)) return;
#if DVR_FROM_ENTRY
    float t0 = t_entry;
#else
    float t0 = t0_eye;
#endif
#if DVR_MIDPOINT
    t0 = t_entry + 0.5 * min(u_step, t_exit - t_entry);  // a chord shorter than the step: its midpoint
#endif
    float lo = max(t_entry, b_entry), hi = min(t_exit, b_exit);
    // The first k with t_k >= lo (ceil, then corrected for rounding).
    int k = int(max(0.0, ceil((lo - t0) / u_step)));
    while (k > 0 && t0 + float(k - 1) * u_step >= lo) --k;
    while (t0 + float(k) * u_step < lo) ++k;
#if DVR_SKIPPING
    // Skipping changes no sample position (t_k = t0 + k step throughout) and passes over only
    // samples that would add 0. The outer loop tests one brick per pass: across a transparent one
    // it advances k, in an occupied one the inner loop takes the brick's samples with no brick
    // test among them (llvmpipe runs an if-block on every sample, masked, whether or not a lane
    // takes it: a test inside the sample loop cost as much as the samples it skipped).
    // A brick's exit along each axis: (bound - origin) / d, as (bound - origin) * inv; an axis the
    // ray does not move along never bounds it. Rounding moves an exit by far less than the one
    // layer of points the occupancy test adds around each brick.
    vec3 inv = vec3(dir.x != 0.0 ? 1.0 / dir.x : 0.0, dir.y != 0.0 ? 1.0 / dir.y : 0.0,
                    dir.z != 0.0 ? 1.0 / dir.z : 0.0);
    vec3 far_side = step(vec3(0.0), dir);  // 1 where the ray leaves through the upper bound
    for (;;) {
#if DVR_EARLY_TERMINATION
        if (acc.a >= u_early_termination) break;
#endif
        float t = t0 + float(k) * u_step;
        if (t >= hi) break;
        vec3 p = origin + t * dir;
        ivec3 b = brick_of(p);
        vec3 bound = u_occupancy_origin + (vec3(b) + far_side) * u_occupancy_size;
        vec3 exits = mix(vec3(3.0e38), (bound - origin) * inv, notEqual(dir, vec3(0.0)));
        float t_leave = min(exits.x, min(exits.y, exits.z));
        if (brick_transparent(b)) {
            // The first k with t_k >= t_leave; at least one sample on (this one is in the brick).
            k = max(k + 1, int(ceil((t_leave - t0) / u_step)));
            continue;
        }
        // This sample, then each one before t_leave (the outer loop repeats the tests that end
        // the inner one and finds the same t and p).
        for (;;) {
            acc = composite_sample(acc, p, t0, k, t_entry, t_exit);
            ++k;
#if DVR_EARLY_TERMINATION
            if (acc.a >= u_early_termination) break;
#endif
            t = t0 + float(k) * u_step;
            if (t >= hi || t >= t_leave) break;
            p = origin + t * dir;
        }
    }
#else
    for (;;) {
#if DVR_EARLY_TERMINATION
        if (acc.a >= u_early_termination) break;
#endif
        float t = t0 + float(k) * u_step;
        if (t >= hi) break;
        vec3 p = origin + t * dir;
        acc = composite_sample(acc, p, t0, k, t_entry, t_exit);
        ++k;
    }
#endif
    o_color = acc;
}
