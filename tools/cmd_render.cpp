// `qtrace render SCENE`: render a scene with one or more methods and write what a researcher needs
// to judge them: the picture, depth, normals, where the work went (heatmap, AOVs), and statistics.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>

#include <fmt/core.h>

#include "cli_common.hpp"
#include "commands.hpp"
#include "heatmap.hpp"
#include "image_io.hpp"
#include "interrupt.hpp"
#include "progress.hpp"
#include "render/renderer.hpp"
#include "render/scene_shader.hpp"
#include "render/stats.hpp"
#include "scenegen/prune.hpp"
#include "scenegen/scene.hpp"

namespace qtrace::cli {
namespace {
namespace fs = std::filesystem;

struct RenderOptions {
  std::string scene, methods{render::method_name(render::Method::sphere)}, size = "640x480";
  int iterations = 64, repeat = 3, tile = 512;
  std::string eye, target, up;
  double fov = 0;
  std::string color, depth, normal, heatmap, aov, stats;
  render::FieldSettings field;
  std::string field_unit = "world";
  PruneCli prune;
  std::string start = "box";
  EngineOptions engine;
  bool quiet = false;
};

// With several methods, "out.png" becomes "out-sphere.png", "out-relaxed.png", ...
std::string output_for(const std::string& path, render::Method m, bool several) {
  if (path.empty() || !several) return path;
  fs::path p(path);
  return (p.parent_path() / (p.stem().string() + "-" + std::string(render::method_name(m)) + p.extension().string())).string();
}

void write_outputs(const RenderOptions& o, render::Method m, bool several, const render::RenderResult& r,
                   const std::string& stats_text) {
  const auto& img = r.images;
  const int W = int(img.width), H = int(img.height);
  const std::size_t n = img.pixels();
  io::StagedOutputs out;  // every file is written before any is renamed into place
  if (auto path = output_for(o.color, m, several); !path.empty()) io::write_png_rgba8(out, path, W, H, img.color);
  if (auto path = output_for(o.depth, m, several); !path.empty()) {
    std::vector<float> z(n);
    for (std::size_t i = 0; i < n; ++i) z[i] = img.aov_at(i).depth;
    io::write_exr(out, path, W, H, {"Z"}, z);
  }
  if (auto path = output_for(o.normal, m, several); !path.empty()) {
    std::vector<float> xyz(n * 3);
    for (std::size_t i = 0; i < n; ++i)
      for (int c = 0; c < 3; ++c) xyz[i * 3 + c] = img.normal_at(i)[c];
    io::write_exr(out, path, W, H, {"N.X", "N.Y", "N.Z"}, xyz);
  }
  if (auto path = output_for(o.aov, m, several); !path.empty()) {
    std::vector<float> data(n * 3);
    for (std::size_t i = 0; i < n; ++i) {
      const render::AovPixel px = img.aov_at(i);
      data[i * 3 + 0] = px.iterations;
      data[i * 3 + 1] = px.evaluations;
      data[i * 3 + 2] = float(px.status);
    }
    io::write_exr(out, path, W, H, {"iterations", "evaluations", "status"}, data);
  }
  if (auto path = output_for(o.heatmap, m, several); !path.empty()) {
    std::vector<float> iterations(n);
    for (std::size_t i = 0; i < n; ++i) iterations[i] = img.aov_at(i).iterations;
    auto h = io::make_heatmap(iterations, W, H);
    io::write_png_rgba8(out, path, h.width, h.height, h.rgba);
  }
  if (auto path = output_for(o.stats, m, several); !path.empty()) io::write_text_file(out, path, stats_text);
  out.commit();
}

int run_render(const RenderOptions& o) {
  const auto methods = parse_methods(o.methods, "--method");
  const Size2 size = parse_size(o.size, "--size");
  render::validate_iterations(o.iterations);
  render::validate_repeat(o.repeat);
  require_extension(o.color, ".png", "-o");
  require_extension(o.heatmap, ".png", "--heatmap");
  require_extension(o.depth, ".exr", "--depth");
  require_extension(o.normal, ".exr", "--normal");
  require_extension(o.aov, ".exr", "--aov");
  require_extension(o.stats, ".json", "--stats");

  // Everything that can fail on the user's input fails before any GPU work or output.
  const bool several = methods.size() > 1;
  for (auto m : methods)
    for (const auto* path : {&o.color, &o.depth, &o.normal, &o.aov, &o.heatmap, &o.stats})
      if (!path->empty()) io::check_output_path(output_for(*path, m, several));

  const scene::Scene sc = scene::load_scene(o.scene);
  const bool prune = parse_prune_modes(o.prune.modes).front();
  const render::SceneShader shader = render::scene_shader(sc, prune_options(o.prune, prune));
  render::RenderSettings settings = scene_settings(sc, size, o.iterations);
  settings.repeat = o.repeat;
  settings.tile = std::uint32_t(o.tile);
  if (!o.eye.empty()) {
    settings.camera.eye = parse_vec3(o.eye, "--eye");
    // The scene was checked with its own camera; a warning it did not get may apply to this eye.
    if (sc.warnings.empty())
      if (auto warning = scene::precision_warning(sc, settings.camera.eye))
        std::fprintf(stderr, "qtrace: %s\n", warning->c_str());
  }
  if (!o.target.empty()) settings.camera.target = parse_vec3(o.target, "--target");
  if (!o.up.empty()) settings.camera.up = parse_vec3(o.up, "--up");
  if (o.fov != 0) settings.camera.fov_y_deg = o.fov;
  settings.shade = !o.color.empty();
  settings.prune = prune;
  settings.prune_mode = parse_prune_mode(o.prune);
  settings.from_camera = parse_start_modes(o.start).front();
  settings.field = o.field;
  settings.field.distance_unit = render::parse_field_unit(o.field_unit);
  render::validate(settings.field);
  render::validate(settings);

  auto ctx = make_context(o.engine);
  const render::StatsContext sctx{o.scene,          sc.name,          ctx->info().name,   ctx->info().driver,
                                  ctx->info().api_version, shader.emit.milliseconds, shader.emit.bytes, sc.primitive_count,
                                  &shader,          host_cpu()};

  struct Row {
    render::Method method;
    render::RenderResult result;
    render::RayCounts counts;
    std::optional<render::Accuracy> accuracy;
  };
  // With the ground truth among the methods it is rendered first, so every other method's stats
  // and the table can say how far it is from it.
  std::vector<render::Method> order = methods;
  std::stable_partition(order.begin(), order.end(), render::is_ground_truth);
  const bool with_truth = render::is_ground_truth(order.front()) && several;
  const double scene_size = sc.bounds.diagonal();

  // The accuracy measures check surfaces on the CPU (pruned, for speed on big scenes).
  std::optional<scene::PrunedScene> cpu;
  if (with_truth) cpu.emplace(sc, scene::PruneSettings{32, 0.125});
  const render::TruthGeometry geometry{sc, settings.camera, cpu ? &*cpu : nullptr};

  std::vector<Row> rows;
  std::shared_ptr<const render::QuadricField> field;  // built once, shared by the quadric methods
  Progress progress(!o.quiet);
  for (auto m : order) {
    check_interrupted();
    const bool build_field = render::uses_field(m) && !field;
    progress.update(fmt::format("{} | {} | {} it | {}/{} methods | {}{}", fs::path(o.scene).stem().string(),
                                render::method_name(m), o.iterations, rows.size(), order.size(),
                                Progress::format_seconds(progress.elapsed_s()),
                                build_field ? fmt::format(" | building the quadric field: {} points x {} rays ...",
                                                          render::field_layout(shader.bounds, o.field.resolution).points(),
                                                          o.field.rays)
                                            : ""));
    settings.method = m;
    if (build_field)
      field = render::make_field(*ctx, shader, settings,
                                 field_progress(progress, fs::path(o.scene).stem().string() + " | " +
                                                              std::string(render::method_name(m))));
    render::Renderer renderer(*ctx, shader, settings, render::uses_field(m) ? field : nullptr);
    Row row{m, renderer.render(), {}, {}};
    progress.finish();  // before this method's lines on stdout
    row.counts = render::count_rays(row.result.images, sc.primitive_count);
    const auto& result = row.result;
    const auto& counts = row.counts;
    if (with_truth)
      row.accuracy =
          render::compare_to_truth(result.images, rows.empty() ? result.images : rows.front().result.images, &geometry);
    write_outputs(o, m, several, result,
                  render::stats_json(sctx, settings, result, counts, with_truth ? &*row.accuracy : nullptr, scene_size));
    std::printf("%s: %.3f ms GPU (median of %d; min %.3f, max %.3f), %dx%d, %u iterations max: %llu hits, %llu misses, "
                "%llu unconverged; mean %.2f iterations, %.2f SDF evaluations per ray%s\n",
                std::string(render::method_name(m)).c_str(), result.timing.median_ms, o.repeat, result.timing.min_ms,
                result.timing.max_ms, size.width, size.height, settings.max_iterations,
                (unsigned long long)counts.hits, (unsigned long long)counts.misses,
                (unsigned long long)counts.unconverged, counts.mean_iterations, counts.mean_evaluations,
                result.float64 ? " (float64)" : "");
    if (result.field) {
      const auto& f = *result.field;
      std::printf("  %s field: %ux%ux%u points, cell %.4g, %u rays per point, built in %.3f ms GPU\n",
                  std::string(render::method_name(m)).c_str(), f.res.x, f.res.y, f.res.z, f.cell, settings.field.rays,
                  result.timing.field->gpu_ms);
      if (settings.prune && result.timing.field->eval != render::SceneEval::pruned && !shader.field_prune_note.empty())
        std::printf("  %s field not pruned: %s\n", std::string(render::method_name(m)).c_str(),
                    shader.field_prune_note.c_str());
    }
    if (result.eval == render::SceneEval::pruned) {
      const auto& p = *shader.prune;
      std::printf("  %s pruned: %.2f of %d primitives per SDF evaluation; grid %dx%dx%d, %d trees, %.1f MiB, built in "
                  "%.1f ms + %.1f ms (host)\n",
                  std::string(render::method_name(m)).c_str(), counts.mean_active_primitives, sc.primitive_count,
                  p.grid.res.x, p.grid.res.y, p.grid.res.z, p.stats.distinct_trees, double(p.tape.bytes()) / (1 << 20),
                  p.stats.build_ms, p.tape_ms);
    } else if (settings.prune && !render::is_ground_truth(m) && !shader.prune_note.empty()) {
      std::printf("  %s not pruned: %s\n", std::string(render::method_name(m)).c_str(), shader.prune_note.c_str());
    }
    rows.push_back(std::move(row));
  }
  if (several) {
    std::printf("\n%s (%d primitives), %dx%d, %d iterations, on %s\n", o.scene.c_str(), sc.primitive_count, size.width,
                size.height, o.iterations, device_line(*ctx).c_str());
    std::printf("| method        | GPU ms (median) | vs sphere | mean SDF evals/ray | mean iterations | hits   | unconverged |%s\n",
                with_truth ? " status != ref | mean depth err / size | depth err sum vs sphere | false hits beyond band | "
                             "false misses beyond band | surface err px (median / p99) |"
                           : "");
    std::printf("|---------------|-----------------|-----------|--------------------|-----------------|--------|-------------|%s\n",
                with_truth ? "---------------|-----------------------|-------------------------|------------------------|"
                             "--------------------------|-------------------------------|"
                           : "");
    auto find = [&](render::Method m) -> const Row* {
      for (const auto& r : rows)
        if (r.method == m) return &r;
      return nullptr;
    };
    const Row* sphere = find(render::Method::sphere);
    const double base = sphere ? sphere->result.timing.median_ms : 0;
    for (auto m : methods) {
      const Row& row = *find(m);
      std::string ratio = base > 0 ? fmt::format("{:.2f}x", row.result.timing.median_ms / base) : "-";
      std::printf("| %-13s | %15.3f | %9s | %18.2f | %15.2f | %6llu | %11llu |",
                  std::string(render::method_name(row.method)).c_str(), row.result.timing.median_ms, ratio.c_str(),
                  row.counts.mean_evaluations, row.counts.mean_iterations, (unsigned long long)row.counts.hits,
                  (unsigned long long)row.counts.unconverged);
      if (with_truth) {
        const auto& a = *row.accuracy;
        const double sphere_sum = sphere ? sphere->accuracy->sum_depth_error : 0;
        std::string rel = sphere_sum > 0 ? fmt::format("{:.4f}", a.sum_depth_error / sphere_sum) : "-";
        const std::string surface = fmt::format("{:.3g} / {:.3g}", a.surface_error_median, a.surface_error_p99);
        std::printf(" %13llu | %21.3g | %23s | %22llu | %24llu | %29s |", (unsigned long long)a.status_differs,
                    a.mean_depth_error / scene_size, rel.c_str(), (unsigned long long)(a.false_hits - a.false_hits_in_band),
                    (unsigned long long)(a.false_misses - a.false_misses_in_band), surface.c_str());
      }
      std::printf("\n");
    }
    if (with_truth)
      std::printf("(against the reference render: pixels whose miss/hit/unconverged status differs; |depth - reference "
                  "depth| where the reference hits and the method stopped (hit or unconverged); its sum relative to "
                  "sphere tracing's, in the spirit of the paper's Table 1; false hits and misses that no pixel cone "
                  "explains; distance between the method's and the reference's hit points on the same surface, in pixel "
                  "footprints. docs/tracers.md defines each measure)\n");
  }
  return finish(*ctx);
}

}  // namespace

void add_render_command(CLI::App& app, Run& run) {
  auto o = std::make_shared<RenderOptions>();
  auto* cmd = app.add_subcommand("render", "Render a scene (.json, .csg or .scad) with one or more tracing methods");
  cmd->add_option("scene", o->scene, "scene file")->required();
  cmd->add_option("--method", o->methods,
                  "a method, a comma-separated list, or 'all' (several: output names get -METHOD before the "
                  "extension). Methods:\n" + render::method_help())
      ->capture_default_str();
  cmd->add_option("--size", o->size, "image size WxH")->capture_default_str();
  cmd->add_option("--iterations", o->iterations, "iteration limit per ray")->capture_default_str();
  cmd->add_option("--eye", o->eye, "camera position x,y,z (overrides the scene camera)");
  cmd->add_option("--target", o->target, "camera target x,y,z");
  cmd->add_option("--up", o->up, "camera up vector x,y,z");
  cmd->add_option("--fov", o->fov, "vertical field of view in degrees, in (0, 180); the pixel cone limits it further: tan(fov/2) / height <= 0.5 "
                  "(docs/tracers.md, \"Widest cone\")");
  cmd->add_option("-o,--output", o->color, "shaded colour image (.png)");
  cmd->add_option("--depth", o->depth, "depth (.exr, float32 channel Z, +inf where the ray missed)");
  cmd->add_option("--normal", o->normal, "normals (.exr, channels N.X N.Y N.Z, 0 on a miss)");
  cmd->add_option("--heatmap", o->heatmap, "iterations per pixel, colour-mapped with a legend (.png)");
  cmd->add_option("--aov", o->aov, "per-pixel iterations, SDF evaluations and status 0 miss/1 hit/2 unconverged (.exr)");
  cmd->add_option("--stats", o->stats, "statistics (.json): timing, counts, compile costs");
  cmd->add_option("--repeat", o->repeat, "timed dispatches after one warm-up; the median is reported")->capture_default_str();
  cmd->add_option("--tile", o->tile, "tile edge in pixels (one dispatch per tile)")->capture_default_str();
  cmd->add_option("--field-res", o->field.resolution, "quadric field: grid points along the longest axis")
      ->capture_default_str();
  cmd->add_option("--field-rays", o->field.rays, "quadric field: rays per grid point (the paper: 70 x 70 = 4900)")
      ->capture_default_str();
  cmd->add_option("--field-margin", o->field.k_margin, "quadric field: k is lowered by this after the min over rays")
      ->capture_default_str();
  cmd->add_option("--field-unit", o->field_unit,
                  "quadric field: length unit of the quadrics, 'world' (the paper) or 'distance' (the stored distance)")
      ->capture_default_str();
  cmd->add_option("--field-threshold", o->field.phase1_threshold,
                  "quadric tracing: phase 1 ends at steps shorter than this many cells")
      ->capture_default_str();
  add_prune_options(*cmd, o->prune);
  add_start_option(*cmd, o->start);
  add_engine_options(*cmd, o->engine);
  add_quiet_option(*cmd, o->quiet);
  cmd->callback([o, &run] { run = [o] { return run_render(*o); }; });
}

}  // namespace qtrace::cli
