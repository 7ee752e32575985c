// Tracers against closed-form ray intersections (tests/support/analytic.hpp) on scenes of spheres,
// boxes and capped cylinders, pixel by pixel.
//
// Tolerances, stated:
// - reference (>= 1000 iterations, float64 where available): hit/miss agrees on >= 99.9 % of the
//   pixels, depth within 1e-4 of the scene size (AABB diagonal) where both hit.
// - sphere, relaxed, enhanced at 256 iterations: every pixel on which the tracer and the closed
//   form disagree is a cone hit: the ray passes within the cone tolerance eps(t) = t * pixel_radius
//   of the surface, which the tracers by definition count as a hit (a silhouette ray grazing the
//   object within half a pixel). No false miss at all. Where both hit, the stopping point lies
//   within eps(t) of the surface (|closed-form SDF| <= eps), i.e. the depth is within the cone
//   tolerance measured as distance to the surface. The strict pixel agreement is printed too.
// - Strict hit/miss agreement (every pixel counted, cone hits included as disagreements) is
//   >= 99.5 % for sphere, relaxed and enhanced at 512x512. At 128x128 it is 98.9-99.3 %: the cone
//   hits form a band about half a pixel wide along each silhouette, so their share of the image
//   falls as 1/resolution (measured numbers: docs/tracers.md).
#include <gtest/gtest.h>

#include "analytic.hpp"
#include "gpu_fixture.hpp"
#include "render/stats.hpp"
#include "render_util.hpp"

