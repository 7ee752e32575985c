// Evaluates the scene at a list of points: the shader behind scenegen's compile test (every
// generated scene.glsl compiles, in float and in double) and the GPU-vs-CPU comparison.
//   binding 0: vec4 points[]   (xyz used)
//   binding 1: vec4 values[]   x = float sdf, yzw = sdf_color
//   binding 2: double values64[] (only with QTRACE_FLOAT64) = double sdf at the same point
#version 460
#extension GL_GOOGLE_include_directive : require

layout(local_size_x = 64) in;

layout(std430, set = 0, binding = 0) readonly buffer Points { vec4 points[]; };
layout(std430, set = 0, binding = 1) writeonly buffer Values { vec4 values[]; };
#ifdef QTRACE_FLOAT64
layout(std430, set = 0, binding = 2) writeonly buffer Values64 { double values64[]; };
#endif
layout(push_constant) uniform Params { uint count; } params;

#include "scene_api.glsl"

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= params.count) return;
    vec3 p = points[i].xyz;
    values[i] = vec4(sdf(p), sdf_color(p));
#ifdef QTRACE_FLOAT64
    values64[i] = sdf(dvec3(p));
#endif
}
