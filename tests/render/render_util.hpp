#pragma once
// Helpers for the render integration tests: render a scene with the engine, evaluate rays on the CPU.
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "analytic.hpp"
#include "render/camera.hpp"
#include "render/renderer.hpp"
#include "render/scene_shader.hpp"
#include "scenegen/scene.hpp"

namespace qtrace::test {

inline render::RenderResult render(const engine::Context& ctx, const scene::Scene& sc, render::Method method,
                                   std::uint32_t width, std::uint32_t height, std::uint32_t iterations,
                                   const scene::Camera& camera, const render::FieldSettings& field = {}) {
  render::RenderSettings s;
  s.method = method;
  s.width = width;
  s.height = height;
  s.max_iterations = iterations;
  s.camera = camera;
  s.shade = false;
  s.repeat = 1;
  s.field = field;
  render::Renderer renderer(ctx, render::scene_shader(sc), s);
  return renderer.render();
}

// Every shipped scene file (scenes/**/*.json and *.csg), sorted.
inline std::vector<std::filesystem::path> shipped_scenes() {
  std::vector<std::filesystem::path> out;
  for (const auto& e : std::filesystem::recursive_directory_iterator(std::filesystem::path(QTRACE_TEST_SOURCE_DIR) / "scenes")) {
    auto ext = e.path().extension();
    if (ext == ".json" || ext == ".csg") out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

// The qtrace scene (JSON) of a union of closed-form primitives, numbers written round-trip exact.
inline std::string json_number(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}
inline std::string json_vec(const glm::dvec3& v) { return "[" + json_number(v.x) + "," + json_number(v.y) + "," + json_number(v.z) + "]"; }

// The same primitives as a qtrace scene: a union of translated primitives.
inline std::string scene_json(const std::vector<AnalyticPrimitive>& prims) {
  std::string s = R"({"qtrace_scene": 1, "root": {"type": "union", "children": [)";
  for (std::size_t i = 0; i < prims.size(); ++i) {
    const auto& p = prims[i];
    std::string prim;
    switch (p.kind) {
      case AnalyticPrimitive::Kind::sphere: prim = R"({"type":"sphere","r":)" + json_number(p.radius) + "}"; break;
      case AnalyticPrimitive::Kind::box: prim = R"({"type":"box","size":)" + json_vec(p.size) + "}"; break;
      case AnalyticPrimitive::Kind::cylinder:
        prim = R"({"type":"cylinder","r":)" + json_number(p.radius) + R"(,"h":)" + json_number(p.height) + R"(,"axis":")" +
               std::string(1, "xyz"[p.axis]) + "\"}";
        break;
    }
    s += (i ? "," : "") + std::string(R"({"type":"translate","v":)") + json_vec(p.center) + R"(,"children":[)" + prim + "]}";
  }
  return s + "]}}";
}

}  // namespace qtrace::test