namespace qtrace {
namespace {

using test::AnalyticPrimitive;

struct Case {
  const char* name;
  std::vector<AnalyticPrimitive> prims;
  glm::dvec3 eye, target;
};

std::vector<Case> cases() {
  using P = AnalyticPrimitive;
  return {
      {"spheres", {P::sphere({0, 0, 0}, 1), P::sphere({1.6, 0.3, -0.4}, 0.6), P::sphere({-1.2, -0.5, 0.8}, 0.45)}, {3, 2.5, 4}, {0.1, 0, 0}},
      {"boxes", {P::box({0, 0, 0}, {1.5, 1, 2}), P::box({1.4, 0.6, 0.2}, {0.8, 0.8, 0.8}), P::box({-1, -0.3, 1.2}, {0.5, 1.6, 0.5})}, {4, 3, 3.5}, {0, 0, 0}},
      {"cylinders", {P::cylinder({0, 0, 0}, 0, 0.5, 3), P::cylinder({0, 0.2, 0}, 1, 0.7, 1.2), P::cylinder({0.9, -0.4, 0.3}, 2, 0.35, 2.2)}, {2.5, 3, 4}, {0, 0, 0}},
      {"mixed", {P::box({0, -0.6, 0}, {3, 0.2, 3}), P::sphere({0.4, 0.1, 0.3}, 0.5), P::cylinder({-0.8, 0, -0.5}, 1, 0.3, 1.0), P::box({0.9, -0.2, -0.9}, {0.5, 0.6, 0.4})}, {2.2, 1.8, 3.1}, {0, -0.2, 0}},
  };
}

class TracerAccuracy : public test::GpuTest {};

// The methods that trace the exact SDF alone (the quadric methods have their own tests).
const render::Method kSphereFamily[] = {render::Method::sphere, render::Method::relaxed, render::Method::enhanced,
                                        render::Method::reference};

struct Comparison {
  int pixels = 0, agree = 0, false_hits = 0, false_misses = 0, cone_violations = 0, unconverged = 0, both_hit = 0;
  double worst_depth = 0;        // |t - t_exact| where both hit
  double worst_surface = 0;      // |closed-form sdf at the stopping point| / eps(t)
};

Comparison compare(const Case& c, const render::RenderResult& r, const render::CameraBasis& basis, int W, int H) {
  Comparison out;
  const glm::dvec3 eye = basis.eye;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const render::AovPixel px = r.images.aov_at(std::size_t(y) * W + x);
      const glm::dvec3 d = render::pixel_ray(basis, x, y, W, H);
      const auto exact = test::intersect(c.prims, eye, d);
      const auto status = px.status;
      const bool hit = status == render::kStatusHit;
      out.pixels++;
      out.unconverged += status == render::kStatusUnconverged;
      const double t = px.depth;
      const double eps = t * r.pixel_radius;
      if (hit == exact.hit) out.agree++;
      if (hit && !exact.hit) {
        out.false_hits++;
        if (std::abs(test::signed_distance(c.prims, eye + t * d)) > eps * 1.001) out.cone_violations++;
      }
      if (!hit && exact.hit && status == render::kStatusMiss) out.false_misses++;
      if (hit && exact.hit) {
        out.both_hit++;
        out.worst_depth = std::max(out.worst_depth, std::abs(t - exact.t));
        const double s = std::abs(test::signed_distance(c.prims, eye + t * d)) / eps;
        out.worst_surface = std::max(out.worst_surface, s);
        if (s > 1.001) out.cone_violations++;
      }
    }
  return out;
}

TEST_F(TracerAccuracy, AgainstClosedFormIntersections) {
  constexpr int W = 128, H = 128;
  for (const auto& c : cases()) {
    SCOPED_TRACE(c.name);
    scene::Scene sc = scene::parse_json_scene(test::scene_json(c.prims), std::string(c.name) + ".json");
    const double size = sc.bounds.diagonal();
    scene::Camera cam{{c.eye.x, c.eye.y, c.eye.z}, {c.target.x, c.target.y, c.target.z}, {0, 1, 0}, 50};
    const auto basis = render::camera_basis(cam);
    for (auto m : kSphereFamily) {
      SCOPED_TRACE(std::string(render::method_name(m)));
      const bool ref = m == render::Method::reference;
      auto r = test::render(ctx(), sc, m, W, H, ref ? 1000 : 256, cam);
      auto cmp = compare(c, r, basis, W, H);
      const double agree = 100.0 * cmp.agree / cmp.pixels;
      std::printf("  %-9s %-9s hit/miss agreement %7.3f %% (false hits %d, false misses %d, unconverged %d), "
                  "worst |dt| %.2e (%.2e of size), worst |sdf|/eps %.3f\n",
                  c.name, std::string(render::method_name(m)).c_str(), agree, cmp.false_hits, cmp.false_misses,
                  cmp.unconverged, cmp.worst_depth, cmp.worst_depth / size, cmp.worst_surface);
      if (ref) {
        EXPECT_GE(agree, 99.9);
        EXPECT_LE(cmp.worst_depth, 1e-4 * size);
      } else {
        EXPECT_EQ(cmp.false_misses, 0);
        EXPECT_EQ(cmp.cone_violations, 0);
        EXPECT_EQ(cmp.unconverged, 0);
        EXPECT_GE(agree, 97.0);  // the remainder are cone hits within half a pixel of a silhouette
      }
      EXPECT_GT(cmp.both_hit, W * H / 10);  // the view really shows the objects
    }
  }
}

TEST_F(TracerAccuracy, StrictHitMissAgreementAt512) {
  constexpr int W = 512, H = 512;
  for (const auto& c : cases()) {
    SCOPED_TRACE(c.name);
    scene::Scene sc = scene::parse_json_scene(test::scene_json(c.prims), std::string(c.name) + ".json");
    scene::Camera cam{{c.eye.x, c.eye.y, c.eye.z}, {c.target.x, c.target.y, c.target.z}, {0, 1, 0}, 50};
    const auto basis = render::camera_basis(cam);
    for (auto m : kSphereFamily) {
      SCOPED_TRACE(std::string(render::method_name(m)));
      const bool ref = m == render::Method::reference;
      auto cmp = compare(c, test::render(ctx(), sc, m, W, H, ref ? 1000 : 256, cam), basis, W, H);
      const double agree = 100.0 * cmp.agree / cmp.pixels;
      std::printf("  %-9s %-9s 512x512 strict hit/miss agreement %7.3f %%\n", c.name,
                  std::string(render::method_name(m)).c_str(), agree);
      EXPECT_GE(agree, ref ? 99.9 : 99.5);
      EXPECT_EQ(cmp.false_misses, 0);
      EXPECT_EQ(cmp.cone_violations, 0);
    }
  }
}

// The accuracy measure's classification (render/stats.hpp) on the closed-form scenes: every false hit
// of sphere, relaxed and enhanced tracing lies in the cone band (the termination rule's own effect),
// and every false miss is a graze. A tracer with a doubled tolerance produces false hits beyond the
// band, which the measure must report.
TEST_F(TracerAccuracy, ClassificationPutsEveryFalseHitInTheConeBand) {
  constexpr int W = 128, H = 128;
  std::uint64_t false_hits = 0, broken_beyond = 0;
  for (const auto& c : cases()) {
    SCOPED_TRACE(c.name);
    scene::Scene sc = scene::parse_json_scene(test::scene_json(c.prims), std::string(c.name) + ".json");
    scene::Camera cam{{c.eye.x, c.eye.y, c.eye.z}, {c.target.x, c.target.y, c.target.z}, {0, 1, 0}, 50};
    const auto truth = test::render(ctx(), sc, render::Method::reference, W, H, 1000, cam);
    const render::TruthGeometry geometry{sc, cam};
    for (auto m : {render::Method::sphere, render::Method::relaxed, render::Method::enhanced}) {
      SCOPED_TRACE(std::string(render::method_name(m)));
      const auto a = render::compare_to_truth(test::render(ctx(), sc, m, W, H, 256, cam).images, truth.images, &geometry);
      EXPECT_EQ(a.false_hits_in_band, a.false_hits);
      EXPECT_EQ(a.false_misses_in_band, a.false_misses);
      EXPECT_GT(a.same_surface, std::uint64_t(W * H / 10));
      false_hits += a.false_hits;
    }
    render::RenderSettings s;
    s.method = render::Method::sphere;
    s.width = W;
    s.height = H;
    s.max_iterations = 256;
    s.camera = cam;
    s.shade = false;
    s.test_defines = {{"QT_TEST_TOLERANCE_SCALE", "2.0"}};
    const auto broken = render::Renderer(ctx(), render::scene_shader(sc), s).render();
    const auto b = render::compare_to_truth(broken.images, truth.images, &geometry);
    broken_beyond += b.false_hits - b.false_hits_in_band;
  }
  EXPECT_GT(false_hits, 0u);     // there are silhouette false hits to classify
  EXPECT_GT(broken_beyond, 0u);  // and the doubled tolerance is caught
}

// The tile size is a scheduling choice only: the images must be bit-identical.
TEST_F(TracerAccuracy, TileSizeDoesNotChangeTheResult) {
  const auto c = cases()[3];
  scene::Scene sc = scene::parse_json_scene(test::scene_json(c.prims), "mixed.json");
  render::RenderSettings s;
  s.width = 70;
  s.height = 45;
  s.camera = {{c.eye.x, c.eye.y, c.eye.z}, {c.target.x, c.target.y, c.target.z}, {0, 1, 0}, 50};
  for (auto m : {render::Method::sphere, render::Method::enhanced}) {
    s.method = m;
    s.tile = 512;
    auto whole = render::Renderer(ctx(), render::scene_shader(sc), s).render();
    s.tile = 16;
    auto tiled = render::Renderer(ctx(), render::scene_shader(sc), s).render();
    EXPECT_EQ(whole.images.aov, tiled.images.aov);
    EXPECT_EQ(whole.images.normal, tiled.images.normal);
    EXPECT_EQ(whole.images.color, tiled.images.color);
  }
}

}  // namespace
}  // namespace qtrace
