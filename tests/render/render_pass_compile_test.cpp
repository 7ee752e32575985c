// Every variant of the render pass compiles through the engine's glslang path, without a GPU: each
// method of the table (render/methods.def) in float32 and with the float64 scene, with the quadric
// field's declarations and, for the methods that do not read the field, without them; and each
// method with the scene from the pruned tape (also with the inlined scene outside the grid, as for
// rays from the camera) and from the full tape.
#include <gtest/gtest.h>

#include "engine/error.hpp"
#include "render/renderer.hpp"
#include "render/scene_shader.hpp"
#include "scenegen/scene.hpp"

namespace qtrace {
namespace {

TEST(RenderPassCompile, EveryMethodPrecisionAndFieldVariant) {
  const scene::Scene sc = scene::load_scene(std::filesystem::path(QTRACE_TEST_SOURCE_DIR) / "scenes" / "demo.json");
  render::PruneOptions prune;
  prune.min_primitives = 0;
  render::SceneShader shader = render::scene_shader(sc, prune);
  shader.full_tape = std::make_shared<scene::Tape>(scene::make_tape(scene::PrunedScene(sc, {1, 0.125}), true));
  int compiled = 0, variants = 0;
  for (const auto& m : render::methods()) {
    variants += render::uses_field(m.method) ? 2 : 4;
    for (bool float64 : {false, true}) {
      for (bool field : {false, true}) {
        if (render::uses_field(m.method) && !field) continue;  // these read the field
        SCOPED_TRACE(std::string(m.name) + (float64 ? " float64" : " float32") + (field ? " with field" : ""));
        engine::CompileStats stats;
        try {
          const auto spirv = engine::compile_compute(render::render_pass_source(shader, m.method, float64, field), &stats);
          EXPECT_EQ(spirv.at(0), 0x07230203u);  // SPIR-V magic
          ++compiled;
        } catch (const engine::ShaderCompileError& e) {
          ADD_FAILURE() << e.what();
        }
      }
    }
  }
  for (const auto& m : render::methods()) {
    for (int v = 0; v < 3; ++v) {
      const auto eval = v == 1 ? render::SceneEval::full_tape : render::SceneEval::pruned;
      const bool inline_outside = v == 2;
      ++variants;
      SCOPED_TRACE(std::string(m.name) + " " + render::scene_eval_name(eval) + (inline_outside ? ", inline outside" : ""));
      try {
        const auto spirv = engine::compile_compute(
            render::render_pass_source(shader, m.method, false, render::uses_field(m.method), eval, inline_outside));
        EXPECT_EQ(spirv.at(0), 0x07230203u);
        ++compiled;
      } catch (const engine::ShaderCompileError& e) {
        ADD_FAILURE() << e.what();
      }
    }
  }
  EXPECT_EQ(compiled, variants);
  EXPECT_GE(compiled, 32);  // the six methods of the paper's comparison at least
}

}  // namespace
}  // namespace qtrace
