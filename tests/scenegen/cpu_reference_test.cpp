// The CPU reference SDF: every primitive and operator against hand-computed values, exactness and
// the 1-Lipschitz bound as properties, colours, and conservative bounding boxes for every shipped
// scene (the paper scenes' boxes agree with scenes/paper/README.md).
#include <cmath>
#include <numbers>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "scenegen/cpu_reference.hpp"
#include "scenegen/scene.hpp"
#include "test_util.hpp"

namespace qtrace::scenegen_test {
namespace {

using glm::dvec2;
using glm::dvec3;
namespace cpu = scene::cpu;

scene::Scene parse(const std::string& root) { return scene::parse_json_scene(scene_text(root), "t.json"); }

// ---- Primitives at hand-computed points ------------------------------------------------------------
TEST(scenegenCpu, Sphere) {
  EXPECT_DOUBLE_EQ(cpu::sd_sphere(dvec3(0), 1.5), -1.5);
  EXPECT_DOUBLE_EQ(cpu::sd_sphere(dvec3(3, 4, 0), 1.0), 4.0);
  EXPECT_DOUBLE_EQ(cpu::sd_sphere(dvec3(0, 0, -0.5), 1.0), -0.5);
}

TEST(scenegenCpu, Box) {
  const dvec3 b(1, 2, 3);
  EXPECT_DOUBLE_EQ(cpu::sd_box(dvec3(2, 3, 4), b), std::sqrt(3.0));  // off a corner
  EXPECT_DOUBLE_EQ(cpu::sd_box(dvec3(-2, -3, -4), b), std::sqrt(3.0));
  EXPECT_DOUBLE_EQ(cpu::sd_box(dvec3(1, 2, 3), b), 0.0);              // the corner itself
  EXPECT_DOUBLE_EQ(cpu::sd_box(dvec3(0, 0, 5), b), 2.0);              // off a face
  EXPECT_DOUBLE_EQ(cpu::sd_box(dvec3(3, 5, 0), b), std::sqrt(13.0));  // off an edge
  EXPECT_DOUBLE_EQ(cpu::sd_box(dvec3(0), b), -1.0);                   // centre: nearest face x
  EXPECT_DOUBLE_EQ(cpu::sd_box(dvec3(0.5, 0, 0), b), -0.5);
}

TEST(scenegenCpu, Cylinder) {
  // r = 1, half height 2, along the axial coordinate.
  EXPECT_DOUBLE_EQ(cpu::sd_cylinder(dvec2(0), 0, 1, 2), -1.0);
  EXPECT_DOUBLE_EQ(cpu::sd_cylinder(dvec2(3, 0), 0, 1, 2), 2.0);
  EXPECT_DOUBLE_EQ(cpu::sd_cylinder(dvec2(0), 5, 1, 2), 3.0);
  EXPECT_DOUBLE_EQ(cpu::sd_cylinder(dvec2(0, 2), -3, 1, 2), std::sqrt(2.0));  // off the rim
  EXPECT_DOUBLE_EQ(cpu::sd_cylinder(dvec2(0.5, 0), 1.8, 1, 2), -0.2);          // nearest the cap
  // The axis field picks the swizzle: along x, the point (5, 0, 0) is 3 above the cap.
  const scene::Scene x = parse(R"({"type": "cylinder", "r": 1, "h": 4, "axis": "x"})");
  EXPECT_DOUBLE_EQ(scene::sdf(x, dvec3(5, 0, 0)), 3.0);
  EXPECT_DOUBLE_EQ(scene::sdf(x, dvec3(0, 0, 5)), 4.0);
  const scene::Scene y = parse(R"({"type": "cylinder", "r": 1, "h": 4, "axis": "y"})");
  EXPECT_DOUBLE_EQ(scene::sdf(y, dvec3(0, 5, 0)), 3.0);
  EXPECT_DOUBLE_EQ(scene::sdf(y, dvec3(5, 0, 0)), 4.0);
}

TEST(scenegenCpu, Cone) {
  // Pointed cone: r1 = 1 at -1, apex at +1.
  EXPECT_NEAR(cpu::sd_cone(dvec2(0), 2, 1, 0, 1), 1.0, 1e-15);   // above the apex
  EXPECT_NEAR(cpu::sd_cone(dvec2(0), -2, 1, 0, 1), 1.0, 1e-15);  // below the base
  EXPECT_NEAR(cpu::sd_cone(dvec2(0), 0, 1, 0, 1), -1.0 / std::sqrt(5.0), 1e-15);  // centre: the side is nearest
  // 0.3 out from the middle of the slanted side, along its outward normal (2, 1) / sqrt 5.
  const dvec2 n = dvec2(2, 1) / std::sqrt(5.0);
  const dvec2 q = dvec2(0.5, 0) + 0.3 * n;
  EXPECT_NEAR(cpu::sd_cone(dvec2(q.x, 0), q.y, 1, 0, 1), 0.3, 1e-15);
  const dvec2 inner = dvec2(0.5, 0) - 0.2 * n;
  EXPECT_NEAR(cpu::sd_cone(dvec2(0, inner.x), inner.y, 1, 0, 1), -0.2, 1e-15);
  // Off the base rim (1, -1): along (1, -1).
  EXPECT_NEAR(cpu::sd_cone(dvec2(2, 0), -2, 1, 0, 1), std::sqrt(2.0), 1e-15);
  // Frustum r1 = 1, r2 = 0.5: the centre is 1.5 / |(-0.5, 2)| from the side.
  EXPECT_NEAR(cpu::sd_cone(dvec2(0), 0, 1, 0.5, 1), -1.5 / std::sqrt(4.25), 1e-15);
  // An inverted cone (r1 = 0): the apex is at the bottom.
  EXPECT_NEAR(cpu::sd_cone(dvec2(0), -1.5, 0, 1, 1), 0.5, 1e-15);
  // A cylinder-shaped frustum equals the cylinder.
  for (const dvec3& p : random_points({dvec3(-1), dvec3(1)}, 200, 1)) {
    EXPECT_NEAR(cpu::sd_cone(dvec2(p.x, p.y), p.z, 0.7, 0.7, 0.6), cpu::sd_cylinder(dvec2(p.x, p.y), p.z, 0.7, 0.6), 1e-12);
  }
}

TEST(scenegenCpu, Torus) {
  EXPECT_DOUBLE_EQ(cpu::sd_torus(dvec2(1, 0), 0, 1, 0.25), -0.25);  // on the ring
  EXPECT_DOUBLE_EQ(cpu::sd_torus(dvec2(0), 0, 1, 0.25), 0.75);     // the centre
  EXPECT_DOUBLE_EQ(cpu::sd_torus(dvec2(2, 0), 0, 1, 0.25), 0.75);
  EXPECT_DOUBLE_EQ(cpu::sd_torus(dvec2(0, 1), 1, 1, 0.25), std::sqrt(1.0) - 0.25);
  EXPECT_DOUBLE_EQ(cpu::sd_torus(dvec2(0), 1, 1, 0.25), std::sqrt(2.0) - 0.25);  // on the axis, above
  const scene::Scene y = parse(R"({"type": "torus", "R": 1, "r": 0.25, "axis": "y"})");
  EXPECT_DOUBLE_EQ(scene::sdf(y, dvec3(0, 0, 1)), -0.25);  // the ring lies in the xz plane
  EXPECT_DOUBLE_EQ(scene::sdf(y, dvec3(0, 1, 0)), std::sqrt(2.0) - 0.25);
}

TEST(scenegenCpu, Plane) {
  EXPECT_DOUBLE_EQ(cpu::sd_plane(dvec3(0, 3, 0), dvec3(0, 1, 0), 1), 2.0);
  EXPECT_DOUBLE_EQ(cpu::sd_plane(dvec3(5, -1, 7), dvec3(0, 1, 0), 1), -2.0);
  // An unnormalized normal [0, 2, 0] with d = 2 is the same half-space y <= 1.
  const scene::Scene s = parse(R"({"type": "intersection", "children": [{"type": "sphere", "r": 9},
                                  {"type": "plane", "normal": [0, 2, 0], "d": 2}]})");
  EXPECT_DOUBLE_EQ(scene::sdf(s, dvec3(0, 3, 0)), 2.0);
}

