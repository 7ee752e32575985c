#pragma once
// Per-render statistics, computed from the AOV image (so the counts are exactly the sums over it),
// and their JSON form (the --stats file).
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "render/images.hpp"
#include "scenegen/prune.hpp"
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

// A render against the ground truth (the reference method's render of the same view), measured
// so that its causes separate (docs/tracers.md, "Accuracy"). eps(t) is the tracers' cone tolerance,
// max(t * pixel_radius, 1e-6 * scene size); the checks against the surface use the scene's CPU SDF
// in double precision and need TruthGeometry (without it only the counts are filled in).
struct Accuracy {
  std::uint64_t status_differs = 0;  // pixels whose status (miss / hit / unconverged) differs from the truth's
  // The paper's Table 1: over the pixels the truth hits and the method stopped on (hit, or ran out of
  // iterations there: an unconverged ray's error is how far short it stopped), |t - t_truth|.
  std::uint64_t depth_compared = 0;
  double sum_depth_error = 0;
  double mean_depth_error = 0, max_depth_error = 0;
  // 1. Classification. False hits: the method hits where the truth misses; in the band when the
  // stopping point lies within eps(t) of the surface, which the termination rule accepts by design
  // (a ray passing a silhouette within a pixel's cone). False misses: the method misses where the
  // truth hits; in the band when the truth's ray only grazes the surface (it does not go deeper than
  // eps into the solid over the 64 tolerances after the truth's hit). The others are errors.
  std::uint64_t false_hits = 0, false_hits_in_band = 0, false_misses = 0, false_misses_in_band = 0;
  // 2. Surface error: over the pixels where both hit the same surface (the ray stays within eps of
  // the surface between the two stopping points), |t - t_truth| in pixel footprints at that depth
  // (the width of a pixel at t_truth, 2 t_truth pixel_radius).
  std::uint64_t same_surface = 0;
  double surface_error_median = 0, surface_error_p99 = 0, surface_error_max = 0;
  // Over every pixel both hit: |t - t_truth| (world units).
  std::uint64_t both_hit = 0;
  double mean_hit_depth_error = 0, max_hit_depth_error = 0;
  // 3. Convergence: rays that ran out of iterations; where the truth hits, how far short they stopped
  // (t_truth - t, world units).
  std::uint64_t unconverged = 0, unconverged_truth_hits = 0;
  double mean_shortfall = 0, max_shortfall = 0;
};

// What the surface checks use: the scene (a pruned CPU evaluator of it, when given, for speed; it
// has the same values) and the view of both renders.
struct TruthGeometry {
  const scene::Scene& scene;
  scene::Camera camera;
  const scene::PrunedScene* fast = nullptr;
};

Accuracy compare_to_truth(const RenderImages& images, const RenderImages& truth, const TruthGeometry* geometry = nullptr);

// The "vs_reference" object of --stats and of the bench rows; depth errors absolute and relative
// to `scene_size`.
nlohmann::json accuracy_json(const Accuracy& accuracy, double scene_size);

struct StatsContext {
  std::string scene_file, scene_name, device, driver, api_version;
  double scene_glsl_ms = 0;   // scene GLSL generation
  std::size_t scene_glsl_bytes = 0;
  int primitives = 0;
  const SceneShader* shader = nullptr;  // for the "prune" section
  std::string host_cpu;                 // the host's CPU (tools/cli_common.hpp, host_cpu)
};

// `accuracy` (when the ground truth was rendered too) adds a "vs_reference" section; depth errors
// are given absolute and relative to `scene_size`.
std::string stats_json(const StatsContext& context, const RenderSettings& settings,
                       const RenderResult& result, const RayCounts& counts,
                       const Accuracy* accuracy = nullptr, double scene_size = 1);

}  // namespace qtrace::render
