#pragma once
// Per-render statistics, computed from the AOV image (so the counts are exactly the sums over it),
// and their JSON form (the --stats file).
#include <cstdint>
#include <string>
#include <vector>

#include "render/images.hpp"
#include "scenegen/scene.hpp"
#include "render/renderer.hpp"
#include "render/scene_shader.hpp"
#include "render/settings.hpp"

namespace qtrace::render {

struct RayCounts {
  std::uint64_t rays = 0, hits = 0, misses = 0, unconverged = 0;
  double mean_iterations = 0, max_iterations = 0;
  double mean_evaluations = 0, max_evaluations = 0;
  // Rays that entered the scene's bounding box (at least one iteration or SDF evaluation, or not a
  // miss), and means over them.
  std::uint64_t rays_in_bounds = 0;
  double mean_iterations_in_bounds = 0, mean_evaluations_in_bounds = 0;
  // Primitives (leaves) evaluated per SDF evaluation, over the whole image: measured by the tape
  // interpreter; with the inlined scene, every primitive every time.
  double mean_active_primitives = 0;
};

// Over every pixel of the image (rays that miss the bounding box count with 0 iterations).
// `primitives`: the scene's, for renders without a per-pixel leaf count.
RayCounts count_rays(const RenderImages& images, int primitives = 0);

// A render against the ground truth (the reference method's render of the same view).
struct Accuracy {
  std::uint64_t status_differs = 0;  // pixels whose status (miss / hit / unconverged) differs from the truth's
  // Depth error: over the pixels the truth hits and the method stopped on (hit, or ran out of
  // iterations there: an unconverged ray's error is how far short it stopped, the error the paper's
  // Table 1 measures), |t - t_truth|.
  std::uint64_t depth_compared = 0;
  double sum_depth_error = 0;
  double mean_depth_error = 0, max_depth_error = 0;
  // Classification: the method hits where the truth misses (false hits) and the reverse (false
  // misses). With the scene's geometry given, a false hit whose stopping point lies within the
  // cone tolerance eps(t) = t * pixel_radius of the surface (CPU SDF, double precision) is counted as
  // in the band: the termination rule accepts it by design; the others are errors.
  std::uint64_t false_hits = 0, false_hits_in_band = 0, false_misses = 0;
  // Over the pixels both hit: |t - t_truth|.
  std::uint64_t both_hit = 0;
  double mean_hit_depth_error = 0, max_hit_depth_error = 0;
};

// What a false hit is checked against: the scene and the view of both renders.
struct TruthGeometry {
  const scene::Scene& scene;
  scene::Camera camera;
};

Accuracy compare_to_truth(const RenderImages& images, const RenderImages& truth, const TruthGeometry* geometry = nullptr);

struct StatsContext {
  std::string scene_file, scene_name, device, driver, api_version;
  double scene_glsl_ms = 0;   // scene GLSL generation
  std::size_t scene_glsl_bytes = 0;
  int primitives = 0;
  const SceneShader* shader = nullptr;  // for the "prune" section
};

// `accuracy` (when the ground truth was rendered too) adds a "vs_reference" section; depth errors
// are given absolute and relative to `scene_size`.
std::string stats_json(const StatsContext& context, const RenderSettings& settings,
                       const RenderResult& result, const RayCounts& counts,
                       const Accuracy* accuracy = nullptr, double scene_size = 1);

}  // namespace qtrace::render
