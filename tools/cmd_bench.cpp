// `qtrace bench SCENE...`: every method at every iteration limit on every scene (with pruning on
// and/or off, from the box and/or the eye), timed on the GPU and compared with the ground truth, as
// one table (terminal, markdown) and machine-readable rows (CSV, JSON); with --report DIR also the
// plots and report.md (tools/plot-report.py). Per scene the reference is rendered once, and the
// quadric field built once per pruning mode.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <sstream>
#include <tuple>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "cli_common.hpp"
#include "commands.hpp"
#include "interrupt.hpp"
#include "output_file.hpp"
#include "progress.hpp"
#include "render/renderer.hpp"
#include "render/scene_shader.hpp"
#include "render/stats.hpp"
#include "scenegen/prune.hpp"
#include "scenegen/scene.hpp"

namespace qtrace::cli {
namespace {
namespace fs = std::filesystem;

struct BenchOptions {
  std::vector<std::string> scenes;
  std::string methods = "all", iterations = "16,32,64", size = "320x240";
  int repeat = 5;
  std::string csv, json, markdown, report;
  std::string start = "box";
  bool quiet = false;
  render::FieldSettings field;
  PruneCli prune;
  std::string glsl_variant;  // --glsl-variant: every row once more with this shader library folder
  EngineOptions engine;
};

std::vector<int> parse_int_list(const std::string& text, const std::string& option) {
  std::vector<int> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    try {
      std::size_t used = 0;
      int v = std::stoi(item, &used);
      if (used != item.size() || v < 1 || v > 1'000'000) throw std::invalid_argument(item);
      out.push_back(v);
    } catch (const std::exception&) {
      throw UsageError(option + ": '" + item + "' is not an iteration limit in 1..1000000");
    }
  }
  if (out.empty()) throw UsageError(option + ": empty list");
  return out;
}

struct Row {
  std::size_t scene;  // index into the scene list
  bool prune, from_camera;
  render::Method method;
  int iterations;
  render::RenderResult result;
  render::RayCounts counts;
  render::Accuracy accuracy;
  double rel_error_vs_sphere = -1;  // sum of depth errors / sphere tracing's at the same limit and modes
  bool variant = false;             // rendered with --glsl-variant's shader files
};

bool same_run(const Row& a, const Row& b) {
  return a.scene == b.scene && a.prune == b.prune && a.from_camera == b.from_camera && a.iterations == b.iterations &&
         a.variant == b.variant;
}

// tools/plot-report.py next to the sources of this build, or installed beside the binary.
std::string plot_script() {
  for (const fs::path& p : {fs::path(QTRACE_SOURCE_TOOLS) / "plot-report.py",
                            fs::path(QTRACE_INSTALL_SHARE) / "plot-report.py"}) {
    std::error_code ec;
    if (fs::is_regular_file(p, ec)) return p.string();
  }
  return {};
}

int run_bench(const BenchOptions& o) {
  const auto methods = parse_methods(o.methods, "--methods", false);
  const auto limits = parse_int_list(o.iterations, "--iterations");
  const Size2 size = parse_size(o.size, "--size");
  const auto prune_modes = parse_prune_modes(o.prune.modes, true);
  const auto start_modes = parse_start_modes(o.start, true);
  const bool any_prune = std::find(prune_modes.begin(), prune_modes.end(), true) != prune_modes.end();
  const render::PruneOptions prune_opts = prune_options(o.prune, any_prune);
  const render::PruneMode prune_mode = parse_prune_mode(o.prune);
  render::validate_repeat(o.repeat);
  render::validate(o.field);
  for (const auto* path : {&o.csv, &o.json, &o.markdown})
    if (!path->empty()) io::check_output_path(*path);
  if (!o.glsl_variant.empty()) {
    std::error_code ec;
    if (!fs::is_directory(o.glsl_variant, ec))
      throw UsageError("--glsl-variant: " + o.glsl_variant + " is not a folder (a copy of glsl/ with the files to try)");
  }
  // Without --glsl-variant one set of rows; with it, every row also with the variant's shader files.
  const std::vector<bool> variants = o.glsl_variant.empty() ? std::vector<bool>{false} : std::vector<bool>{false, true};
  if (!o.report.empty()) {
    std::error_code ec;
    fs::create_directories(o.report, ec);
    if (ec) throw UsageError("--report: cannot create the folder " + o.report + " (" + ec.message() + ")");
    io::check_output_path(fs::path(o.report) / "results.json");
  }
  std::vector<scene::Scene> scenes;
  for (const auto& f : o.scenes) scenes.push_back(scene::load_scene(f));  // every input error before GPU work

  auto ctx = make_context(o.engine);
  Progress progress(!o.quiet);
  const std::size_t total =
      scenes.size() * prune_modes.size() * start_modes.size() * limits.size() * methods.size() * variants.size();
  std::vector<Row> rows;
  std::vector<std::shared_ptr<const render::SceneShader>> shaders;  // per scene, for the rows' prune data
  for (std::size_t si = 0; si < scenes.size(); ++si) {
    const auto& sc = scenes[si];
    auto shader = std::make_shared<const render::SceneShader>(render::scene_shader(sc, prune_opts));
    shaders.push_back(shader);
    // The surface checks of the accuracy measure evaluate the scene on the CPU, pruned for speed.
    const scene::PrunedScene cpu(sc, {32, 0.125});
    render::RenderSettings s = scene_settings(sc, size, 1000);
    const render::TruthGeometry geometry{sc, s.camera, &cpu};
    s.shade = false;
    s.field = o.field;
    s.prune_mode = prune_mode;
    s.method = render::Method::reference;
    s.repeat = 1;
    // The ground truth starts at the box whatever the methods do: it finds the same surface.
    const std::string name = fs::path(o.scenes[si]).stem().string();
    check_interrupted();
    progress.update(fmt::format("{} | ground truth | {}/{} rows | {}", name, rows.size(), total,
                                Progress::format_seconds(progress.elapsed_s())));
    const auto truth = render::Renderer(*ctx, *shader, s).render();
    s.repeat = o.repeat;
    progress.finish();
    std::fprintf(stderr, "%s: ground truth rendered (%.1f ms)\n", o.scenes[si].c_str(), truth.timing.median_ms);
    // The rows of one iteration limit and start (every pruning mode and method) are timed together:
    // each gets its warm-up frame, then the timed frames go round the rows, so that a slow spell of
    // the device (another process, the host of a virtual machine) is spread over all of them
    // instead of slowing one row. The rows are output in the order prune, start, limit, method.
    std::shared_ptr<const render::QuadricField> fields[2];  // per pruning mode, built when first needed
    const std::size_t scene_first = rows.size();
    for (bool from_camera : start_modes) {
      s.from_camera = from_camera;
      for (int limit : limits) {
        s.max_iterations = std::uint32_t(limit);
        struct Pending {
          Row row;
          std::unique_ptr<render::Renderer> renderer;
        };
        std::vector<Pending> group;
        // The variant's rows (--glsl-variant) share the ground truth and the quadric field (built
        // with the built-in shaders) and are timed together with the others, frame by frame.
        for (bool prune : prune_modes) {
          s.prune = prune;
          for (bool variant : variants) {
            s.glsl_dir = variant ? o.glsl_variant : std::string();
            for (auto m : methods) {
              s.method = m;
              check_interrupted();
              const std::string where = fmt::format("{} | prune {} | start {} | {} | {} it{}", name, prune ? "on" : "off",
                                                    from_camera ? "camera" : "box", render::method_name(m), limit,
                                                    variant ? " | variant" : "");
              progress.update(fmt::format("{} | warm-up | {}/{} rows | {}", where, rows.size() + group.size(), total,
                                          Progress::format_seconds(progress.elapsed_s())));
              auto& field = fields[prune ? 1 : 0];
              if (render::uses_field(m) && !field) field = render::make_field(*ctx, *shader, s, field_progress(progress, where));
              auto renderer = std::make_unique<render::Renderer>(*ctx, *shader, s, render::uses_field(m) ? field : nullptr);
              renderer->warm_up();
              Row row{si, prune, from_camera, m, limit, {}, {}, {}};
              row.variant = variant;
              group.push_back({std::move(row), std::move(renderer)});
            }
          }
        }
        s.glsl_dir.clear();
        for (int round = 0; round < std::max(o.repeat, 1); ++round) {
          check_interrupted();
          progress.update(fmt::format("{} | start {} | {} it | timed frame {}/{} of {} rows | {}", name,
                                      from_camera ? "camera" : "box", limit, round + 1, std::max(o.repeat, 1),
                                      group.size(), Progress::format_seconds(progress.elapsed_s())));
          for (auto& g : group) g.renderer->timed_frame();
        }
        for (auto& g : group) {
          g.row.result = g.renderer->result();
          g.renderer.reset();
          g.row.counts = render::count_rays(g.row.result.images, sc.primitive_count);
          g.row.accuracy = render::compare_to_truth(g.row.result.images, truth.images, &geometry);
          rows.push_back(std::move(g.row));
        }
      }
    }
    // Back to the output order: pruning mode, then start, limit and method as given.
    auto position = [](const auto& list, const auto& value) {
      return std::find(list.begin(), list.end(), value) - list.begin();
    };
    std::stable_sort(rows.begin() + static_cast<std::ptrdiff_t>(scene_first), rows.end(), [&](const Row& a, const Row& b) {
      return std::tuple(position(prune_modes, a.prune), position(start_modes, a.from_camera),
                        position(limits, a.iterations)) <
             std::tuple(position(prune_modes, b.prune), position(start_modes, b.from_camera),
                        position(limits, b.iterations));
    });
    for (std::size_t i = scene_first; i < rows.size(); ++i)
      for (std::size_t j = scene_first; j < rows.size(); ++j)
        if (same_run(rows[i], rows[j]) && rows[j].method == render::Method::sphere && rows[j].accuracy.sum_depth_error > 0)
          rows[i].rel_error_vs_sphere = rows[i].accuracy.sum_depth_error / rows[j].accuracy.sum_depth_error;
  }
  progress.finish();

  // Output: one row per (scene, pruning, start, iteration limit, method).
  const auto& info = ctx->info();
  const std::string host = host_cpu();
  std::string md = fmt::format("{} / {}, Vulkan {}; host {}; {}x{}, median of {} timed frames; accuracy against the "
                               "reference (>= 1000 iterations{})\n\n",
                               info.name, info.driver, info.api_version, host, size.width, size.height, o.repeat,
                               info.float64 ? ", float64" : "");
  md += "| scene | prims | iterations | method | GPU ms | vs sphere | SDF evals/ray | iterations/ray | unconverged | "
        "status != ref | mean depth err / size | depth err sum vs sphere | field build ms | prune | prims/eval | start | "
        "false hits beyond band | false misses beyond band | surface err px (median / p99) |\n";
  md += "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  std::string csv = "scene,primitives,iterations,method,width,height,gpu_ms_median,gpu_ms_min,gpu_ms_max,repeat,"
                    "mean_sdf_evaluations,mean_sdf_evaluations_in_bounds,mean_iterations,mean_iterations_in_bounds,hits,"
                    "misses,unconverged,status_differs,mean_depth_error_rel_size,max_depth_error_rel_size,"
                    "depth_error_sum_vs_sphere,field_build_ms,device,driver,prune,eval,mean_active_primitives,"
                    "prune_build_ms,start,false_hits,false_hits_in_band,false_misses,false_misses_in_band,"
                    "surface_error_px_median,surface_error_px_p99,surface_error_px_max,surface_pixels,"
                    "unconverged_shortfall_mean_rel_size,unconverged_shortfall_max_rel_size,host_cpu";
  // With --glsl-variant, one more column: which shader files the row was rendered with.
  csv += o.glsl_variant.empty() ? "\n" : ",glsl\n";
  nlohmann::json js = nlohmann::json::array();
  for (const auto& r : rows) {
    double sphere_ms = 0;
    for (const auto& q : rows)
      if (same_run(q, r) && q.method == render::Method::sphere) sphere_ms = q.result.timing.median_ms;
    const std::string& scene = o.scenes[r.scene];
    const double diag = scenes[r.scene].bounds.diagonal();
    const render::ScenePrune* pruned = shaders[r.scene]->prune.get();
    // The grid and its tapes: the guarded code reads the same cell table.
    const bool uses_grid = r.result.eval == render::SceneEval::pruned || r.result.eval == render::SceneEval::guarded;
    const double prune_ms = uses_grid ? pruned->stats.build_ms + pruned->tape_ms : 0;
    const char* prune_name = r.prune ? "on" : "off";
    const char* start_name = r.from_camera ? "camera" : "box";
    const double field_ms = r.result.timing.field ? r.result.timing.field->gpu_ms : 0;
    const std::string name(render::method_name(r.method));
    const char* glsl_name = r.variant ? "variant" : "default";
    const auto& a = r.accuracy;
    md += fmt::format(
        "| {} | {} | {} | {} | {:.3f} | {} | {:.3f} | {:.3f} | {} | {} | {:.3g} | {} | {} | {} | {:.2f} | {} | {} | {} | "
        "{:.3g} / {:.3g} |\n",
        scene, scenes[r.scene].primitive_count, r.iterations, r.variant ? name + " (variant)" : name, r.result.timing.median_ms,
        sphere_ms > 0 ? fmt::format("{:.2f}x", r.result.timing.median_ms / sphere_ms) : "-",
        r.counts.mean_evaluations_in_bounds, r.counts.mean_iterations_in_bounds, r.counts.unconverged,
        a.status_differs, a.mean_depth_error / diag,
        r.rel_error_vs_sphere >= 0 ? fmt::format("{:.4f}", r.rel_error_vs_sphere) : "-",
        r.result.timing.field ? fmt::format("{:.0f}", field_ms) : "-", prune_name, r.counts.mean_active_primitives,
        start_name, a.false_hits - a.false_hits_in_band, a.false_misses - a.false_misses_in_band, a.surface_error_median,
        a.surface_error_p99);
    csv += fmt::format(
        "{},{},{},{},{},{},{:.6f},{:.6f},{:.6f},{},{:.6f},{:.6f},{:.6f},{:.6f},{},{},{},{},{:.6g},{:.6g},{:.6g},{:.3f},"
        "\"{}\",\"{}\",{},{},{:.6f},{:.3f},{},{},{},{},{},{:.6g},{:.6g},{:.6g},{},{:.6g},{:.6g},\"{}\"{}\n",
        scene, scenes[r.scene].primitive_count, r.iterations, name, size.width, size.height, r.result.timing.median_ms,
        r.result.timing.min_ms, r.result.timing.max_ms, o.repeat, r.counts.mean_evaluations,
        r.counts.mean_evaluations_in_bounds, r.counts.mean_iterations, r.counts.mean_iterations_in_bounds, r.counts.hits,
        r.counts.misses, r.counts.unconverged, a.status_differs, a.mean_depth_error / diag, a.max_depth_error / diag,
        r.rel_error_vs_sphere, field_ms, info.name, info.driver, prune_name, render::scene_eval_name(r.result.eval),
        r.counts.mean_active_primitives, prune_ms, start_name, a.false_hits, a.false_hits_in_band, a.false_misses,
        a.false_misses_in_band, a.surface_error_median, a.surface_error_p99, a.surface_error_max, a.same_surface,
        a.mean_shortfall / diag, a.max_shortfall / diag, host, o.glsl_variant.empty() ? "" : std::string(",") + glsl_name);
    nlohmann::json vs = render::accuracy_json(a, diag);
    vs["depth_error_sum_vs_sphere"] = r.rel_error_vs_sphere;
    js.push_back({{"scene", scene}, {"primitives", scenes[r.scene].primitive_count}, {"iterations", r.iterations},
                  {"method", name}, {"method_index", static_cast<int>(r.method)},
                  {"ground_truth", render::is_ground_truth(r.method)}, {"width", size.width}, {"height", size.height}, {"start", start_name},
                  {"gpu_ms", {{"median", r.result.timing.median_ms}, {"min", r.result.timing.min_ms},
                              {"max", r.result.timing.max_ms}, {"runs", r.result.timing.frame_ms}}},
                  {"mean_sdf_evaluations", r.counts.mean_evaluations},
                  {"mean_sdf_evaluations_in_bounds", r.counts.mean_evaluations_in_bounds},
                  {"mean_iterations", r.counts.mean_iterations},
                  {"mean_iterations_in_bounds", r.counts.mean_iterations_in_bounds},
                  {"hits", r.counts.hits}, {"misses", r.counts.misses}, {"unconverged", r.counts.unconverged},
                  {"vs_reference", vs}, {"field_build_ms", field_ms}, {"device", info.name}, {"driver", info.driver},
                  {"host_cpu", host}, {"prune", {{"requested", r.prune}, {"eval", render::scene_eval_name(r.result.eval)},
                             {"mean_active_primitives", r.counts.mean_active_primitives}, {"build_ms", prune_ms}}}});
    if (!o.glsl_variant.empty()) js.back()["glsl"] = glsl_name;
  }
  std::fwrite(md.data(), 1, md.size(), stdout);
  if (!o.csv.empty()) io::write_text_file(o.csv, csv);
  if (!o.markdown.empty()) io::write_text_file(o.markdown, md);
  if (!o.json.empty()) io::write_text_file(o.json, js.dump(2) + "\n");
  if (!o.report.empty()) {
    const fs::path dir(o.report);
    io::write_text_file(dir / "results.csv", csv);
    io::write_text_file(dir / "results.json", js.dump(2) + "\n");
    const std::string script = plot_script();
    const int plotted = script.empty() ? -1 : std::system(("/usr/bin/python3 '" + script + "' '" + o.report + "'").c_str());
    if (plotted != 0) {
      std::fprintf(stderr, "qtrace: %s; %s/report.md has the table without plots\n",
                   script.empty() ? "tools/plot-report.py was not found"
                                  : "tools/plot-report.py failed (is python3-matplotlib installed?)",
                   o.report.c_str());
      io::write_text_file(dir / "report.md", "# qtrace bench\n\n" + md);
    } else {
      std::fprintf(stderr, "wrote %s/report.md with its plots\n", o.report.c_str());
    }
  }
  return finish(*ctx);
}

}  // namespace

