// Classification shared by the ray caster and texture slicing (docs/rendering-model.md (3), (4)).
// The transfer function is evaluated exactly from its control points (two 1D textures read with
// texelFetch): piecewise linear, held constant beyond the ends, the later point of a step holding
// at its scalar -- the rule of core/transfer_function.cpp. A program may instead define
// DVR_TF_COMPILED and its own tf_evaluate with the points as constants (gl/compiled_transfer_function.h).
uniform sampler1D u_tf_scalars;  // R32F: control point scalars, sorted
uniform sampler1D u_tf_values;   // RGBA32F: (r, g, b, opacity)
uniform int u_tf_count;
uniform float u_unit;            // opacity_unit_length (world units)

uniform sampler3D u_volume;      // R32F scalar or RGBA32F pre-classified colour
// 0 data, 1 colour (associated), 2 colour (separate): compiled in where a program defines
// DVR_INTERPOLATION (the ray caster), else a uniform.
#ifdef DVR_INTERPOLATION
const int u_interpolation = DVR_INTERPOLATION;
#else
uniform int u_interpolation;
#endif

#ifndef DVR_TF_COMPILED
vec4 tf_evaluate(float f) {
    if (u_tf_count <= 0) return vec4(0.0);
    // i = the last control point with scalar <= f (upper bound - 1).
    int lo = 0, hi = u_tf_count;
    while (lo < hi) {
        int mid = (lo + hi) / 2;
        if (f < texelFetch(u_tf_scalars, mid, 0).r)
            hi = mid;
        else
            lo = mid + 1;
    }
    int i = lo - 1;
    if (i < 0) return texelFetch(u_tf_values, 0, 0);
    if (i + 1 >= u_tf_count) return texelFetch(u_tf_values, u_tf_count - 1, 0);
    float sa = texelFetch(u_tf_scalars, i, 0).r, sb = texelFetch(u_tf_scalars, i + 1, 0).r;
    vec4 va = texelFetch(u_tf_values, i, 0), vb = texelFetch(u_tf_values, i + 1, 0);
    float w = (f - sa) / (sb - sa);  // sb > sa: i is the last point <= f < sb
    return va + (vb - va) * w;
}
#endif

// Opacity of a segment of length L for the unit-slab opacity o: 1 - (1 - o)^(L / unit), with
// the model's limits (o = 1 gives 1 for L > 0; L = 0 gives 0).
float segment_alpha(float o, float L) {
    if (L <= 0.0 || o <= 0.0) return 0.0;
    if (o >= 1.0) return 1.0;
    return 1.0 - exp2(log2(1.0 - o) * (L / u_unit));
}

// The associated (premultiplied) RGBA of one sample at texture coordinate tc standing for a
// segment of length L.
vec4 classify_sample(vec3 tc, float L) {
    vec3 rgb;
    float o;
    if (u_interpolation == 0) {
        vec4 c = tf_evaluate(textureLod(u_volume, tc, 0.0).r);
        rgb = c.rgb;
        o = c.a;
    } else {
        vec4 s = textureLod(u_volume, tc, 0.0);
        o = s.a;
        if (u_interpolation == 1)
            rgb = o > 0.0 ? s.rgb / o : vec3(0.0);
        else
            rgb = s.rgb;
    }
    float alpha = segment_alpha(o, L);
    return vec4(rgb * alpha, alpha);
}
