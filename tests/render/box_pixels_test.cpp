// The pixels whose rays cannot meet the scene's box are written as misses by a pipeline without a
// tracer (render::box_pixels, docs/tracers.md, "Pixels whose rays miss the box"): the rectangle holds
// every pixel whose ray meets the box, and the images are those of tracing every pixel, bit for bit.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "gpu_fixture.hpp"
#include "render/camera.hpp"
#include "render_util.hpp"

namespace qtrace {
namespace {

// Whether the ray o + t d (t >= 0) meets the box [lo, hi] (slabs, in double).
bool ray_meets_box(const glm::dvec3& o, const glm::dvec3& d, const glm::dvec3& lo, const glm::dvec3& hi) {
  double t0 = 0, t1 = INFINITY;
  for (int a = 0; a < 3; ++a) {
    if (d[a] == 0) {
      if (o[a] < lo[a] || o[a] > hi[a]) return false;
      continue;
    }
    const double u = (lo[a] - o[a]) / d[a], v = (hi[a] - o[a]) / d[a];
    t0 = std::max(t0, std::min(u, v));
    t1 = std::min(t1, std::max(u, v));
  }
  return t0 <= t1;
}

// Random cameras around a box: every pixel whose ray meets the box lies in the rectangle with no
// margin at all, and the rectangle is the whole image exactly when the eye is not in front of every
// corner. Most views leave pixels out, so the test would fail if the rectangle were always the image.
TEST(BoxPixels, TheRectangleHoldsEveryPixelWhoseRayMeetsTheBox) {
  constexpr int W = 64, H = 48;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const glm::dvec3 lo(-0.5, -0.25, -1.0), hi(0.75, 0.5, 0.25);
  int partial = 0, whole = 0, missing = 0;
  for (int view = 0; view < 300; ++view) {
    scene::Camera cam;
    cam.eye = glm::dvec3(u(rng), u(rng), u(rng)) * (view % 3 == 0 ? 1.0 : 6.0);
    cam.target = glm::dvec3(u(rng), u(rng), u(rng)) * 2.0;
    cam.up = {0, 1, 0};
    cam.fov_y_deg = 20 + 100 * (0.5 + 0.5 * u(rng));
    const render::CameraBasis b = render::camera_basis(cam);
    const render::PixelRect r = render::box_pixels(b, lo, hi, W, H, 0.0);
    bool in_front = true;
    for (int c = 0; c < 8; ++c) {
      const glm::dvec3 p(c & 1 ? hi.x : lo.x, c & 2 ? hi.y : lo.y, c & 4 ? hi.z : lo.z);
      in_front = in_front && glm::dot(p - b.eye, b.forward) > 1e-6 * glm::length(hi - lo);
    }
    const bool is_whole = r.x0 == 0 && r.y0 == 0 && r.x1 == W && r.y1 == H;
    if (!in_front) {
      EXPECT_TRUE(is_whole) << "view " << view;
      ++whole;
      continue;
    }
    partial += !is_whole;
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x) {
        const bool inside = x >= r.x0 && x < r.x1 && y >= r.y0 && y < r.y1;
        missing += !inside && ray_meets_box(b.eye, render::pixel_ray(b, x, y, W, H), lo, hi);
      }
  }
  EXPECT_EQ(missing, 0);
  EXPECT_GT(partial, 100);
  EXPECT_GT(whole, 10);
}

class BoxPixelsGpu : public test::GpuTest {};

// Every paper scene (its camera, a camera that sees the box off to one side, and one inside the box),
// sphere tracing with shading and quadric tracing (i) without (models 5 and 8), in one tile and in
// tiles of 24 pixels: the colour, AOV, normal and leaves images equal those of tracing every pixel.
TEST_F(BoxPixelsGpu, ImagesEqualThoseOfTracingEveryPixel) {
  constexpr std::uint32_t W = 80, H = 60;
  int culled_views = 0;
  for (int model = 0; model <= 8; ++model) {
    SCOPED_TRACE("model" + std::to_string(model));
    const scene::Scene sc = scene::load_scene(std::filesystem::path(QTRACE_TEST_SOURCE_DIR) / "scenes" / "paper" /
                                              ("model" + std::to_string(model) + ".json"));
    const render::SceneShader shader = render::scene_shader(sc);
    const scene::Camera own = scene::camera_or_default(sc);
    const glm::dvec3 centre = 0.5 * (sc.bounds.lo + sc.bounds.hi);
    scene::Camera corner = own;  // the box off to one side: most pixels miss it
    corner.target = own.target + 0.6 * glm::length(own.eye - own.target) * render::camera_basis(own).right;
    scene::Camera inside = own;  // the eye in the box: every pixel is traced
    inside.eye = centre + 0.01 * (sc.bounds.hi - sc.bounds.lo);
    inside.target = centre + glm::dvec3(1.0, 0.2, 0.1);
    for (const scene::Camera& cam : {own, corner, inside}) {
      const render::PixelRect r = render::box_pixels(render::camera_basis(cam), sc.bounds.lo, sc.bounds.hi, int(W), int(H), 0.0);
      culled_views += !(r.x0 == 0 && r.y0 == 0 && r.x1 == int(W) && r.y1 == int(H));
      for (auto method : {render::Method::sphere, render::Method::quadric}) {
        if (method == render::Method::quadric && model != 5 && model != 8) continue;
        render::RenderSettings s;
        s.method = method;
        s.width = W;
        s.height = H;
        s.max_iterations = 32;
        s.camera = cam;
        s.shade = method == render::Method::sphere;
        s.repeat = 1;
        s.field.resolution = 8;  // a small field: the test compares renders of the same one
        s.field.rays = 256;
        s.trace_all_pixels = true;
        const auto all = render::Renderer(ctx(), shader, s).render();
        s.trace_all_pixels = false;
        for (std::uint32_t tile : {512u, 24u}) {
          SCOPED_TRACE(std::string(render::method_name(method)) + " tile " + std::to_string(tile));
          s.tile = tile;
          const auto culled = render::Renderer(ctx(), shader, s).render();
          EXPECT_EQ(culled.images.aov, all.images.aov);
          EXPECT_EQ(culled.images.normal, all.images.normal);
          EXPECT_EQ(culled.images.leaves, all.images.leaves);
          if (s.shade) {
            EXPECT_EQ(culled.images.color, all.images.color);  // not written without shading
          }
        }
      }
    }
  }
  EXPECT_GT(culled_views, 9);  // the rectangle left pixels out in most views
}

}  // namespace
}  // namespace qtrace
