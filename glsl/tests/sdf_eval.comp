#version 460
// Test shader: evaluates the scene SDF (float32, and float64 when QTRACE_FLOAT64 is defined) at
// points from a buffer, so tests can compare it with scenegen's CPU reference. With QT_EVAL_COLOR
// also the colour (binding 2). With QT_PRUNE the scene comes from the tape interpreter.
#extension GL_GOOGLE_include_directive : require
#include "scene_api.glsl"

layout(local_size_x = 64) in;
layout(binding = 0, std430) readonly buffer Points { vec4 points[]; };
layout(binding = 1, std430) writeonly buffer Values { vec2 values[]; };  // x: float32 sdf, y: float64 sdf rounded
#ifdef QT_EVAL_COLOR
layout(binding = 2, std430) writeonly buffer Colors { vec4 colors[]; };
#endif
layout(push_constant) uniform Push { uvec4 count; } push;

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= push.count.x) return;
    vec3 p = points[i].xyz;
    float f32 = sdf(p);
#ifdef QTRACE_FLOAT64
    float f64 = float(sdf(dvec3(p)));
#else
    float f64 = f32;
#endif
    values[i] = vec2(f32, f64);
#ifdef QT_EVAL_COLOR
    colors[i] = vec4(sdf_color(p), 0.0);
#endif
}
