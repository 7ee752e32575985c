// Quadric tracing (paper Sec. 6) on lavapipe: configuration (i) must render what the exact SDF
// renders (the field only accelerates), configuration (ii) approximates the surface to within about
// a cell. The field is the paper's 16 points per axis, with 400 rays per point instead of 4900 to
// keep the suite fast (docs/results.md has the paper's settings).
#include <gtest/gtest.h>

#include "gpu_fixture.hpp"
#include "render/stats.hpp"
#include "render_util.hpp"

namespace qtrace {
namespace {

class Quadric : public test::GpuTest {};

TEST_F(Quadric, PaperScenesConfigurationOneMatchesTheGroundTruth) {
  constexpr std::uint32_t W = 96, H = 72, kIterations = 64;
  render::FieldSettings field;
  field.resolution = 16;
  field.rays = 400;
  std::printf("  model | evals/ray enhanced quadric | iterations enhanced quadric | quadric vs truth: false miss, false hit "
              "beyond the cone, unconverged | quadric-field: status agreement %%, mean/worst depth error (cells) | field "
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
    std::printf("  %5d | %8.3f %8.3f | %8.3f %8.3f | %5llu %5llu %5llu | %7.2f %6.3f %6.3f | %8.2f\n", model,
                ec.mean_evaluations, qc.mean_evaluations, ec.mean_iterations, qc.mean_iterations,
                (unsigned long long)q.false_misses, (unsigned long long)(q.false_hits - q.false_hits_in_band),
                (unsigned long long)qc.unconverged, f_agree, f.mean_hit_depth_error / cell, f.max_hit_depth_error / cell,
                quadric.timing.field->gpu_ms);
    // (i) renders the exact surface: no hit off the surface, and misses of the truth's hits stay rare
    // (a quadric sampled by 400 rays can step over a feature thinner than the gaps between its rays).
    EXPECT_EQ(q.false_hits, q.false_hits_in_band);
    EXPECT_LE(q.false_misses, W * H / 100) << "more than 1 % of the pixels lost";
  }
}

}  // namespace
}  // namespace qtrace