void add_bench_command(CLI::App& app, Run& run) {
  auto o = std::make_shared<BenchOptions>();
  auto* cmd = app.add_subcommand("bench", "Time every method at several iteration limits and compare it with the ground truth");
  cmd->add_option("scenes", o->scenes, "scene files")->required();
  cmd->add_option("--methods", o->methods,
                  "comma-separated methods, or 'all'; the reference is always the ground truth. Methods:\n" +
                      render::method_help(false))
      ->capture_default_str();
  cmd->add_option("--iterations", o->iterations, "comma-separated iteration limits")->capture_default_str();
  cmd->add_option("--size", o->size, "image size WxH")->capture_default_str();
  cmd->add_option("--repeat", o->repeat, "timed frames per measurement (the median is reported)")->capture_default_str();
  cmd->add_option("--csv", o->csv, "write the rows as CSV");
  cmd->add_option("--json", o->json, "write the rows as JSON");
  cmd->add_option("--markdown", o->markdown, "write the table as markdown");
  cmd->add_option("--report", o->report,
                  "write results.csv, results.json, the plots and report.md into this folder (plots: tools/plot-report.py "
                  "with python3-matplotlib)");
  cmd->add_option("--field-res", o->field.resolution, "quadric field: grid points along the longest axis")->capture_default_str();
  cmd->add_option("--field-rays", o->field.rays, "quadric field: rays per grid point")->capture_default_str();
  add_start_option(*cmd, o->start, true);
  add_prune_options(*cmd, o->prune, true);
  cmd->add_option("--glsl-variant", o->glsl_variant,
                  "developer tool: a folder laid out like glsl/ (a copy with the change to measure); every row is "
                  "rendered once more with its files in place of the built-in ones, timed frame by frame together with "
                  "the others (method '<name> (variant)' in the table, glsl 'variant' in the CSV and JSON); the ground "
                  "truth and the quadric field use the built-in shaders");
  add_quiet_option(*cmd, o->quiet);
  add_engine_options(*cmd, o->engine);
  cmd->callback([o, &run] { run = [o] { return run_bench(*o); }; });
}

}  // namespace qtrace::cli
