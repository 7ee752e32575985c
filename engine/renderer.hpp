#pragma once
// The render pass: compiles glsl/render.comp with a generated scene and a tracer, dispatches it in
// tiles, times it with timestamp queries and reads back the per-pixel outputs.
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "context.hpp"
#include "quadric_field.hpp"

namespace qtrace::engine {

enum class Method {
  sphere,         // Hart 1996
  relaxed,        // Keinert et al. 2014, omega = 1.6
  enhanced,       // Balint & Valasek 2018, omega = 0.95
  reference,      // ground truth: >= 1000 iterations, tight tolerance, float64 where available
  quadric,        // Balint & Kiglics 2021, configuration (i): field steps, then enhanced on the exact SDF
  quadric_field,  // configuration (ii): field steps, then the interpolated field alone (no SDF)
};

// Per-pixel termination status (AOV channel 3); the values of QT_STATUS_* in glsl/render_interface.h.
inline constexpr std::uint32_t kStatusMiss = 0, kStatusHit = 1, kStatusUnconverged = 2;

std::string_view method_name(Method m);
std::optional<Method> parse_method(std::string_view name);
const std::vector<Method>& all_methods();
bool uses_field(Method m);

struct CameraSetup {
  std::array<double, 3> eye{0, 0, 5}, target{0, 0, 0}, up{0, 1, 0};
  double fov_y_deg = 45;
};

// f = normalize(target - eye), r = normalize(cross(f, up)), u = cross(r, f) (the documented camera).
struct CameraBasis {
  std::array<double, 3> eye, forward, right, up;
  double tan_half_fov;
};
// Throws std::invalid_argument when eye == target or up is parallel to the view direction.
CameraBasis camera_basis(const CameraSetup& camera);

struct SceneShader {
  std::string glsl;                  // the generated scene.glsl (scenegen::emit_glsl)
  std::array<double, 3> lo, hi;      // the scene's conservative bounding box
};

struct RenderSettings {
  Method method = Method::sphere;
  std::uint32_t width = 640, height = 480;
  std::uint32_t max_iterations = 64;
  CameraSetup camera;
  bool shade = true;
  std::uint32_t tile = 512;          // tile edge in pixels; one dispatch per tile
  int repeat = 1;                    // timed dispatches after one warm-up
  float relax_omega = 1.6f;          // relaxed sphere tracing (Keinert et al. 2014)
  float enhanced_omega = 0.95f;      // enhanced sphere tracing (Balint & Valasek 2018)
  bool allow_float64 = true;         // the reference runs in float64 when the device has shaderFloat64
  FieldSettings field;               // the quadric methods' field
};

struct RenderImages {
  std::uint32_t width = 0, height = 0;
  std::vector<std::uint8_t> color;   // RGBA8, row 0 at the top
  std::vector<float> aov;            // 4 per pixel: depth (+inf on miss), iterations, SDF evaluations, status
  std::vector<float> normal;         // 4 per pixel: xyz unit normal (0 on miss), 0
};

struct RenderTiming {
  double glslang_ms = 0;             // GLSL -> SPIR-V (0 when the SPIR-V cache had it)
  bool glslang_cached = false;
  std::size_t spirv_words = 0;
  double pipeline_ms = 0;            // vkCreateComputePipelines
  double first_dispatch_ms = 0;      // GPU time of the warm-up frame: trace + normals + shading (+ lavapipe's JIT)
  std::vector<double> frame_ms;      // GPU time of each timed frame, tracing only (sum over its tiles)
  double median_ms = 0, min_ms = 0, max_ms = 0;
  std::optional<FieldBuildStats> field;  // quadric methods: the field's build
};

struct RenderResult {
  RenderImages images;
  RenderTiming timing;
  bool float64 = false;              // the tracer evaluated the SDF in float64
  float pixel_radius = 0;            // tan(fov_y / 2) / H: the cone tolerance per unit of t
  std::optional<FieldLayout> field;  // quadric methods: the grid
};

class Renderer {
 public:
  // The quadric methods use `field` when given (one field serves several renders of a scene),
  // else they build their own from settings.field.
  Renderer(const Context& ctx, const SceneShader& scene, const RenderSettings& settings,
           std::shared_ptr<const QuadricField> field = nullptr);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  RenderResult render();

  // Interactive use (qtrace view): records one shaded frame, every tile, into colour_image() with
  // the given camera. No readback, no timing.
  void record_frame(vk::CommandBuffer cb, const CameraSetup& camera);
  const class Image& color_image() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace qtrace::engine
