#include "render_stats.hpp"

#include <algorithm>
#include <cmath>

#include <nlohmann/json.hpp>

namespace qtrace::cli {

RayCounts count_rays(const engine::RenderImages& images) {
  RayCounts c;
  const std::size_t n = std::size_t(images.width) * images.height;
  double iterations = 0, evaluations = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const float* px = &images.aov[i * 4];
    const auto status = static_cast<std::uint32_t>(px[3]);
    c.hits += status == engine::kStatusHit;
    c.misses += status == engine::kStatusMiss;
    c.unconverged += status == engine::kStatusUnconverged;
    iterations += px[1];
    evaluations += px[2];
    // A ray that misses the bounding box does no work and misses; every other ray entered it.
    c.rays_in_bounds += px[1] > 0 || px[2] > 0 || status != engine::kStatusMiss;
    c.max_iterations = std::max(c.max_iterations, double(px[1]));
    c.max_evaluations = std::max(c.max_evaluations, double(px[2]));
  }
  c.rays = n;
  c.mean_iterations = n ? iterations / n : 0;
  c.mean_evaluations = n ? evaluations / n : 0;
  c.mean_iterations_in_bounds = c.rays_in_bounds ? iterations / c.rays_in_bounds : 0;
  c.mean_evaluations_in_bounds = c.rays_in_bounds ? evaluations / c.rays_in_bounds : 0;
  return c;
}

Accuracy compare_to_truth(const engine::RenderImages& img, const engine::RenderImages& truth) {
  Accuracy a;
  const std::size_t n = std::size_t(img.width) * img.height;
  for (std::size_t i = 0; i < n; ++i) {
    const float* px = &img.aov[i * 4];
    const float* tx = &truth.aov[i * 4];
    a.status_differs += px[3] != tx[3];
    if (std::uint32_t(px[3]) != engine::kStatusMiss && std::uint32_t(tx[3]) == engine::kStatusHit) {
      const double e = std::abs(double(px[0]) - double(tx[0]));
      a.depth_compared++;
      a.sum_depth_error += e;
      a.max_depth_error = std::max(a.max_depth_error, e);
    }
  }
  a.mean_depth_error = a.depth_compared ? a.sum_depth_error / a.depth_compared : 0;
  return a;
}

std::string stats_json(const StatsContext& ctx, const engine::RenderSettings& s, const engine::RenderResult& r,
                       const RayCounts& c, const Accuracy* acc, double size) {
  using nlohmann::json;
  const auto& cam = s.camera;
  json j = {
      {"qtrace_stats", 1},
      {"method", std::string(engine::method_name(s.method))},
      {"scene", {{"file", ctx.scene_file}, {"name", ctx.scene_name}, {"primitives", ctx.primitives}}},
      {"device", {{"name", ctx.device}, {"driver", ctx.driver}, {"vulkan", ctx.api_version}}},
      {"image", {{"width", s.width}, {"height", s.height}, {"tile", s.tile}}},
      {"camera", {{"eye", cam.eye}, {"target", cam.target}, {"up", cam.up}, {"fov_y", cam.fov_y_deg}}},
      {"iteration_limit", s.max_iterations},
      {"precision", r.float64 ? "float64" : "float32"},
      {"pixel_radius", r.pixel_radius},
      {"parameters", {{"relax_omega", s.relax_omega}, {"enhanced_omega", s.enhanced_omega}}},
      {"gpu_ms",
       {{"median", r.timing.median_ms},
        {"min", r.timing.min_ms},
        {"max", r.timing.max_ms},
        {"runs", r.timing.frame_ms},
        {"repeat", r.timing.frame_ms.size()},
        {"warmup", r.timing.first_dispatch_ms}}},
      {"compile_ms",
       {{"scene_glsl", ctx.scene_glsl_ms},
        {"scene_glsl_bytes", ctx.scene_glsl_bytes},
        {"glslang", r.timing.glslang_ms},
        {"glslang_cached", r.timing.glslang_cached},
        {"spirv_words", r.timing.spirv_words},
        {"pipeline", r.timing.pipeline_ms}}},
      {"rays",
       {{"total", c.rays},
        {"hits", c.hits},
        {"misses", c.misses},
        {"unconverged", c.unconverged},
        {"mean_iterations", c.mean_iterations},
        {"max_iterations", c.max_iterations},
        {"mean_sdf_evaluations", c.mean_evaluations},
        {"max_sdf_evaluations", c.max_evaluations},
        {"in_bounds", c.rays_in_bounds},
        {"mean_iterations_in_bounds", c.mean_iterations_in_bounds},
        {"mean_sdf_evaluations_in_bounds", c.mean_evaluations_in_bounds}}},
  };
  if (acc) {
    j["vs_reference"] = {{"status_differs", acc->status_differs},
                         {"depth_compared", acc->depth_compared},
                         {"sum_depth_error", acc->sum_depth_error},
                         {"mean_depth_error", acc->mean_depth_error},
                         {"max_depth_error", acc->max_depth_error},
                         {"mean_depth_error_rel_size", acc->mean_depth_error / size},
                         {"max_depth_error_rel_size", acc->max_depth_error / size}};
  }
  if (r.field) {
    const auto& f = *r.field;
    const auto& fs = *r.timing.field;
    j["field"] = {{"resolution", {f.res[0], f.res[1], f.res[2]}},
                  {"cell", f.cell},
                  {"lo", f.lo},
                  {"rays_per_point", s.field.rays},
                  {"k_margin", s.field.k_margin},
                  {"unit", s.field.distance_unit ? "distance" : "world"},
                  {"phase1_threshold_cells", s.field.phase1_threshold},
                  {"bytes", fs.bytes},
                  {"build_gpu_ms", fs.gpu_ms},
                  {"glslang_ms", fs.glslang_ms},
                  {"pipeline_ms", fs.pipeline_ms}};
  }
  return j.dump(2) + "\n";
}

}  // namespace qtrace::cli
