// Quadric tracing (paper Sec. 6) on lavapipe: configuration (i) must render what the exact SDF
// renders (the field only accelerates), configuration (ii) approximates the surface to within about
// a cell (its depth and hit/miss agreement with the ground truth are asserted). The field is the paper's 16 points per axis, with 400 rays per point instead of 4900 to
// keep the suite fast (docs/results.md has the paper's settings).
#include <algorithm>
#include <vector>

#include <gtest/gtest.h>

#include "gpu_fixture.hpp"
#include "render/stats.hpp"
#include "render_util.hpp"

namespace qtrace {
namespace {

class Quadric : public test::GpuTest {};

// The q-quantile of |t - t_truth| over the pixels both renders hit.
double hit_depth_error_quantile(const render::RenderImages& img, const render::RenderImages& truth, double q) {
  std::vector<double> e;
  for (std::size_t i = 0; i < img.pixels(); ++i) {
    const auto px = img.aov_at(i), tx = truth.aov_at(i);
    if (px.status == render::kStatusHit && tx.status == render::kStatusHit) e.push_back(std::abs(double(px.depth) - tx.depth));
  }
  if (e.empty()) return 0;
  const auto k = std::size_t(q * double(e.size() - 1));
  std::nth_element(e.begin(), e.begin() + std::ptrdiff_t(k), e.end());
  return e[k];
}

TEST_F(Quadric, PaperScenesConfigurationOneMatchesTheGroundTruth) {
  constexpr std::uint32_t W = 96, H = 72, kIterations = 64;
  render::FieldSettings field;
  field.resolution = 16;
  field.rays = 400;
  std::printf("  model | evals/ray enhanced quadric | iterations enhanced quadric | quadric vs truth: false miss, false hit "
              "beyond the cone, unconverged | quadric-field: status agreement %%, mean/p90/worst depth error (cells) | field "
              "build ms\n");
  // Models 7 and 8 (660 and 512 primitives) are left to tools/paper-table.sh: their field builds
  // take seconds each on lavapipe.
  for (int model = 0; model <= 6; ++model) {
    SCOPED_TRACE("model" + std::to_string(model));
    const std::string file = "model" + std::to_string(model) + ".json";
    auto sc = scene::load_scene(std::filesystem::path(QTRACE_TEST_SOURCE_DIR) / "scenes" / "paper" / file);
    const auto cam = scene::camera_or_default(sc);
    auto truth = test::render(ctx(), sc, render::Method::reference, W, H, 1000, cam);
    auto enhanced = test::render(ctx(), sc, render::Method::enhanced, W, H, kIterations, cam);
    auto quadric = test::render(ctx(), sc, render::Method::quadric, W, H, kIterations, cam, field);
    auto approx = test::render(ctx(), sc, render::Method::quadric_field, W, H, kIterations, cam, field);
    const double cell = quadric.field->cell;
    const render::TruthGeometry geometry{sc, cam};
    const auto ec = render::count_rays(enhanced.images), qc = render::count_rays(quadric.images);
    const auto q = render::compare_to_truth(quadric.images, truth.images, &geometry);
    const auto f = render::compare_to_truth(approx.images, truth.images);
    const double f_agree = 100.0 * double(W * H - f.status_differs) / double(W * H);
    const double f_p90 = hit_depth_error_quantile(approx.images, truth.images, 0.9) / cell;
    std::printf("  %5d | %8.3f %8.3f | %8.3f %8.3f | %5llu %5llu %5llu | %7.2f %6.3f %6.3f %6.3f | %8.2f\n", model,
                ec.mean_evaluations, qc.mean_evaluations, ec.mean_iterations, qc.mean_iterations,
                (unsigned long long)q.false_misses, (unsigned long long)(q.false_hits - q.false_hits_in_band),
                (unsigned long long)qc.unconverged, f_agree, f.mean_hit_depth_error / cell, f_p90,
                f.max_hit_depth_error / cell, quadric.timing.field->gpu_ms);
    // (i) renders the exact surface: no hit off the surface, and misses of the truth's hits stay rare
    // (a quadric sampled by 400 rays can step over a feature thinner than the gaps between its rays).
    EXPECT_EQ(q.false_hits, q.false_hits_in_band);
    EXPECT_LE(q.false_misses, W * H / 100) << "more than 1 % of the pixels lost";
    // (ii) renders the field's interpolated surface: where both hit it lies within about a cell of
    // the true one (measured mean 0.23-0.65 cells), and it agrees on hit/miss except where features
    // thinner than a cell vanish (measured: 99.2-99.8 % on models 0-4, 93.5 % on model 5, 79.9 % on
    // model 6, whose inset walls are thinner than a cell; docs/results.md).
    EXPECT_LE(f.mean_hit_depth_error, 1.0 * cell);
    EXPECT_GE(f_agree, model <= 4 ? 98.5 : model == 5 ? 90.0 : 75.0);
  }
}

}  // namespace
}  // namespace qtrace
