// The scene's SDF through the pruned expression of the cell that holds the point (docs/pruning.md):
// a small interpreter of the per-cell instruction tapes of glsl/prune/tape_interface.h.
//
// Include through scene_api.glsl (with QT_PRUNE defined): it defines the precision macros the
// glsl/sdf/ library needs and includes the generated "scene_tape.glsl" first, which sets what this
// scene needs (QT_TAPE_*: its leaf kinds, layout, stack depth, grid) and includes the library files
// of its leaf kinds. With QT_TAPE_UNPRUNED every point uses the full expression.
//
// Provides float sdf(vec3 p), vec3 sdf_color(vec3 p), and the counter qt_leaf_evaluations, which
// every sdf call advances by the number of leaves it evaluated (render.comp reports it).
//
// On lavapipe a branch costs what its slowest lane costs and both sides of an if run for every
// lane, so the loop body below does the same work for every instruction: each of the scene's leaf
// kinds and merge operators, selected afterwards. Only loops skip work, which is why the tape is a
// loop over the cell's instructions. Every choice that depends on the scene alone is a
// compile-time constant of scene_tape.glsl.
#ifndef QT_PRUNE_TAPE_GLSL
#define QT_PRUNE_TAPE_GLSL

#include "grid.glsl"

layout(set = 0, binding = QT_BINDING_SCENE_TAPE, rgba32ui) uniform readonly uimageBuffer qt_scene_tape;

// The distance of one leaf in its own frame (q); prm.xyz holds its parameters (tape_interface.h).
float qt_tape_leaf(uint kind, uint axis, vec3 q, vec4 prm) {
    // Axis-symmetric leaves see their axis as z: radial = qa.xy, axial = qa.z.
#ifdef QT_TAPE_AXIS
    // Every axis-symmetric leaf has this axis, and boxes that share the cylinders' formula are stored in
    // its frame (scenegen/tape.cpp): the swizzle is a constant.
    const uint leaf_axis = QT_TAPE_AXIS;
#else
    uint leaf_axis = axis;
#endif
    vec3 qa = leaf_axis == 0u ? q.yzx : (leaf_axis == 1u ? q.xzy : q);
    float d = 0.0;
#ifdef QT_TAPE_KIND_SPHERE
    if (kind == QT_TAPE_KIND_SPHERE) d = sd_sphere(q, prm.x);
#endif
#if defined(QT_TAPE_KIND_BOX) && defined(QT_TAPE_KIND_CYLINDER)
    // One formula for both (lavapipe would run both): a box has axis z (qa = q); a cylinder is
    // sd_box_excess of (|radial| - r, |qa.y| - inf, |axial| - hh), its parameters being (r, +inf, hh):
    // the -inf adds 0 to the length and never wins the max, which gives sd_cylinder's value.
    if (kind == QT_TAPE_KIND_BOX || kind == QT_TAPE_KIND_CYLINDER) {
        vec3 u = abs(qa);
        if (kind == QT_TAPE_KIND_CYLINDER) u.x = length(qa.xy);
        d = sd_box_excess(u - prm.xyz);
    }
#else
#ifdef QT_TAPE_KIND_BOX
    if (kind == QT_TAPE_KIND_BOX) d = sd_box(q, prm.xyz);
#endif
#ifdef QT_TAPE_KIND_CYLINDER
    if (kind == QT_TAPE_KIND_CYLINDER) d = sd_cylinder(qa.xy, qa.z, prm.x, prm.z);
#endif
#endif
#ifdef QT_TAPE_KIND_CONE
    if (kind == QT_TAPE_KIND_CONE) d = sd_cone(qa.xy, qa.z, prm.x, prm.y, prm.z);
#endif
#ifdef QT_TAPE_KIND_TORUS
    if (kind == QT_TAPE_KIND_TORUS) d = sd_torus(qa.xy, qa.z, prm.x, prm.y);
#endif
#ifdef QT_TAPE_KIND_PLANE
    if (kind == QT_TAPE_KIND_PLANE) d = sd_plane(q, prm.xyz, 0.0);  // its offset d is part of the bias
#endif
    return d;
}

