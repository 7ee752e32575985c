#pragma once
// Scene -> what the GPU passes need: the generated scene.glsl, the conservative bounding box and,
// for per-region pruning, the scene's instruction tapes (scenegen/tape.hpp). The one place where a
// scene becomes shader input (render, bench, view, emit-glsl and the tests).
#include <memory>
#include <optional>
#include <string>

#include "engine/shader_compiler.hpp"
#include "scenegen/glsl_emitter.hpp"
#include "scenegen/prune.hpp"
#include "scenegen/scene.hpp"
#include "scenegen/tape.hpp"

namespace qtrace::render {

// How the pruned scene reaches the shader (docs/pruning.md compares the two on lavapipe): a
// per-cell instruction tape and its interpreter, or the inlined scene with per-primitive guards.
enum class PruneMode { tape, guards };

// Scenes with more primitives are not inlined as GLSL: the LLVM JIT of the inlined code grows
// faster than the scene (lavapipe, cold cache, both pipeline variants of the render pass: 256
// primitives 1.6 s, 1024 13 s; 4096 took over 15 minutes), while the tape interpreter on the full
// expression compiles in a few seconds at most and runs a frame within 1.8 times the inlined code's
// time (docs/pruning.md, "Scale"). Their whole-scene evaluations, the ground truth included, run
// that interpreter (float32).
inline constexpr int kMaxInlinePrimitives = 1024;

struct PruneOptions {
  bool build = true;             // build the pruning grid and its tapes
  scene::PruneSettings grid;     // --prune-res: cells along the longest axis (default: docs/pruning.md)
  // --prune-min: smaller scenes are evaluated inline even with pruning on. The tape interpreter
  // costs a fixed amount per evaluation (a cell lookup, two texel fetches per leaf, the stack), so
  // it wins only where the scene is large enough: on lavapipe, paper model 2 and random scenes of 24
  // primitives rendered 0.86-1.01 times as fast pruned, scenes of 28 primitives 0.98-1.08 times and
  // of 32 primitives 1.05-1.14 times (docs/pruning.md, §6).
  int min_primitives = 28;
  // --prune-field-min: the quadric field's build evaluates smaller scenes inline even when their
  // renders are pruned. The build's rays do little besides evaluating the scene, so the
  // interpreter's fixed cost weighs more there: on lavapipe, random scenes of 24 and 28 primitives
  // built their fields 0.78-1.20 times as fast through the tape, paper model 2 (24) 0.73-0.86 times,
  // and scenes of 32-48 primitives 0.96-1.62 times (docs/pruning.md, §6).
  int field_min_primitives = 32;
  // Also build the guards candidate (--prune-mode guards): the guarded inline code and the trees'
  // masks. Only that mode uses them, and on paper model 8 the masks alone took longer than the grid.
  bool guards = false;
};

// The pruned scene, ready for the GPU.
struct ScenePrune {
  scene::PruneGrid grid;
  scene::PruneStats stats;       // the CPU build (host time)
  scene::Tape tape;              // every cell's pruned tree
  double tape_ms = 0;            // encoding the tapes (host time)
  // The guards candidate (PruneMode::guards), for scenes that are inlined: the inline code with
  // guards, and the masks of the trees. Empty unless built with PruneOptions::guards.
  std::string guard_glsl;
  scene::GuardMasks masks;
};

struct SceneShader {
  std::string prune_note;        // why pruning is not used, when it was asked for and is not
  bool prune_field = false;      // the quadric field's build may evaluate `prune` (PruneOptions::field_min_primitives)
  std::string field_prune_note;  // why it does not, when pruning was built
  std::string glsl;              // scene.glsl (scenegen/glsl_emitter.hpp); empty above kMaxInlinePrimitives
  scene::Aabb bounds;            // the scene's conservative bounding box (finite)
  scene::EmitStats emit;         // generation time and size
  int primitives = 0;
  std::shared_ptr<const ScenePrune> prune;        // null unless built
  std::shared_ptr<const scene::Tape> full_tape;   // the whole expression, when glsl is empty
};

SceneShader scene_shader(const scene::Scene& scene, const PruneOptions& options = {});

// How a pass evaluates the scene's SDF.
enum class SceneEval {
  inline_glsl,  // the generated scene.glsl: every primitive, inlined
  pruned,       // the tape interpreter on the pruned tree of each point's cell
  full_tape,    // the tape interpreter on the whole expression (scenes too large to inline)
  guarded,      // the inlined scene with each primitive guarded by its cell's mask (a candidate)
};
const char* scene_eval_name(SceneEval e);  // "inline", "pruned", "full-tape", "guarded"

// The evaluation a pass uses: the ground truth and unpruned renders evaluate the whole scene
// (inlined where it can be, so the ground truth stays independent of the pruning code), the others
// the pruned scene when it was built and `prune` is on: the tape, or the guarded inline code
// (guards, where the scene is inlined).
SceneEval scene_eval(const SceneShader& scene, bool prune, bool ground_truth, PruneMode mode = PruneMode::tape);

// Adds what a shader including scene_api.glsl needs for `eval`: its defines and virtual files.
// With inline_outside (pruned evaluations of a scene that is also inlined; rays that start at the
// camera), points outside the pruning grid evaluate the inlined scene instead of the interpreter on
// the full expression: the same value, faster (docs/pruning.md, §4).
void add_scene_source(engine::CompileRequest& request, const SceneShader& scene, SceneEval eval,
                      bool inline_outside = false);

// Whether a pass that evaluates `eval` and starts rays at the camera (from_camera) gets inline_outside.
bool inline_outside_grid(const SceneShader& scene, SceneEval eval, bool from_camera);

// The tape a tape evaluation reads (null for inline_glsl).
const scene::Tape* scene_tape(const SceneShader& scene, SceneEval eval);

}  // namespace qtrace::render
