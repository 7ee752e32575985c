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

namespace {

double quantile(std::vector<double>& v, double q) {
  if (v.empty()) return 0;
  const auto k = static_cast<std::size_t>(q * double(v.size() - 1) + 0.5);
  std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(k), v.end());
  return v[k];
}

// The checks against the surface along one pixel's ray.
class RayChecks {
 public:
  RayChecks(const TruthGeometry& g, const RenderImages& img)
      : g_(g), basis_(camera_basis(g.camera)), pixel_radius_(basis_.tan_half_fov / img.height),
        floor_(1e-6 * g.scene.bounds.diagonal()), width_(int(img.width)), height_(int(img.height)) {
    // A few float32 ulps of the coordinates: the GPU traced the ray in float32.
    const double m = std::max({glm::length(g.scene.bounds.lo), glm::length(g.scene.bounds.hi), glm::length(basis_.eye)});
    slack_ = 4 * 1.2e-7 * (m + g.scene.bounds.diagonal());
  }

  double eps(double t) const { return std::max(t * pixel_radius_, floor_); }
  double footprint(double t) const { return 2.0 * t * pixel_radius_; }

  void start(std::size_t pixel) {
    dir_ = pixel_ray(basis_, int(pixel % std::size_t(width_)), int(pixel / std::size_t(width_)), width_, height_);
  }
  double sdf_at(double t) const {
    const glm::dvec3 p = basis_.eye + t * dir_;
    return g_.fast ? g_.fast->sdf(p) : scene::sdf(g_.scene, p);
  }
  bool within_band(double t) const { return std::abs(sdf_at(t)) <= 1.001 * eps(t) + slack_; }

  // The truth's ray grazes the surface at t: it goes no deeper than eps into the solid over the 64
  // tolerances after t.
  bool grazes(double t) const {
    for (int k = 1; k <= 64; ++k) {
      const double u = t + k * eps(t);
      if (sdf_at(u) < -(1.001 * eps(u) + slack_)) return false;
    }
    return true;
  }

  // Between the two stopping points the ray stays within eps of the surface (at most 256 samples;
  // a longer stretch counts as another surface).
  bool same_surface(double a, double b) const {
    const double lo = std::min(a, b), hi = std::max(a, b);
    const double step = 0.5 * eps(lo);
    const double n = std::ceil((hi - lo) / step);
    if (n > 256) return false;
    for (int k = 0; k <= int(n); ++k) {
      const double u = std::min(lo + k * step, hi);
      if (sdf_at(u) > 1.001 * eps(u) + slack_) return false;
    }
    return true;
  }

 private:
  const TruthGeometry& g_;
  CameraBasis basis_;
  double pixel_radius_, floor_, slack_ = 0;
  int width_, height_;
  glm::dvec3 dir_{0.0};
};

}  // namespace

Accuracy compare_to_truth(const RenderImages& img, const RenderImages& truth, const TruthGeometry* geometry) {
  Accuracy a;
  const std::size_t n = img.pixels();
  std::optional<RayChecks> checks;
  if (geometry) checks.emplace(*geometry, img);
  std::vector<double> surface;
  double shortfall = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const AovPixel px = img.aov_at(i), tx = truth.aov_at(i);
    const double t = px.depth, t_ref = tx.depth;
    if (checks) checks->start(i);
    a.status_differs += px.status != tx.status;
    if (px.status != kStatusMiss && tx.status == kStatusHit) {
      const double e = std::abs(t - t_ref);
      a.depth_compared++;
      a.sum_depth_error += e;
      a.max_depth_error = std::max(a.max_depth_error, e);
    }
    if (px.status == kStatusHit && tx.status == kStatusMiss) {
      a.false_hits++;
      if (checks) a.false_hits_in_band += checks->within_band(t);
    }
    if (px.status == kStatusMiss && tx.status == kStatusHit) {
      a.false_misses++;
      if (checks) a.false_misses_in_band += checks->grazes(t_ref);
    }
    if (px.status == kStatusHit && tx.status == kStatusHit) {
      const double e = std::abs(t - t_ref);
      a.both_hit++;
      a.mean_hit_depth_error += e;
      a.max_hit_depth_error = std::max(a.max_hit_depth_error, e);
      if (checks && checks->same_surface(t, t_ref)) surface.push_back(e / checks->footprint(t_ref));
    }
    if (px.status == kStatusUnconverged) {
      a.unconverged++;
      if (tx.status == kStatusHit) {
        a.unconverged_truth_hits++;
        shortfall += t_ref - t;
        a.max_shortfall = std::max(a.max_shortfall, t_ref - t);
      }
    }
  }
  a.mean_depth_error = a.depth_compared ? a.sum_depth_error / double(a.depth_compared) : 0;
  if (a.both_hit) a.mean_hit_depth_error /= double(a.both_hit);
  if (a.unconverged_truth_hits) a.mean_shortfall = shortfall / double(a.unconverged_truth_hits);
  a.same_surface = surface.size();
  if (!surface.empty()) {
    a.surface_error_max = *std::max_element(surface.begin(), surface.end());
    a.surface_error_p99 = quantile(surface, 0.99);
    a.surface_error_median = quantile(surface, 0.5);
  }
  return a;
}

