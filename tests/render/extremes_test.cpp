// Numerical stability at the extremes: the same small scene at tiny and huge scales and far from the
// origin, traced in float32 by every method, compared with the closed form in double. The tracers'
// tolerances are relative (cone, and 1e-6 of the scene size), so behaviour must not depend on the
// scale; far offsets cost float32 precision (ULP(1e4) = 1e-3), which the report shows. Quadric
// tracing runs with both length units of the quadrics: world units (the paper; scale-dependent) and
// the stored distance (scale-free). Beyond what can render: a camera inside the solid (one start rule
// for every method), fields of view too wide for the pixel cone, and scenes too far from the origin
// for float32 (rejected or warned about by every command).
#include <array>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "analytic.hpp"
#include "gpu_fixture.hpp"
#include "render/method.hpp"
#include "render/settings.hpp"
#include "render_util.hpp"
#include "run_cli.hpp"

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

// `qtrace render` at the edges of what a scene and a camera can be (docs/scene-format.md, "Numbers and
// limits"; docs/tracers.md, "Tolerance").
namespace fs = std::filesystem;
using test::run_qtrace;
bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

std::string write_file(const std::string& dir, const std::string& name, const std::string& text) {
  const std::string path = dir + "/" + name;
  std::ofstream(path) << text;
  return path;
}

// A pixel cone wider than kMaxPixelSlope made five methods hit in every pixel at 179.9 degrees (the
// reference in none). Every method now refuses it the same way, from the option and from a scene
// file's fov_y, in render and in bench; at the widest accepted fov every method renders, and no
// exact-SDF method hits beyond its cone band.
TEST(ExtremesCli, AFieldOfViewTooWideForThePixelConeIsRejectedByEveryMethod) {
  const auto dir = test::temp_dir("extremes-fov");
  const std::string scene = write_file(dir, "s.json", R"({"qtrace_scene": 1, "camera": {"eye": [0, 1, 6], "target": [0, 0, 0]},
 "root": {"type": "union", "children": [{"type": "sphere", "r": 1},
  {"type": "translate", "v": [2.5, 0, 0], "children": [{"type": "box", "size": [1, 1, 1]}]}]}})");
  ASSERT_NEAR(render::max_fov_deg(48), 175.228, 0.001);  // 2 atan(0.5 * 48)
  for (const auto& info : render::methods()) {
    SCOPED_TRACE(info.name);
    auto r = run_qtrace({"render", scene, "--method", std::string(info.name), "--size", "64x48", "--fov", "179.9", "-o",
                         dir + "/x.png"});
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_TRUE(contains(r.output, "--fov: a field of view of 179.9 degrees is too wide for an image 48 pixels high")) << r.output;
    EXPECT_TRUE(contains(r.output, "at most 175.2 degrees")) << r.output;
    EXPECT_FALSE(fs::exists(dir + "/x.png"));
  }
  // Just above the limit, and from the scene file (render and bench).
  auto above = run_qtrace({"render", scene, "--size", "64x48", "--fov", "175.3", "-o", dir + "/x.png"});
  EXPECT_EQ(above.exit_code, 2) << above.output;
  const std::string wide = write_file(dir, "wide.json", R"({"qtrace_scene": 1, "camera": {"eye": [0, 1, 6], "target": [0, 0, 0], "fov_y": 179.9},
 "root": {"type": "sphere", "r": 1}})");
  for (const std::string command : {"render", "bench"}) {
    auto r = run_qtrace({command, wide, "--size", "64x48", "--repeat", "1", "--iterations", "8"});
    EXPECT_EQ(r.exit_code, 2) << command << ": " << r.output;
    EXPECT_TRUE(contains(r.output, "is too wide for an image 48 pixels high")) << command << ": " << r.output;
  }
  // The widest accepted field of view renders with every method.
  auto r = run_qtrace({"render", scene, "--method", "all", "--size", "64x48", "--fov", "175.2", "--repeat", "1",
                       "--field-res", "8", "--field-rays", "64", "--stats", dir + "/st.json"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const auto& info : render::methods()) {
    SCOPED_TRACE(info.name);
    std::ifstream in(dir + "/st-" + std::string(info.name) + ".json");
    const auto stats = nlohmann::json::parse(in);
    EXPECT_LT(stats["rays"]["hits"].get<int>(), 64 * 48 / 10);  // the scene covers a few pixels at 175 degrees
    if (info.method != render::Method::reference && info.method != render::Method::quadric_field) {
      EXPECT_EQ(stats["vs_reference"]["false_hits_beyond"].get<int>(), 0);
    }
  }
}

