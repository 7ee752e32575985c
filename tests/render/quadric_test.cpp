// Quadric tracing (paper Sec. 6) on lavapipe: configuration (i) must render what the exact SDF
// renders (the field only accelerates), configuration (ii) approximates the surface to within about
// a cell. The field is the paper's 16 points per axis, with 400 rays per point instead of 4900 to
// keep the suite fast (docs/results.md has the paper's settings).
#include <gtest/gtest.h>

#include "cpu_reference.hpp"
#include "gpu_fixture.hpp"
#include "render_util.hpp"

namespace qtrace {
namespace {

class Quadric : public test::GpuTest {};

struct Agreement {
  int pixels = 0, false_misses = 0, false_hits = 0, unconverged = 0, both = 0;
  double mean_evals = 0, mean_iterations = 0, worst_depth_cells = 0, mean_depth_cells = 0;
};

// Compares a render with the ground truth (the reference tracer), pixel by pixel. A false hit
// counts only if its stopping point lies farther than eps(t) from the surface (CPU SDF).
Agreement against_truth(const scene::Scene& sc, const engine::RenderResult& r, const engine::RenderResult& truth,
                        const engine::CameraBasis& basis, double cell) {
  Agreement a;
  const int W = int(r.images.width), H = int(r.images.height);
  const glm::dvec3 eye = test::to_dvec3(basis.eye);
  for (int i = 0; i < W * H; ++i) {
    const float* px = &r.images.aov[i * 4];
    const float* tx = &truth.images.aov[i * 4];
    const auto st = std::uint32_t(px[3]), tst = std::uint32_t(tx[3]);
    a.pixels++;
    a.mean_evals += px[2];
    a.mean_iterations += px[1];
    a.unconverged += st == engine::kStatusUnconverged;
    if (st == engine::kStatusMiss && tst == engine::kStatusHit) a.false_misses++;
    if (st == engine::kStatusHit && tst == engine::kStatusMiss) {
      const glm::dvec3 d = test::pixel_ray(basis, i % W, i / W, W, H);
      if (std::abs(scene::sdf(sc, eye + double(px[0]) * d)) > 1.001 * px[0] * r.pixel_radius) a.false_hits++;
    }
    if (st == engine::kStatusHit && tst == engine::kStatusHit) {
      a.both++;
      const double e = std::abs(double(px[0]) - tx[0]) / cell;
      a.worst_depth_cells = std::max(a.worst_depth_cells, e);
      a.mean_depth_cells += e;
    }
  }
  a.mean_evals /= a.pixels;
  a.mean_iterations /= a.pixels;
  if (a.both) a.mean_depth_cells /= a.both;
  return a;
}

TEST_F(Quadric, PaperScenesConfigurationOneMatchesTheGroundTruth) {
  constexpr std::uint32_t W = 96, H = 72, kIterations = 64;
  engine::FieldSettings field;
  field.resolution = 16;
  field.rays = 400;
  std::printf("  model | evals/ray enhanced quadric | iterations enhanced quadric | quadric vs truth: false miss, false hit, "
              "unconverged | quadric-field: false miss, false hit, mean/worst depth error (cells) | field build ms\n");
  // Models 7 and 8 (660 and 512 primitives) are left to tools/paper-table.sh: their field builds
  // take seconds each on lavapipe.
  for (int model = 0; model <= 6; ++model) {
    SCOPED_TRACE("model" + std::to_string(model));
    const std::string file = "model" + std::to_string(model) + ".json";
    auto sc = scene::load_scene(std::filesystem::path(QTRACE_TEST_SOURCE_DIR) / "scenes" / "paper" / file);
    const auto cam = test::camera_setup(scene::camera_or_default(sc));
    const auto basis = engine::camera_basis(cam);
    auto truth = test::render(ctx(), sc, engine::Method::reference, W, H, 1000, cam);
    auto enhanced = test::render(ctx(), sc, engine::Method::enhanced, W, H, kIterations, cam);
    auto quadric = test::render(ctx(), sc, engine::Method::quadric, W, H, kIterations, cam, field);
    auto approx = test::render(ctx(), sc, engine::Method::quadric_field, W, H, kIterations, cam, field);
    const double cell = quadric.field->cell;
    auto e = against_truth(sc, enhanced, truth, basis, cell);
    auto q = against_truth(sc, quadric, truth, basis, cell);
    auto f = against_truth(sc, approx, truth, basis, cell);
    std::printf("  %5d | %8.3f %8.3f | %8.3f %8.3f | %5d %5d %5d | %5d %5d %6.3f %6.3f | %8.2f\n", model, e.mean_evals,
                q.mean_evals, e.mean_iterations, q.mean_iterations, q.false_misses, q.false_hits, q.unconverged,
                f.false_misses, f.false_hits, f.mean_depth_cells, f.worst_depth_cells, quadric.timing.field->gpu_ms);
    // (i) renders the exact surface: no hit off the surface, and misses of the truth's hits stay rare
    // (a quadric sampled by 400 rays can step over a feature thinner than the gaps between its rays).
    EXPECT_EQ(q.false_hits, 0);
    EXPECT_LE(q.false_misses, int(W * H) / 100) << "more than 1 % of the pixels lost";
  }
}

}  // namespace
}  // namespace qtrace