TEST(scenegenCpu, SmoothMinMax) {
  // At a = b the polynomial smooth min is k/4 below (and smooth max k/4 above).
  EXPECT_DOUBLE_EQ(cpu::op_smin(0.5, 0.5, 0.2), 0.45);
  EXPECT_DOUBLE_EQ(cpu::op_smax(0.5, 0.5, 0.2), 0.55);
  // |a - b| >= k: exactly min and max.
  EXPECT_DOUBLE_EQ(cpu::op_smin(0.1, 0.4, 0.2), 0.1);
  EXPECT_DOUBLE_EQ(cpu::op_smax(0.1, 0.4, 0.2), 0.4);
  // Halfway: h = 0.5, min - h^2 k / 4.
  EXPECT_DOUBLE_EQ(cpu::op_smin(0.0, 0.1, 0.2), -0.0125);
  EXPECT_DOUBLE_EQ(cpu::op_smin(0.3, -0.2, 1.0), -0.2 - 0.5 * 0.5 * 1.0 * 0.25);
}

// ---- Operators and transforms in scenes -------------------------------------------------------------
TEST(scenegenCpu, Operators) {
  const std::string a = R"({"type": "translate", "v": [-0.5, 0, 0], "children": [{"type": "sphere", "r": 1}]})";
  const std::string b = R"({"type": "translate", "v": [0.5, 0, 0], "children": [{"type": "sphere", "r": 1}]})";
  const auto two = [&](const std::string& type, const std::string& extra = "") {
    return parse("{\"type\": \"" + type + "\"" + extra + ", \"children\": [" + a + ", " + b + "]}");
  };
  const dvec3 p(2, 0, 0), o(0);
  EXPECT_DOUBLE_EQ(scene::sdf(two("union"), p), 0.5);
  EXPECT_DOUBLE_EQ(scene::sdf(two("intersection"), p), 1.5);
  // a = |p + 0.5| - 1, b = |p - 0.5| - 1 on the x axis; difference = max(a, -b).
  EXPECT_DOUBLE_EQ(scene::sdf(two("difference"), o), 0.5);
  EXPECT_DOUBLE_EQ(scene::sdf(two("difference"), dvec3(0.3, 0, 0)), 0.8);
  EXPECT_DOUBLE_EQ(scene::sdf(two("difference"), dvec3(-1.2, 0, 0)), -0.3);
  EXPECT_NEAR(scene::sdf(two("difference"), dvec3(-1.6, 0, 0)), 0.1, 1e-15);
  EXPECT_DOUBLE_EQ(scene::sdf(two("smooth_union", ", \"k\": 0.4"), o), -0.5 - 0.1);  // a = b = -0.5: k/4 below
  EXPECT_DOUBLE_EQ(scene::sdf(two("smooth_intersection", ", \"k\": 0.4"), o), -0.5 + 0.1);
  EXPECT_DOUBLE_EQ(scene::sdf(two("smooth_difference", ", \"k\": 0.4"), p), 1.5);  // |a - (-b)| = 2 >= k: hard
  EXPECT_DOUBLE_EQ(scene::sdf(two("offset", ", \"r\": 0.25"), p), 0.25);
  EXPECT_DOUBLE_EQ(scene::sdf(two("offset", ", \"r\": -0.25"), p), 0.75);
  // A complement alone is unbounded: clip it with a big box.
  const scene::Scene c = parse(R"({"type": "intersection", "children": [{"type": "box", "size": [99, 99, 99]},
      {"type": "complement", "children": [)" + a + ", " + b + "]}]}");
  EXPECT_DOUBLE_EQ(scene::sdf(c, p), -0.5);
  // N-ary difference: first minus every other child.
  const scene::Scene d3 = parse(R"({"type": "difference", "children": [{"type": "box", "size": [4, 4, 4]},
      {"type": "sphere", "r": 1}, {"type": "translate", "v": [2, 0, 0], "children": [{"type": "sphere", "r": 1}]}]})");
  EXPECT_DOUBLE_EQ(scene::sdf(d3, dvec3(0)), 1.0);
  EXPECT_DOUBLE_EQ(scene::sdf(d3, dvec3(1.5, 0, 0)), 0.5);
  EXPECT_DOUBLE_EQ(scene::sdf(d3, dvec3(0, 1.5, 0)), -0.5);
}

