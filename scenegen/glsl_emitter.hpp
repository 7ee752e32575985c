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

std::string emit_glsl(const Scene& scene, EmitStats* stats = nullptr);

// The glsl/ library files the generated text includes, sorted (e.g. {"sdf/box.glsl", "sdf/sphere.glsl"}).
std::vector<std::string> glsl_library_files(const Scene& scene);

// A GLSL literal for x in generated code: "R(1.5lf)" or "-R(1.5lf)".
std::string glsl_real(double x);

}  // namespace qtrace::scene
