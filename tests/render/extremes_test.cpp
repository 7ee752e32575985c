// Numerical stability at the extremes: the same small scene at tiny and huge scales and far from the
// origin, traced in float32 by every method, compared with the closed form in double. The tracers'
// tolerances are relative (cone, and 1e-6 of the scene size), so behaviour must not depend on the
// scale; far offsets cost float32 precision (ULP(1e4) = 1e-3), which the report shows. Quadric
// tracing runs with both length units of the quadrics: world units (the paper; scale-dependent) and
// the stored distance (scale-free).
#include <array>

#include <gtest/gtest.h>

#include "analytic.hpp"
#include "gpu_fixture.hpp"
#include "render_util.hpp"

namespace qtrace {
namespace {

using test::AnalyticPrimitive;

class Extremes : public test::GpuTest {};

TEST_F(Extremes, ScaleAndOffsetDoNotBreakTheTracers) {
  constexpr int W = 64, H = 64;
  struct Config {
    double scale, offset;  // the scene is scaled by `scale`, then moved by `offset` (in scene sizes) along x
    double min_agreement;  // sphere, relaxed, enhanced: cone-consistent agreement with the closed form, %
  };
  const Config configs[] = {{1e-4, 0, 100}, {1, 0, 100}, {1e4, 0, 100}, {1, 100, 100}, {1e-3, 1000, 99}};
  std::printf("  scale    offset(sizes) | method: cone-consistent agreement %%, unconverged\n");
  std::vector<double> distance_unit_pct;  // quadric tracing with the scale-free unit, per configuration
  for (const auto& c : configs) {
    const double s = c.scale;
    const glm::dvec3 o(c.offset * 3 * s, 0, 0);
    std::vector<AnalyticPrimitive> prims = {AnalyticPrimitive::sphere(o + glm::dvec3(0, 0, 0) * s, 1.0 * s),
                                            AnalyticPrimitive::box(o + glm::dvec3(1.2, -0.3, 0.2) * s, glm::dvec3(0.8, 0.8, 0.8) * s),
                                            AnalyticPrimitive::cylinder(o + glm::dvec3(-0.9, 0.2, -0.4) * s, 1, 0.35 * s, 1.6 * s)};
    scene::Scene sc = scene::parse_json_scene(test::scene_json(prims), "extreme.json");
    engine::CameraSetup cam{{o.x + 3 * s, 2.5 * s, 4 * s}, {o.x, 0, 0}, {0, 1, 0}, 50};
    const auto basis = engine::camera_basis(cam);
    const glm::dvec3 eye = test::to_dvec3(basis.eye);
    std::printf("  %-8g %-13g |", c.scale, c.offset);
    for (int variant = 0; variant < 5; ++variant) {
      const engine::Method m = variant < 3 ? std::array{engine::Method::sphere, engine::Method::relaxed,
                                                        engine::Method::enhanced}[variant]
                                           : engine::Method::quadric;
      const bool distance_unit = variant == 4;
      const std::string name = variant == 3 ? "quadric(world)" : variant == 4 ? "quadric(distance)" : std::string(engine::method_name(m));
      SCOPED_TRACE(std::to_string(s) + " " + std::to_string(c.offset) + " " + name);
      engine::RenderSettings rs;
      rs.method = m;
      rs.width = W;
      rs.height = H;
      rs.max_iterations = 256;
      rs.camera = cam;
      rs.shade = false;
      rs.field.resolution = 16;
      rs.field.rays = 400;
      rs.field.distance_unit = distance_unit;
      auto r = engine::Renderer(ctx(), test::shader_for(sc), rs).render();
      int agree = 0, unconverged = 0;
      for (int i = 0; i < W * H; ++i) {
        const float* px = &r.images.aov[i * 4];
        const glm::dvec3 d = test::pixel_ray(basis, i % W, i / W, W, H);
        const auto exact = test::intersect(prims, eye, d);
        const auto st = std::uint32_t(px[3]);
        unconverged += st == engine::kStatusUnconverged;
        const bool hit = st == engine::kStatusHit;
        // Cone-consistent: a hit must stop within eps(t) of the surface (with the float32 rounding of
        // the far scene: 4 ULP of the coordinates), a miss must be a miss of the closed form.
        const double t = px[0];
        const double slack = 4 * 1.2e-7 * (glm::length(eye) + t);
        const bool ok = hit ? std::abs(test::signed_distance(prims, eye + t * d)) <= t * r.pixel_radius * 1.001 + slack
                            : !exact.hit;
        agree += ok;
      }
      const double pct = 100.0 * agree / (W * H);
      std::printf(" %s %.2f %d |", name.c_str(), pct, unconverged);
      if (m == engine::Method::quadric) {
        // The sampled quadrics may step over an edge seen between two of the 400 rays (docs/tracers.md).
        EXPECT_GE(pct, 99.5);
        if (distance_unit) distance_unit_pct.push_back(pct);
      } else {
        EXPECT_GE(pct, c.min_agreement);
        EXPECT_EQ(unconverged, 0);
      }
    }
    std::printf("\n");
  }
  // With the stored distance as the quadrics' unit the field is scale-free: the same picture at
  // every scale (up to float32 rounding far from the origin).
  for (double pct : distance_unit_pct) EXPECT_NEAR(pct, distance_unit_pct[1], 0.1);
}

}  // namespace
}  // namespace qtrace
