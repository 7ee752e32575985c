// The pruning grid on the GPU: the cell table and the lookup of a point's cell (docs/pruning.md).
// Needs the generated "scene_grid.glsl" (QT_TAPE_GRID_*) first. Used by the tape interpreter
// (tape.glsl) and by guarded inline code (guards.glsl).
#ifndef QT_PRUNE_GRID_GLSL
#define QT_PRUNE_GRID_GLSL

#include "render_interface.h"
#include "tape_interface.h"

layout(set = 0, binding = QT_BINDING_SCENE_CELLS, rgba32ui) uniform readonly uimageBuffer qt_scene_cells;

// The leaves of the cell trees the scene's evaluations went through (render.comp reports it).
uint qt_leaf_evaluations = 0u;

// The cell-table entry for p: its grid cell's, or the full expression's outside the grid.
int qt_tape_entry(vec3 p) {
#ifdef QT_TAPE_UNPRUNED
    return QT_TAPE_FULL_ENTRY;
#else
    vec3 g = (p - QT_TAPE_GRID_LO) * QT_TAPE_GRID_INV_CELL;
    // Written so that NaN coordinates fail the test too.
    if (!(all(greaterThanEqual(g, vec3(0.0))) && all(lessThan(g, vec3(QT_TAPE_GRID_RES))))) return QT_TAPE_FULL_ENTRY;
    ivec3 i = min(ivec3(g), QT_TAPE_GRID_RES - 1);
    return (i.z * QT_TAPE_GRID_RES.y + i.y) * QT_TAPE_GRID_RES.x + i.x;
#endif
}

#endif
