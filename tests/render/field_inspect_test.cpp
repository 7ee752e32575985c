// render/field_inspect's check of the quadrics, on the CPU against closed forms: the side test
// against the table of shapes of docs/quadric-math.md, the k bisection, and verify_field on one grid
// point beside a half-space solid, where the samples' failure share and the margin that removes
// every failure are known exactly.
#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "render/field_inspect.hpp"
#include "scenegen/scene.hpp"

namespace qtrace {
namespace {

const glm::dvec3 kAxis(0, 0, 1);

TEST(FieldInspect, SideTestFollowsTheTableOfShapes) {
  using render::quadric_empty_side;
  struct Case {
    double k;
    glm::dvec3 q;
    bool in_e;
  };
  const Case cases[] = {
      {1, {0, 0, 0.5}, false},    {1, {0, 0, 1}, false},       {1, {0, 0, 1.001}, true},   {1, {0.5, 0, 0.5}, false},
      {1, {0.501, 0, 0.5}, true}, {1, {0, 0, -1e-9}, true},    {-1, {0, 0, -0.5}, true},   {-1, {0, 0, -1}, false},
      {-1, {0, 0, -0.999}, true}, {-1, {0, 0, 1e-9}, false},   {-1, {0.5, 0, -0.5}, false}, {0, {5, 0, -1e-9}, true},
      {0, {5, 0, 0}, false},      {0.5, {2, 0, 2}, false},     {0.5, {2, 0, 1.99}, true},  {0.5, {2, 0, 2.01}, false},
      {0.25, {0, 0, -1}, true},   {0.25, {2, 0, 0.5}, false},  {0.25, {2.01, 0, 0.5}, true}, {0, {0, 0, 0}, false},
  };
  for (const auto& c : cases)
    EXPECT_EQ(quadric_empty_side(c.k, kAxis, c.q), c.in_e) << "k " << c.k << " q " << c.q.x << " " << c.q.y << " " << c.q.z;
}

TEST(FieldInspect, LargestKLeavesThePointOutOfETightly) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  int unremovable = 0, lowered = 0;
  for (int i = 0; i < 20000; ++i) {
    const glm::dvec3 n = glm::normalize(glm::dvec3(u(rng), u(rng), u(rng)) + 1e-9);
    const glm::dvec3 q = 3.0 * glm::dvec3(u(rng), u(rng), u(rng));
    const double k = u(rng);
    const double kk = render::largest_k_without(k, n, q);
    if (std::isnan(kk)) {
      EXPECT_TRUE(render::quadric_empty_side(-1, n, q));
      ++unremovable;
      continue;
    }
    ASSERT_LE(kk, k);
    EXPECT_FALSE(render::quadric_empty_side(kk, n, q));
    if (kk < k) {
      ++lowered;
      EXPECT_TRUE(render::quadric_empty_side(std::min(k, kk + 1e-12), n, q)) << "not the largest k";
    }
  }
  EXPECT_GT(unremovable, 0);
  EXPECT_GT(lowered, 1000);
}

// One grid point at the origin, the grid's box [-1, 1]^3, and a solid that fills z >= 1/2 of it (a
// large box whose face is the plane z = 1/2). The build's hit tolerance is 1e-3 cells = 0.002, so a
// sample fails when it lies at z > 0.502.
class OnePointField : public ::testing::Test {
 protected:
  static constexpr double kTolerance = 0.002;
  static double z_fail() { return 0.5 + kTolerance; }
  const scene::Scene scene = scene::parse_json_scene(
      R"({"qtrace_scene": 1, "root": {"type": "translate", "v": [0, 0, 5], "children": [{"type": "box", "size": [10, 10, 9]}]}})",
      "half-space.json");
  render::FieldLayout layout;
  render::FieldSettings settings;

  void SetUp() override {
    layout.lo = glm::dvec3(-1);
    layout.cell = 2;
    layout.res = glm::uvec3(1);
  }

