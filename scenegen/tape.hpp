#pragma once
// The pruned scene as the GPU reads it (glsl/prune/tape_interface.h): a cell table and the
// instruction tapes of the distinct cell trees, plus the generated "scene_tape.glsl" that tells the
// interpreter (glsl/prune/tape.glsl) what this scene needs: its leaf kinds, whether it has rotated or
// scaled leaves, smooth operators, colours, and how deep its stack gets. Only what the scene uses
// reaches the shader.
#include <cstdint>
#include <string>
#include <vector>

#include "prune.hpp"

namespace qtrace::scene {

struct TapeLayout {
  int stride = 2;          // texels per instruction
  bool texel2 = false;     // scales other than +-1 or smooth radii are stored
  int linear_texel = -1;   // first of the 3 rows of `linear`, or -1 (every leaf is only translated)
  int k_texel = -1;        // radii of merges 2..5, or -1
  int color_texel = -1;    // the leaf colour, or -1 (the scene has one colour)
  int stack = 1;           // stack slots the deepest tree needs
  int merges = 0;          // merge steps per instruction (the most any leaf needs, at most QT_TAPE_MAX_MERGES)
  bool smooth = false;     // smin / smax merges occur
  bool flat_min = false;   // the expression is one min over leaves (every tree then is too)
  bool spheres = false;    // a flat min of translated, unscaled spheres: one texel per instruction
  bool one_radius = false; // spheres, all with the same radius less bias (`radius`, as float32)
  float radius = 0.0f;
  std::vector<NodeKind> kinds;  // the leaf kinds that occur; kind code = index + 1
  // The one axis (0 x, 1 y, 2 z) of every cylinder, cone and torus, or -1 (none, or several): the
  // interpreter's swizzle to the leaf's axis is then a constant. Boxes that share the cylinders'
  // formula are stored in that axis's frame too (axis and half sizes permuted as q is).
  int axis = -1;
};

struct Tape {
  TapeLayout layout;
  std::vector<std::uint32_t> cells;  // 4 words per cell, and one more entry for the full expression
  std::vector<std::uint32_t> texels; // 4 words per texel
  std::string glsl;                  // scene_tape.glsl (includes scene_grid.glsl)
  std::string grid_glsl;             // scene_grid.glsl: the grid's constants, for the cell lookup
  std::size_t instructions = 0;      // over every stored tree
  std::size_t bytes() const { return 4 * (cells.size() + texels.size()); }
  std::size_t texel_count() const { return texels.size() / 4; }
};

// Encodes every tree of `pruned`. With unpruned, every cell refers to the full expression (the
// interpreter then evaluates the whole scene, for scenes too large to inline as GLSL). Throws
// std::length_error when a tree needs more stack than the interpreter has (16 slots).
Tape make_tape(const PrunedScene& pruned, bool unpruned = false);

// For guarded inline code (glsl_emitter.hpp, EmitOptions::guards): per stored tree, the mask of the
// primitives it keeps (bit = the primitive's index in the scene's pre-order), 128 bits per texel.
// The cell table's w component is the cell's tree (make_tape).
struct GuardMasks {
  int texels_per_tree = 1;
  std::vector<std::uint32_t> texels;  // 4 words per texel
};
GuardMasks make_guard_masks(const PrunedScene& pruned);

}  // namespace qtrace::scene
