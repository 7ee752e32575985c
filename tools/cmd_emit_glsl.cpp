// `qtrace emit-glsl SCENE`: print the GLSL that scenegen generates for a scene.
#include <chrono>
#include <cstdio>

#include "cli_common.hpp"
#include "commands.hpp"
#include "render/renderer.hpp"
#include "render/scene_shader.hpp"
#include "scenegen/scene.hpp"

namespace qtrace::cli {

void add_emit_glsl_command(CLI::App& app, Run& run) {
  struct Options {
    std::string scene;
    bool stats = false;
    EngineOptions engine;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("emit-glsl", "Print the generated GLSL of a scene (the scene.glsl the shaders include)");
  cmd->add_option("scene", o->scene, "scene file (.json, .csg, .scad)")->required();
  cmd->add_flag("--stats", o->stats,
                "instead of the source, report its compile cost: generation, glslang, and Vulkan pipeline creation "
                "of the sphere-tracing render pass");
  add_engine_options(*cmd, o->engine);
  cmd->callback([o, &run] {
    run = [o] {
      const scene::Scene sc = scene::load_scene(o->scene);
      const render::SceneShader shader = render::scene_shader(sc);
      const scene::EmitStats& es = shader.emit;
      if (!o->stats) {
        std::fwrite(shader.glsl.data(), 1, shader.glsl.size(), stdout);
        return kExitOk;
      }
      auto ctx = make_context(o->engine);
      render::RenderSettings settings;
      settings.width = settings.height = 8;
      settings.camera.eye = {0, 0, 1};
      settings.camera.target = {0, 0, 0};
      settings.camera.up = {0, 1, 0};
      settings.camera.fov_y_deg = 45;
      render::Renderer renderer(*ctx, shader, settings);
      auto r = renderer.render();
      std::printf("scene %s: %d primitives, %d operators\n", o->scene.c_str(), es.primitives, es.operators);
      std::printf("  GLSL generation   %10.3f ms  (%zu bytes)\n", es.milliseconds, es.bytes);
      std::printf("  glslang -> SPIR-V %10.3f ms  (%zu words, render pass with the sphere tracer)\n", r.timing.glslang_ms,
                  r.timing.spirv_words);
      std::printf("  pipeline creation %10.3f ms\n", r.timing.pipeline_ms);
      std::printf("  first dispatch    %10.3f ms  (8x8 pixels; on lavapipe this includes the LLVM JIT)\n",
                  r.timing.first_dispatch_ms);
      std::printf("  device: %s\n", device_line(*ctx).c_str());
      return finish(*ctx);
    };
  });
}

}  // namespace qtrace::cli
