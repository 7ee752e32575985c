// The host/device contract of the render pass and of the field build, written once and included by
// C++ and GLSL. C++ includes it inside namespace qtrace::render::gpu with the GLSL vector types
// mapped to plain structs (render/gpu_interface.hpp); GLSL includes it directly. Keep every member
// 16-byte aligned (vec4/uvec4 only) so that the std430/std140 layouts and the C++ layout agree.
#ifndef QTRACE_RENDER_INTERFACE_H
#define QTRACE_RENDER_INTERFACE_H

// Per-pixel termination status, stored in the AOV image's w channel.
#define QT_STATUS_MISS 0u
#define QT_STATUS_HIT 1u
#define QT_STATUS_UNCONVERGED 2u

// Descriptor bindings of the render pass (set 0).
#define QT_BINDING_COLOR 0   // rgba8 storage image: shaded colour
#define QT_BINDING_AOV 1     // rgba32f storage image: x depth (+inf on miss), y iterations, z SDF evaluations, w status
#define QT_BINDING_NORMAL 2  // rgba32f storage image: xyz unit normal at the hit (0 on miss), w unused (0)
#define QT_BINDING_FIELD 3   // quadric methods: rgba32f 3D storage image, the quadric field (read only)
#define QT_BINDING_FIELD_PARAMS 4  // quadric methods: uniform buffer FieldParams

// The pruned scene (QT_PRUNE: prune/tape.glsl; QT_GUARDS: prune/guards.glsl; docs/pruning.md), in
// every pass that evaluates the scene: uniform texel buffers of R32G32B32A32_UINT (layout:
// prune/tape_interface.h): the cell table, and the tape (or, for guards, the trees' masks).
#define QT_BINDING_SCENE_CELLS 8
#define QT_BINDING_SCENE_TAPE 9
// Render pass with QT_PRUNE: r32f storage image, the leaves evaluated along the ray (the sum over its
// SDF evaluations of the leaves each one evaluated).
#define QT_BINDING_LEAVES 5
// r32f storage image: the depth alone (+inf on miss), written by the trace-only pass of the timed
// frames instead of the AOV image (render.comp, "the timed frames' store").
#define QT_BINDING_TIMED_DEPTH 6

// Work-group size of the render pass.
#define QT_RENDER_GROUP_X 32
#define QT_RENDER_GROUP_Y 32
// The pixel block of QT_RENDER_BLOCK_X x QT_RENDER_BLOCK_Y invocations that are consecutive in the
// work group (render.comp): 4 x 2, the 8 lanes of one SIMD group on lavapipe (docs/tracers.md,
// "What a frame costs on lavapipe"). The work group holds 8 x 16 such blocks.
#define QT_RENDER_BLOCK_X 4
#define QT_RENDER_BLOCK_Y 2

// Push constants of the render pass.
struct RenderParams {
    vec4 eye;      // xyz: camera position; w: tan(fov_y / 2)
    vec4 right;    // xyz: r = normalize(cross(f, up)); w: aspect W / H
    vec4 up;       // xyz: u = cross(r, f); w: pixel radius = tan(fov_y / 2) / H (cone tolerance per unit t)
    vec4 forward;  // xyz: f = normalize(target - eye); w: unused
    vec4 bounds_lo;  // xyz: scene AABB minimum (already padded); w: scene size (AABB diagonal)
    vec4 bounds_hi;  // xyz: scene AABB maximum (already padded); w: far limit t_max along any ray
    uvec4 image;   // x: width, y: height, z: dispatch origin x, w: dispatch origin y
    uvec4 control; // x: max iterations; y: flags (QT_FLAG_*); z: where rays start (QT_START_*);
                   // w: the dispatch's end, x in bits 0-15, y in bits 16-31 (pixels from the origin to
                   // the end, exclusive, are written; the end is at most the image size, 16384)
    // (8 x 16 bytes = 128, the guaranteed minimum of maxPushConstantsSize)
};

// control.z: where the marching starts. BOX: at the ray's entry into the scene's padded box (rays
// that miss the box miss without an evaluation). CAMERA: at the eye, as in the quadric tracing
// paper, for every ray, up to the box exit (or the far limit for rays that miss the box).
#define QT_START_BOX 0u
#define QT_START_CAMERA 1u

// control.y flags
#define QT_FLAG_SHADE 1u      // write the shaded colour image (implies normals)
#define QT_FLAG_NORMALS 2u    // write the normal image
// With neither flag the pass traces and writes the AOV image only. The timed frames run the pass's
// trace-only variant (QT_SPEC_OUTPUTS false), which writes the depth alone (QT_BINDING_TIMED_DEPTH).