TEST(scenegenCpu, Transforms) {
  // rotate 90 degrees about z: a box long in x becomes long in y (exact: matrix entries 0 and 1).
  const scene::Scene r = parse(R"({"type": "rotate", "axis": [0, 0, 1], "deg": 90, "children": [
      {"type": "box", "size": [4, 1, 1]}]})");
  EXPECT_DOUBLE_EQ(scene::sdf(r, dvec3(0, 3, 0)), 1.0);
  EXPECT_DOUBLE_EQ(scene::sdf(r, dvec3(3, 0, 0)), 2.5);
  // A right-handed rotation: +x turns towards +y.
  const scene::Scene r30 = parse(R"({"type": "rotate", "axis": [0, 0, 2], "deg": 30, "children": [
      {"type": "translate", "v": [1, 0, 0], "children": [{"type": "sphere", "r": 0.1}]}]})");
  EXPECT_NEAR(scene::sdf(r30, dvec3(std::cos(M_PI / 6), std::sin(M_PI / 6), 0)), -0.1, 1e-15);
  // A uniform scale is exact: s f(p / s).
  const scene::Scene s = parse(R"({"type": "scale", "s": 2, "children": [{"type": "sphere", "r": 1}]})");
  EXPECT_DOUBLE_EQ(scene::sdf(s, dvec3(5, 0, 0)), 3.0);
  // A non-uniform scale is min(s) f(S^-1 p): an ellipsoid, a bound.
  const scene::Scene e = parse(R"({"type": "scale", "s": [2, 1, 1], "children": [{"type": "sphere", "r": 1}]})");
  EXPECT_DOUBLE_EQ(scene::sdf(e, dvec3(4, 0, 0)), 1.0);  // the true distance is 2
  EXPECT_DOUBLE_EQ(scene::sdf(e, dvec3(0, 3, 0)), 2.0);  // exact on the short axes
  // A matrix: a pure translation, a mirror, and a shear (scaled by the smallest singular value).
  const scene::Scene t = parse(R"({"type": "matrix", "m": [[1, 0, 0, 1], [0, 1, 0, 2], [0, 0, 1, 3], [0, 0, 0, 1]],
      "children": [{"type": "sphere", "r": 1}]})");
  EXPECT_DOUBLE_EQ(scene::sdf(t, dvec3(1, 2, 3)), -1.0);
  EXPECT_EQ(t.root().xf.map, scene::PointMap::Translate);
  const scene::Scene m = parse(R"({"type": "matrix", "m": [[-1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]],
      "children": [{"type": "translate", "v": [2, 0, 0], "children": [{"type": "sphere", "r": 1}]}]})");
  EXPECT_DOUBLE_EQ(scene::sdf(m, dvec3(-2, 0, 0)), -1.0);
  EXPECT_EQ(m.root().xf.distance_scale, 1.0);
  const scene::Scene sh = parse(R"({"type": "matrix", "m": [[1, 1, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]],
      "children": [{"type": "sphere", "r": 1}]})");
  // Singular values of [[1, 1], [0, 1]]: (sqrt 5 -+ 1) / 2.
  EXPECT_NEAR(sh.root().xf.distance_scale, (std::sqrt(5.0) - 1.0) / 2.0, 1e-15);
  EXPECT_NEAR(scene::sdf(sh, dvec3(0, 0, 3)), 2.0 * (std::sqrt(5.0) - 1.0) / 2.0, 1e-15);
}

