#pragma once
// A scene's tape on the GPU: the cell table and the instruction tape as read-only storage texel
// buffers (engine::TexelAccess::storage), bound at QT_BINDING_SCENE_CELLS and QT_BINDING_SCENE_TAPE
// of every pass that evaluates the scene with the tape interpreter (glsl/prune/tape.glsl).
#include <cstddef>
#include <memory>

#include "engine/buffer.hpp"
#include "engine/context.hpp"
#include "engine/pipeline.hpp"
#include "render/scene_shader.hpp"
#include "scenegen/tape.hpp"

namespace qtrace::render {

class SceneBuffers {
 public:
  SceneBuffers(const engine::Context& ctx, const scene::Tape& tape);
  // Guarded inline code: the cell table and the trees' masks.
  SceneBuffers(const engine::Context& ctx, const scene::Tape& tape, const scene::GuardMasks& masks);
  // The buffers `eval` reads (SceneEval::inline_glsl reads none: do not call it then).
  static std::unique_ptr<SceneBuffers> for_eval(const engine::Context& ctx, const SceneShader& scene, SceneEval eval);

  // The two bindings, for a pipeline's descriptor layout.
  static void add_bindings(engine::PipelineDesc& desc);
  void bind(engine::ComputePipeline& pipeline) const;
  std::size_t bytes() const { return std::size_t(cells_.bytes() + tape_.bytes()); }

 private:
  engine::TexelBuffer cells_, tape_;
};

}  // namespace qtrace::render
