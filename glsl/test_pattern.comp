#version 460
// Smoke test pattern: a known analytic function of the pixel position, written to an rgba32f image.
// The same function is evaluated on the CPU by tests/engine (pattern_value in engine_test.cpp).
#extension GL_GOOGLE_include_directive : require
#include "tests/pattern.glsl"

layout(local_size_x = 8, local_size_y = 8, local_size_z = 1) in;
layout(binding = 0, rgba32f) uniform writeonly image2D out_image;
layout(push_constant) uniform Push { uvec4 size; } push;

void main() {
    uvec2 id = gl_GlobalInvocationID.xy;
    if (id.x >= push.size.x || id.y >= push.size.y) return;
    imageStore(out_image, ivec2(id), pattern_2d(id, push.size.xy));
}