// ---- Properties ------------------------------------------------------------------------------------
// Exactness of an SDF f at p: the ball of radius |f(p)| holds no surface point (sampled), and the
// point p - f(p) grad f(p) lies on the surface.
void expect_exact(const scene::Scene& s, int points, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int touching = 0, total = 0;
  for (const dvec3& p : random_points(s.bounds, points, seed)) {
    const double d = scene::sdf(s, p);
    if (std::abs(d) < 1e-6) continue;
    ++total;
    for (int k = 0; k < 64; ++k) {
      dvec3 v(u(rng), u(rng), u(rng));
      if (glm::length(v) > 1.0 || glm::length(v) == 0.0) continue;
      const double inner = scene::sdf(s, p + 0.999 * std::abs(d) * v);
      ASSERT_TRUE(inner * d > 0.0) << "surface inside the ball at " << p.x << " " << p.y << " " << p.z;
    }
    const double h = 1e-6;
    const dvec3 g(scene::sdf(s, p + dvec3(h, 0, 0)) - scene::sdf(s, p - dvec3(h, 0, 0)),
                  scene::sdf(s, p + dvec3(0, h, 0)) - scene::sdf(s, p - dvec3(0, h, 0)),
                  scene::sdf(s, p + dvec3(0, 0, h)) - scene::sdf(s, p - dvec3(0, 0, h)));
    if (glm::length(g) == 0.0) continue;
    const dvec3 q = p - d * glm::normalize(g);
    touching += std::abs(scene::sdf(s, q)) < 1e-5;
  }
  EXPECT_GE(touching, total * 99 / 100) << "of " << total;
}