// float32 at the scene's position (scenegen/precision.cpp): a unit sphere at x = 1e9 (float32 numbers
// 64 apart) once rendered blank without a word; at 1e7 (1 apart) it cannot be represented either. Both
// are exit code 2 at the sphere's position, for every command. At 1e5 (2 sphere diameters = 256 steps)
// precision is degraded: one warning, and the render still works.
TEST(ExtremesCli, AScenePastFloat32PrecisionIsRejectedOrWarnedAbout) {
  const auto dir = test::temp_dir("extremes-far");
  auto far_sphere = [&](const std::string& x) {
    return write_file(dir, "far" + x + ".json", "{\"qtrace_scene\": 1,\n \"root\": {\"type\": \"translate\", \"v\": [" + x +
                                                    ", 0, 0], \"children\": [\n  {\"type\": \"sphere\", \"r\": 1}]}}\n");
  };
  for (const std::string x : {"1e9", "1e7"}) {
    const std::string scene = far_sphere(x);
    for (const std::vector<std::string>& args :
         {std::vector<std::string>{"render", scene, "--size", "32x24", "-o", dir + "/x.png"}, {"emit-glsl", scene},
          {"bench", scene, "--size", "32x24", "--repeat", "1", "--iterations", "8"}}) {
      SCOPED_TRACE(args[0] + " " + x);
      auto r = run_qtrace(args);
      EXPECT_EQ(r.exit_code, 2) << r.output;
      EXPECT_TRUE(contains(r.output, scene + ":3:3: this sphere is 2 across")) << r.output;
      EXPECT_TRUE(contains(r.output, "at least 16 are needed to represent it")) << r.output;
      EXPECT_TRUE(contains(r.output, "(at /root/children/0)")) << r.output;
    }
    EXPECT_FALSE(fs::exists(dir + "/x.png"));
  }
  const std::string degraded = far_sphere("1e5");
  auto r = run_qtrace({"render", degraded, "--size", "32x24", "--repeat", "1", "-o", dir + "/ok.png", "--stats", dir + "/st.json"});
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::exists(dir + "/ok.png"));
  EXPECT_TRUE(contains(r.output, "qtrace: " + degraded + ":3:3: warning: this sphere is 2 across")) << r.output;
  EXPECT_TRUE(contains(r.output, "it spans 256 float32 steps (fewer than 1024)")) << r.output;
  std::ifstream in(dir + "/st.json");
  EXPECT_GT(nlohmann::json::parse(in)["rays"]["hits"].get<int>(), 32 * 24 / 10);  // it rendered the sphere
  std::size_t warnings = 0;
  for (std::size_t at = r.output.find("warning:"); at != std::string::npos; at = r.output.find("warning:", at + 1)) ++warnings;
  EXPECT_EQ(warnings, 1u) << r.output;
  // Near the origin: no warning.
  auto near = run_qtrace({"emit-glsl", far_sphere("1e3")});
  EXPECT_EQ(near.exit_code, 0);
  EXPECT_FALSE(contains(near.output, "warning")) << near.output;
  // The same scene seen from a far --eye: the view is degraded, and the warning says the eye sets it.
  auto far_eye = run_qtrace({"render", far_sphere("1e3"), "--size", "32x24", "--repeat", "1", "--eye", "1e5,0,3",
                             "--target", "1e3,0,0", "-o", dir + "/eye.png"});
  EXPECT_EQ(far_eye.exit_code, 0) << far_eye.output;
  EXPECT_TRUE(contains(far_eye.output, "(the camera's eye)")) << far_eye.output;
  EXPECT_TRUE(contains(far_eye.output, "move the scene and the camera towards the origin")) << far_eye.output;
}

}  // namespace
}  // namespace qtrace
