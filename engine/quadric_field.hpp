#pragma once
// The quadric field of paper Sec. 5, built on the GPU by glsl/field/build_field.comp: a grid of
// cubic cells over the scene's bounding box; per grid point the SDF value and an unbounding quadric.
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "buffer.hpp"
#include "context.hpp"
#include "image.hpp"

namespace qtrace::engine {

struct SceneShader;

struct FieldSettings {
  std::uint32_t resolution = 16;      // grid points along the box's longest axis (the paper: 16)
  std::uint32_t rays = 4900;          // rays per grid point (the paper: 70 x 70)
  float k_margin = 0.02f;             // k is lowered by this after the min over the rays (safety)
  bool distance_unit = false;         // quadric length unit: false = world units (paper), true = stored distance
  float phase1_threshold = 0.25f;     // phase 1 ends when its step is shorter than this many cells
  std::uint32_t build_steps = 256;    // sphere-tracing steps per build ray
  float hit_tolerance = 1e-3f;        // build rays stop this close to the surface, in cells
};

// Grid geometry: cubic cells of edge `cell`; `res` grid points per axis at the cell centres; the box
// [lo, lo + res * cell] holds the scene's bounding box with at least one cell to spare on each side.
struct FieldLayout {
  std::array<double, 3> lo{};
  double cell = 0;
  std::array<std::uint32_t, 3> res{};
  std::size_t points() const { return std::size_t(res[0]) * res[1] * res[2]; }
};
FieldLayout field_layout(const std::array<double, 3>& scene_lo, const std::array<double, 3>& scene_hi,
                         std::uint32_t resolution);

struct FieldBuildStats {
  double gpu_ms = 0;             // the three passes, timed after a warm-up on a 1-point grid (no JIT inside)
  double glslang_ms = 0;         // the three passes' GLSL -> SPIR-V
  double pipeline_ms = 0;        // their vkCreateComputePipelines
  std::size_t bytes = 0;         // size of the field image
};

class QuadricField {
 public:
  QuadricField(const Context& ctx, const SceneShader& scene, const FieldSettings& settings);
  ~QuadricField();

  const FieldLayout& layout() const { return layout_; }
  const FieldSettings& settings() const { return settings_; }
  const FieldBuildStats& stats() const { return stats_; }
  const Image& image() const { return *image_; }
  const Buffer& params() const { return *params_; }

  // rgba32f texels (d, (2 + k) n), x fastest: for tests and diagnostics.
  std::vector<float> download() const { return image_->download_as<float>(); }

 private:
  struct Passes;
  const Context& ctx_;
  FieldSettings settings_;
  FieldLayout layout_;
  FieldBuildStats stats_;
  std::unique_ptr<Image> image_;
  std::unique_ptr<Buffer> params_;
};

}  // namespace qtrace::engine
