// The layout of the pruned scene on the GPU (docs/pruning.md), written once and included by C++
// (scenegen/tape.cpp) and GLSL (prune/tape.glsl). Plain defines only.
#ifndef QTRACE_TAPE_INTERFACE_H
#define QTRACE_TAPE_INTERFACE_H

// Two read-only storage texel buffers of R32G32B32A32_UINT texels (read with imageLoad; engine/buffer.hpp,
// TexelAccess, says why not uniform texel buffers):
//   cells: one texel per grid cell, x fastest, then one more for the full expression (used outside
//          the grid): (first tape texel, instructions, leaves, 0);
//   tape:  the instructions of every distinct cell tree, one after the other; each instruction is
//          QT_TAPE_STRIDE texels (the stride and the optional texels' positions are per scene, in the
//          generated scene_tape.glsl).
//
// An instruction evaluates one leaf (unless its kind code is 0): v = scale * sd(q) + bias with
// q = linear * p + offset, pushes v, then performs `merges` merge steps: pop b, pop a, push op(a, b)
// (op of step j in bits QT_TAPE_OPS + 2j). A tree is the post-order of its pruned expression, so one
// tree leaves exactly its value on the stack.
//
// A scene that is one min over translated, unscaled spheres (QT_TAPE_SPHERES) has one texel per leaf:
// xyz offset, w radius less the bias (float bits), then the colour texel if the scene has colours.
// Every other scene:
// Texel 0: x control word (below), yzw offset (float bits)
// Texel 1: xyz parameters 0-2, w bias (float bits)
// Texel 2 (QT_TAPE_TEXEL2, scenes with scaled leaves or smooth operators): x scale, y unused,
//          z k of merge 0, w k of merge 1. Without it the scale is +-1, its sign in the control word.
// Optional, at per-scene positions: rows of `linear` (3 texels), k of merges 2..5, the leaf colour.
//
// Leaf parameters: sphere r; box half size xyz; cylinder r, +inf, half height (the box formula's
// parameters for the excess of its section, prune/tape.glsl); cone r1, r2, half height; torus R, r;
// plane unit normal xyz (its offset d is part of the bias). Cylinders, cones and tori have their axis
// in the control word; boxes have axis z, which leaves q as it is, except in a scene whose cylinders,
// cones and tori all have one axis (QT_TAPE_AXIS, a constant of the generated scene_tape.glsl): with
// cylinders, boxes are then stored in that axis's frame (that axis, half sizes permuted as q is).

// Control word.
#define QT_TAPE_KIND_MASK 7u      // bits 0-2: leaf kind code (per scene), 0 = no leaf
#define QT_TAPE_AXIS_SHIFT 3u     // bits 3-4: axis 0 x, 1 y, 2 z
#define QT_TAPE_MERGES_SHIFT 5u   // bits 5-7: merge steps after the leaf
#define QT_TAPE_OPS 8u            // bits 8-23: 2 bits per merge step
#define QT_TAPE_RESET_BIT 24u     // bit 24: after the merges the top of the stack is a completed smooth
                                  // node that is its parent's first operand (its colour selector resets)
#define QT_TAPE_NEGATE_BIT 25u    // bit 25: scale is -1 (scenes without texel 2)
#define QT_TAPE_MAX_MERGES 6u     // merge steps one instruction can hold

// Merge operators.
#define QT_TAPE_OP_MIN 0u
#define QT_TAPE_OP_MAX 1u
#define QT_TAPE_OP_SMIN 2u
#define QT_TAPE_OP_SMAX 3u

#endif
