// The paper's nine benchmark scenes at the paper's iteration limit (32): relaxed and enhanced need
// fewer iterations than sphere tracing, and no method reports a hit where the ground truth
// (the reference tracer) misses unless its stopping point lies within the cone tolerance of the
// surface (checked with the CPU reference SDF in double precision).
#include <chrono>

#include <gtest/gtest.h>

#include "scenegen/cpu_reference.hpp"
#include "gpu_fixture.hpp"
#include "render_util.hpp"

namespace qtrace {
namespace {

class PaperScenes : public test::GpuTest {};

TEST_F(PaperScenes, RelaxedAndEnhancedTakeFewerIterationsAndNeverFalselyHit) {
  constexpr std::uint32_t W = 96, H = 72, kIterations = 32;
  std::printf("  model  prims | mean iterations per ray: sphere relaxed enhanced | evaluations: sphere relaxed enhanced\n");
  for (int model = 0; model <= 8; ++model) {
    SCOPED_TRACE("model" + std::to_string(model));
    const auto start = std::chrono::steady_clock::now();
    const std::string file = "model" + std::to_string(model) + ".json";
    auto sc = scene::load_scene(std::filesystem::path(QTRACE_TEST_SOURCE_DIR) / "scenes" / "paper" / file);
    const auto cam = scene::camera_or_default(sc);
    const auto basis = render::camera_basis(cam);
    const glm::dvec3 eye = basis.eye;
    auto truth = test::render(ctx(), sc, render::Method::reference, W, H, 1000, cam);
    const double truth_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

    double mean_it[3] = {}, mean_ev[3] = {};
    const render::Method methods[3] = {render::Method::sphere, render::Method::relaxed, render::Method::enhanced};
    for (int k = 0; k < 3; ++k) {
      SCOPED_TRACE(std::string(render::method_name(methods[k])));
      auto r = test::render(ctx(), sc, methods[k], W, H, kIterations, cam);
      int false_hits_outside_cone = 0;
      for (std::uint32_t i = 0; i < W * H; ++i) {
        const render::AovPixel px = r.images.aov_at(i);
        mean_it[k] += px.iterations / (W * H);
        mean_ev[k] += px.evaluations / (W * H);
        const bool hit = px.status == render::kStatusHit;
        const bool truth_miss = truth.images.aov_at(i).status == render::kStatusMiss;
        if (hit && truth_miss) {
          const glm::dvec3 d = render::pixel_ray(basis, int(i % W), int(i / W), int(W), int(H));
          const double t = px.depth;
          if (std::abs(scene::sdf(sc, eye + t * d)) > 1.001 * t * r.pixel_radius) false_hits_outside_cone++;
        }
      }
      EXPECT_EQ(false_hits_outside_cone, 0);
    }
    std::printf("  %5d  %5d | %6.3f %7.3f %8.3f | %6.3f %7.3f %8.3f | %.1f s (reference %.1f s)\n", model,
                sc.primitive_count, mean_it[0], mean_it[1], mean_it[2], mean_ev[0], mean_ev[1], mean_ev[2],
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), truth_s);
    EXPECT_LT(mean_it[1], mean_it[0]) << "relaxed";
    EXPECT_LT(mean_it[2], mean_it[0]) << "enhanced";
  }
}

}  // namespace
}  // namespace qtrace
