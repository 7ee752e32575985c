#pragma once
// Scene -> what the GPU passes need: the generated scene.glsl and the conservative bounding box.
// The one place where a scene becomes shader input (render, bench, view, emit-glsl and the tests).
#include <string>

#include "scenegen/glsl_emitter.hpp"
#include "scenegen/scene.hpp"

namespace qtrace::render {

struct SceneShader {
  std::string glsl;        // scene.glsl (scenegen/glsl_emitter.hpp)
  scene::Aabb bounds;      // the scene's conservative bounding box (finite)
  scene::EmitStats emit;   // generation time and size
  int primitives = 0;
};

SceneShader scene_shader(const scene::Scene& scene);

}  // namespace qtrace::render
