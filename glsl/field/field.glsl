// The quadric field as the tracers and the builder see it: grid geometry, encoding, lookups.
// Needs: render_interface.h (FieldParams) and a `field_params` uniform of that type declared by the
// including shader; field_nearest / field_distance also need a readonly rgba32f image3D `field_image`.
#ifndef QT_FIELD_FIELD_GLSL
#define QT_FIELD_FIELD_GLSL

// Centre of grid point i.
vec3 field_point(uvec3 i) {
    return field_params.lo.xyz + (vec3(i) + 0.5) * field_params.lo.w;
}

// Length unit of the quadric at a grid point whose stored distance is d (FieldParams.tuning.y):
// 1 in world units (the paper), or d (scale-free: the nearest surface point is at distance 1 in
// every cell), floored at 1 % of a cell so that cells on the surface stay finite.
float field_quadric_unit(float d) {
    return field_params.tuning.y > 0.5 ? max(abs(d), 0.01 * field_params.lo.w) : 1.0;
}

// Storage: (d, (2 + k) n). A zero vector means "no quadric at this grid point".
vec4 field_encode(float d, float k, vec3 n, bool valid) {
    return vec4(d, valid ? (2.0 + k) * n : vec3(0.0));
}

struct FieldSample {
    vec3 pivot;   // the grid point
    float d;      // SDF at the grid point
    vec3 n;       // quadric axis (unit), towards the surface
    float k;      // quadric shape
    bool valid;   // a usable quadric is stored
};

FieldSample field_decode(vec3 pivot, vec4 texel) {
    FieldSample s;
    s.pivot = pivot;
    s.d = texel.x;
    float len = length(texel.yzw);
    s.valid = len >= 0.5;
    s.n = s.valid ? texel.yzw / len : vec3(0.0, 0.0, 1.0);
    s.k = clamp(len - 2.0, -1.0, 1.0);
    return s;
}

#ifdef QT_FIELD_READ
// The grid point nearest to p (clamped to the grid), as the paper's tracer queries it.
FieldSample field_nearest(vec3 p) {
    vec3 g = (p - field_params.lo.xyz) / field_params.lo.w - 0.5;
    uvec3 i = uvec3(clamp(round(g), vec3(0.0), vec3(field_params.res.xyz) - 1.0));
    return field_decode(field_point(i), imageLoad(field_image, ivec3(i)));
}

// Distance from p to the grid's box (0 inside).
float field_box_distance(vec3 p) {
    vec3 lo = field_params.lo.xyz;
    vec3 hi = lo + vec3(field_params.res.xyz) * field_params.lo.w;
    return length(max(max(lo - p, p - hi), 0.0));
}

// Trilinear interpolation of the stored distances (configuration (ii) of the paper traces this).
// Outside the grid points' hull the sample is clamped to the border and the distance to the box is
// added, which stays a lower bound there (the box contains the whole solid).
float field_distance(vec3 p) {
    vec3 g = clamp((p - field_params.lo.xyz) / field_params.lo.w - 0.5, vec3(0.0), vec3(field_params.res.xyz) - 1.0);
    ivec3 i0 = ivec3(min(floor(g), vec3(field_params.res.xyz) - 2.0));
    i0 = max(i0, ivec3(0));
    vec3 f = clamp(g - vec3(i0), 0.0, 1.0);
    ivec3 top = ivec3(field_params.res.xyz) - 1;
    float c[8];
    for (int j = 0; j < 8; ++j) {
        ivec3 o = ivec3(j & 1, (j >> 1) & 1, (j >> 2) & 1);
        c[j] = imageLoad(field_image, min(i0 + o, top)).x;
    }
    float x00 = mix(c[0], c[1], f.x), x10 = mix(c[2], c[3], f.x);
    float x01 = mix(c[4], c[5], f.x), x11 = mix(c[6], c[7], f.x);
    return mix(mix(x00, x10, f.y), mix(x01, x11, f.y), f.z) + field_box_distance(p);
}
#endif

#endif
