// `qtrace field SCENE`: build the quadric field exactly as a render would and write it out for
// inspection: the grid as an EXR, slices of d and k as pictures, the statistics of k and, with
// --verify, how often each grid point's empty side actually holds solid (render/field_inspect.hpp).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <system_error>

#include <fmt/core.h>

#include "cli_common.hpp"
#include "commands.hpp"
#include "heatmap.hpp"
#include "image_io.hpp"
#include "interrupt.hpp"
#include "progress.hpp"
#include "render/field_inspect.hpp"
#include "render/quadric_field.hpp"
#include "render/scene_shader.hpp"
#include "scenegen/scene.hpp"

namespace qtrace::cli {
namespace {
namespace fs = std::filesystem;

struct FieldOptions {
  std::string scene, exr, slices, stats;
  int verify = 0;
  render::FieldSettings field;
  std::string field_unit = "world";
  PruneCli prune;
  EngineOptions engine;
  bool quiet = false;
};

constexpr const char* kAxisNames = "xyz";

// The six slice files under DIR.
std::vector<fs::path> slice_paths(const std::string& dir) {
  std::vector<fs::path> out;
  for (const char* q : {"d", "k"})
    for (int a = 0; a < 3; ++a) out.push_back(fs::path(dir) / fmt::format("{}-{}.png", q, kAxisNames[a]));
  return out;
}

// The volume as one 2D image: the (y, z) rows of the grid stacked, row z * res.y + y from the top,
// column x; channels d, k, n.x, n.y, n.z, valid. OpenEXR has no volume images, and one image keeps
// the file readable by every EXR tool; the header attributes give the geometry back.
void write_field_exr(io::StagedOutputs& out, const std::string& path, const render::QuadricField& field,
                     const std::vector<render::FieldPoint>& points, const std::string& scene_file) {
  const auto& l = field.layout();
  const auto& s = field.settings();
  std::vector<float> data(points.size() * 6);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto& p = points[i];
    float* c = &data[i * 6];  // texel order (x fastest, then y, then z) is the stacked row order
    c[0] = p.d, c[1] = p.k, c[2] = p.n.x, c[3] = p.n.y, c[4] = p.n.z, c[5] = p.valid ? 1.0f : 0.0f;
  }
  const io::ImageAttributes attributes = {
      {"qtrace:layout", "volume as stacked z slices: row z * res.y + y (from the top), column x"},
      {"qtrace:res", fmt::format("{} {} {}", l.res.x, l.res.y, l.res.z)},
      {"qtrace:lo", fmt::format("{:.17g} {:.17g} {:.17g}", l.lo.x, l.lo.y, l.lo.z)},
      {"qtrace:cell", fmt::format("{:.17g}", l.cell)},
      {"qtrace:rays", std::to_string(s.rays)},
      {"qtrace:margin", fmt::format("{:.9g}", s.k_margin)},
      {"qtrace:unit", render::field_unit_name(s.distance_unit)},
      {"qtrace:eval", render::scene_eval_name(field.eval())},
      {"qtrace:scene", scene_file},
  };
  io::write_exr(out, path, int(l.res.x), int(l.res.y * l.res.z), {"d", "k", "n.x", "n.y", "n.z", "valid"}, data,
                attributes);
}

void write_slices(io::StagedOutputs& out, const std::string& dir, const render::QuadricField& field,
                  const std::vector<render::FieldPoint>& points, const render::FieldSummary& summary) {
  const auto& l = field.layout();
  // One scale for all six pictures: at least 256 pixels along the grid's longest axis.
  const std::uint32_t longest = std::max({l.res.x, l.res.y, l.res.z});
  const int scale = int((256 + longest - 1) / longest);
  // d on a diverging scale symmetric about 0 (the surface), the same for the three slices.
  const double d_extent = std::max({std::abs(summary.d_min), std::abs(summary.d_max), 1e-30});
  const auto paths = slice_paths(dir);
  for (int q = 0; q < 2; ++q)
    for (int a = 0; a < 3; ++a) {
      const bool is_d = q == 0;
      const auto slice =
          render::field_slice(l, points, a, is_d ? render::FieldChannel::d : render::FieldChannel::k);
      const auto img = is_d ? io::make_value_map(slice.values, slice.width, slice.height, scale,
                                                 io::ColorScale::diverging, -d_extent, d_extent)
                            : io::make_value_map(slice.values, slice.width, slice.height, scale,
                                                 io::ColorScale::sequential, -1.0, 1.0);
      io::write_png_rgba8(out, paths[std::size_t(q * 3 + a)], img.width, img.height, img.rgba);
    }
}

std::string fmt_vec(const glm::dvec3& v) { return fmt::format("({:.4g}, {:.4g}, {:.4g})", v.x, v.y, v.z); }

void print_field(const std::string& name, const render::QuadricField& field, const render::FieldSummary& s,
                 double wall_s) {
  const auto& l = field.layout();
  const auto& f = field.settings();
  const auto& b = field.stats();
  std::printf("%s: quadric field %ux%ux%u = %zu points, cell %.4g, from %s; %u rays per point, margin %g, unit %s, "
              "scene evaluated %s\n",
              name.c_str(), l.res.x, l.res.y, l.res.z, l.points(), l.cell, fmt_vec(l.lo).c_str(), f.rays, double(f.k_margin),
              render::field_unit_name(f.distance_unit), render::scene_eval_name(field.eval()));
  std::printf("  built in %.3f ms GPU (glslang %.1f ms, pipelines %.1f ms; %.1f s in all), %zu bytes\n", b.gpu_ms,
              b.glslang_ms, b.pipeline_ms, wall_s, b.bytes);
  if (s.valid > 0)
    std::printf("  k over the %zu valid points: min %.4g, median %.4g, max %.4g; k < 0 at %.1f %%, k = -1 at %zu\n",
                s.valid, s.k_min, s.k_median, s.k_max, 100.0 * s.k_negative_share, s.k_minus_one);
  std::printf("  %zu points without a quadric; d from %.4g to %.4g\n", s.invalid, s.d_min, s.d_max);
}

void print_verification(const render::QuadricField& field, const std::vector<render::FieldPoint>& points,
                        const render::FieldVerification& v) {
  const auto& l = field.layout();
  std::printf("verify: %u samples per valid grid point, uniform in its empty side E within the grid's box; a sample "
              "fails when it lies on the other side of the surface than its grid point, by more than %.3g\n",
              v.samples_per_point, v.tolerance);
  std::printf("  %zu points, %llu samples (%llu draws%s): %llu failed at %zu of the points: %llu inside the solid "
              "(grid points outside), %llu outside (grid points inside)",
              v.points_checked, (unsigned long long)v.samples, (unsigned long long)v.draws,
              v.points_short ? fmt::format("; {} points got fewer samples", v.points_short).c_str() : "",
              (unsigned long long)v.wrong_side, v.points_failing, (unsigned long long)v.inside_solid,
              (unsigned long long)v.outside_solid);
  if (v.unremovable) std::printf("; %llu lie in E at k = -1, which no k removes", (unsigned long long)v.unremovable);
  std::printf("\n");
  const double margin = field.settings().k_margin;
  if (v.wrong_side > 0)
    std::printf("  %llu of them at %zu points are seen from the grid point: the first surface point on the way there lies "
                "in E too; the others lie behind surface that is in S\n",
                (unsigned long long)v.seen, v.points_seen);
  if (v.wrong_side > v.unremovable)
    std::printf("  smallest k margin that removes them all: %.4g more, %.4g in all (--field-margin %g)\n", v.extra_margin,
                margin + v.extra_margin, double(margin));
  if (v.seen > v.seen_unremovable)
    std::printf("  smallest k margin that removes the surface points seen in E: %.4g more, %.4g in all%s\n",
                v.seen_extra_margin, margin + v.seen_extra_margin,
                v.seen_unremovable ? fmt::format(" ({} of them lie in E at k = -1)", v.seen_unremovable).c_str() : "");
  if (v.wrong_side == 0)
    std::printf("  no sample failed: the margin %g suffices for these samples\n",
                double(field.settings().k_margin));
  auto worst = v.failing;
  std::sort(worst.begin(), worst.end(), [](const auto& a, const auto& b) {
    return a.wrong_side != b.wrong_side ? a.wrong_side > b.wrong_side : a.index < b.index;
  });
  if (worst.size() > 5) worst.resize(5);
  for (const auto& p : worst) {
    const glm::uvec3 gi(std::uint32_t(p.index % l.res.x), std::uint32_t(p.index / l.res.x % l.res.y),
                        std::uint32_t(p.index / (std::size_t(l.res.x) * l.res.y)));
    std::printf("  grid point (%u, %u, %u) at %s: k %.4g, d %.4g: %u of %u samples failed (%u seen), needs %.4g more "
                "margin%s\n",
                gi.x, gi.y, gi.z, fmt_vec(render::field_position(l, gi)).c_str(), double(points[p.index].k),
                double(points[p.index].d), p.wrong_side, p.samples, p.seen, p.extra_margin,
                p.unremovable ? fmt::format(" ({} not removable)", p.unremovable).c_str() : "");
  }
}

int run_field(const FieldOptions& o) {
  // Everything that can fail on the user's input fails before any GPU work or output.
  render::FieldSettings field = o.field;
  field.distance_unit = render::parse_field_unit(o.field_unit);
  render::validate(field);
  if (o.verify < 0 || o.verify > 100000) throw UsageError("--verify: must be in 0..100000 samples per grid point");
  require_extension(o.exr, ".exr", "-o");
  require_extension(o.stats, ".json", "--stats");
  for (const auto* path : {&o.exr, &o.stats})
    if (!path->empty()) io::check_output_path(*path);
  bool make_slice_dir = false;
  if (!o.slices.empty()) {
    require_image_files("--slices");
    std::error_code ec;
    if (fs::is_directory(o.slices, ec)) {
      for (const auto& p : slice_paths(o.slices)) io::check_output_path(p);
    } else if (fs::exists(fs::symlink_status(o.slices, ec))) {
      throw UsageError("--slices: '" + o.slices + "' exists and is not a folder");
    } else {
      io::check_output_path(o.slices);  // its parent exists and nothing is in the way: made after the build
      make_slice_dir = true;
    }
  }
  const scene::Scene sc = scene::load_scene(o.scene);
  const bool prune = parse_prune_modes(o.prune.modes).front();
  const render::SceneShader shader = render::scene_shader(sc, prune_options(o.prune, prune));
  render::RenderSettings settings;
  settings.prune = prune;
  settings.prune_mode = parse_prune_mode(o.prune);
  settings.field = field;
  const render::FieldLayout planned = render::field_layout(shader.bounds, field.resolution);

  auto ctx = make_context(o.engine);
  const std::string name = sc.name.empty() ? fs::path(o.scene).stem().string() : sc.name;
  Progress progress(!o.quiet);
  progress.update(fmt::format("{} | building the quadric field: {} points x {} rays ...", name, planned.points(),
                              field.rays));
  const auto field_ptr = render::make_field(*ctx, shader, settings, field_progress(progress, name));
  const double build_s = progress.elapsed_s();
  progress.finish();
  const render::QuadricField& qf = *field_ptr;
  const auto points = render::decode_field(qf.download());
  const auto summary = render::summarize_field(points);
  print_field(name, qf, summary, build_s);
  if (prune && qf.eval() != render::SceneEval::pruned) {
    const std::string& why = shader.prune_note.empty() ? shader.field_prune_note : shader.prune_note;
    if (!why.empty()) std::printf("  not pruned: %s\n", why.c_str());
  }

  std::optional<render::FieldVerification> verification;
  if (o.verify > 0) {
    render::VerifySettings vs;
    vs.samples = std::uint32_t(o.verify);
    const double start = progress.elapsed_s();
    verification = render::verify_field(sc, qf.layout(), qf.settings(), points, vs, [&](std::size_t done, std::size_t total) {
      check_interrupted();
      progress.update(fmt::format("{} | verifying the quadrics | {}/{} points x {} samples | {}", name, done, total,
                                  o.verify, Progress::format_seconds(progress.elapsed_s() - start)));
    });
    progress.finish();
    print_verification(qf, points, *verification);
  }

  if (make_slice_dir) fs::create_directory(o.slices);
  try {
    // Every file is written before any is renamed into place; inside the try, so that a failure
    // removes the temporaries before the handler removes the slice folder it made.
    io::StagedOutputs out;
    if (!o.exr.empty()) write_field_exr(out, o.exr, qf, points, o.scene);
    if (!o.slices.empty()) write_slices(out, o.slices, qf, points, summary);
    if (!o.stats.empty()) {
      const render::FieldReportContext rc{o.scene, sc.name, ctx->info().name, ctx->info().driver, sc.primitive_count,
                                                host_cpu()};
      io::write_text_file(out, o.stats,
                          render::field_stats_json(rc, qf, points, summary, verification ? &*verification : nullptr));
    }
    out.commit();
  } catch (...) {
    std::error_code ec;
    if (make_slice_dir) fs::remove(o.slices, ec);  // only if still empty
    throw;
  }
  return finish(*ctx);
}

}  // namespace

