#version 460
// The render pass: one invocation per pixel of one tile; traces the camera ray with the tracer chosen
// at compile time and writes the AOV, normal and (optionally) shaded colour images.
//
// The tracer is chosen at compile time: the host supplies "method.glsl", generated from the method
// table (render/methods.def), which includes the tracer's file from glsl/tracers/ and defines QT_TRACE
// as its entry point, TraceResult QT_TRACE(Ray, TraceParams). Other defines from the host:
//   QT_USES_FIELD    the method reads the quadric field (built by field/build_field.comp)
//   QTRACE_FLOAT64   the scene is also available as `double sdf(dvec3)` (the float64 ground truth)
//   QT_PRUNE         the scene is evaluated by the tape interpreter (prune/tape.glsl, through
//                    scene_api.glsl), and the leaves it evaluates are counted per pixel
// Specialization constants: QT_SPEC_RELAX_OMEGA (1.6), QT_SPEC_ENHANCED_OMEGA (0.95), QT_SPEC_OUTPUTS
// (true; false compiles the trace-only pass of the timed frames, which writes the depth alone).
// Inputs: RenderParams push constants and the scene, `scene_api.glsl` (float sdf(vec3),
// vec3 sdf_color(vec3), double sdf(dvec3) under QTRACE_FLOAT64). Contract: render_interface.h.
// Tracer conventions (tolerance, status, iteration and evaluation counts): tracers/common.glsl and
// docs/tracers.md.
#extension GL_GOOGLE_include_directive : require

#include "render_interface.h"
#include "scene_api.glsl"
#include "tracers/common.glsl"

#ifdef QT_USES_FIELD
// The quadric field (built by field/build_field.comp) and its parameters.
layout(set = 0, binding = QT_BINDING_FIELD, rgba32f) uniform readonly image3D field_image;
layout(set = 0, binding = QT_BINDING_FIELD_PARAMS, std140) uniform FieldUniform { FieldParams field_params; };
#define QT_FIELD_READ
#include "field/field.glsl"
#include "quadric/quadric.glsl"
#endif

#include "method.glsl"

layout(local_size_x = QT_RENDER_GROUP_X, local_size_y = QT_RENDER_GROUP_Y, local_size_z = 1) in;

layout(push_constant, std430) uniform RenderPush {
    RenderParams params;
};

layout(set = 0, binding = QT_BINDING_COLOR, rgba8) uniform writeonly image2D color_image;
layout(set = 0, binding = QT_BINDING_AOV, rgba32f) uniform writeonly image2D aov_image;
layout(set = 0, binding = QT_BINDING_NORMAL, rgba32f) uniform writeonly image2D normal_image;
layout(set = 0, binding = QT_BINDING_TIMED_DEPTH, r32f) uniform writeonly image2D timed_depth_image;
#if defined(QT_PRUNE) || defined(QT_GUARDS)
layout(set = 0, binding = QT_BINDING_LEAVES, r32f) uniform writeonly image2D leaves_image;
#endif

#define QT_INF uintBitsToFloat(0x7f800000u)  // +inf

// False in the pipeline of the timed frames: the AOV, the normals, the shading and the leaves count
// are then not part of its code (it writes the depth alone). Lavapipe runs the code of a branch that
// no lane takes (masked), so a branch on the push constant's flags alone left 7 SDF evaluations per
// pixel in every timed frame.
layout(constant_id = QT_SPEC_OUTPUTS) const bool qt_spec_outputs = true;
// False in the pipeline that writes the outputs of the pixels whose rays cannot meet the scene's box
// (the renderer finds them on the CPU; the timed frames fill their depth image with misses instead
// and launch no invocation for those pixels): it holds no tracer. Lavapipe runs every loop's body at
// least once, even with no lane in it, so in the tracing pipeline each SIMD group of such pixels
// would still pay one trip of the tracer's loop, an SDF evaluation (docs/tracers.md, "Pixels whose
// rays miss the box").
layout(constant_id = QT_SPEC_TRACE) const bool qt_spec_trace = true;

// Normals: central differences with h = max(QT_NORMAL_H_CONE * t * pixel_radius,
// QT_NORMAL_H_FLOOR_REL * scene_size): about the pixel footprint at the hit, so that float32 noise
// (h >> ULP(p)) and sub-pixel detail do not show.
#define QT_NORMAL_H_CONE 1.0
#define QT_NORMAL_H_FLOOR_REL 1.0e-5

