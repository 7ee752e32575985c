// The paper's nine benchmark scenes at the paper's iteration limit (32): relaxed and enhanced need
// fewer iterations than sphere tracing, and no method reports a hit where the ground truth
// (the reference tracer) misses unless its stopping point lies within the cone tolerance of the
// surface (checked with the CPU reference SDF in double precision).
#include <chrono>

#include <gtest/gtest.h>

#include "cpu_reference.hpp"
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
    const auto cam = test::camera_setup(scene::camera_or_default(sc));
    const auto basis = engine::camera_basis(cam);
    const glm::dvec3 eye = test::to_dvec3(basis.eye);
    auto truth = test::render(ctx(), sc, engine::Method::reference, W, H, 1000, cam);
    const double truth_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

    double mean_it[3] = {}, mean_ev[3] = {};
    const engine::Method methods[3] = {engine::Method::sphere, engine::Method::relaxed, engine::Method::enhanced};
    for (int k = 0; k < 3; ++k) {
      SCOPED_TRACE(std::string(engine::method_name(methods[k])));
      auto r = test::render(ctx(), sc, methods[k], W, H, kIterations, cam);
      int false_hits_outside_cone = 0;
      for (std::uint32_t i = 0; i < W * H; ++i) {
        const float* px = &r.images.aov[i * 4];
        mean_it[k] += px[1] / (W * H);
        mean_ev[k] += px[2] / (W * H);
        const bool hit = std::uint32_t(px[3]) == engine::kStatusHit;
        const bool truth_miss = std::uint32_t(truth.images.aov[i * 4 + 3]) == engine::kStatusMiss;
        if (hit && truth_miss) {
          const glm::dvec3 d = test::pixel_ray(basis, int(i % W), int(i / W), int(W), int(H));
          const double t = px[0];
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
