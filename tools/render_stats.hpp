#pragma once
// Per-render statistics, computed from the AOV image (so the counts are exactly the sums over it),
// and their JSON form (the --stats file).
#include <cstdint>
#include <string>
#include <vector>

#include "renderer.hpp"

namespace qtrace::cli {

struct RayCounts {
  std::uint64_t rays = 0, hits = 0, misses = 0, unconverged = 0;
  double mean_iterations = 0, max_iterations = 0;
  double mean_evaluations = 0, max_evaluations = 0;
  // Rays that entered the scene's bounding box (at least one iteration or SDF evaluation, or not a
  // miss), and means over them.
  std::uint64_t rays_in_bounds = 0;
  double mean_iterations_in_bounds = 0, mean_evaluations_in_bounds = 0;
};

// Over every pixel of the image (rays that miss the bounding box count with 0 iterations).
RayCounts count_rays(const engine::RenderImages& images);

// A render against the ground truth (the reference method's render of the same view).
struct Accuracy {
  std::uint64_t status_differs = 0;  // pixels whose status (miss / hit / unconverged) differs from the truth's
  // Depth error: over the pixels the truth hits and the method stopped on (hit, or ran out of
  // iterations there: an unconverged ray's error is how far short it stopped, the error the paper's
  // Table 1 measures), |t - t_truth|.
  std::uint64_t depth_compared = 0;
  double sum_depth_error = 0;
  double mean_depth_error = 0, max_depth_error = 0;
};
Accuracy compare_to_truth(const engine::RenderImages& images, const engine::RenderImages& truth);

struct StatsContext {
  std::string scene_file, scene_name, device, driver, api_version;
  double scene_glsl_ms = 0;   // scene GLSL generation
  std::size_t scene_glsl_bytes = 0;
  int primitives = 0;
};

// `accuracy` (when the ground truth was rendered too) adds a "vs_reference" section; depth errors
// are given absolute and relative to `scene_size`.
std::string stats_json(const StatsContext& context, const engine::RenderSettings& settings,
                       const engine::RenderResult& result, const RayCounts& counts,
                       const Accuracy* accuracy = nullptr, double scene_size = 1);

}  // namespace qtrace::cli