float qt_tape_merge(uint op, float a, float b, float k) {
    float r = op == QT_TAPE_OP_MAX ? max(a, b) : min(a, b);
#if QT_TAPE_SMOOTH
    if (op == QT_TAPE_OP_SMIN) r = op_smin(a, b, k);
    if (op == QT_TAPE_OP_SMAX) r = op_smax(a, b, k);
#endif
    return r;
}

float qt_tape_texel_float(int texel, int component) {
    return uintBitsToFloat(imageLoad(qt_scene_tape, texel)[component]);
}

// Merge step j of the current instruction: pop b (the top), pop a, push op(a, b). With want_color,
// the colour follows the operand that holds the running hard min (max): qe is that running value.
#define QT_TAPE_MERGE_STEP(j)                                                              \
    if (merges > uint(j)) {                                                                \
        uint op = (ctrl >> (QT_TAPE_OPS + 2u * uint(j))) & 3u;                              \
        float k = uint(j) == 0u ? k01.x : k01.y;                                           \
        if (QT_TAPE_K_TEXEL >= 0 && uint(j) >= 2u) k = qt_tape_texel_float(base + max(QT_TAPE_K_TEXEL, 0), (j) - 2); \
        float merged = qt_tape_merge(op, qs1, qs0, k);                                     \
        if (want_color) {                                                                  \
            bool minimum = op == QT_TAPE_OP_MIN || op == QT_TAPE_OP_SMIN;                  \
            bool take = minimum ? qs0 < qe1 : qs0 > qe1;                                   \
            QT_TAPE_COLOR_POP(take ? qs0 : qe1, take ? qc0 : qc1)                          \
        }                                                                                  \
        QT_TAPE_POP(merged)                                                                \
    }

// Runs the tape of p's cell. With want_color (a constant at each call), also the colour rule of the
// scene format: the colour of the first operand equal to the hard min (max) of an operator's operands.
// With skip, the instructions are not run (the caller evaluates p another way); the leaves of the
// entry are counted all the same.
float qt_tape_eval(vec3 p, int cell, bool skip, const bool want_color, out vec3 color) {
    uvec4 entry = imageLoad(qt_scene_cells, cell);
    qt_leaf_evaluations += entry.z;
    uint count = skip ? 0u : entry.y;
    // The stack (generated in scene_tape.glsl for this scene's depth): qs0 on top; qe, qc the colour
    // selectors and colours.
    QT_TAPE_STACK_DECLARE
    QT_TAPE_COLOR_DECLARE
#if QT_TAPE_FLAT_MIN
    qs0 = uintBitsToFloat(0x7f800000u);  // +inf: each instruction's merge is then min(qs0, leaf)
#endif
    int base = int(entry.x);
    for (uint i = 0u; i < count; ++i, base += QT_TAPE_STRIDE) {
#if QT_TAPE_SPHERES
        // A union of spheres: the offset and the radius less the bias, in one texel.
        vec4 sphere = uintBitsToFloat(imageLoad(qt_scene_tape, base));
        float leaf = sd_sphere(p + sphere.xyz, sphere.w);
#else
        uvec4 t0 = imageLoad(qt_scene_tape, base);
        uvec4 t1 = imageLoad(qt_scene_tape, base + 1);
        uint ctrl = t0.x;
        uint kind = ctrl & QT_TAPE_KIND_MASK;
#if QT_TAPE_TEXEL2
        uvec4 t2 = imageLoad(qt_scene_tape, base + 2);
        float scale = uintBitsToFloat(t2.x);
        vec2 k01 = uintBitsToFloat(t2.zw);
#else
        float scale = ((ctrl >> QT_TAPE_NEGATE_BIT) & 1u) != 0u ? -1.0 : 1.0;
        vec2 k01 = vec2(0.0);
#endif
#if QT_TAPE_LINEAR_TEXEL >= 0
        vec3 q = uintBitsToFloat(t0.yzw) +
                 vec3(dot(uintBitsToFloat(imageLoad(qt_scene_tape, base + QT_TAPE_LINEAR_TEXEL).xyz), p),
                      dot(uintBitsToFloat(imageLoad(qt_scene_tape, base + QT_TAPE_LINEAR_TEXEL + 1).xyz), p),
                      dot(uintBitsToFloat(imageLoad(qt_scene_tape, base + QT_TAPE_LINEAR_TEXEL + 2).xyz), p));
#else
        vec3 q = p + uintBitsToFloat(t0.yzw);
#endif
        vec4 prm = vec4(uintBitsToFloat(t1.xyz), 0.0);
        float leaf = scale * qt_tape_leaf(kind, (ctrl >> QT_TAPE_AXIS_SHIFT) & 3u, q, prm) + uintBitsToFloat(t1.w);
#endif
#if QT_TAPE_FLAT_MIN
        // The scene is one min over leaves: every instruction merges its leaf with min (the colour is
        // the first minimum's).
        if (want_color && (i == 0u || leaf < qs0)) {
#if QT_TAPE_COLOR_TEXEL >= 0
            qc0 = uintBitsToFloat(imageLoad(qt_scene_tape, base + QT_TAPE_COLOR_TEXEL).xyz);
#endif
        }
        qs0 = min(qs0, leaf);
    }
#else
#if QT_TAPE_MERGE_ONLY
        if (kind != 0u)
#endif
        {
            QT_TAPE_PUSH(leaf)
#if QT_TAPE_COLOR_TEXEL >= 0
            if (want_color) {
                QT_TAPE_COLOR_PUSH(leaf, uintBitsToFloat(imageLoad(qt_scene_tape, base + QT_TAPE_COLOR_TEXEL).xyz))
            }
#endif
        }
        uint merges = (ctrl >> QT_TAPE_MERGES_SHIFT) & 7u;
        QT_TAPE_MERGES
        if (want_color && ((ctrl >> QT_TAPE_RESET_BIT) & 1u) != 0u) qe0 = qs0;
    }
