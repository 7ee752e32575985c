// Numerical stability at the extremes: the same small scene at tiny and huge scales and far from the
// origin, traced in float32 by every method, compared with the closed form in double. The tracers'
// tolerances are relative (cone, and 1e-6 of the scene size), so behaviour must not depend on the
// scale; far offsets cost float32 precision (ULP(1e4) = 1e-3), which the report shows. Quadric
// tracing runs with both length units of the quadrics: world units (the paper; scale-dependent) and
// the stored distance (scale-free). A camera inside the solid: one start rule for every method.
#include <array>

#include <gtest/gtest.h>

#include "analytic.hpp"
#include "gpu_fixture.hpp"
#include "render/method.hpp"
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
    scene::Camera cam{{o.x + 3 * s, 2.5 * s, 4 * s}, {o.x, 0, 0}, {0, 1, 0}, 50};
    const auto basis = render::camera_basis(cam);
    const glm::dvec3 eye = basis.eye;
    std::printf("  %-8g %-13g |", c.scale, c.offset);
    for (int variant = 0; variant < 5; ++variant) {
      const render::Method m = variant < 3 ? std::array{render::Method::sphere, render::Method::relaxed,
                                                        render::Method::enhanced}[variant]
                                           : render::Method::quadric;
      const bool distance_unit = variant == 4;
      const std::string name = variant == 3 ? "quadric(world)" : variant == 4 ? "quadric(distance)" : std::string(render::method_name(m));
      SCOPED_TRACE(std::to_string(s) + " " + std::to_string(c.offset) + " " + name);
      render::RenderSettings rs;
      rs.method = m;
      rs.width = W;
      rs.height = H;
      rs.max_iterations = 256;
      rs.camera = cam;
      rs.shade = false;
      rs.field.resolution = 16;
      rs.field.rays = 400;
      rs.field.distance_unit = distance_unit;
      auto r = render::Renderer(ctx(), render::scene_shader(sc), rs).render();
      int agree = 0, unconverged = 0;
      for (int i = 0; i < W * H; ++i) {
        const render::AovPixel px = r.images.aov_at(std::size_t(i));
        const glm::dvec3 d = render::pixel_ray(basis, i % W, i / W, W, H);
        const auto exact = test::intersect(prims, eye, d);
        const auto st = px.status;
        unconverged += st == render::kStatusUnconverged;
        const bool hit = st == render::kStatusHit;
        // Cone-consistent: a hit must stop within eps(t) of the surface (with the float32 rounding of
        // the far scene: 4 ULP of the coordinates), a miss must be a miss of the closed form.
        const double t = px.depth;
        const double slack = 4 * 1.2e-7 * (glm::length(eye) + t);
        const bool ok = hit ? std::abs(test::signed_distance(prims, eye + t * d)) <= t * r.pixel_radius * 1.001 + slack
                            : !exact.hit;
        agree += ok;
      }
      const double pct = 100.0 * agree / (W * H);
      std::printf(" %s %.2f %d |", name.c_str(), pct, unconverged);
      if (m == render::Method::quadric) {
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

// docs/tracers.md, "Termination": a ray whose start point is inside the solid hits at t_min with depth
// t_min. The eye is inside a sphere of radius 10 (so inside the box, and t_min = 0 for both --start
// modes), once near its centre and once 3.6 from its wall; every method, configuration (ii) included
// (the interpolated field is negative there too), must report HIT at depth 0 with no step in every
// pixel. The quadric tracers once marched phase 1 through the solid and stopped at depths 1.4 to 6.6.
TEST_F(Extremes, ACameraInsideTheSolidHitsAtTheStartForEveryMethod) {
  constexpr std::uint32_t W = 32, H = 24;
  const scene::Scene sc = scene::parse_json_scene(R"({"qtrace_scene": 1, "root": {"type": "sphere", "r": 10}})", "in.json");
  const scene::Camera cameras[] = {{{0, 0, 3}, {0, 0, 0}, {0, 1, 0}, 60}, {{5, 3, 3}, {0, 0, 0}, {0, 1, 0}, 60}};
  for (const auto& cam : cameras) {
    for (const bool from_camera : {false, true}) {
      for (const auto& info : render::methods()) {
        SCOPED_TRACE(std::string(info.name) + (from_camera ? " --start camera" : " --start box") + " eye " +
                     std::to_string(cam.eye.x));
        render::RenderSettings rs;
        rs.method = info.method;
        rs.width = W;
        rs.height = H;
        rs.max_iterations = 64;
        rs.camera = cam;
        rs.shade = false;
        rs.from_camera = from_camera;
        rs.field.rays = 400;
        auto r = render::Renderer(ctx(), render::scene_shader(sc), rs).render();
        int wrong = 0;
        for (std::size_t i = 0; i < W * H; ++i) {
          const render::AovPixel px = r.images.aov_at(i);
          wrong += !(px.status == render::kStatusHit && px.depth == 0.0f && px.iterations == 0);
          if (wrong == 1 && !(px.status == render::kStatusHit && px.depth == 0.0f))
            ADD_FAILURE() << "pixel " << i << ": status " << px.status << ", depth " << px.depth;
        }
        EXPECT_EQ(wrong, 0);
      }
    }
  }
}

}  // namespace
}  // namespace qtrace