TEST(scenegenCpu, PrimitivesAreExact) {
  for (const char* root : {R"({"type": "sphere", "r": 0.8})", R"({"type": "box", "size": [1, 2, 0.6]})",
                           R"({"type": "cylinder", "r": 0.5, "h": 1.5, "axis": "y"})",
                           R"({"type": "cone", "r1": 0.7, "r2": 0.2, "h": 1.2, "axis": "x"})",
                           R"({"type": "cone", "r1": 0.0, "r2": 0.6, "h": 0.8})",
                           R"({"type": "torus", "R": 0.8, "r": 0.3, "axis": "z"})",
                           R"({"type": "rotate", "axis": [1, 2, 3], "deg": 40, "children": [{"type": "box", "size": [1, 2, 0.6]}]})",
                           R"({"type": "scale", "s": 1.7, "children": [{"type": "cone", "r1": 0.7, "r2": 0.2, "h": 1.2}]})"}) {
    SCOPED_TRACE(root);
    expect_exact(parse(root), 400, 11);
  }
}

// |f(p) - f(q)| <= |p - q| at random pairs, near and far.
void expect_lipschitz(const scene::Scene& s, int pairs, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double size = s.bounds.diagonal();
  const auto points = random_points(s.bounds, pairs, seed);
  for (int i = 0; i < pairs; ++i) {
    const dvec3 p = points[i];
    const double scale = (i % 2 ? 0.01 : 0.3) * size;
    const dvec3 q = p + scale * dvec3(u(rng), u(rng), u(rng));
    const double lhs = std::abs(scene::sdf(s, p) - scene::sdf(s, q));
    ASSERT_LE(lhs, glm::length(p - q) * (1.0 + 1e-9) + 1e-12) << "at " << p.x << " " << p.y << " " << p.z;
  }
}

TEST(scenegenCpu, NonUniformScaleAndMatrixAreLowerBounds) {
  const scene::Scene e = parse(R"({"type": "scale", "s": [2, 0.5, 1], "children": [{"type": "sphere", "r": 1}]})");
  const scene::Scene m = parse(R"({"type": "matrix", "m": [[1, 0.8, 0, 0], [0, 1, 0.3, 0], [0.2, 0, 0.5, 0], [0, 0, 0, 1]],
      "children": [{"type": "box", "size": [1, 1, 1]}]})");
  for (const scene::Scene* s : {&e, &m}) {
    expect_lipschitz(*s, 20000, 5);
  }
  // The ellipsoid's value never exceeds the true distance (brute force: a dense surface sampling,
  // whose nearest sample is at least the true distance away) and has the right sign.
  std::vector<dvec3> surface;
  for (int i = 0; i <= 400; ++i) {
    const double theta = M_PI * i / 400;
    for (int j = 0; j < 800; ++j) {
      const double phi = 2 * M_PI * j / 800;
      surface.emplace_back(2 * std::sin(theta) * std::cos(phi), 0.5 * std::sin(theta) * std::sin(phi), std::cos(theta));
    }
  }
  for (const dvec3& p : random_points(e.bounds, 150, 9)) {
    double best = 1e300;
    for (const dvec3& q : surface) best = std::min(best, glm::length(p - q));
    const double f = scene::sdf(e, p);
    const dvec3 t = p / dvec3(2, 0.5, 1);
    const bool inside = glm::dot(t, t) < 1.0;
    EXPECT_EQ(f < 0.0, inside);
    EXPECT_LE(std::abs(f), best + 1e-12);
  }
}

TEST(scenegenCpu, ShippedScenesAreOneLipschitz) {
  for (const auto& path : shipped_scenes()) {
    SCOPED_TRACE(path.string());
    const scene::Scene s = scene::load_scene(path);
    expect_lipschitz(s, s.primitive_count > 100 ? 1000 : 4000, 21);
  }
}

