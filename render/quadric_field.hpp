#pragma once
// The quadric field of paper Sec. 5, built on the GPU by glsl/field/build_field.comp: a grid of
// cubic cells over the scene's bounding box; per grid point the SDF value and an unbounding quadric
// (docs/quadric-math.md).
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include <glm/glm.hpp>

#include "engine/buffer.hpp"
#include "engine/context.hpp"
#include "engine/image.hpp"
#include "render/scene_shader.hpp"
#include "render/settings.hpp"

namespace qtrace::render {

// Grid geometry: cubic cells of edge `cell`; `res` grid points per axis at the cell centres; the box
// [lo, lo + res * cell] holds the scene's bounding box with at least one cell to spare on each side.
struct FieldLayout {
  glm::dvec3 lo{0.0};
  double cell = 0;
  glm::uvec3 res{0};
  std::size_t points() const { return std::size_t(res.x) * res.y * res.z; }
};
FieldLayout field_layout(const scene::Aabb& scene_box, std::uint32_t resolution);

// The directions of the build's rays from each grid point: `rays` points of a Fibonacci sphere
// (z = 1 - 2 (i + 1/2) / rays, azimuth i times the golden angle), listed along a Hilbert curve over
// their octahedral map. Consecutive entries are neighbouring directions, and the ray pass traces
// consecutive entries from one grid point in neighbouring invocations (docs/tracers.md, "The
// field's rays in SIMD groups").
std::vector<glm::vec4> field_ray_directions(std::uint32_t rays);

// The most rays of one grid point that one chunk of the build's ray pass traces (a chunk is a layer
// of grid points times a range of rays): a whole number of blocks of QT_FIELD_RAY_INTERLEAVE x
// QT_FIELD_RAYS_PER_INVOCATION rays, few enough that the direct dispatch over the layer
// (blocks x INTERLEAVE x res.x invocations along x) and the indirect one over its work list (at
// most blocks x res.x x res.y items, INTERLEAVE invocations each) stay within 65535 work groups per
// dimension, the least every device supports.
std::uint32_t field_chunk_rays(const FieldLayout& layout);
// The most layers of grid points (along z) in one chunk of `chunk_rays` rays per point: all of them
// where the work list of the slab (blocks x res.x x res.y x layers items) fits the same limit, and at
// least one.
std::uint32_t field_chunk_layers(const FieldLayout& layout, std::uint32_t chunk_rays);

struct FieldBuildStats {
  double gpu_ms = 0;             // the three passes (sum of their submissions), timed after a warm-up on a
                                 // 1-point grid (no JIT inside)
  double glslang_ms = 0;         // the three passes' GLSL -> SPIR-V
  double pipeline_ms = 0;        // their vkCreateComputePipelines
  std::size_t bytes = 0;         // size of the field image
  SceneEval eval = SceneEval::inline_glsl;  // how the build evaluated the scene
};

// Called after each chunk of the build (a slab of layers of grid points times a range of rays) with
// the work done and its total, counted in layers times ranges of rays. It may throw to cancel the
// build: the field is then not constructed and nothing is left on the device.
using FieldProgress = std::function<void(std::size_t done, std::size_t total)>;

class QuadricField {
 public:
  // The build evaluates the scene as `eval` says (render/scene_shader.hpp).
  QuadricField(const engine::Context& ctx, const SceneShader& scene, const FieldSettings& settings,
               SceneEval eval = SceneEval::inline_glsl, const FieldProgress& progress = {});
  ~QuadricField();

  const FieldLayout& layout() const { return layout_; }
  const FieldSettings& settings() const { return settings_; }
  SceneEval eval() const { return eval_; }
  const FieldBuildStats& stats() const { return stats_; }
  const engine::Image& image() const { return *image_; }
  const engine::Buffer& params() const { return *params_; }

  // rgba32f texels (d, (2 + k) n), x fastest: for tests and diagnostics.
  std::vector<float> download() const { return image_->download_as<float>(); }

 private:
  FieldSettings settings_;
  SceneEval eval_;
  FieldLayout layout_;
  FieldBuildStats stats_;
  std::unique_ptr<engine::Image> image_;
  std::unique_ptr<engine::Buffer> params_;
};

// The field a render with `settings` uses: built from settings.field, evaluating the scene as the
// render's methods do (pruned when settings.prune is on and the scene has a pruning grid), except
// that scenes below PruneOptions::field_min_primitives are evaluated unpruned (scene.prune_field).
std::shared_ptr<const QuadricField> make_field(const engine::Context& ctx, const SceneShader& scene,
                                               const RenderSettings& settings, const FieldProgress& progress = {});

}  // namespace qtrace::render
