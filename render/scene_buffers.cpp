#include "scene_buffers.hpp"

#include "render/gpu_interface.hpp"

namespace qtrace::render {
namespace {
// The interpreter reads both in its inner loop: storage texel buffers (engine::TexelAccess says why).
constexpr engine::TexelAccess kAccess = engine::TexelAccess::storage;
}  // namespace

SceneBuffers::SceneBuffers(const engine::Context& ctx, const scene::Tape& tape)
    : cells_(ctx, std::as_bytes(std::span(tape.cells)), vk::Format::eR32G32B32A32Uint, 16, kAccess),
      tape_(ctx, std::as_bytes(std::span(tape.texels)), vk::Format::eR32G32B32A32Uint, 16, kAccess) {}

SceneBuffers::SceneBuffers(const engine::Context& ctx, const scene::Tape& tape, const scene::GuardMasks& masks)
    : cells_(ctx, std::as_bytes(std::span(tape.cells)), vk::Format::eR32G32B32A32Uint, 16, kAccess),
      tape_(ctx, std::as_bytes(std::span(masks.texels)), vk::Format::eR32G32B32A32Uint, 16, kAccess) {}

std::unique_ptr<SceneBuffers> SceneBuffers::for_eval(const engine::Context& ctx, const SceneShader& scene, SceneEval eval) {
  if (eval == SceneEval::guarded) return std::make_unique<SceneBuffers>(ctx, scene.prune->tape, scene.prune->masks);
  return std::make_unique<SceneBuffers>(ctx, *scene_tape(scene, eval));
}

void SceneBuffers::add_bindings(engine::PipelineDesc& desc) {
  desc.bindings.push_back({QT_BINDING_SCENE_CELLS, engine::descriptor_type(kAccess)});
  desc.bindings.push_back({QT_BINDING_SCENE_TAPE, engine::descriptor_type(kAccess)});
}

void SceneBuffers::bind(engine::ComputePipeline& pipeline) const {
  pipeline.set_texel_buffer(QT_BINDING_SCENE_CELLS, cells_);
  pipeline.set_texel_buffer(QT_BINDING_SCENE_TAPE, tape_);
}

}  // namespace qtrace::render
