#pragma once
// Helpers for the render integration tests: render a scene with the engine, evaluate rays on the CPU.
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "glsl_emitter.hpp"
#include "renderer.hpp"
#include "analytic.hpp"
#include "scene.hpp"

namespace qtrace::test {

inline engine::SceneShader shader_for(const scene::Scene& sc) {
  return {scene::emit_glsl(sc), {sc.bounds.lo.x, sc.bounds.lo.y, sc.bounds.lo.z},
          {sc.bounds.hi.x, sc.bounds.hi.y, sc.bounds.hi.z}};
}

inline engine::CameraSetup camera_setup(const scene::Camera& c) {
  return {{c.eye.x, c.eye.y, c.eye.z}, {c.target.x, c.target.y, c.target.z}, {c.up.x, c.up.y, c.up.z}, c.fov_y_deg};
}

inline engine::RenderResult render(const engine::Context& ctx, const scene::Scene& sc, engine::Method method,
                                   std::uint32_t width, std::uint32_t height, std::uint32_t iterations,
                                   const engine::CameraSetup& camera, const engine::FieldSettings& field = {}) {
  engine::RenderSettings s;
  s.method = method;
  s.width = width;
  s.height = height;
  s.max_iterations = iterations;
  s.camera = camera;
  s.shade = false;
  s.repeat = 1;
  s.field = field;
  engine::Renderer renderer(ctx, shader_for(sc), s);
  return renderer.render();
}

// The documented camera ray of pixel (x, y), in double precision.
inline glm::dvec3 pixel_ray(const engine::CameraBasis& b, int x, int y, int W, int H) {
  auto v = [](const std::array<double, 3>& a) { return glm::dvec3(a[0], a[1], a[2]); };
  const double sx = (2.0 * (x + 0.5) / W - 1.0) * b.tan_half_fov * double(W) / H;
  const double sy = (1.0 - 2.0 * (y + 0.5) / H) * b.tan_half_fov;
  return glm::normalize(v(b.forward) + sx * v(b.right) + sy * v(b.up));
}

inline glm::dvec3 to_dvec3(const std::array<double, 3>& a) { return {a[0], a[1], a[2]}; }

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
