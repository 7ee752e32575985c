// `qtrace render SCENE`: render a scene with one or more methods and write what a researcher needs
// to judge them: the picture, depth, normals, where the work went (heatmap, AOVs), and statistics.
#include <algorithm>
#include <cmath>
#include <optional>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include <fmt/core.h>

#include "cli_common.hpp"
#include "commands.hpp"
#include "cpu_reference.hpp"
#include "glsl_emitter.hpp"
#include "heatmap.hpp"
#include "image_io.hpp"
#include "render_stats.hpp"
#include "renderer.hpp"
#include "scene.hpp"

namespace qtrace::cli {
namespace {
namespace fs = std::filesystem;

struct RenderOptions {
  std::string scene, methods = "sphere", size = "640x480";
  int iterations = 64, repeat = 3, tile = 512;
  std::string eye, target, up;
  double fov = 0;
  std::string color, depth, normal, heatmap, aov, stats;
  engine::FieldSettings field;
  std::string field_unit = "world";
  EngineOptions engine;
};

std::vector<engine::Method> parse_methods(const std::string& text) {
  std::vector<engine::Method> out;
  if (text == "all") return engine::all_methods();
  std::stringstream in(text);
  std::string name;
  while (std::getline(in, name, ',')) {
    auto m = engine::parse_method(name);
    if (!m) {
      std::string known;
      for (auto k : engine::all_methods()) known += (known.empty() ? "" : ", ") + std::string(engine::method_name(k));
      throw UsageError("--method: unknown method '" + name + "' (known: " + known + ", or all)");
    }
    out.push_back(*m);
  }
  if (out.empty()) throw UsageError("--method: no method given");
  return out;
}

// With several methods, "out.png" becomes "out-sphere.png", "out-relaxed.png", ...
std::string output_for(const std::string& path, engine::Method m, bool several) {
  if (path.empty() || !several) return path;
  fs::path p(path);
  return (p.parent_path() / (p.stem().string() + "-" + std::string(engine::method_name(m)) + p.extension().string())).string();
}

void require_extension(const std::string& path, const char* ext, const char* option) {
  if (!path.empty() && fs::path(path).extension() != ext)
    throw UsageError(std::string(option) + ": '" + path + "' must end in " + ext);
}

void write_outputs(const RenderOptions& o, engine::Method m, bool several, const engine::RenderResult& r,
                   const std::string& stats_text) {
  const auto& img = r.images;
  const int W = int(img.width), H = int(img.height);
  const std::size_t n = std::size_t(W) * H;
  io::StagedOutputs out;  // every file is written before any is renamed into place
  if (auto path = output_for(o.color, m, several); !path.empty()) io::write_png_rgba8(out, path, W, H, img.color);
  if (auto path = output_for(o.depth, m, several); !path.empty()) {
    std::vector<float> z(n);
    for (std::size_t i = 0; i < n; ++i) z[i] = img.aov[i * 4];
    io::write_exr(out, path, W, H, {"Z"}, z);
  }
  if (auto path = output_for(o.normal, m, several); !path.empty()) {
    std::vector<float> xyz(n * 3);
    for (std::size_t i = 0; i < n; ++i)
      for (int c = 0; c < 3; ++c) xyz[i * 3 + c] = img.normal[i * 4 + c];
    io::write_exr(out, path, W, H, {"N.X", "N.Y", "N.Z"}, xyz);
  }
  if (auto path = output_for(o.aov, m, several); !path.empty()) {
    std::vector<float> data(n * 3);
    for (std::size_t i = 0; i < n; ++i) {
      data[i * 3 + 0] = img.aov[i * 4 + 1];
      data[i * 3 + 1] = img.aov[i * 4 + 2];
      data[i * 3 + 2] = img.aov[i * 4 + 3];
    }
    io::write_exr(out, path, W, H, {"iterations", "evaluations", "status"}, data);
  }
  if (auto path = output_for(o.heatmap, m, several); !path.empty()) {
    std::vector<float> iterations(n);
    for (std::size_t i = 0; i < n; ++i) iterations[i] = img.aov[i * 4 + 1];
    auto h = io::make_heatmap(iterations, W, H);
    io::write_png_rgba8(out, path, h.width, h.height, h.rgba);
  }
  if (auto path = output_for(o.stats, m, several); !path.empty()) io::write_text_file(out, path, stats_text);
  out.commit();
}

int run_render(const RenderOptions& o) {
  const auto methods = parse_methods(o.methods);
  const Size2 size = parse_size(o.size, "--size");
  if (o.iterations < 1 || o.iterations > 1'000'000) throw UsageError("--iterations: must be in 1..1000000");
  if (o.repeat < 1 || o.repeat > 1000) throw UsageError("--repeat: must be in 1..1000");
  if (o.tile < 8 || o.tile > 16384) throw UsageError("--tile: must be in 8..16384");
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

  scene::Scene sc = scene::load_scene(o.scene);
  scene::EmitStats emit_stats{};
  engine::SceneShader shader{scene::emit_glsl(sc, &emit_stats), {sc.bounds.lo.x, sc.bounds.lo.y, sc.bounds.lo.z},
                             {sc.bounds.hi.x, sc.bounds.hi.y, sc.bounds.hi.z}};
  const scene::Camera cam = scene::camera_or_default(sc);
  engine::RenderSettings settings;
  settings.width = std::uint32_t(size.width);
  settings.height = std::uint32_t(size.height);
  settings.max_iterations = std::uint32_t(o.iterations);
  settings.repeat = o.repeat;
  settings.tile = std::uint32_t(o.tile);
  settings.camera = {{cam.eye.x, cam.eye.y, cam.eye.z}, {cam.target.x, cam.target.y, cam.target.z},
                     {cam.up.x, cam.up.y, cam.up.z}, cam.fov_y_deg};
  if (!o.eye.empty()) settings.camera.eye = parse_vec3(o.eye, "--eye");
  if (!o.target.empty()) settings.camera.target = parse_vec3(o.target, "--target");
  if (!o.up.empty()) settings.camera.up = parse_vec3(o.up, "--up");
  if (o.fov != 0) settings.camera.fov_y_deg = o.fov;
  try {
    engine::camera_basis(settings.camera);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  settings.shade = !o.color.empty();
  settings.field = o.field;
  if (o.field_unit != "world" && o.field_unit != "distance")
    throw UsageError("--field-unit: 'world' or 'distance', got '" + o.field_unit + "'");
  settings.field.distance_unit = o.field_unit == "distance";
  if (o.field.resolution < 3 || o.field.resolution > 256) throw UsageError("--field-res: must be in 3..256");
  if (o.field.rays < 1 || o.field.rays > 1'000'000) throw UsageError("--field-rays: must be in 1..1000000");
  if (!(o.field.k_margin >= 0 && o.field.k_margin <= 2)) throw UsageError("--field-margin: must be in [0, 2]");
  if (!(o.field.phase1_threshold > 0 && o.field.phase1_threshold <= 100))
    throw UsageError("--field-threshold: must be in (0, 100] cells");

  auto ctx = make_context(o.engine);
  StatsContext sctx{o.scene, sc.name, ctx->info().name, ctx->info().driver, ctx->info().api_version,
                    emit_stats.milliseconds, emit_stats.bytes, sc.primitive_count};

  struct Row {
    engine::Method method;
    engine::RenderResult result;
    RayCounts counts;
    std::optional<Accuracy> accuracy;
  };
  // With the ground truth among the methods it is rendered first, so every other method's stats
  // and the table can say how far it is from it.
  std::vector<engine::Method> order = methods;
  std::stable_partition(order.begin(), order.end(), [](engine::Method m) { return m == engine::Method::reference; });
  const bool with_truth = order.front() == engine::Method::reference && several;
  const double scene_size = sc.bounds.diagonal();

  std::vector<Row> rows;
  std::shared_ptr<const engine::QuadricField> field;  // built once, shared by the quadric methods
  for (auto m : order) {
    settings.method = m;
    if (engine::uses_field(m) && !field) field = std::make_shared<engine::QuadricField>(*ctx, shader, settings.field);
    engine::Renderer renderer(*ctx, shader, settings, engine::uses_field(m) ? field : nullptr);
    Row row{m, renderer.render(), {}, {}};
    row.counts = count_rays(row.result.images);
    const auto& result = row.result;
    const auto& counts = row.counts;
    if (with_truth) row.accuracy = compare_to_truth(result.images, rows.empty() ? result.images : rows.front().result.images);
    write_outputs(o, m, several, result,
                  stats_json(sctx, settings, result, counts, with_truth ? &*row.accuracy : nullptr, scene_size));
    std::printf("%s: %.3f ms GPU (median of %d; min %.3f, max %.3f), %dx%d, %u iterations max: %llu hits, %llu misses, "
                "%llu unconverged; mean %.2f iterations, %.2f SDF evaluations per ray%s\n",
                std::string(engine::method_name(m)).c_str(), result.timing.median_ms, o.repeat, result.timing.min_ms,
                result.timing.max_ms, size.width, size.height, settings.max_iterations,
                (unsigned long long)counts.hits, (unsigned long long)counts.misses,
                (unsigned long long)counts.unconverged, counts.mean_iterations, counts.mean_evaluations,
                result.float64 ? " (float64)" : "");
    if (result.field) {
      const auto& f = *result.field;
      std::printf("  %s field: %ux%ux%u points, cell %.4g, %u rays per point, built in %.3f ms GPU\n",
                  std::string(engine::method_name(m)).c_str(), f.res[0], f.res[1], f.res[2], f.cell, settings.field.rays,
                  result.timing.field->gpu_ms);
    }
    rows.push_back(std::move(row));
  }
  if (several) {
    std::printf("\n%s (%d primitives), %dx%d, %d iterations, on %s\n", o.scene.c_str(), sc.primitive_count, size.width,
                size.height, o.iterations, device_line(*ctx).c_str());
    std::printf("| method        | GPU ms (median) | vs sphere | mean SDF evals/ray | mean iterations | hits   | unconverged |%s\n",
                with_truth ? " status != ref | mean depth err / size | depth err sum vs sphere |" : "");
    std::printf("|---------------|-----------------|-----------|--------------------|-----------------|--------|-------------|%s\n",
                with_truth ? "---------------|-----------------------|-------------------------|" : "");
    auto find = [&](engine::Method m) -> const Row* {
      for (const auto& r : rows)
        if (r.method == m) return &r;
      return nullptr;
    };
    const Row* sphere = find(engine::Method::sphere);
    const double base = sphere ? sphere->result.timing.median_ms : 0;
    for (auto m : methods) {
      const Row& row = *find(m);
      std::string ratio = base > 0 ? fmt::format("{:.2f}x", row.result.timing.median_ms / base) : "-";
      std::printf("| %-13s | %15.3f | %9s | %18.2f | %15.2f | %6llu | %11llu |",
                  std::string(engine::method_name(row.method)).c_str(), row.result.timing.median_ms, ratio.c_str(),
                  row.counts.mean_evaluations, row.counts.mean_iterations, (unsigned long long)row.counts.hits,
                  (unsigned long long)row.counts.unconverged);
      if (with_truth) {
        const auto& a = *row.accuracy;
        const double sphere_sum = sphere ? sphere->accuracy->sum_depth_error : 0;
        std::string rel = sphere_sum > 0 ? fmt::format("{:.4f}", a.sum_depth_error / sphere_sum) : "-";
        std::printf(" %13llu | %21.3g | %23s |", (unsigned long long)a.status_differs, a.mean_depth_error / scene_size,
                    rel.c_str());
      }
      std::printf("\n");
    }
    if (with_truth)
      std::printf("(against the reference render: pixels whose miss/hit/unconverged status differs; |depth - reference "
                  "depth| where the reference hits and the method stopped (hit or unconverged); its sum relative to "
                  "sphere tracing's, in the spirit of the paper's Table 1)\n");
  }
  return finish(*ctx);
}

}  // namespace

void add_render_command(CLI::App& app, Run& run) {
  auto o = std::make_shared<RenderOptions>();
  auto* cmd = app.add_subcommand("render", "Render a scene (.json, .csg or .scad) with one or more tracing methods");
  cmd->add_option("scene", o->scene, "scene file")->required();
  cmd->add_option("--method", o->methods,
                  "sphere, relaxed, enhanced, reference, quadric (configuration (i): field, then the exact SDF) or "
                  "quadric-field (configuration (ii): the field alone); a comma-separated list or 'all' renders each "
                  "(output names then get -METHOD before the extension)")
      ->capture_default_str();
  cmd->add_option("--size", o->size, "image size WxH")->capture_default_str();
  cmd->add_option("--iterations", o->iterations, "iteration limit per ray")->capture_default_str();
  cmd->add_option("--eye", o->eye, "camera position x,y,z (overrides the scene camera)");
  cmd->add_option("--target", o->target, "camera target x,y,z");
  cmd->add_option("--up", o->up, "camera up vector x,y,z");
  cmd->add_option("--fov", o->fov, "vertical field of view in degrees, in (0, 180)");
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
  add_engine_options(*cmd, o->engine);
  cmd->callback([o, &run] { run = [o] { return run_render(*o); }; });
}

}  // namespace qtrace::cli
