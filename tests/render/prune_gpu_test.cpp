// Per-region pruning on the GPU (lavapipe): the tape interpreter against the CPU, point by point,
// and renders with pruning against renders without, pixel by pixel, on the paper's scenes.
#include <random>

#include <gtest/gtest.h>

#include "engine/buffer.hpp"
#include "engine/pipeline.hpp"
#include "engine/shader_compiler.hpp"
#include "gpu_fixture.hpp"
#include "render/scene_buffers.hpp"
#include "render/scene_shader.hpp"
#include "render/stats.hpp"
#include "render_util.hpp"
#include "scenegen/cpu_reference.hpp"

namespace qtrace {
namespace {

class PruneGpu : public test::GpuTest {
 protected:
  struct OffAndOn {
    render::RenderResult off, on;
  };
  // The same render with pruning off, then on.
  OffAndOn render_off_and_on(const render::SceneShader& shader, render::RenderSettings s) {
    s.prune = false;
    render::RenderResult off = render::Renderer(ctx(), shader, s).render();
    s.prune = true;
    return {std::move(off), render::Renderer(ctx(), shader, s).render()};
  }
};

// The default grid of render, bench and view (--prune-res auto: model 7 gets its 128-cell grid).
render::SceneShader forced_prune(const scene::Scene& sc) {
  render::PruneOptions o;
  o.min_primitives = 0;  // the tape even for the smallest scenes
  o.field_min_primitives = 0;  // and for their quadric fields' builds
  o.grid = scene::auto_prune_settings();
  o.guards = true;       // and the guards candidate, which one test compares
  return render::scene_shader(sc, o);
}

scene::Scene paper_scene(int model) {
  return scene::load_scene(std::filesystem::path(QTRACE_TEST_SOURCE_DIR) / "scenes" / "paper" /
                           ("model" + std::to_string(model) + ".json"));
}

// Tracing only (no shading), 32 iterations, the scene's camera.
render::RenderSettings trace_settings(const scene::Scene& sc, std::uint32_t width, std::uint32_t height) {
  render::RenderSettings s;
  s.width = width;
  s.height = height;
  s.max_iterations = 32;
  s.camera = scene::camera_or_default(sc);
  s.shade = false;
  return s;
}

// How two renders of the same view agree: pixels whose status differs, and where both hit, their
// count and the largest depth difference.
struct Agreement {
  int status_differs = 0, both_hit = 0;
  double worst_depth = 0;
};

Agreement agreement(const render::RenderImages& a, const render::RenderImages& b) {
  Agreement r;
  for (std::size_t i = 0; i < a.pixels(); ++i) {
    const auto pa = a.aov_at(i), pb = b.aov_at(i);
    r.status_differs += pa.status != pb.status;
    if (pa.status == render::kStatusHit && pb.status == render::kStatusHit) {
      ++r.both_hit;
      r.worst_depth = std::max(r.worst_depth, std::abs(double(pa.depth) - pb.depth));
    }
  }
  return r;
}

// 1000 points per shipped scene (in the box grown by 25 %), the pruned tape and the full tape on
// the GPU against the CPU reference: values within the float32 tolerance of the inline test
// (1e-5 of the scene size), colours equal.
TEST_F(PruneGpu, TapeInterpreterMatchesTheCpuReference) {
  constexpr int kPoints = 1000;
  for (const auto& path : test::shipped_scenes()) {
    SCOPED_TRACE(path.string());
    const scene::Scene sc = scene::load_scene(path);
    render::SceneShader shader = forced_prune(sc);
    shader.full_tape = std::make_shared<scene::Tape>(scene::make_tape(scene::PrunedScene(sc, {1, 0.125}), true));
    const glm::dvec3 size = sc.bounds.size();
    const glm::dvec3 lo = sc.bounds.lo - 0.25 * size, hi = sc.bounds.hi + 0.25 * size;
    std::mt19937_64 rng(std::hash<std::string>{}(path.filename().string()));
    std::vector<float> points(kPoints * 4);
    for (int i = 0; i < kPoints; ++i)
      for (int a = 0; a < 3; ++a) points[i * 4 + a] = float(std::uniform_real_distribution<double>(lo[a], hi[a])(rng));
    for (auto eval : {render::SceneEval::pruned, render::SceneEval::full_tape}) {
      SCOPED_TRACE(render::scene_eval_name(eval));
      engine::CompileRequest request{"tests/sdf_eval.comp", {{"QT_EVAL_COLOR", "1"}}, {}};
      render::add_scene_source(request, shader, eval);
      engine::PipelineDesc desc{{{0, vk::DescriptorType::eStorageBuffer},
                                 {1, vk::DescriptorType::eStorageBuffer},
                                 {2, vk::DescriptorType::eStorageBuffer}},
                                16,
                                {}};
      render::SceneBuffers::add_bindings(desc);
      engine::ComputePipeline pipeline(ctx(), engine::compile_compute(request), desc);
      const render::SceneBuffers buffers(ctx(), *render::scene_tape(shader, eval));
      buffers.bind(pipeline);
      engine::Buffer in(ctx(), points.size() * 4, vk::BufferUsageFlagBits::eStorageBuffer, engine::MemoryKind::device_local);
      engine::Buffer out(ctx(), kPoints * 2 * 4, vk::BufferUsageFlagBits::eStorageBuffer, engine::MemoryKind::device_local);
      engine::Buffer colors(ctx(), kPoints * 4 * 4, vk::BufferUsageFlagBits::eStorageBuffer, engine::MemoryKind::device_local);
      in.upload_values(std::span<const float>(points));
      pipeline.set_storage_buffer(0, in);
      pipeline.set_storage_buffer(1, out);
      pipeline.set_storage_buffer(2, colors);
      const std::uint32_t push[4] = {kPoints, 0, 0, 0};
      ctx().submit_and_wait([&](vk::CommandBuffer cb) {
        pipeline.dispatch(cb, (kPoints + 63) / 64, 1, 1, std::as_bytes(std::span(push)));
      });
      const auto values = out.download_as<float>();
      const auto rgb = colors.download_as<float>();
      const double tol = 1e-5 * sc.bounds.diagonal();
      int bad_value = 0, bad_color = 0;
      double worst = 0;
      for (int i = 0; i < kPoints; ++i) {
        const glm::dvec3 p(points[i * 4], points[i * 4 + 1], points[i * 4 + 2]);
        glm::dvec3 want_color;
        const double want = scene::sdf_and_color(sc, p, &want_color);
        worst = std::max(worst, std::abs(values[i * 2] - want));
        bad_value += !(std::abs(values[i * 2] - want) <= tol);
        bad_color += glm::distance(glm::dvec3(rgb[i * 4], rgb[i * 4 + 1], rgb[i * 4 + 2]), want_color) > 1e-6;
      }
      EXPECT_EQ(bad_value, 0) << "worst " << worst << " vs tolerance " << tol;
      EXPECT_EQ(bad_color, 0);
    }
  }
}

// Every paper scene at 320 x 240 with and without pruning (the tape forced even for the small ones):
// the status agrees in >= 99.99 % of the pixels and the depth within 1e-5 of the scene size where
// both hit; against the ground truth, pruning adds no miss of a surface.
TEST_F(PruneGpu, RendersAgreeWithAndWithoutPruningOnThePaperScenes) {
  constexpr std::uint32_t W = 320, H = 240;
  std::printf("  model | method   | status differs | worst depth diff / size | false misses vs truth off/on | "
              "primitives per evaluation\n");
  for (int model = 0; model <= 8; ++model) {
    SCOPED_TRACE("model" + std::to_string(model));
    const scene::Scene sc = paper_scene(model);
    const render::SceneShader shader = forced_prune(sc);
    render::RenderSettings s = trace_settings(sc, W, H);
    s.method = render::Method::reference;
    const auto truth = render::Renderer(ctx(), shader, s).render();
    for (auto method : {render::Method::sphere, render::Method::enhanced}) {
      s.method = method;
      const auto [off, on] = render_off_and_on(shader, s);
      ASSERT_EQ(off.eval, render::SceneEval::inline_glsl);
      ASSERT_EQ(on.eval, render::SceneEval::pruned);
      const Agreement g = agreement(off.images, on.images);
      const int differ = g.status_differs;
      const double worst = g.worst_depth;
      const auto acc_off = render::compare_to_truth(off.images, truth.images);
      const auto acc_on = render::compare_to_truth(on.images, truth.images);
      const auto counts = render::count_rays(on.images, sc.primitive_count);
      std::printf("  %5d | %-8s | %14d | %23.3g | %13llu / %-13llu | %.2f of %d\n", model,
                  std::string(render::method_name(method)).c_str(), differ, worst / sc.bounds.diagonal(),
                  (unsigned long long)acc_off.false_misses, (unsigned long long)acc_on.false_misses,
                  counts.mean_active_primitives, sc.primitive_count);
      EXPECT_LE(differ, int(W * H / 10000)) << "more than 0.01 % of the pixels";
      EXPECT_LE(worst, 1e-5 * sc.bounds.diagonal());
      EXPECT_LE(acc_on.false_misses, acc_off.false_misses);
      EXPECT_LT(counts.mean_active_primitives, sc.primitive_count);
      if (method != render::Method::sphere) continue;
      // The other candidate, guarded inline code, gives the unpruned image exactly: it computes the
      // same expressions, with neutral operands where the cell's mask says a subtree is not needed.
      s.prune = true;
      s.prune_mode = render::PruneMode::guards;
      const auto guarded = render::Renderer(ctx(), shader, s).render();
      s.prune_mode = render::PruneMode::tape;
      ASSERT_EQ(guarded.eval, render::SceneEval::guarded);
      EXPECT_EQ(guarded.images.aov, off.images.aov);
      EXPECT_NEAR(render::count_rays(guarded.images, sc.primitive_count).mean_active_primitives,
                  counts.mean_active_primitives, 0.5);
    }
  }
}

// A union of coloured spheres of one radius takes the squared-distance shortcut of the tape
// (QT_TAPE_SPHERE_RADIUS) with a colour texel after each sphere: the renders pruned and unpruned are
// the same, colours, depths and counts bit for bit.
TEST_F(PruneGpu, ColouredSpheresOfOneRadiusRenderAsUnpruned) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-3.0, 3.0), c(0.0, 1.0);
  std::string children;
  for (int i = 0; i < 48; ++i) {
    const glm::dvec3 v(u(rng), u(rng), u(rng)), col(c(rng), c(rng), c(rng));
    children += std::string(i ? "," : "") + R"({"type":"translate","v":)" + test::json_vec(v) +
                R"(,"children":[{"type":"sphere","r":0.4,"color":)" + test::json_vec(col) + "}]}";
  }
  const scene::Scene sc = scene::parse_json_scene(
      R"({"qtrace_scene":1,"root":{"type":"union","children":[)" + children + "]}}", "coloured.json");
  const render::SceneShader shader = forced_prune(sc);
  ASSERT_TRUE(shader.prune);
  ASSERT_TRUE(shader.prune->tape.layout.one_radius);
  ASSERT_GE(shader.prune->tape.layout.color_texel, 0);
  render::RenderSettings s = trace_settings(sc, 96, 72);
  s.shade = true;
  const auto [off, on] = render_off_and_on(shader, s);
  ASSERT_EQ(on.eval, render::SceneEval::pruned);
  EXPECT_EQ(off.images.aov, on.images.aov);
  EXPECT_EQ(off.images.color, on.images.color);
  EXPECT_EQ(off.images.normal, on.images.normal);
}