// Shading: a key light fixed relative to the camera (above, left of and behind the eye; `to_light`
// below), Lambert diffuse plus a constant ambient term, in linear space; the scene colours are
// sRGB-encoded and the rgba8 image holds sRGB-encoded values.
#define QT_KEY_RIGHT (-0.45)
#define QT_KEY_UP 0.65
#define QT_KEY_BACK 0.61
#define QT_AMBIENT 0.18
#define QT_DIFFUSE 0.82
const vec3 QT_SKY_TOP = vec3(0.32, 0.45, 0.62);     // background at the top (sRGB)
const vec3 QT_SKY_BOTTOM = vec3(0.80, 0.83, 0.86);  // background at the bottom (sRGB)

// Ray vs the scene's bounding box (slab test). Returns false if the ray misses the box or the box lies
// behind the origin; a direction component of (almost) zero is a slab the ray is either always in or
// never in, decided by the origin, so no 0 * inf = NaN arises.
bool clip_to_box(vec3 o, vec3 d, vec3 lo, vec3 hi, out float t_enter, out float t_exit) {
    t_enter = -QT_INF;
    t_exit = QT_INF;
    for (int a = 0; a < 3; ++a) {
        if (abs(d[a]) < 1.0e-20) {
            if (o[a] < lo[a] || o[a] > hi[a]) return false;
            continue;
        }
        float inv = 1.0 / d[a];
        float t0 = (lo[a] - o[a]) * inv;
        float t1 = (hi[a] - o[a]) * inv;
        t_enter = max(t_enter, min(t0, t1));
        t_exit = min(t_exit, max(t0, t1));
    }
    return t_enter <= t_exit && t_exit >= 0.0;
}

vec3 srgb_to_linear(vec3 c) {
    c = clamp(c, 0.0, 1.0);
    return mix(c / 12.92, pow((c + 0.055) / 1.055, vec3(2.4)), greaterThan(c, vec3(0.04045)));
}

vec3 linear_to_srgb(vec3 c) {
    c = clamp(c, 0.0, 1.0);
    return mix(c * 12.92, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, greaterThan(c, vec3(0.0031308)));
}

// Unit normal from the central-difference gradient of sdf (6 evaluations, not counted in the AOV).
// The evaluations run in a loop, so that the pass holds one copy of the scene's code for them, not
// six (inlined scenes JIT in time that grows with their code). Per axis a the gradient is
// sdf(p + h e_a) - sdf(p - h e_a), summed from 0 in that order, so it is exactly that difference.
vec3 surface_normal(vec3 p, float h, vec3 view_dir) {
    vec3 g = vec3(0.0);
    for (uint k = 0u; k < 6u; ++k) {
        uint axis = k >> 1u;
        float side = (k & 1u) == 0u ? 1.0 : -1.0;
        vec3 e = vec3(0.0);
        e[axis] = side * h;
        g[axis] += side * sdf(p + e);
    }
    float len = length(g);
    // A flat (or non-finite) difference has no direction: face the viewer.
    if (!(len > 0.0) || isinf(len)) return -view_dir;
    return g / len;
}

