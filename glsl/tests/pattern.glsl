// A deterministic function of the texel index that exercises arithmetic the CPU reproduces exactly
// (integer-derived values and correctly rounded division). Used by the smoke render and engine tests.
vec4 pattern_2d(uvec2 id, uvec2 size) {
    float u = (float(id.x) + 0.5) / float(size.x);
    float v = (float(id.y) + 0.5) / float(size.y);
    float checker = float(((id.x / 8u) + (id.y / 8u)) & 1u);
    return vec4(u, v, 0.25 + 0.5 * checker, 1.0);
}

vec4 pattern_3d(uvec3 id, uvec3 size) {
    return vec4(float(id.x) / float(size.x), float(id.y) / float(size.y), float(id.z) / float(size.z),
                float(id.x + 2u * id.y + 3u * id.z));
}