// Rays from the camera cross the space outside the pruning grid, where the pass evaluates the inlined
// scene (QT_PRUNE_INLINE_OUTSIDE): the renders still agree with the unpruned ones as above.
TEST_F(PruneGpu, RendersFromTheCameraAgreeWithAndWithoutPruning) {
  constexpr std::uint32_t W = 160, H = 120;
  for (int model : {2, 5, 7, 8}) {
    SCOPED_TRACE("model" + std::to_string(model));
    const scene::Scene sc = paper_scene(model);
    const render::SceneShader shader = forced_prune(sc);
    ASSERT_TRUE(render::inline_outside_grid(shader, render::SceneEval::pruned, true));
    render::RenderSettings s = trace_settings(sc, W, H);
    s.from_camera = true;
    for (auto method : {render::Method::sphere, render::Method::enhanced}) {
      SCOPED_TRACE(std::string(render::method_name(method)));
      s.method = method;
      const auto [off, on] = render_off_and_on(shader, s);
      ASSERT_EQ(on.eval, render::SceneEval::pruned);
      const Agreement g = agreement(off.images, on.images);
      EXPECT_GT(g.both_hit, int(W * H / 20));
      EXPECT_LE(g.status_differs, 2) << "more than 0.01 % of the pixels";
      EXPECT_LE(g.worst_depth, 1e-5 * sc.bounds.diagonal());
      // Outside the grid every leaf is counted, inside only the cell's.
      const auto counts = render::count_rays(on.images, sc.primitive_count);
      EXPECT_LT(counts.mean_active_primitives, sc.primitive_count);
    }
  }
}

}  // namespace
}  // namespace qtrace