TEST(scenegenCpu, BoundsAreConservativeForShippedScenes) {
  for (const auto& path : shipped_scenes()) {
    SCOPED_TRACE(path.string());
    const scene::Scene s = scene::load_scene(path);
    ASSERT_TRUE(s.bounds.finite());
    int inside = 0;
    const int n = s.primitive_count > 100 ? 4000 : 20000;
    for (const dvec3& p : random_points(s.bounds, n, 13, 0.5)) {
      if (scene::sdf(s, p) < 0.0) {
        ++inside;
        ASSERT_TRUE(s.bounds.contains(p, 1e-12)) << "solid outside its box at " << p.x << " " << p.y << " " << p.z;
      }
    }
    EXPECT_GT(inside, 0);
    // Points just outside the box are outside the solid.
    std::mt19937_64 rng(17);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int i = 0; i < 2000; ++i) {
      dvec3 p = s.bounds.lo + dvec3(u(rng), u(rng), u(rng)) * s.bounds.size();
      const int axis = i % 3;
      p[axis] = (i / 3) % 2 ? s.bounds.hi[axis] + 1e-9 + 0.02 * u(rng) * s.bounds.diagonal()
                            : s.bounds.lo[axis] - 1e-9 - 0.02 * u(rng) * s.bounds.diagonal();
      ASSERT_GT(scene::sdf(s, p), 0.0) << "at " << p.x << " " << p.y << " " << p.z;
    }
  }
}

TEST(scenegenCpu, BoundsOfGrowingOperatorsAreConservative) {
  // Offsets and smooth unions above bound-only nodes (intersection, non-uniform scale) grow the
  // box by r / slack; check with dense sampling.
  for (const char* root :
       {R"({"type": "offset", "r": 0.3, "children": [{"type": "intersection", "children": [
            {"type": "box", "size": [2, 2, 2]}, {"type": "rotate", "axis": [1, 1, 0], "deg": 45, "children": [
            {"type": "box", "size": [2, 2, 2]}]}]}]})",
        R"({"type": "smooth_union", "k": 0.8, "children": [
            {"type": "scale", "s": [3, 0.3, 1], "children": [{"type": "sphere", "r": 1}]},
            {"type": "translate", "v": [0, 1, 0], "children": [{"type": "sphere", "r": 0.5}]},
            {"type": "translate", "v": [0, -1, 0], "children": [{"type": "sphere", "r": 0.5}]}]})",
        R"({"type": "offset", "r": 0.5, "children": [{"type": "matrix", "m": [[1, 2, 0, 0], [0, 1, 0, 0],
            [0, 0, 0.5, 0], [0, 0, 0, 1]], "children": [{"type": "torus", "R": 1, "r": 0.2}]}]})"}) {
    SCOPED_TRACE(root);
    const scene::Scene s = parse(root);
    for (const dvec3& p : random_points(s.bounds, 40000, 23, 0.5)) {
      if (scene::sdf(s, p) < 0.0) {
        ASSERT_TRUE(s.bounds.contains(p, 1e-12)) << p.x << " " << p.y << " " << p.z;
      }
    }
  }
}

TEST(scenegenCpu, PaperBoundsAgreeWithReadme) {
  // scenes/paper/README.md: min and max of each model's box.
  struct Expected {
    const char* file;
    dvec3 lo, hi;
  };
  const Expected table[] = {
      {"model0.json", {-1.01, -0.76, -1.01}, {1.01, 3.01, 1.01}},
      {"model1.json", {-0.5, -0.03, -0.25}, {0.5, 0.3, 0.25}},
      {"model2.json", {-1, -0.126, -1}, {1, 0.24, 1}},
      {"model3.json", {-0.5, -0.3, -0.5}, {0.5, 0.7, 0.5}},
      {"model4.json", {-0.55, -0.55, -0.55}, {0.55, 0.55, 0.55}},
      {"model5.json", {-0.55, -0.55, -0.55}, {3.95, 0.55, 3.95}},
      {"model6.json", {-0.5, -0.09, -0.575}, {1.75, 0.3, 1.975}},
      {"model7.json", {-1, -0.126, -1}, {11, 0.24, 11}},
      {"model8.json", {-0.5, -0.5, -0.5}, {7.5, 7.5, 7.5}},
  };
  const int counts[] = {5, 19, 24, 16, 5, 69, 188, 660, 512};
  for (int i = 0; i < 9; ++i) {
    SCOPED_TRACE(table[i].file);
    const scene::Scene s = scene::load_scene(source_dir() / "scenes/paper" / table[i].file);
    EXPECT_EQ(s.primitive_count, counts[i]);
    const scene::Aabb readme{table[i].lo, table[i].hi};
    EXPECT_TRUE(s.bounds.contains(readme, 1e-12));
    for (int k = 0; k < 3; ++k) {  // and no looser than the README's (rounded) numbers
      EXPECT_NEAR(s.bounds.lo[k], readme.lo[k], 1e-9);
      EXPECT_NEAR(s.bounds.hi[k], readme.hi[k], 1e-9);
    }
  }
}

