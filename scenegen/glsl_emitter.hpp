#pragma once
// Scene -> "scene.glsl": the generated GLSL that shaders reach through glsl/scene_api.glsl.
//
// The generated text is straight-line SSA code, one line per node named after its node path
// (n0_2_1 = distance of node 0_2_1, p0_2 = the point in node 0_2's children's frame, c0_2 = a
// colour), with the scene's numbers inlined as literals. It holds only what the scene uses: an
// #include of glsl/sdf/<primitive>.glsl for each primitive kind present (and sdf/smooth.glsl for
// smooth operators); hard min/max, offsets and transforms are inline expressions.
//
// Precision: the text is written once with the macros real, rvec2, rvec3, rmat3 and R(x), and
// scene_api.glsl includes it once with float types and, when QTRACE_FLOAT64 is defined, once more
// with double types (GLSL overloads by parameter type). Every literal is written R(<x>lf): a
// double constant converted with real(...), which glslang folds to a float constant in the float
// pass (no Float64 capability) and keeps exact in the double pass. (Token pasting x##lf would be
// neater, but glslang 12 rejects '##' on number tokens.)
//
// Deterministic: the same scene always gives byte-identical text. Numbers are formatted by
// format_double (round-trip exact); no string from the scene file reaches the output.
#include <cstddef>
#include <string>
#include <vector>

#include "scene.hpp"

namespace qtrace::scene {

struct EmitStats {
  double milliseconds = 0.0;  // time spent in emit_glsl
  std::size_t bytes = 0;      // size of the generated text
  int primitives = 0;         // primitive nodes
  int operators = 0;          // operator and transform nodes
};

// With guards (one of the pruning candidates measured in docs/pruning.md), every primitive, and every
// node that is an operand of an operator with several operands, is guarded by its bit in the cell's
// mask of needed nodes (a node is needed where a primitive below it is): a primitive becomes
// `real nX = <+-inf>; if (<bit>) nX = <primitive>;`, another node `real nX = <bit> ? <value> : <+-inf>;`,
// where the infinity is the neutral operand of the operator the node feeds, so that a dropped
// subtree changes nothing. The masks come from glsl/prune/guards.glsl; float32 only.
struct EmitOptions {
  bool guards = false;
};

std::string emit_glsl(const Scene& scene, EmitStats* stats = nullptr, const EmitOptions& options = {});

// The guard bit of each node (EmitOptions::guards): primitives and operands of operators with several
// operands, numbered in pre-order; -1 for the other nodes. `count` receives the number of bits.
std::vector<int> guard_bits(const Scene& scene, int* count = nullptr);

// The glsl/ library files the generated text includes, sorted (e.g. {"sdf/box.glsl", "sdf/sphere.glsl"}).
std::vector<std::string> glsl_library_files(const Scene& scene);

// A GLSL literal for x in generated code: "R(1.5lf)" or "-R(1.5lf)".
std::string glsl_real(double x);

}  // namespace qtrace::scene
