#version 460
// Engine test: fills a 3D rgba32f storage image with pattern_3d.
#extension GL_GOOGLE_include_directive : require
#include "pattern.glsl"

layout(local_size_x = 4, local_size_y = 4, local_size_z = 4) in;
layout(binding = 0, rgba32f) uniform writeonly image3D out_image;
layout(push_constant) uniform Push { uvec4 size; } push;

void main() {
    uvec3 id = gl_GlobalInvocationID;
    if (any(greaterThanEqual(id, push.size.xyz))) return;
    imageStore(out_image, ivec3(id), pattern_3d(id, push.size.xyz));
}
