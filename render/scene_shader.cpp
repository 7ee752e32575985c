#include "scene_shader.hpp"

namespace qtrace::render {

SceneShader scene_shader(const scene::Scene& scene) {
  SceneShader s;
  s.glsl = scene::emit_glsl(scene, &s.emit);
  s.bounds = scene.bounds;
  s.primitives = scene.primitive_count;
  return s;
}

}  // namespace qtrace::render
