// `qtrace field` as a user runs it: the EXR holds exactly the field a render uses (built here again
// through the render layer, read back from the GPU and decoded independently of render/field_inspect),
// the slices and the statistics are written, and bad options give exit code 2, one clear message and
// no output.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "gpu_fixture.hpp"
#include "render/field_inspect.hpp"
#include "render/gpu_interface.hpp"
#include "render/quadric_field.hpp"
#include "render/scene_shader.hpp"
#include "run_cli.hpp"
#include "scenegen/cpu_reference.hpp"
#include "scenegen/scene.hpp"
#include "tools/image_io.hpp"

namespace qtrace {
namespace {
namespace fs = std::filesystem;
using test::run_qtrace;

const std::string kScenes = (fs::path(QTRACE_TEST_SOURCE_DIR) / "scenes").string();
bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

std::string attribute(const io::FloatImage& img, const std::string& name) {
  for (const auto& [n, v] : img.attributes)
    if (n == name) return v;
  ADD_FAILURE() << "no attribute " << name;
  return "";
}

int channel(const io::FloatImage& img, const std::string& name) {
  for (std::size_t i = 0; i < img.channels.size(); ++i)
    if (img.channels[i] == name) return int(i);
  ADD_FAILURE() << "no channel " << name;
  return 0;
}

class FieldCli : public test::GpuTest {};

TEST_F(FieldCli, ExrChannelsEqualTheFieldTheRendererUses) {
  const auto dir = test::temp_dir("field-exr");
  const std::string scene = kScenes + "/demo.json";
  auto r = run_qtrace({"field", scene, "--field-res", "8", "--field-rays", "64", "-o", dir + "/f.exr", "--slices",
                       dir + "/slices", "--stats", dir + "/s.json", "--verify", "20"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "quadric field 8x")) << r.output;
  EXPECT_TRUE(contains(r.output, "verify: 20 samples")) << r.output;
  EXPECT_FALSE(contains(r.output, "\r")) << "a progress line reached a pipe";

  // The same field as `qtrace render` builds it: the CLI's default prune options, settings.field.
  const auto sc = scene::load_scene(scene);
  render::PruneOptions prune;
  prune.grid.resolution = scene::auto_prune_settings().resolution;
  const auto shader = render::scene_shader(sc, prune);
  render::RenderSettings settings;
  settings.field.resolution = 8;
  settings.field.rays = 64;
  const auto field = render::make_field(ctx(), shader, settings);
  const auto& l = field->layout();
  const std::vector<float> texels = field->download();

  const auto exr = io::read_float_image(dir + "/f.exr");
  ASSERT_EQ(exr.width, int(l.res.x));
  ASSERT_EQ(exr.height, int(l.res.y * l.res.z));
  EXPECT_EQ(attribute(exr, "qtrace:res"),
            std::to_string(l.res.x) + " " + std::to_string(l.res.y) + " " + std::to_string(l.res.z));
  std::istringstream lo(attribute(exr, "qtrace:lo"));
  glm::dvec3 exr_lo;
  lo >> exr_lo.x >> exr_lo.y >> exr_lo.z;
  EXPECT_EQ(exr_lo, l.lo);  // written with 17 digits: exact
  EXPECT_EQ(std::stod(attribute(exr, "qtrace:cell")), l.cell);
  EXPECT_EQ(attribute(exr, "qtrace:eval"), render::scene_eval_name(field->eval()));
  EXPECT_EQ(attribute(exr, "qtrace:rays"), "64");

  const int cd = channel(exr, "d"), ck = channel(exr, "k"), cv = channel(exr, "valid");
  const int cn[3] = {channel(exr, "n.x"), channel(exr, "n.y"), channel(exr, "n.z")};
  const std::size_t nc = exr.channels.size();
  std::size_t valid = 0, invalid = 0;
  for (std::uint32_t z = 0; z < l.res.z; ++z)
    for (std::uint32_t y = 0; y < l.res.y; ++y)
      for (std::uint32_t x = 0; x < l.res.x; ++x) {
        // The texel as the renderer stores it: (d, (2 + k) n), decoded as field_decode does.
        const float* t = &texels[((std::size_t(z) * l.res.y + y) * l.res.x + x) * 4];
        const float len = std::sqrt(t[1] * t[1] + t[2] * t[2] + t[3] * t[3]);
        const bool is_valid = len >= 0.5f;
        // The documented layout: row z * res.y + y from the top, column x.
        const float* px = &exr.data[((std::size_t(z) * l.res.y + y) * l.res.x + x) * nc];
        SCOPED_TRACE(::testing::Message() << "grid point " << x << " " << y << " " << z);
        EXPECT_EQ(px[cd], t[0]);
        EXPECT_EQ(px[cv], is_valid ? 1.0f : 0.0f);
        if (is_valid) {
          ++valid;
          EXPECT_NEAR(px[ck], std::clamp(len - 2.0f, -1.0f, 1.0f), 1e-6f);
          for (int c = 0; c < 3; ++c) EXPECT_NEAR(px[cn[c]], t[1 + c] / len, 1e-6f);
        } else {
          ++invalid;  // documented: k = -1 (what field_decode returns), n = 0
          EXPECT_EQ(px[ck], -1.0f);
          for (int c = 0; c < 3; ++c) EXPECT_EQ(px[cn[c]], 0.0f);
        }
      }
  EXPECT_GT(valid, 0u);

  std::ifstream in(dir + "/s.json");
  const auto stats = nlohmann::json::parse(in);
  EXPECT_EQ(stats["k"]["valid"].get<std::size_t>(), valid);
  EXPECT_EQ(stats["k"]["invalid"].get<std::size_t>(), invalid);
  EXPECT_EQ(stats["field"]["points"].get<std::size_t>(), l.points());
  EXPECT_EQ(stats["field"]["rays_per_point"].get<int>(), 64);
  const auto& v = stats["verify"];
  EXPECT_EQ(v["points_checked"].get<std::size_t>(), valid);
  EXPECT_LE(v["samples"].get<std::uint64_t>(), 20 * valid);
  EXPECT_EQ(v["samples"].get<std::uint64_t>() == 20 * valid, v["points_short"].get<std::size_t>() == 0);
  EXPECT_EQ(v["wrong_side"].get<std::uint64_t>(),
            v["inside_solid"].get<std::uint64_t>() + v["outside_solid"].get<std::uint64_t>());
  EXPECT_EQ(v["failing_points"].size(), v["points_failing"].get<std::size_t>());

  for (const char* q : {"d", "k"})
    for (const char* a : {"x", "y", "z"}) {
      const auto png = dir + "/slices/" + q + "-" + a + ".png";
      ASSERT_TRUE(fs::exists(png)) << png;
      const auto img = io::read_float_image(png);
      EXPECT_GE(img.width, 256) << png;  // an 8-point grid drawn legibly
    }
}

// Ray `ray` of the build's `rays` directions, written here from the definition (a Fibonacci sphere:
// z = 1 - 2 (ray + 1/2) / rays, azimuth ray times the golden angle), independently of the renderer.
glm::dvec3 fibonacci_direction(std::uint32_t ray, std::uint32_t rays) {
  const double z = 1.0 - 2.0 * (ray + 0.5) / rays, rho = std::sqrt(std::max(1 - z * z, 0.0));
  const double phi = ray * 2.39996322972865332;
  return {rho * std::cos(phi), rho * std::sin(phi), z};
}

// The CPU side test of `--verify` and the GPU build agree on what the decoded quadrics mean (axis,
// unit, sides): the build's own rays, replayed on the CPU in double (the same Fibonacci directions,
// sphere tracing with |sdf| to the build's hit tolerance), hit the surface only outside E(k). Without
// the margin the quadrics are tight: the hits that set k fall in E(k + 2 margin).
TEST_F(FieldCli, TheBuildsOwnHitsLieOutsideTheEmptySides) {
  const auto sc = scene::load_scene(kScenes + "/demo.json");
  render::RenderSettings settings;
  settings.field.resolution = 8;
  settings.field.rays = 64;
  const auto field = render::make_field(ctx(), render::scene_shader(sc), settings);
  const auto points = render::decode_field(field->download());
  const auto& l = field->layout();
  const glm::dvec3 lo = l.lo, hi = l.lo + glm::dvec3(l.res) * l.cell;
  const std::uint32_t rays = settings.field.rays;
  const double margin = settings.field.k_margin;
  std::size_t hits = 0, in_e = 0, in_e_without_margin = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto& p = points[i];
    if (!p.valid) continue;
    const glm::uvec3 gi(std::uint32_t(i % l.res.x), std::uint32_t(i / l.res.x % l.res.y),
                        std::uint32_t(i / (std::size_t(l.res.x) * l.res.y)));
    const glm::dvec3 pc = render::field_position(l, gi);
    const double unit = render::field_unit(l, settings.field, p.d);
    for (std::uint32_t ray = 0; ray < rays; ++ray) {
      const glm::dvec3 v = fibonacci_direction(ray, rays);
      const glm::dvec3 t_far = glm::max((lo - pc) / v, (hi - pc) / v);
      const double t_exit = std::min({t_far.x, t_far.y, t_far.z});
      double t = 0;
      bool hit = false;
      for (std::uint32_t step = 0; step < settings.field.build_steps && !hit && t <= t_exit; ++step) {
        const double r = std::abs(scene::sdf(sc, pc + t * v));
        hit = r < settings.field.hit_tolerance * l.cell;
        if (!hit) t += r;
      }
      if (!hit) continue;
      ++hits;
      const glm::dvec3 q = t * v / unit;
      in_e += render::quadric_empty_side(p.k, glm::dvec3(p.n), q);
      in_e_without_margin += render::quadric_empty_side(p.k + 2 * margin, glm::dvec3(p.n), q);
    }
  }
  std::printf("  %zu hits: %zu in E(k), %zu in E(k + 2 margin)\n", hits, in_e, in_e_without_margin);
  EXPECT_GT(hits, 1000u);
  EXPECT_EQ(in_e, 0u);
  EXPECT_GT(in_e_without_margin, 0u);
}

// Rays that cannot lower their grid point's k are not traced, or not to the end
// (FieldSettings::skip_rays, with or without the pilot rays of FieldSettings::pilot_stride): the rays
// of a point that an earlier ray has already left without a quadric, rays ahead of the point once its
// min is below every k they can add, and rays behind it beyond the distance where every k they can
// add is above its min. The field must be the same, texel for texel: built all three ways (skips and
// pilot, skips alone, every ray traced), pruned and unpruned, on a scene where most grid points end
// without a quadric (paper model 8, a lattice of spheres, also with the stored distance as the
// quadrics' unit, which scales the distances behind), on one with a smooth union (demo) and on one of
// boxes and cylinders (paper model 5).
TEST_F(FieldCli, SkippingRaysThatCannotLowerKChangesNothing) {
  struct Case {
    const char* name;
    bool distance_unit;
  };
  for (const Case& c : {Case{"paper/model8.json", false}, Case{"paper/model8.json", true}, Case{"demo.json", false},
                        Case{"paper/model5.json", false}}) {
    const std::string name = c.name;
    for (const bool prune : {true, false}) {
      SCOPED_TRACE(::testing::Message() << name << (c.distance_unit ? ", unit distance" : "")
                                        << (prune ? ", pruned" : ", unpruned"));
      const auto sc = scene::load_scene(kScenes + "/" + name);
      render::PruneOptions options;
      options.grid = scene::auto_prune_settings();
      options.min_primitives = 0;  // demo (11 primitives) through the tape too
      options.field_min_primitives = 0;
      const auto shader = render::scene_shader(sc, options);
      render::RenderSettings settings;
      settings.prune = prune;
      settings.field.resolution = 10;
      settings.field.rays = 300;
      settings.field.distance_unit = c.distance_unit;
      const auto skipping = render::make_field(ctx(), shader, settings);
      EXPECT_EQ(skipping->eval(), prune ? render::SceneEval::pruned : render::SceneEval::inline_glsl);
      ASSERT_GT(settings.field.pilot_stride, 1u);  // by default, a pilot of 5 rays runs first
      ASSERT_GE(settings.field.rays, 2 * settings.field.pilot_stride);
      settings.field.pilot_stride = 0;
      const auto without_pilot = render::make_field(ctx(), shader, settings);
      settings.field.skip_rays = false;
      const auto tracing_all = render::make_field(ctx(), shader, settings);
      EXPECT_EQ(render::scene_eval_name(skipping->eval()), render::scene_eval_name(tracing_all->eval()));
      const std::vector<float> a = skipping->download(), b = tracing_all->download(), d = without_pilot->download();
      ASSERT_EQ(a.size(), b.size());
      ASSERT_EQ(a.size(), d.size());
      std::size_t differing = 0, differing_pilot = 0, invalid = 0, negative = 0;
      for (std::size_t i = 0; i < a.size(); ++i) {
        differing += a[i] != b[i];
        differing_pilot += a[i] != d[i];
      }
      EXPECT_EQ(differing_pilot, 0u);
      for (const auto& point : render::decode_field(a)) {
        invalid += !point.valid;
        negative += point.valid && point.k < 0;
      }
      EXPECT_EQ(differing, 0u);
      std::printf("  %s%s, %s: %zu of %zu grid points without a quadric, %zu with k < 0\n", name.c_str(),
                  c.distance_unit ? " (unit distance)" : "", prune ? "pruned" : "unpruned", invalid, a.size() / 4,
                  negative);
      // The skips are exercised: points left without a quadric (their other rays are not traced),
      // and points whose min falls below 0, after which no ray ahead of them is traced and the rays
      // behind them stop early.
      if (name == "paper/model8.json" && !c.distance_unit) {
        EXPECT_GT(invalid, a.size() / 4 / 4);  // (none of its valid points has k < 0 at this resolution)
      } else {
        EXPECT_GT(negative, a.size() / 4 / 20);
      }
    }
  }
}

// --prune-field-min: a scene above --prune-min but below --prune-field-min (paper model 2, 24
// primitives, with --prune-min 20, below the default --prune-min 28, and the default --prune-field-min
// 32) renders pruned, and its field is built unpruned; with
// --prune-field-min 0 the build runs the tape. Both fields hold the same distances to within float
// rounding (the tape and the inlined code evaluate the same formulas), and `qtrace field` says why
// its build was not pruned.
TEST_F(FieldCli, AFieldBelowPruneFieldMinIsBuiltUnpruned) {
  const auto sc = scene::load_scene(kScenes + "/paper/model2.json");
  ASSERT_EQ(sc.primitive_count, 24);
  render::PruneOptions options;
  options.grid = scene::auto_prune_settings();
  ASSERT_GT(options.min_primitives, sc.primitive_count);  // by default model 2 stays inlined
  options.min_primitives = 20;
  ASSERT_GT(options.field_min_primitives, sc.primitive_count);
  const auto by_default = render::scene_shader(sc, options);
  EXPECT_TRUE(by_default.prune);
  EXPECT_FALSE(by_default.prune_field);
  EXPECT_TRUE(contains(by_default.field_prune_note, "--prune-field-min 32")) << by_default.field_prune_note;
  EXPECT_EQ(render::scene_eval(by_default, true, false), render::SceneEval::pruned);  // the render is pruned
  options.field_min_primitives = 0;
  const auto forced = render::scene_shader(sc, options);
  EXPECT_TRUE(forced.prune_field);

  render::RenderSettings settings;
  settings.prune = true;
  settings.field.resolution = 8;
  settings.field.rays = 64;
  const auto unpruned = render::make_field(ctx(), by_default, settings);
  const auto pruned = render::make_field(ctx(), forced, settings);
  EXPECT_EQ(unpruned->eval(), render::SceneEval::inline_glsl);
  EXPECT_EQ(unpruned->stats().eval, render::SceneEval::inline_glsl);
  EXPECT_EQ(pruned->eval(), render::SceneEval::pruned);
  const std::vector<float> a = unpruned->download(), b = pruned->download();
  ASSERT_EQ(a.size(), b.size());
  const double tol = 1e-5 * sc.bounds.diagonal();
  std::size_t far_apart = 0;
  for (std::size_t i = 0; i < a.size(); i += 4) far_apart += !(std::abs(double(a[i]) - b[i]) <= tol);
  EXPECT_EQ(far_apart, 0u);

  const auto dir = test::temp_dir("field-min");
  auto r = run_qtrace({"field", kScenes + "/paper/model2.json", "--prune-min", "20", "--field-res", "8", "--field-rays",
                       "64", "--stats", dir + "/s.json"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "scene evaluated inline")) << r.output;
  EXPECT_TRUE(contains(r.output, "not pruned: the scene has 24 primitives, fewer than --prune-field-min 32")) << r.output;
  auto f = run_qtrace({"field", kScenes + "/paper/model2.json", "--prune-min", "20", "--field-res", "8", "--field-rays",
                       "64", "--prune-field-min", "0"});
  ASSERT_EQ(f.exit_code, 0) << f.output;
  EXPECT_TRUE(contains(f.output, "scene evaluated pruned")) << f.output;
}

// The build's ray directions: exactly the Fibonacci sphere (each direction once), listed so that
// consecutive entries, which neighbouring invocations trace, are neighbouring directions.
TEST(FieldRays, AreTheFibonacciSphereWithNeighboursNextToEachOther) {
  const std::uint32_t rays = 4900;
  std::vector<glm::vec3> listed;
  for (const glm::vec4& v : render::field_ray_directions(rays)) {
    EXPECT_EQ(v.w, 0.0f);
    listed.emplace_back(v);
  }
  ASSERT_EQ(listed.size(), rays);
  std::vector<glm::vec3> fibonacci;
  for (std::uint32_t ray = 0; ray < rays; ++ray) fibonacci.emplace_back(fibonacci_direction(ray, rays));
  const auto angle = [](const glm::vec3& a, const glm::vec3& b) {
    return std::acos(std::clamp(double(glm::dot(glm::dvec3(a), glm::dvec3(b))), -1.0, 1.0));
  };
  const auto mean_step = [&](const std::vector<glm::vec3>& v) {
    double sum = 0;
    for (std::size_t i = 1; i < v.size(); ++i) sum += angle(v[i - 1], v[i]);
    return sum / double(v.size() - 1);
  };
  const double in_index_order = mean_step(fibonacci), in_listed_order = mean_step(listed);
  // The spacing of n points spread evenly over the sphere is about sqrt(4 pi / n) = 0.051 rad.
  const double spacing = std::sqrt(4 * 3.14159265358979 / rays);
  std::printf("  mean angle between consecutive rays: %.4f rad listed, %.4f rad in index order (spacing %.4f)\n",
              in_listed_order, in_index_order, spacing);
  EXPECT_LT(in_listed_order, 2 * spacing);
  EXPECT_GT(in_index_order, 20 * spacing);
  const auto less = [](const glm::vec3& a, const glm::vec3& b) {
    return a.x != b.x ? a.x < b.x : a.y != b.y ? a.y < b.y : a.z < b.z;
  };
  auto sorted = listed;
  std::sort(sorted.begin(), sorted.end(), less);
  std::sort(fibonacci.begin(), fibonacci.end(), less);
  EXPECT_TRUE(sorted == fibonacci) << "the listed directions are not the Fibonacci sphere's";
}

TEST(FieldCliInput, BadOptionsAreExit2WithoutOutput) {
  const auto dir = test::temp_dir("field-bad");
  const std::string scene = kScenes + "/spheres.json";
  const std::string exr = dir + "/f.exr";
  struct Bad {
    std::vector<std::string> args;
    std::string message;
  };
  const std::vector<Bad> cases = {
      {{"field", scene, "--field-res", "1", "-o", exr}, "--field-res"},
      {{"field", scene, "--field-rays", "0", "-o", exr}, "--field-rays"},
      {{"field", scene, "--field-unit", "inches", "-o", exr}, "--field-unit"},
      {{"field", scene, "--field-margin", "-1", "-o", exr}, "--field-margin"},
      {{"field", scene, "--verify", "-5", "-o", exr}, "--verify"},
      {{"field", scene, "--prune", "maybe", "-o", exr}, "--prune"},
      {{"field", scene, "-o", dir + "/f.png"}, ".exr"},
      {{"field", scene, "-o", exr, "--stats", dir + "/s.txt"}, ".json"},
      {{"field", scene, "-o", dir + "/no/such/folder/f.exr"}, "no/such/folder"},
      {{"field", scene, "-o", exr, "--slices", dir + "/missing/parent/slices"}, "missing/parent"},
      {{"field", dir + "/missing.json", "-o", exr}, "missing.json"},
  };
  for (const auto& c : cases) {
    auto r = run_qtrace(c.args);
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_TRUE(contains(r.output, c.message)) << "expected '" << c.message << "' in: " << r.output;
  }
  for (const auto& e : fs::directory_iterator(dir)) ADD_FAILURE() << "left behind: " << e.path();
}

// The ray pass's chunks keep every dispatch within 65535 work groups per dimension: the direct one
// over a slab of layers (blocks x INTERLEAVE x res.x invocations along x) and the indirect one over
// its work list (up to blocks x res.x x res.y x layers items of INTERLEAVE invocations), for every
// --field-res; and they are as large as the limits allow.
TEST(FieldRays, ChunksKeepEveryDispatchWithinTheWorkGroupLimits) {
  constexpr std::uint64_t G = QT_FIELD_GROUP_SIZE, L = QT_FIELD_RAY_INTERLEAVE;
  constexpr std::uint64_t block = L * QT_FIELD_RAYS_PER_INVOCATION;
  for (const glm::dvec3 size : {glm::dvec3(1.0), glm::dvec3(12, 0.37, 12), glm::dvec3(1, 1, 0.01), glm::dvec3(0.01, 1, 1)})
    for (std::uint32_t res : {3u, 16u, 64u, 128u, 256u}) {
      scene::Aabb box;
      box.lo = glm::dvec3(0.0);
      box.hi = size;
      const auto l = render::field_layout(box, res);
      const std::uint64_t rays = render::field_chunk_rays(l);
      ASSERT_GE(rays, block);
      ASSERT_EQ(rays % block, 0u);
      const std::uint64_t blocks = rays / block;
      EXPECT_LE((blocks * L * l.res.x + G - 1) / G, 65535u) << "res " << res;
      EXPECT_LE((blocks * l.res.x * l.res.y * L + G - 1) / G, 65535u) << "res " << res;
      // No smaller than it needs to be: one block more would exceed one of the limits.
      const std::uint64_t more = blocks + 1;
      EXPECT_TRUE((more * L * l.res.x + G - 1) / G > 65535u || (more * l.res.x * l.res.y * L + G - 1) / G > 65535u)
          << "res " << res;
      // A slab of layers: its work list fits too, and one layer more would not (or it is the whole grid).
      for (const std::uint32_t chunk : {std::uint32_t(rays), std::uint32_t(block), std::min<std::uint32_t>(4900, rays)}) {
        const std::uint64_t b = (chunk + block - 1) / block, layers = render::field_chunk_layers(l, chunk);
        ASSERT_GE(layers, 1u);
        ASSERT_LE(layers, l.res.z);
        EXPECT_LE((b * l.res.x * l.res.y * layers * L + G - 1) / G, 65535u) << "res " << res << ", " << chunk << " rays";
        EXPECT_TRUE(layers == l.res.z || (b * l.res.x * l.res.y * (layers + 1) * L + G - 1) / G > 65535u)
            << "res " << res << ", " << chunk << " rays";
      }
    }
}

}  // namespace
}  // namespace qtrace