void add_field_command(CLI::App& app, Run& run) {
  auto o = std::make_shared<FieldOptions>();
  auto* cmd = app.add_subcommand("field", "Build the quadric field of a scene as a render would, and write it for inspection");
  cmd->add_option("scene", o->scene, "scene file")->required();
  cmd->add_option("-o,--output", o->exr,
                  "the grid (.exr): channels d, k, n.x, n.y, n.z, valid; the z slices stacked (row z * res.y + y), "
                  "geometry in the qtrace:* header attributes");
  cmd->add_option("--slices", o->slices,
                  "folder for PNG slices through the box centre: d-x.png, d-y.png, d-z.png, k-x.png, k-y.png, k-z.png "
                  "(made if missing)");
  cmd->add_option("--verify", o->verify,
                  "samples per grid point drawn in its quadric's empty side and checked against the exact SDF (0: off)")
      ->capture_default_str();
  cmd->add_option("--stats", o->stats, "statistics (.json): grid, build costs, k's distribution, the verification");
  cmd->add_option("--field-res", o->field.resolution, "grid points along the longest axis")->capture_default_str();
  cmd->add_option("--field-rays", o->field.rays, "rays per grid point (the paper: 70 x 70 = 4900)")->capture_default_str();
  cmd->add_option("--field-margin", o->field.k_margin, "k is lowered by this after the min over rays")->capture_default_str();
  cmd->add_option("--field-unit", o->field_unit, "length unit of the quadrics, 'world' (the paper) or 'distance'")
      ->capture_default_str();
  cmd->add_option("--field-threshold", o->field.phase1_threshold,
                  "quadric tracing's phase-1 exit in cells (not used by the build; checked and recorded as for render)")
      ->capture_default_str();
  add_prune_options(*cmd, o->prune);
  add_engine_options(*cmd, o->engine);
  add_quiet_option(*cmd, o->quiet);
  cmd->callback([o, &run] { run = [o] { return run_field(*o); }; });
}

}  // namespace qtrace::cli