// The quadric field (paper Sec. 5): a grid of cubic cells over the scene's bounding box (grown by
// one cell on every side). Grid point i sits at the cell centre lo + (i + 0.5) * h and stores
// (d, (2 + k) * n): the SDF value there, and the unbounding quadric with unit axis n (towards the
// surface, -grad f / |grad f|) and shape k in [-1, 1]. |xyz| = 0 marks a point without a usable
// quadric (only its distance is used).
struct FieldParams {
    vec4 lo;       // xyz: the grid's minimum corner; w: cell edge h
    uvec4 res;     // xyz: grid points per axis; w: rays shot per grid point when building
    vec4 tuning;   // x: k margin (k is lowered by this much after the min over rays);
                   // y: length unit of the quadric (0: world units as in the paper; 1: the stored distance d);
                   // z: phase-1 exit threshold, in cells (quadric and field steps shorter than this end phase 1);
                   // w: unused
    vec4 build;    // x: absolute hit tolerance of the build rays; y: max steps per build ray; z, w: unused
};

// Push constant of the field build's ray pass: the build is split into chunks (a slab of grid-point
// layers times a range of rays), each its own submission, so that a long build can report progress
// and be cancelled between chunks, and no dispatch exceeds the work-group count limits.
struct FieldRayChunk {
    uint first_ray;   // the chunk's rays j = 0 .. ray_count - 1 are the directions first_ray + j ray_stride
    uint ray_count;
    uint first_z;     // its grid-point layers: first_z .. first_z + (dispatched z groups) - 1
    uint ray_stride;  // 1, or the pilot's stride (FieldSettings::pilot_stride)
    uint compacted;   // 0: every block of every grid point of the layer; 1: the blocks of the work list
    uint pad0, pad1, pad2;
};

// The work list of a layer's ray pass after its pilot (field/build_field.comp, QT_FIELD_PASS_COMPACT):
// the blocks of QT_FIELD_RAY_INTERLEAVE invocations that have a ray left to trace, and the indirect
// dispatch of the ray pass over them. Item: (point within the chunk's slab of layers, x fastest) *
// blocks per point + block.
struct FieldWorkHeader {
    uint groups_x;  // work groups of the ray pass over the list: one per QT_FIELD_GROUP_SIZE / INTERLEAVE items
    uint groups_y;  // 1
    uint groups_z;  // 1
    uint items;     // items in the list
};

// Descriptor bindings (set 0) and work-group size of the field build (field/build_field.comp).
#define QT_FIELD_BINDING_IMAGE 0   // rgba32f 3D storage image: the field, (d, n) then (d, (2 + k) n)
#define QT_FIELD_BINDING_K_BITS 1  // storage buffer of uint: per grid point, the running min of k (ordered bits)
#define QT_FIELD_BINDING_PARAMS 2  // uniform buffer FieldParams
#define QT_FIELD_BINDING_RAYS 3    // uniform texel buffer of rgba32f: the rays' directions (xyz), in the order traced
#define QT_FIELD_BINDING_WORK 4    // storage buffer: FieldWorkHeader, then the items (uint)
#define QT_FIELD_GROUP_SIZE 64     // invocations per work group along x, in every pass
// The ray pass: each invocation traces QT_FIELD_RAYS_PER_INVOCATION rays of one grid point, one after
// the other; QT_FIELD_RAY_INTERLEAVE consecutive invocations trace consecutive directions at each of
// them (invocation i of a point traces, in its block of INTERLEAVE x RAYS_PER_INVOCATION directions,
// the directions i mod INTERLEAVE + j INTERLEAVE). A point has a whole number of blocks of invocations.
#define QT_FIELD_RAYS_PER_INVOCATION 8
#define QT_FIELD_RAY_INTERLEAVE 8

// Tracer constants, as specialization constants (constant_id).
#define QT_SPEC_RELAX_OMEGA 0      // float, default 1.6  (relaxed sphere tracing, Keinert et al. 2014)
#define QT_SPEC_ENHANCED_OMEGA 1   // float, default 0.95 (enhanced sphere tracing, Balint & Valasek 2018)
// The render pass's outputs, a specialization constant so that the pipeline of the timed frames holds
// no code for them (docs/getting-started.md, "How the frames are timed").
#define QT_SPEC_OUTPUTS 2          // bool, default true: normals, shading and the leaves count; false:
                                   // trace and write the AOV image only
// Whether the pass traces at all (docs/tracers.md, "Pixels whose rays miss the box"): false writes
// every pixel as a miss, with a pipeline that holds no tracer, for pixels whose rays cannot meet the
// scene's box.
#define QT_SPEC_TRACE 3            // bool, default true

#endif
