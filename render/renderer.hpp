#pragma once
// The render pass: compiles glsl/render.comp with a generated scene and a tracer, dispatches it in
// tiles, times it with timestamp queries and reads back the per-pixel outputs.
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "engine/context.hpp"
#include "engine/shader_compiler.hpp"
#include "render/images.hpp"
#include "render/quadric_field.hpp"
#include "render/scene_shader.hpp"
#include "render/settings.hpp"

namespace qtrace::engine {
class Window;
}

namespace qtrace::render {

struct RenderTiming {
  double glslang_ms = 0;             // GLSL -> SPIR-V (0 when the SPIR-V cache had it)
  bool glslang_cached = false;
  std::size_t spirv_words = 0;
  double pipeline_ms = 0;            // vkCreateComputePipelines
  double first_dispatch_ms = 0;      // GPU time of the warm-up frame: trace + normals + shading (+ lavapipe's JIT)
  double trace_first_dispatch_ms = 0;  // GPU time of the trace-only warm-up frame (+ the JIT of its variant)
  std::vector<double> frame_ms;      // GPU time of each timed frame, tracing only (sum over its tiles)
  double median_ms = 0, min_ms = 0, max_ms = 0;
  std::optional<FieldBuildStats> field;  // quadric methods: the field's build
};

struct RenderResult {
  RenderImages images;
  RenderTiming timing;
  bool float64 = false;              // the tracer evaluated the SDF in float64
  SceneEval eval = SceneEval::inline_glsl;  // how the scene was evaluated
  float pixel_radius = 0;            // tan(fov_y / 2) / H: the cone tolerance per unit of t
  std::optional<FieldLayout> field;  // quadric methods: the grid
};

// The GLSL of the render pass for `method` on `scene`: glsl/render.comp with the scene as `eval`
// evaluates it (render/scene_shader.hpp), the generated method.glsl, the quadric field's
// declarations (with_field; the methods that use the field need them) and the float64 scene
// (float64; inline evaluation only), and with inline_outside the inlined scene for the points
// outside the pruning grid (add_scene_source). Tests compile every variant without a GPU.
engine::CompileRequest render_pass_source(const SceneShader& scene, Method method, bool float64, bool with_field,
                                          SceneEval eval = SceneEval::inline_glsl, bool inline_outside = false);

class Renderer {
 public:
  // The quadric methods use `field` when given (one field serves several renders of a scene),
  // else they build their own from settings.field.
  Renderer(const engine::Context& ctx, const SceneShader& scene, const RenderSettings& settings,
           std::shared_ptr<const QuadricField> field = nullptr);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  const RenderSettings& settings() const;

  // A trace-only warm-up frame, one warm-up frame that writes every output, then `repeat` timed frames
  // that trace only (with a pipeline variant that holds no code for the outputs and writes the depth
  // alone).
  RenderResult render();

  // The steps of render(), for a caller that interleaves the timed frames of several renderers, so
  // that a slow spell of the device is spread over all of them (qtrace bench): warm_up() first, then
  // any number of timed_frame()s, then result() (the timing of those frames and the warm-up's
  // outputs).
  void warm_up();
  void timed_frame();
  RenderResult result();

  // Interactive use (qtrace view): renders one shaded frame with `camera` and shows it in the
  // window. No readback, no timing.
  void show(engine::Window& window, const scene::Camera& camera);
  // The shaded colour image of the last frame (RGBA8, row 0 at the top).
  std::vector<std::uint8_t> download_color() const;
  // The AOV image as the last frame with outputs left it (rgba32f, row-major; the warm-up's).
  std::vector<float> download_aov() const;
  // The depth image of the timed frames (r32f, row-major): the last timed frame's depth per pixel.
  std::vector<float> download_timed_depth() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace qtrace::render
