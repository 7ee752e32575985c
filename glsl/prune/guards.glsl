// Guarded inline code (one of the pruning candidates, docs/pruning.md): the generated scene.glsl,
// written with EmitOptions::guards, evaluates a primitive only where the mask of its cell has its
// bit; elsewhere the primitive is the neutral operand +-QT_GUARD_INF of the operator it feeds.
// On a GPU a guard is a real branch; on lavapipe both sides of a branch run for every lane, so the
// guards cannot save work there (measured in docs/pruning.md).
#ifndef QT_PRUNE_GUARDS_GLSL
#define QT_PRUNE_GUARDS_GLSL

#include "grid.glsl"

layout(set = 0, binding = QT_BINDING_SCENE_TAPE, rgba32ui) uniform readonly uimageBuffer qt_scene_masks;

#define QT_GUARD_INF uintBitsToFloat(0x7f800000u)

// The tree of p's cell (the cell table's w component); counts its leaves.
uint qt_guard_tree(vec3 p) {
    uvec4 entry = imageLoad(qt_scene_cells, qt_tape_entry(p));
    qt_leaf_evaluations += entry.z;
    return entry.w;
}

// Texel w (128 bits) of a tree's mask.
uvec4 qt_guard_texel(uint tree, int w) { return imageLoad(qt_scene_masks, int(tree) * QT_GUARD_TEXELS + w); }

#endif