#endif
    color = qc0;
    return qs0;
}

#ifdef QT_TAPE_SPHERE_RADIUS
// A union of spheres of one radius (QT_TAPE_SPHERE_RADIUS, their radius less the bias): the least
// squared distance to a centre, then one square root, which is the min of the spheres' distances
// (scenegen/tape.cpp). The distance alone; sdf_color runs qt_tape_eval.
float qt_tape_eval_one_radius(vec3 p, int cell, bool skip) {
    uvec4 entry = imageLoad(qt_scene_cells, cell);
    qt_leaf_evaluations += entry.z;
    uint count = skip ? 0u : entry.y;
    float dd = uintBitsToFloat(0x7f800000u);
    int base = int(entry.x);
    for (uint i = 0u; i < count; ++i, base += QT_TAPE_STRIDE) {
        vec3 q = p + uintBitsToFloat(imageLoad(qt_scene_tape, base).xyz);
        dd = min(dd, dot(q, q));
    }
    return sqrt(dd) - QT_TAPE_SPHERE_RADIUS;
}
#define QT_TAPE_EVAL_DISTANCE(p, cell, skip) qt_tape_eval_one_radius(p, cell, skip)
#else
#define QT_TAPE_EVAL_DISTANCE(p, cell, skip) qt_tape_eval(p, cell, skip, false, unused)
#endif

float sdf(vec3 p) {
    vec3 unused;
    int cell = qt_tape_entry(p);
#ifdef QT_PRUNE_INLINE_OUTSIDE
    // Outside the grid, the inlined scene (scene_api.glsl), and the tape runs no instruction. A device
    // that branches skips the inlined scene where no lane of a group is outside; lavapipe runs it for
    // every evaluation, masked, as it runs every branch (docs/pruning.md, §4).
    bool outside = cell == QT_TAPE_FULL_ENTRY;
    float d = 0.0;
    if (outside) d = qt_inline_sdf(p);
    float t = QT_TAPE_EVAL_DISTANCE(p, cell, outside);
    return outside ? d : t;
#else
    return QT_TAPE_EVAL_DISTANCE(p, cell, false);
#endif
}

vec3 sdf_color(vec3 p) {
#if QT_TAPE_COLOR_TEXEL >= 0
    vec3 c;
    qt_tape_eval(p, qt_tape_entry(p), false, true, c);
    return c;
#else
    return QT_TAPE_UNIFORM_COLOR;
#endif
}

#endif