nlohmann::json accuracy_json(const Accuracy& a, double size) {
  return {{"status_differs", a.status_differs},
          {"depth_compared", a.depth_compared},
          {"sum_depth_error", a.sum_depth_error},
          {"mean_depth_error", a.mean_depth_error},
          {"max_depth_error", a.max_depth_error},
          {"mean_depth_error_rel_size", a.mean_depth_error / size},
          {"max_depth_error_rel_size", a.max_depth_error / size},
          {"false_hits", a.false_hits},
          {"false_hits_in_band", a.false_hits_in_band},
          {"false_hits_beyond", a.false_hits - a.false_hits_in_band},
          {"false_misses", a.false_misses},
          {"false_misses_in_band", a.false_misses_in_band},
          {"false_misses_beyond", a.false_misses - a.false_misses_in_band},
          {"surface_error_px",
           {{"median", a.surface_error_median}, {"p99", a.surface_error_p99}, {"max", a.surface_error_max},
            {"pixels", a.same_surface}}},
          {"unconverged", a.unconverged},
          {"unconverged_truth_hits", a.unconverged_truth_hits},
          {"unconverged_shortfall_rel_size", {{"mean", a.mean_shortfall / size}, {"max", a.max_shortfall / size}}}};
}

std::string stats_json(const StatsContext& ctx, const RenderSettings& s, const RenderResult& r,
                       const RayCounts& c, const Accuracy* acc, double size) {
  using nlohmann::json;
  const auto& cam = s.camera;
  json j = {
      {"qtrace_stats", 1},
      {"method", std::string(method_name(s.method))},
      {"scene", {{"file", ctx.scene_file}, {"name", ctx.scene_name}, {"primitives", ctx.primitives}}},
      {"device", {{"name", ctx.device}, {"driver", ctx.driver}, {"vulkan", ctx.api_version}, {"host_cpu", ctx.host_cpu}}},
      {"image", {{"width", s.width}, {"height", s.height}, {"tile", s.tile}}},
      {"camera", {{"eye", xyz(cam.eye)}, {"target", xyz(cam.target)}, {"up", xyz(cam.up)}, {"fov_y", cam.fov_y_deg}}},
      {"iteration_limit", s.max_iterations},
      {"start", s.from_camera ? "camera" : "box"},
      {"precision", r.float64 ? "float64" : "float32"},
      {"pixel_radius", r.pixel_radius},
      {"parameters", {{"relax_omega", s.relax_omega}, {"enhanced_omega", s.enhanced_omega}}},
      {"gpu_ms",
       {{"median", r.timing.median_ms},
        {"min", r.timing.min_ms},
        {"max", r.timing.max_ms},
        {"runs", r.timing.frame_ms},
        {"repeat", r.timing.frame_ms.size()},
        {"warmup", r.timing.first_dispatch_ms},
        {"trace_warmup", r.timing.trace_first_dispatch_ms}}},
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
    if (p.stats.crowded_from > 0)  // --prune-res auto refined the grid of a crowded scene
      prune["crowded"] = {{"from_resolution", p.stats.crowded_from},
                          {"mean_primitives_per_cell_near_surface", p.stats.crowded_near}};
  }
  j["prune"] = prune;
  if (acc) {
    j["vs_reference"] = accuracy_json(*acc, size);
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
                  {"pipeline_ms", fs.pipeline_ms},
                  {"eval", scene_eval_name(fs.eval)}};
    if (ctx.shader && fs.eval != SceneEval::pruned && s.prune && !ctx.shader->field_prune_note.empty())
      j["field"]["note"] = ctx.shader->field_prune_note;
  }
  return j.dump(2) + "\n";
}

}  // namespace qtrace::render