  render::FieldVerification verify(double k, glm::dvec3 n, std::uint32_t samples) { return verify(scene, k, n, samples); }
  render::FieldVerification verify(const scene::Scene& solid, double k, glm::dvec3 n, std::uint32_t samples) {
    render::FieldPoint p;
    p.d = 0.5f;
    p.k = float(k);
    p.n = glm::vec3(n);
    p.valid = true;
    render::VerifySettings v;
    v.samples = samples;
    v.threads = 2;
    return render::verify_field(solid, layout, settings, {p}, v);
  }
};

TEST_F(OnePointField, AxisTowardsTheSolidFindsTheMarginThatRemovesEveryFailure) {
  // n towards the solid, 0 < k < 1/2: S is the inside of a hyperboloid sheet ahead of the pivot,
  // k^2 rho^2 <= (1 - 2k) z^2 + k z. The solid points in the box that need the lowest k are at the
  // box's corners rho = sqrt(2) on the face z = 0.502: 2 k^2 + (2 z^2 - z) k - z^2 = 0 there.
  const double z = 0.5 + kTolerance, b = 2 * z * z - z;
  const double k_lowest = (-b + std::sqrt(b * b + 8 * z * z)) / 4;
  const double k = 0.45;
  const auto v = verify(k, kAxis, 50000);
  EXPECT_EQ(v.points_checked, 1u);
  EXPECT_EQ(v.samples, 50000u);
  EXPECT_GT(v.wrong_side, 0u);
  EXPECT_EQ(v.inside_solid, v.wrong_side);  // the grid point is outside the solid
  EXPECT_EQ(v.unremovable, 0u);
  ASSERT_EQ(v.failing.size(), 1u);
  // No sample can need more than the corner; the samples nearest the corner need nearly as much.
  std::printf("  extra margin %.6f, at most %.6f\n", v.extra_margin, k - k_lowest);
  EXPECT_LE(v.extra_margin, k - k_lowest + 1e-9);
  EXPECT_GE(v.extra_margin, k - k_lowest - 0.02);
  // The plane is seen from the pivot everywhere: the failures are where the segment to them crosses
  // the plane (at z = 0.498, the first point within the tolerance) outside S, which needs at most as
  // much as the corner there.
  const double zs = 0.5 - kTolerance, bs = 2 * zs * zs - zs;
  const double k_seen = (-bs + std::sqrt(bs * bs + 8 * zs * zs)) / 4;
  EXPECT_GT(v.seen, 0u);
  EXPECT_LE(v.seen, v.wrong_side);
  EXPECT_LE(v.seen_extra_margin, k - k_seen + 1e-9);
  EXPECT_GE(v.seen_extra_margin, k - k_seen - 0.02);
  // Every k up to k_lowest keeps the solid out of E.
  EXPECT_EQ(verify(k_lowest - 1e-6, kAxis, 20000).wrong_side, 0u);
  EXPECT_EQ(verify(0.0, kAxis, 20000).wrong_side, 0u);
}

TEST_F(OnePointField, SamplesAreUniformInEWithinTheBox) {
  // n away from the solid, k = 0: E is the half of the box with z > 0 (sampled from the box), of
  // which the part with z > 0.502 is solid.
  auto v = verify(0.0, -kAxis, 50000);
  EXPECT_NEAR(double(v.wrong_side) / double(v.samples), 1 - z_fail(), 0.02);
  // Of them, those in E(-1), the ball of radius 1/2 centred at z = 1/2, which no k removes: the cap
  // of height h = 1/2 - 0.002 above z = 0.502, pi h^2 (3 r - h) / 3, over E's volume 4.
  const double h = 0.5 - kTolerance;
  EXPECT_NEAR(double(v.unremovable) / double(v.samples), std::numbers::pi * h * h * (1.5 - h) / 3 / 4, 0.01);

  // k = -0.9: E is the ellipsoid 0.81 rho^2 < 0.9 s - 0.8 s^2 behind the pivot (s = z > 0, up to
  // s = 1.125, cut by the box at s = 1), sampled from a cylinder around it. The share of it beyond
  // s = 0.502, from the volume F(s) = pi / 0.81 (0.45 s^2 - 0.8 s^3 / 3) below s:
  const auto F = [](double s) { return std::numbers::pi / 0.81 * (0.45 * s * s - 0.8 * s * s * s / 3); };
  v = verify(-0.9, -kAxis, 50000);
  EXPECT_EQ(v.samples, 50000u);
  EXPECT_NEAR(double(v.wrong_side) / double(v.samples), (F(1) - F(z_fail())) / F(1), 0.02);
  // E(-1) lies inside E(-0.9): some of the failures no k removes, not all.
  EXPECT_GT(v.unremovable, 0u);
  EXPECT_LT(v.unremovable, v.wrong_side);
}

TEST_F(OnePointField, FailuresBehindSurfaceInSAreNotSeen) {
  // A taller box, z in [-1, 3], and a slab z in [0.5, 2]; k = 1: S is the ball of diameter 1 ahead
  // of the pivot, which holds the slab's face for rho < 1/2. Solid in E off the ball's side is seen
  // (the way there crosses the face outside the ball); solid above the ball, behind the face that
  // lies in S, is not.
  layout.res = glm::uvec3(1, 1, 2);
  const auto slab = scene::parse_json_scene(
      R"({"qtrace_scene": 1, "root": {"type": "translate", "v": [0, 0, 1.25], "children": [{"type": "box", "size": [10, 10, 1.5]}]}})",
      "slab.json");
  const auto v = verify(slab, 1.0, kAxis, 50000);
  EXPECT_EQ(v.samples, 50000u);
  EXPECT_GT(v.seen, 0u);
  EXPECT_LT(v.seen, v.wrong_side);
  // A sample seen through the face: the face point within rho < 1/2 of the axis is in S.
  EXPECT_EQ(v.seen_unremovable, 0u);
  EXPECT_GT(v.seen_extra_margin, 0.0);
}

}  // namespace
}  // namespace qtrace
