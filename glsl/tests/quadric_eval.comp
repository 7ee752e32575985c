#version 460
// Test shader: evaluates the functions of quadric/quadric.glsl for inputs from a buffer, so that
// tests/quadric/quadric_math_test.cpp can compare them with its double-precision oracle.
#extension GL_GOOGLE_include_directive : require
#include "quadric/quadric.glsl"

layout(local_size_x = 64) in;

struct QuadricCase {
    vec4 kq;  // x: k, y: qx, z: qy (inputs of quadric_k_for_point), w: c = dot(v, n) of a ray from the pivot
    vec4 n;   // xyz: unit axis
    vec4 q;   // xyz: point relative to the pivot
    vec4 v;   // xyz: unit ray direction
};
struct QuadricResult {
    vec4 r;     // x: quadric_in_empty_side(k, n, q) (0/1), y: quadric_step(k, n, q, v),
                // z: quadric_k_for_point(qx, qy), w: quadric_in_empty_side(kb, n, q) (0/1)
    vec4 coef;  // xyz: quadric_coefficients(k), w: kb = quadric_k_for_point of q itself
    vec4 ray;   // x: quadric_k_floor_ahead(c), y: quadric_k_reach_behind(c, k), zw: unused
};
layout(binding = 0, std430) readonly buffer Cases { QuadricCase cases[]; };
layout(binding = 1, std430) writeonly buffer Results { QuadricResult results[]; };
layout(push_constant) uniform Push { uvec4 count; } push;

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= push.count.x) return;
    QuadricCase c = cases[i];
    float k = c.kq.x;
    vec3 n = c.n.xyz, q = c.q.xyz;
    bool side = quadric_in_empty_side(k, n, q);
    float step = quadric_step(k, n, q, c.v.xyz);
    float kp = quadric_k_for_point(c.kq.y, c.kq.z);
    // The quadric builder's use: (qx, qy) from q and n, then the check that the hit is kept out of E.
    float qy = dot(q, n);
    float qx = sqrt(max(dot(q, q) - qy * qy, 0.0));
    float kb = quadric_k_for_point(qx, qy);
    bool side_b = quadric_in_empty_side(kb, n, q);
    results[i].r = vec4(side ? 1.0 : 0.0, step, kp, side_b ? 1.0 : 0.0);
    results[i].coef = vec4(quadric_coefficients(k), kb);
    results[i].ray = vec4(quadric_k_floor_ahead(c.kq.w), quadric_k_reach_behind(c.kq.w, k), 0.0, 0.0);
}
