#include "scene_shader.hpp"

#include <chrono>
#include <stdexcept>
#include <string>

namespace qtrace::render {

SceneShader scene_shader(const scene::Scene& scene, const PruneOptions& options) {
  SceneShader s;
  s.bounds = scene.bounds;
  s.primitives = scene.primitive_count;
  if (scene.primitive_count <= kMaxInlinePrimitives) s.glsl = scene::emit_glsl(scene, &s.emit);
  const bool build = options.build && scene.primitive_count >= options.min_primitives;
  if (options.build && !build)
    s.prune_note = "the scene has " + std::to_string(scene.primitive_count) + " primitives, fewer than --prune-min " +
                   std::to_string(options.min_primitives) + ": evaluated inline";
  if (build || s.glsl.empty()) {
    // The full tape alone needs no pruning: a one-cell grid then.
    scene::PruneSettings grid = options.grid;
    if (!build) grid.resolution = 1;
    const scene::PrunedScene pruned(scene, grid);
    if (build) {
      auto p = std::make_shared<ScenePrune>();
      p->grid = pruned.grid();
      p->stats = pruned.stats();
      const auto start = std::chrono::steady_clock::now();
      p->tape = scene::make_tape(pruned);
      p->tape_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
      if (options.guards && !s.glsl.empty()) {
        scene::EmitOptions guards;
        guards.guards = true;
        p->guard_glsl = scene::emit_glsl(scene, nullptr, guards);
        p->masks = scene::make_guard_masks(pruned);
      }
      s.prune = std::move(p);
      s.prune_field = scene.primitive_count >= options.field_min_primitives;
      if (!s.prune_field)
        s.field_prune_note = "the scene has " + std::to_string(scene.primitive_count) +
                             " primitives, fewer than --prune-field-min " +
                             std::to_string(options.field_min_primitives) + ": the field's build evaluates it unpruned";
    }
    if (s.glsl.empty()) s.full_tape = std::make_shared<scene::Tape>(scene::make_tape(pruned, true));
  }
  return s;
}

const char* scene_eval_name(SceneEval e) {
  switch (e) {
    case SceneEval::inline_glsl: return "inline";
    case SceneEval::pruned: return "pruned";
    case SceneEval::full_tape: return "full-tape";
    case SceneEval::guarded: return "guarded";
  }
  return "?";
}

SceneEval scene_eval(const SceneShader& s, bool prune, bool ground_truth, PruneMode mode) {
  if (prune && !ground_truth && s.prune) {
    if (mode == PruneMode::tape) return SceneEval::pruned;
    if (!s.glsl.empty()) {  // guards exist only for inlined scenes; built on request (PruneOptions::guards)
      if (s.prune->guard_glsl.empty())
        throw std::logic_error("scene_eval: guards requested, but the scene shader was built without them");
      return SceneEval::guarded;
    }
  }
  return s.glsl.empty() ? SceneEval::full_tape : SceneEval::inline_glsl;
}

const scene::Tape* scene_tape(const SceneShader& s, SceneEval e) {
  switch (e) {
    case SceneEval::inline_glsl: return nullptr;
    case SceneEval::pruned: return &s.prune->tape;
    case SceneEval::full_tape: return s.full_tape.get();
    case SceneEval::guarded: return &s.prune->tape;  // its cell table
  }
  return nullptr;
}

bool inline_outside_grid(const SceneShader& s, SceneEval e, bool from_camera) {
  return from_camera && e == SceneEval::pruned && !s.glsl.empty();
}

void add_scene_source(engine::CompileRequest& r, const SceneShader& s, SceneEval e, bool inline_outside) {
  if (e == SceneEval::inline_glsl) {
    r.virtual_files["scene.glsl"] = s.glsl;
    return;
  }
  const scene::Tape* tape = scene_tape(s, e);
  if (!tape) throw std::logic_error("add_scene_source: no tape for this evaluation");
  r.virtual_files["scene_grid.glsl"] = tape->grid_glsl;
  if (e == SceneEval::guarded) {
    r.defines.emplace_back("QT_GUARDS", "1");
    r.virtual_files["scene.glsl"] = s.prune->guard_glsl;
    return;
  }
  r.defines.emplace_back("QT_PRUNE", "1");
  if (e == SceneEval::full_tape) r.defines.emplace_back("QT_TAPE_UNPRUNED", "1");
  if (inline_outside) {
    if (e != SceneEval::pruned || s.glsl.empty())
      throw std::logic_error("add_scene_source: inline_outside needs a pruned evaluation of an inlined scene");
    r.defines.emplace_back("QT_PRUNE_INLINE_OUTSIDE", "1");
    r.virtual_files["scene.glsl"] = s.glsl;
  }
  r.virtual_files["scene_tape.glsl"] = tape->glsl;
}

}  // namespace qtrace::render