// ---- Colours ---------------------------------------------------------------------------------------
TEST(scenegenCpu, ColourRule) {
  const scene::Scene u = parse(R"({"type": "union", "children": [
      {"type": "translate", "v": [-1, 0, 0], "color": [1, 0, 0], "children": [{"type": "sphere", "r": 0.5}]},
      {"type": "translate", "v": [1, 0, 0], "color": [0, 0, 1], "children": [{"type": "sphere", "r": 0.5}]},
      {"type": "translate", "v": [0, 3, 0], "children": [{"type": "sphere", "r": 0.5}]}]})");
  EXPECT_EQ(scene::color(u, dvec3(-1.5, 0, 0)), dvec3(1, 0, 0));  // closest part
  EXPECT_EQ(scene::color(u, dvec3(1.6, 0, 0)), dvec3(0, 0, 1));
  EXPECT_EQ(scene::color(u, dvec3(0, 3, 0)), scene::default_color());
  EXPECT_EQ(scene::color(u, dvec3(0, 0, 0)), dvec3(1, 0, 0));  // a tie goes to the earlier child
  // Difference: the cut face shows the subtracted part's colour, the rest the first child's.
  const scene::Scene d = parse(R"({"type": "difference", "children": [
      {"type": "box", "size": [2, 2, 2], "color": [0, 1, 0]},
      {"type": "translate", "v": [1, 0, 0], "children": [{"type": "sphere", "r": 0.5, "color": [1, 0, 0]}]}]})");
  EXPECT_EQ(scene::color(d, dvec3(0.5, 0, 0)), dvec3(1, 0, 0));
  EXPECT_EQ(scene::color(d, dvec3(-1, 0, 0)), dvec3(0, 1, 0));
  // Intersection: the part whose surface bounds the solid there.
  const scene::Scene i = parse(R"({"type": "intersection", "children": [
      {"type": "box", "size": [2, 2, 2], "color": [0, 1, 0]}, {"type": "sphere", "r": 1.2, "color": [1, 0, 0]}]})");
  EXPECT_EQ(scene::color(i, dvec3(1, 0, 0)), dvec3(0, 1, 0));
  EXPECT_EQ(scene::color(i, dvec3(0.85, 0.85, 0)), dvec3(1, 0, 0));
  // Smooth operators choose like their hard versions; colour on an operator is inherited below it.
  const scene::Scene s = parse(R"({"type": "smooth_union", "k": 0.5, "color": [0.2, 0.2, 0.2], "children": [
      {"type": "sphere", "r": 0.5}, {"type": "translate", "v": [1, 0, 0], "children": [
      {"type": "sphere", "r": 0.5, "color": [1, 1, 0]}]}]})");
  EXPECT_EQ(scene::color(s, dvec3(-0.4, 0, 0)), dvec3(0.2, 0.2, 0.2));
  EXPECT_EQ(scene::color(s, dvec3(1.4, 0, 0)), dvec3(1, 1, 0));
  double value = 0;
  dvec3 c;
  value = scene::sdf_and_color(s, dvec3(1.4, 0, 0), &c);
  EXPECT_EQ(value, scene::sdf(s, dvec3(1.4, 0, 0)));
  EXPECT_EQ(c, dvec3(1, 1, 0));
}

TEST(scenegenCpu, SingularValues) {
  // Through the matrix node: distance_scale is the smallest singular value.
  const scene::Scene d = parse(R"({"type": "matrix", "m": [[0, 3, 0, 0], [0.5, 0, 0, 0], [0, 0, -2, 0], [0, 0, 0, 1]],
      "children": [{"type": "sphere", "r": 1}]})");
  EXPECT_NEAR(d.root().xf.distance_scale, 0.5, 1e-15);
}

}  // namespace
}  // namespace qtrace::scenegen_test