void main() {
    // Consecutive invocations cover a compact block of pixels, not a row: lavapipe runs 8 of them as
    // the lanes of one SIMD group, whose loops last as long as their slowest lane, and rays of a
    // 4 x 2 block agree more in their step counts and cells than rays of an 8 x 1 row.
    const uint blocks_x = QT_RENDER_GROUP_X / QT_RENDER_BLOCK_X;
    const uint block_size = QT_RENDER_BLOCK_X * QT_RENDER_BLOCK_Y;
    uint block = gl_LocalInvocationIndex / block_size, lane = gl_LocalInvocationIndex % block_size;
    uvec2 local = uvec2(block % blocks_x, block / blocks_x) * uvec2(QT_RENDER_BLOCK_X, QT_RENDER_BLOCK_Y) +
                  uvec2(lane % QT_RENDER_BLOCK_X, lane / QT_RENDER_BLOCK_X);
    uvec2 pixel = params.image.zw + gl_WorkGroupID.xy * uvec2(QT_RENDER_GROUP_X, QT_RENDER_GROUP_Y) + local;
    if (pixel.x >= (params.control.w & 0xffffu) || pixel.y >= (params.control.w >> 16u)) return;
    ivec2 texel = ivec2(pixel);

    // Camera ray (docs/tracers.md, "Camera"; y = 0 is the top row).
    float width = float(params.image.x);
    float height = float(params.image.y);
    float tan_half_fov = params.eye.w;
    float aspect = params.right.w;
    float sx = (2.0 * (float(pixel.x) + 0.5) / width - 1.0) * tan_half_fov * aspect;
    float sy = (1.0 - 2.0 * (float(pixel.y) + 0.5) / height) * tan_half_fov;
    Ray ray;
    ray.o = params.eye.xyz;
    ray.d = normalize(params.forward.xyz + sx * params.right.xyz + sy * params.up.xyz);

    float pixel_radius = params.up.w;
    float scene_size = params.bounds_lo.w;

    // The marched segment: the ray inside the scene's box, from the eye on, up to the far limit.
    TraceResult result = qt_result(QT_INF, 0u, 0u, QT_STATUS_MISS);
    float t_enter, t_exit;
    bool in_box = clip_to_box(ray.o, ray.d, params.bounds_lo.xyz, params.bounds_hi.xyz, t_enter, t_exit);
    bool from_eye = params.control.z == QT_START_CAMERA;
    if (qt_spec_trace && (in_box || from_eye)) {
        TraceParams tp;
        tp.t_min = from_eye ? 0.0 : max(t_enter, 0.0);
        tp.t_max = in_box ? min(t_exit, params.bounds_hi.w) : params.bounds_hi.w;
        tp.pixel_radius = pixel_radius;
        tp.max_iterations = params.control.x;
        tp.scene_size = scene_size;
        if (tp.t_min <= tp.t_max) result = QT_TRACE(ray, tp);
    }

    bool on_surface = result.status != QT_STATUS_MISS;  // HIT or UNCONVERGED: shaded where it stopped
    float depth = on_surface ? result.t : QT_INF;
    // The timed frames' store: the depth alone, one 32-bit word per pixel, as a depth buffer holds.
    // Lavapipe stores an image's texel lane by lane and word by word, so the AOV's four words cost
    // four times as much: at 640 x 480 about a millisecond of every frame, which is a sixth of a
    // pruned frame of paper model 8 (docs/tracers.md, "The timed frames' store"). The
    // counts and the status of the timed frames' trace are those of the warm-up's AOV (the same code;
    // tested).
    if (!qt_spec_outputs) {
        imageStore(timed_depth_image, texel, vec4(depth, 0.0, 0.0, 0.0));
        return;
    }
    imageStore(aov_image, texel,
               vec4(depth, float(result.iterations), float(result.evaluations), float(result.status)));
#if defined(QT_PRUNE) || defined(QT_GUARDS)
    // The leaves the tracer's evaluations went through (normals and colour below are not counted);
    // like the normals, only in the frame that writes the outputs (the trace is the same).
    if ((params.control.y & (QT_FLAG_NORMALS | QT_FLAG_SHADE)) != 0u)
        imageStore(leaves_image, texel, vec4(float(qt_leaf_evaluations), 0.0, 0.0, 0.0));
#endif

    // Normals and shading only when asked for (the timed frames use the pipeline without them).
    if ((params.control.y & (QT_FLAG_NORMALS | QT_FLAG_SHADE)) == 0u) return;
    vec3 normal = vec3(0.0);
    vec3 p = ray.o + result.t * ray.d;
    if (on_surface) {
        float h = max(QT_NORMAL_H_CONE * result.t * pixel_radius, QT_NORMAL_H_FLOOR_REL * scene_size);
        normal = surface_normal(p, h, ray.d);
    }
    imageStore(normal_image, texel, vec4(normal, 0.0));

    if ((params.control.y & QT_FLAG_SHADE) != 0u) {
        vec3 color;
        if (on_surface) {
            vec3 to_light = normalize(QT_KEY_RIGHT * params.right.xyz + QT_KEY_UP * params.up.xyz -
                                      QT_KEY_BACK * params.forward.xyz);
            vec3 albedo = srgb_to_linear(sdf_color(p));
            float diffuse = max(dot(normal, to_light), 0.0);
            color = linear_to_srgb(albedo * (QT_AMBIENT + QT_DIFFUSE * diffuse));
        } else {
            float up_amount = clamp(0.5 + 0.5 * dot(ray.d, params.up.xyz), 0.0, 1.0);
            color = mix(QT_SKY_BOTTOM, QT_SKY_TOP, up_amount);
        }
        imageStore(color_image, texel, vec4(color, 1.0));
    }
}
