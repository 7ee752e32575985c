#include "stats.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>

#include <nlohmann/json.hpp>

#include "render/camera.hpp"
#include "scenegen/cpu_reference.hpp"

namespace qtrace::render {
namespace {
std::array<double, 3> xyz(const glm::dvec3& v) { return {v.x, v.y, v.z}; }
}  // namespace

RayCounts count_rays(const RenderImages& images, int primitives) {
  RayCounts c;
  const std::size_t n = images.pixels();
  double iterations = 0, evaluations = 0, leaves = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const AovPixel px = images.aov_at(i);
    c.hits += px.status == kStatusHit;
    c.misses += px.status == kStatusMiss;
    c.unconverged += px.status == kStatusUnconverged;
    iterations += px.iterations;
    evaluations += px.evaluations;
    // A ray that misses the bounding box does no work and misses; every other ray entered it.
    c.rays_in_bounds += px.iterations > 0 || px.evaluations > 0 || px.status != kStatusMiss;
    c.max_iterations = std::max(c.max_iterations, double(px.iterations));
    c.max_evaluations = std::max(c.max_evaluations, double(px.evaluations));
    leaves += images.leaves.empty() ? double(px.evaluations) * primitives : double(images.leaves[i]);
  }
  c.mean_active_primitives = evaluations > 0 ? leaves / evaluations : 0;
  c.rays = n;
  c.mean_iterations = n ? iterations / n : 0;
  c.mean_evaluations = n ? evaluations / n : 0;
  c.mean_iterations_in_bounds = c.rays_in_bounds ? iterations / c.rays_in_bounds : 0;
  c.mean_evaluations_in_bounds = c.rays_in_bounds ? evaluations / c.rays_in_bounds : 0;
  return c;
}

Accuracy compare_to_truth(const RenderImages& img, const RenderImages& truth, const TruthGeometry* geometry) {
  Accuracy a;
  const std::size_t n = img.pixels();
  std::optional<CameraBasis> basis;
  if (geometry) basis = camera_basis(geometry->camera);
  const double pixel_radius = basis ? basis->tan_half_fov / img.height : 0;
  for (std::size_t i = 0; i < n; ++i) {
    const AovPixel px = img.aov_at(i), tx = truth.aov_at(i);
    a.status_differs += px.status != tx.status;
    if (px.status != kStatusMiss && tx.status == kStatusHit) {
      const double e = std::abs(double(px.depth) - double(tx.depth));
      a.depth_compared++;
      a.sum_depth_error += e;
      a.max_depth_error = std::max(a.max_depth_error, e);
    }
    if (px.status == kStatusHit && tx.status == kStatusMiss) {
      a.false_hits++;
      if (basis) {
        const int x = int(i % img.width), y = int(i / img.width);
        const glm::dvec3 p = basis->eye + double(px.depth) * pixel_ray(*basis, x, y, int(img.width), int(img.height));
        // 0.1 % for the float32 ray the GPU traced.
        a.false_hits_in_band += std::abs(scene::sdf(geometry->scene, p)) <= 1.001 * px.depth * pixel_radius;
      }
    }
    a.false_misses += px.status == kStatusMiss && tx.status == kStatusHit;
    if (px.status == kStatusHit && tx.status == kStatusHit) {
      const double e = std::abs(double(px.depth) - double(tx.depth));
      a.both_hit++;
      a.mean_hit_depth_error += e;
      a.max_hit_depth_error = std::max(a.max_hit_depth_error, e);
    }
  }
  a.mean_depth_error = a.depth_compared ? a.sum_depth_error / a.depth_compared : 0;
  if (a.both_hit) a.mean_hit_depth_error /= double(a.both_hit);
  return a;
}

std::string stats_json(const StatsContext& ctx, const RenderSettings& s, const RenderResult& r,
                       const RayCounts& c, const Accuracy* acc, double size) {
  using nlohmann::json;
  const auto& cam = s.camera;
  json j = {
      {"qtrace_stats", 1},
      {"method", std::string(method_name(s.method))},
      {"scene", {{"file", ctx.scene_file}, {"name", ctx.scene_name}, {"primitives", ctx.primitives}}},
      {"device", {{"name", ctx.device}, {"driver", ctx.driver}, {"vulkan", ctx.api_version}}},
      {"image", {{"width", s.width}, {"height", s.height}, {"tile", s.tile}}},
      {"camera", {{"eye", xyz(cam.eye)}, {"target", xyz(cam.target)}, {"up", xyz(cam.up)}, {"fov_y", cam.fov_y_deg}}},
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
  // Per-region pruning: what was asked, how the scene was evaluated, the structure and its cost.
  json prune = {{"requested", s.prune}, {"eval", scene_eval_name(r.eval)}, {"mean_active_primitives", c.mean_active_primitives}};
  if (ctx.shader && !ctx.shader->prune_note.empty()) prune["note"] = ctx.shader->prune_note;
  if (ctx.shader && ctx.shader->prune) {
    const ScenePrune& p = *ctx.shader->prune;
    prune["grid"] = {{"resolution", {p.grid.res.x, p.grid.res.y, p.grid.res.z}}, {"cell", p.grid.cell}, {"lo", xyz(p.grid.lo)}};
    prune["cells"] = p.stats.cells;
    prune["trees"] = p.stats.distinct_trees;
    prune["instructions"] = p.tape.instructions;
    prune["bytes"] = p.tape.bytes();
    prune["build_ms"] = p.stats.build_ms;
    prune["tape_ms"] = p.tape_ms;
    prune["levels"] = p.stats.levels;
    prune["mean_primitives_per_cell"] = p.stats.mean_primitives;
    prune["mean_primitives_per_cell_near_surface"] = p.stats.mean_primitives_near;
    prune["max_primitives_per_cell"] = p.stats.max_primitives;
  }
  j["prune"] = prune;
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
    j["field"] = {{"resolution", {f.res.x, f.res.y, f.res.z}},
                  {"cell", f.cell},
                  {"lo", xyz(f.lo)},
                  {"rays_per_point", s.field.rays},
                  {"k_margin", s.field.k_margin},
                  {"unit", field_unit_name(s.field.distance_unit)},
                  {"phase1_threshold_cells", s.field.phase1_threshold},
                  {"bytes", fs.bytes},
                  {"build_gpu_ms", fs.gpu_ms},
                  {"glslang_ms", fs.glslang_ms},
                  {"pipeline_ms", fs.pipeline_ms}};
  }
  return j.dump(2) + "\n";
}

}  // namespace qtrace::render
